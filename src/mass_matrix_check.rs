//! Why a mass matrix cannot be inverted, in terms of the robot file. The forward dynamics of
//! the simulation solves `(B(q) + diag(N^2 Jm)) qdd = ...`; a robot whose distal links are
//! massless and whose drives have no rotor inertia has a zero row there, which the energy
//! evaluator (inverse dynamics only) never notices. This module names the joints.

use robot_core::{DimensionError, Payload, RobotDynamics};

/// Joint-space inertia `B(q) + diag(N^2 Jm)`, row-major.
pub fn joint_inertia<M: RobotDynamics + ?Sized>(
    model: &M,
    q: &[f64],
    payload: &Payload,
) -> Result<Vec<f64>, DimensionError> {
    let n = model.dof();
    let mut b = vec![0.0; n * n];
    model.mass_matrix(q, payload, &mut b)?;
    for i in 0..n {
        if let Some(d) = model.drive(i) {
            b[i * n + i] += d.gear_ratio * d.gear_ratio * d.motor.j;
        }
    }
    Ok(b)
}

/// Whether the joint-space inertia at `q` is positive definite; when it is not, a message
/// naming the joints without inertia (or the first joint whose row depends on the others)
/// and what to change in the robot file.
pub fn diagnose<M: RobotDynamics + ?Sized>(
    model: &M,
    q: &[f64],
    payload: &Payload,
) -> Result<Option<String>, DimensionError> {
    let n = model.dof();
    let b = joint_inertia(model, q, payload)?;
    let name = |i: usize| match model.joint_name(i) {
        Some(s) => format!("joint {} ({})", i + 1, crate::text::escape(s)),
        None => format!("joint {}", i + 1),
    };
    let scale = (0..n).map(|i| b[i * n + i].abs()).fold(0.0, f64::max);
    let zero: Vec<usize> = (0..n)
        .filter(|&i| !(b[i * n + i] > 1e-12 * scale) || !b[i * n + i].is_finite())
        .collect();
    if !zero.is_empty() {
        let names: Vec<String> = zero.iter().map(|&i| name(i)).collect();
        return Ok(Some(format!(
            "the joint-space inertia B(q) + diag(N^2 Jm) is singular: {} {} no inertia about \
             {} axis (the links it moves are massless or have no inertia about it, and {} no \
             rotor inertia). The simulation solves for accelerations and needs it; the energy \
             evaluator does not. Give those links mass and inertia, or their motors a rotor \
             inertia `j`",
            names.join(", "),
            if zero.len() == 1 { "has" } else { "have" },
            if zero.len() == 1 { "its" } else { "their" },
            if zero.len() == 1 {
                "its drive has"
            } else {
                "their drives have"
            },
        )));
    }
    // Cholesky: the first non-positive pivot names a joint whose inertia the joints before
    // it already account for.
    let mut l = b.clone();
    for k in 0..n {
        let mut d = l[k * n + k];
        for j in 0..k {
            d -= l[k * n + j] * l[k * n + j];
        }
        if !(d > 1e-12 * scale) {
            return Ok(Some(format!(
                "the joint-space inertia B(q) + diag(N^2 Jm) is singular at the start pose: \
                 {} adds no inertia of its own to joints 1..{} (its motion is a combination \
                 of theirs). The simulation needs a positive definite inertia; give the links \
                 it moves inertia about its axis, or its motor a rotor inertia `j`",
                name(k),
                k
            )));
        }
        let d = d.sqrt();
        l[k * n + k] = d;
        for i in k + 1..n {
            let mut s = l[i * n + k];
            for j in 0..k {
                s -= l[i * n + j] * l[k * n + j];
            }
            l[i * n + k] = s / d;
        }
    }
    Ok(None)
}
