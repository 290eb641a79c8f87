//! robot-energy: how much electric energy an industrial arm spends on a motion, and which
//! timing spends least.
//!
//! A tour, following MODEL.md sections 3-5:
//! - [`trajectory`]: synchronised joint-space point-to-point motion (trapezoid, S-curve,
//!   quintic, through via poses), evaluated analytically, with its smooth pieces exposed;
//! - [`drive`]: the gear and PMSM drive model, power and limits of one joint;
//! - [`energy`]: the energy integral (paper Eq. 18) under a regeneration policy, its breakdown
//!   and the feasibility check; [`quadrature`] holds the Gauss-Legendre machinery behind it;
//! - [`sweep`]: energy against duration and the energy-optimal timing ([`optimize`]).
//!
//! Everything is generic over [`RobotDynamics`], so the generated closed-form models and the
//! numeric reference model are interchangeable.
//!
//! The energy of a 1.5 s point-to-point motion of the shipped two-link arm:
//!
//! ```
//! use robot_energy::energy::{EnergyOptions, energy};
//! use robot_energy::sweep::joint_limits;
//! use robot_energy::trajectory::{Profile, Trajectory};
//!
//! let arm = robot_generated::find("planar2").unwrap().model;
//! let limits = joint_limits(arm);
//! let motion = Trajectory::ptp(&[0.0, 0.0], &[1.0, 1.0], 1.5, Profile::trapezoid(0.25), &limits)
//!     .unwrap();
//! let report = energy(arm, &motion, &EnergyOptions::default()).unwrap();
//! assert!(report.energy_j > 0.0);
//! ```
#![deny(missing_docs)]

pub mod batch;
pub mod caps;
pub mod drive;
pub mod energy;
pub mod finite;
pub mod identify;
pub mod optimize;
pub(crate) mod parallel;
pub mod program;
pub mod quadrature;
pub mod recorded;
pub mod report;
pub mod sweep;
pub mod text;
pub mod trajectory;

pub use robot_core::*;

/// `robot!("robots/my_arm.yaml")`: closed-form dynamics of a robot description, generated at
/// compile time (path relative to the calling crate's `CARGO_MANIFEST_DIR`). The generated
/// code names `::robot_core` by absolute path, so the calling crate depends on `robot-core`
/// as well. See `dh_macro` and `robot_emit` for the generated API.
pub use dh_macro::robot;

pub mod mass_matrix_check;
pub mod mass_properties;
pub mod output;
pub mod progress;
pub mod simulate;
pub mod stl;
