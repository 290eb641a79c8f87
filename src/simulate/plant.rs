//! The drive chain both simulation structures integrate: per drive the PMSM's d-q equations
//! with the hot winding resistance, the inverter's average-value loss, and the power split the
//! energy accumulators carry; and the RK4 step they share. The arm's side (gear in both
//! directions, joint-side friction, rotor inertia) is [`super::forward`].
//!
//! The loss equations are the algebraic evaluator's (docs/MODEL.md sections 3-4,
//! [`crate::drive`]), taken on the simulated currents instead of `i_d = 0` and the neglected
//! `L di/dt`:
//!
//! ```text
//! copper   = 3/2 Rs(T) (i_d^2 + i_q^2)
//! P_inv    = 3 [ (2/pi) (v_threshold + f_sw E_sw) I + r_on I^2 / 2 ],  I = sqrt(i_d^2 + i_q^2)
//! P        = 3/2 (u_d i_d + u_q i_q) + P_inv        drive power at its DC link
//! ```
//!
//! The model's PMSM update ([`RobotDynamics::pmsm_derivatives`]; generated models fold the
//! file's `rs` in) takes the resistance at 20 C; the hot part `(Rs(T) - rs) i / L` is
//! subtracted here, so both axes see `Rs(T)` exactly as the evaluator does. At 20 C nothing is
//! added and the result is bit-identical to the model's update.

use robot_core::{Drive, PmsmState, RobotDynamics};

use super::SimError;
use super::forward::{DriveConstants, JointSide};

/// Per-drive constants of the electrical plant and the controllers, copied out of the model
/// once (zeros for a joint without a drive).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct MotorConsts {
    /// Pole pairs.
    pub p: f64,
    /// Phase resistance at the winding temperature, ohm.
    pub rs: f64,
    /// Phase resistance the model's PMSM update uses (the file's `rs`, at 20 C), ohm.
    pub rs_model: f64,
    pub ld: f64,
    pub lq: f64,
    pub psi: f64,
    /// Torque constant `3/2 p psi_m`, N m/A.
    pub kt: f64,
    pub i_max: f64,
    pub speed_max: f64,
    /// Inverter loss `inv_linear I + inv_quadratic I^2` (both 0 without an inverter).
    pub inv_linear: f64,
    pub inv_quadratic: f64,
    pub has_inverter: bool,
}

impl MotorConsts {
    /// From a joint's drive.
    pub fn of(d: &Drive) -> MotorConsts {
        let mo = d.motor;
        let c = crate::drive::DriveConsts::new(Some(d));
        MotorConsts {
            p: mo.pole_pairs as f64,
            rs: mo.resistance(),
            rs_model: mo.rs,
            ld: mo.ld,
            lq: mo.lq,
            psi: mo.psi_m,
            kt: 1.5 * mo.pole_pairs as f64 * mo.psi_m,
            i_max: mo.i_max.unwrap_or(f64::INFINITY),
            speed_max: mo.speed_max.unwrap_or(f64::INFINITY),
            inv_linear: c.inv_linear,
            inv_quadratic: c.inv_quadratic,
            has_inverter: c.has_inverter(),
        }
    }
}

/// One drive's electrical state derivative and powers at one instant.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Electrics {
    pub di_d: f64,
    pub di_q: f64,
    pub tau_e: f64,
    /// Power at the drive's DC link, `3/2 (u_d i_d + u_q i_q) + P_inv`, W.
    pub power: f64,
    /// Copper loss, W.
    pub copper: f64,
    /// Inverter loss, W.
    pub inverter: f64,
}

