//! Closed-form robot dynamics generated at compile time: one dependency for the [`robot!`]
//! macro and everything its code names ([`RobotDynamics`], [`Payload`], [`Drive`], ...).
//!
//! ```
//! robot_dynamics::robot!("../generated/robots/planar2.yaml"); // relative to CARGO_MANIFEST_DIR
//!
//! use robot_dynamics::{Payload, RobotDynamics};
//! let q = [0.3, -0.2];
//! let b = Planar2.mass_matrix(&q, &Payload::NONE); // [[f64; 2]; 2], kg m^2
//! assert!((b[0][1] - b[1][0]).abs() < 1e-15);      // B is symmetric
//! assert_eq!(Planar2.dof(), 2);                     // and the trait's slice interface
//! ```
//!
//! The generated type (named after the YAML `name`, `planar2` -> `Planar2`) has the
//! description's data as constants, fixed-size-array functions (`mass_matrix`,
//! `coriolis_matrix`, `gravity`, `inverse_dynamics`, `forward_kinematics`, `tcp_velocity`,
//! `pmsm_derivatives`, ...) and implements [`RobotDynamics`]; `robot-emit` documents the
//! generated API. This crate is `#![no_std]` without its default `std` feature.
//!
//! The energy runtime (trajectories, the drive model, energy, sweeps, simulation) is the
//! `robot-energy` crate; it takes any [`RobotDynamics`]. Loading a description at run time and
//! the numeric reference model are `robot-spec`.
#![no_std]
#![deny(missing_docs)]

pub use robot_core::*;

/// Generates the robot type described by the YAML file at the given path (relative to the
/// calling crate's `CARGO_MANIFEST_DIR`). The generated code names this crate's items, so
/// the calling crate needs no other dependency. A bad file is one `compile_error!` naming the
/// file, line, column and field; the type is still emitted with its full interface (values
/// zero), so code using it adds no errors of its own.
#[macro_export]
macro_rules! robot {
    ($($input:tt)*) => {
        $crate::__macro::robot! { @runtime $crate; $($input)* }
    };
}

#[doc(hidden)]
pub mod __macro {
    pub use dh_macro::robot;
}
