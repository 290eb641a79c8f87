//! Partial derivatives of the arm's rigid-body forward dynamics, for linearising it in
//! model-predictive and optimal control (what Pinocchio's `computeABADerivatives` gives).
//!
//! With `qdd = FD(q, qd, tau) = B(q)^-1 (tau - C(q, qd) qd - g(q))`, differentiating the
//! identity `ID(q, qd, FD(q, qd, tau)) = tau` gives (Carpentier and Mansard, "Analytical
//! derivatives of rigid body dynamics algorithms", RSS 2018)
//!
//! ```text
//! d qdd / d q   = -B^-1 d tau / d q     (at qdd = FD)
//! d qdd / d qd  = -B^-1 d tau / d qd
//! d qdd / d tau =  B^-1
//! ```
//!
//! so one call of [`RobotDynamics::inverse_dynamics_derivatives`] and one Cholesky
//! factorisation of `B` give all three. The dynamics are those of
//! [`RobotDynamics::inverse_dynamics`]: the rigid bodies, without the drives' rotor inertia
//! and friction (the simulation's [`super::forward_dynamics`] adds those).

use robot_core::{DerivativesError, Payload, RobotDynamics};

use super::SimError;
use super::forward::{MAX_DOF, cholesky_factor, cholesky_substitute};

/// Forward dynamics and its partial derivatives at one state, `n x n` matrices row-major with
/// stride `n` (entry `i * n + j` is the derivative of `qdd_i` with respect to `q_j`, `qd_j`
/// or `tau_j`).
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardDerivatives {
    /// Joint accelerations `FD(q, qd, tau)`, `n`.
    pub qdd: Vec<f64>,
    /// `d qdd / d q`, `n * n`.
    pub dqdd_dq: Vec<f64>,
    /// `d qdd / d qd`, `n * n`.
    pub dqdd_dqd: Vec<f64>,
    /// `d qdd / d tau = B(q)^-1`, `n * n`.
    pub dqdd_dtau: Vec<f64>,
}

/// [`ForwardDerivatives`] of `model` at `(q, qd)` under joint torques `tau` (slices of length
/// `model.dof()`, at most [`MAX_DOF`]). Fails when the model has no inverse-dynamics
/// derivatives ([`SimError::NoDerivatives`]; `robot!` types and the numeric model have them),
/// when `B(q)` is not positive definite, or when a result is not finite.
pub fn forward_dynamics_derivatives<M: RobotDynamics + ?Sized>(
    model: &M,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    payload: &Payload,
) -> Result<ForwardDerivatives, SimError> {
    let n = model.dof();
    if n > MAX_DOF {
        return Err(SimError::TooManyJoints {
            dof: n,
            max: MAX_DOF,
        });
    }
    robot_core::check_len("tau", tau.len(), n)?;
    const S: usize = MAX_DOF;
    let mut b = [0.0; S * S];
    let mut bias = [0.0; S];
    let zero = [0.0; S];
    // `B` and the bias `C qd + g` (the inverse dynamics at zero acceleration) in one call.
    let mut b_dense = [0.0; S * S];
    model.mass_matrix_and_inverse_dynamics(
        q,
        qd,
        &zero[..n],
        payload,
        &mut b_dense[..n * n],
        &mut bias[..n],
    )?;
    for i in 0..n {
        b[i * S..i * S + n].copy_from_slice(&b_dense[i * n..(i + 1) * n]);
    }
    if !cholesky_factor(n, &mut b) {
        return Err(SimError::SingularMassMatrix);
    }
    let mut qdd = [0.0; MAX_DOF];
    for i in 0..n {
        qdd[i] = tau[i] - bias[i];
    }
    cholesky_substitute(n, &b, &mut qdd);

    let mut tau_id = [0.0; S];
    let (mut dtau_dq, mut dtau_dqd) = ([0.0; S * S], [0.0; S * S]);
    model
        .inverse_dynamics_derivatives(
            q,
            qd,
            &qdd[..n],
            payload,
            &mut tau_id[..n],
            &mut dtau_dq[..n * n],
            &mut dtau_dqd[..n * n],
        )
        .map_err(|e| match e {
            DerivativesError::Dimension(d) => SimError::Dimension(d),
            DerivativesError::Unavailable => SimError::NoDerivatives,
        })?;
    // Column j of each result is B^-1 times column j of the right-hand side.
    let solve = |rhs: &dyn Fn(usize, usize) -> f64| -> Vec<f64> {
        let mut out = vec![0.0; n * n];
        for j in 0..n {
            let mut col = [0.0; MAX_DOF];
            for (i, c) in col.iter_mut().enumerate().take(n) {
                *c = rhs(i, j);
            }
            cholesky_substitute(n, &b, &mut col);
            for i in 0..n {
                out[i * n + j] = col[i];
            }
        }
        out
    };
    let out = ForwardDerivatives {
        qdd: qdd[..n].to_vec(),
        dqdd_dq: solve(&|i, j| -dtau_dq[i * n + j]),
        dqdd_dqd: solve(&|i, j| -dtau_dqd[i * n + j]),
        dqdd_dtau: solve(&|i, j| if i == j { 1.0 } else { 0.0 }),
    };
    let all = [&out.qdd, &out.dqdd_dq, &out.dqdd_dqd, &out.dqdd_dtau];
    if all.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(SimError::NonFinite);
    }
    Ok(out)
}