/// Drive `i`'s PMSM update and powers (module doc) at currents `(i_d, i_q)`, applied voltages
/// `(u_d, u_q)` and rotor speed `w_m`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn electrics<M: RobotDynamics + ?Sized>(
    model: &M,
    i: usize,
    m: &MotorConsts,
    i_d: f64,
    i_q: f64,
    u_d: f64,
    u_q: f64,
    w_m: f64,
) -> Result<Electrics, SimError> {
    let pm = model
        .pmsm_derivatives(i, PmsmState { i_d, i_q }, u_d, u_q, w_m)
        .ok_or_else(|| {
            SimError::BadConfig(format!(
                "joint {} has a drive but the model gives no PMSM update",
                i + 1
            ))
        })?;
    let (mut di_d, mut di_q) = (pm.di_d, pm.di_q);
    if m.rs != m.rs_model {
        let dr = m.rs - m.rs_model;
        di_d -= dr * i_d / m.ld;
        di_q -= dr * i_q / m.lq;
    }
    let p_motor = 1.5 * (u_d * i_d + u_q * i_q);
    let (inverter, power) = if m.has_inverter {
        let amp = i_d.hypot(i_q);
        let l = m.inv_linear * amp + m.inv_quadratic * amp * amp;
        (l, p_motor + l)
    } else {
        (0.0, p_motor)
    };
    Ok(Electrics {
        di_d,
        di_q,
        tau_e: pm.tau_e,
        power,
        copper: 1.5 * m.rs * (i_d * i_d + i_q * i_q),
        inverter,
    })
}

/// The arm-side powers of joint `i` after [`super::forward::forward_dynamics`], W.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct JointPowers {
    /// Gear loss `tau_load w_m - tau_j qd` (0 for an ideal torque source).
    pub gear: f64,
    /// Joint-side friction loss `tau_f qd`.
    pub joint_friction: f64,
    /// Rigid-body power `tau qd = (tau_j - tau_f) qd`, the rate of change of the arm's kinetic
    /// plus potential energy.
    pub mechanical: f64,
}

/// [`JointPowers`] of joint `i` at joint speed `qd`, with the joint friction torque `tau_f` the
/// forward dynamics used ([`super::forward::Workspace::joint_friction`]).
#[inline]
pub(crate) fn joint_powers(
    d: &DriveConstants,
    side: &JointSide,
    tau_f: f64,
    i: usize,
    qd: f64,
) -> JointPowers {
    let gear = if d.driven[i] {
        side.tau_load[i] * d.gear_ratio[i] * qd - side.tau_joint[i] * qd
    } else {
        0.0
    };
    let through_gear = side.tau_joint[i] * qd;
    if d.joint_coulomb[i] == 0.0 && d.joint_viscous[i] == 0.0 {
        return JointPowers {
            gear,
            joint_friction: 0.0,
            mechanical: through_gear,
        };
    }
    let jf = tau_f * qd;
    JointPowers {
        gear,
        joint_friction: jf,
        mechanical: through_gear - jf,
    }
}

/// One classic RK4 step of `x' = f(stage, x)` over `h`, with the first stage's derivative `k1`
/// already evaluated at `x` (the callers observe its outputs); `f(s, xs, dx)` evaluates stage
/// `s` = 1, 2, 3 (at `t + h/2`, `t + h/2`, `t + h`). Returns whether the new state is finite.
pub(crate) fn rk4<const N: usize>(
    x: &mut [f64; N],
    h: f64,
    k1: &[f64; N],
    mut f: impl FnMut(usize, &[f64; N], &mut [f64; N]) -> Result<(), SimError>,
) -> Result<bool, SimError> {
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut xs = [0.0; N];
    for j in 0..N {
        xs[j] = x[j] + 0.5 * h * k1[j];
    }
    f(1, &xs, &mut k2)?;
    for j in 0..N {
        xs[j] = x[j] + 0.5 * h * k2[j];
    }
    f(2, &xs, &mut k3)?;
    for j in 0..N {
        xs[j] = x[j] + h * k3[j];
    }
    f(3, &xs, &mut k4)?;
    let mut finite = true;
    for j in 0..N {
        let v = x[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        finite &= v.is_finite();
        x[j] = v;
    }
    Ok(finite)
}
