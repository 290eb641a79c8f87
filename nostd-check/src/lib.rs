//! A `#![no_std]` crate that embeds one robot, as a controller would: it proves that the code
//! `robot!` generates needs neither `std` nor an allocator (`sin_cos` comes from `libm` when
//! `robot-dynamics` is built without its `std` feature), and that `robot-dynamics` is the only
//! dependency a downstream crate needs (the generated code names nothing else).
//!
//! Build it on its own, so that cargo does not unify `robot-core`'s features with the rest of
//! the workspace: `cargo build -p nostd-check`.
#![no_std]
#![deny(missing_docs)]

robot_dynamics::robot!("../generated/robots/kr5_arc.yaml");

/// Gravity torques of the KR 5 arc at `q` with no payload, N m: what a controller's
/// feed-forward would call.
pub fn gravity_feed_forward(q: &[f64; 6]) -> [f64; 6] {
    Kr5Arc.gravity(q, &robot_dynamics::Payload::NONE)
}

/// Inverse dynamics through the trait's slice interface, which reports wrong lengths as
/// errors instead of panicking.
pub fn torques(
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), robot_dynamics::DimensionError> {
    // The inherent fixed-size `inverse_dynamics` shadows the trait method in method-call
    // syntax, so the slice version is called through the trait.
    robot_dynamics::RobotDynamics::inverse_dynamics(
        &Kr5Arc,
        q,
        qd,
        qdd,
        &robot_dynamics::Payload::NONE,
        tau,
    )
}
