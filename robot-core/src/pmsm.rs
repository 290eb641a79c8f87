//! The d-q model of one PMSM (MODEL.md section 3, paper Eqs. 7-12).

use crate::Motor;

/// Electrical state of one motor: d and q currents, A.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PmsmState {
    /// d-axis current, A.
    pub i_d: f64,
    /// q-axis current, A.
    pub i_q: f64,
}

/// What the PMSM update returns.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PmsmDerivatives {
    /// `di_d/dt`, A/s (Eq. 11).
    pub di_d: f64,
    /// `di_q/dt`, A/s (Eq. 12).
    pub di_q: f64,
    /// Electromagnetic torque `tau_e = 3/2 p (psi_m i_q + (Ld - Lq) i_d i_q)`, N m (Eq. 10).
    pub tau_e: f64,
}

/// Eqs. 10-12 for motor `m` at rotor speed `w_m` (mechanical, rad/s):
///
/// ```text
/// di_d/dt = (u_d - Rs i_d + Lq p w_m i_q) / Ld
/// di_q/dt = (u_q - Rs i_q - Ld p w_m i_d - psi_m p w_m) / Lq
/// ```
///
/// ```
/// # use robot_core::{Motor, pmsm::{derivatives, PmsmState}};
/// let m = Motor { pole_pairs: 4, rs: 0.5, ld: 2e-3, lq: 2e-3, psi_m: 0.1, j: 1e-4, b: 0.0,
///                 tau_c: 0.0, i_max: None, speed_max: None, winding_temperature: 20.0,
///                 copper_coefficient: 0.00393 };
/// // At standstill with i_q = 2 A, the steady voltage is Rs i_q = 1 V: no current change.
/// let d = derivatives(&m, PmsmState { i_d: 0.0, i_q: 2.0 }, 0.0, 1.0, 0.0);
/// assert!(d.di_q.abs() < 1e-12 && (d.tau_e - 1.5 * 4.0 * 0.1 * 2.0).abs() < 1e-12);
/// ```
#[inline]
pub fn derivatives(m: &Motor, s: PmsmState, u_d: f64, u_q: f64, w_m: f64) -> PmsmDerivatives {
    let p = m.pole_pairs as f64;
    let w_e = p * w_m;
    PmsmDerivatives {
        di_d: (u_d - m.rs * s.i_d + m.lq * w_e * s.i_q) / m.ld,
        di_q: (u_q - m.rs * s.i_q - m.ld * w_e * s.i_d - m.psi_m * w_e) / m.lq,
        tau_e: 1.5 * p * (m.psi_m * s.i_q + (m.ld - m.lq) * s.i_d * s.i_q),
    }
}

/// Phase voltages that hold the currents `s` with derivatives `di_d`, `di_q` at rotor speed
/// `w_m` (Eqs. 7-8): `(u_d, u_q)`.
#[inline]
pub fn voltages(m: &Motor, s: PmsmState, di_d: f64, di_q: f64, w_m: f64) -> (f64, f64) {
    let w_e = m.pole_pairs as f64 * w_m;
    (
        m.rs * s.i_d + m.ld * di_d - m.lq * w_e * s.i_q,
        m.rs * s.i_q + m.lq * di_q + m.ld * w_e * s.i_d + m.psi_m * w_e,
    )
}
