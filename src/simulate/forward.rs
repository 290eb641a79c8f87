//! Forward dynamics of the arm coupled to its drives, without allocation.
//!
//! Seen from the joint side, each drive adds its rotor inertia and viscous friction through the
//! gear (MODEL.md section 3):
//!
//! ```text
//! (B(q) + diag(k N^2 Jm)) qdd = k N tau_m - C(q, qd) qd - g(q) - diag(k N^2 Bm) qd
//! ```
//!
//! where `tau_m = tau_e - tau_c sign(w_m)` is the motor torque left after Coulomb friction and
//! `k` is the gear's transmission factor for the direction the power flows: `k = eta_f` when
//! the motor drives the joint (`tau_load w_m >= 0`, so also at standstill; the gear loss is
//! taken from the motor's torque) and `k = 1/eta_b` when the joint drives the motor (braking:
//! the loss is taken from the joint's torque). With `eta_f = eta_b = 1` this is the ideal gear
//! `tau_load = tau_j / N`.
//!
//! Joint-side friction `tau_f(qd)` (MODEL.md section 3) acts before the gear: the gear carries
//! `tau_j = tau + tau_f`, so the rigid-body equation is `B qdd + C qd + g = tau_j - tau_f` and
//! `tau_f` joins the right-hand side. Its Coulomb part is the evaluator's `coulomb sign(qd)`
//! wherever the joint moves faster than a small stick band `v_b`
//! ([`DriveConstants::coulomb_band`]; the simulations set it from their step with
//! [`DriveConstants::set_coulomb_bands`]). Inside the band (Karnopp's stick-slip model) the
//! Coulomb part is the torque `s`, `|s| <= coulomb`, that brings the joint to rest over the
//! relaxation time `t_r`: `s` makes `qdd_i = -qd_i / t_r`, and is clamped to `+-coulomb`, so a
//! joint whose drive pushes harder than the friction breaks away with the full `coulomb`
//! opposing it (the evaluator's one-sided limit at a motion's start), and a joint held by less
//! than it sticks instead of chattering between `+coulomb` and `-coulomb` from one RK4 stage to
//! the next. `s` comes from the joint's own row of `A^-1` (`s = (qdd0_i + qd_i / t_r) /
//! (A^-1)_ii`, with `qdd0` the accelerations without it); two joints sticking at once are
//! each treated so, one re-solve for all. With the band 0 the Coulomb part is `coulomb sign(qd)`
//! everywhere, `sign(0) = 0`.

use robot_core::{Drive, Payload, RobotDynamics};

use super::SimError;

/// Largest number of joints the simulator handles; its buffers are fixed arrays of this size.
pub const MAX_DOF: usize = 8;

/// Joint-side constants of the drives, one entry per joint (zeros for an ideal torque source).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveConstants {
    /// Number of joints.
    pub n: usize,
    /// Gear ratio `N` (motor angle = `N` joint angle); 1 for an ideal torque source.
    pub gear_ratio: [f64; MAX_DOF],
    /// Gear efficiency `eta_f` in (0, 1] when the motor drives the joint; 1 for an ideal
    /// torque source.
    pub gear_efficiency: [f64; MAX_DOF],
    /// Gear efficiency `eta_b` in (0, 1] when the joint drives the motor; 1 for an ideal
    /// torque source.
    pub gear_efficiency_backward: [f64; MAX_DOF],
    /// Rotor inertia `Jm`, kg m^2, motor side.
    pub rotor_inertia: [f64; MAX_DOF],
    /// Viscous friction `Bm`, N m s/rad, motor side.
    pub viscous_friction: [f64; MAX_DOF],
    /// Coulomb friction `tau_c`, N m, motor side.
    pub coulomb_friction: [f64; MAX_DOF],
    /// Whether the joint has a drive (otherwise the torque passed for it is a joint torque).
    pub driven: [bool; MAX_DOF],
    /// Joint-side Coulomb friction, N m (before the gear).
    pub joint_coulomb: [f64; MAX_DOF],
    /// Joint-side viscous friction, N m s/rad (before the gear).
    pub joint_viscous: [f64; MAX_DOF],
    /// Stick band `v_b` of the joint Coulomb friction, rad/s: below this speed the joint may
    /// stick (module doc); 0 takes `coulomb sign(qd)` at every speed.
    pub coulomb_band: [f64; MAX_DOF],
    /// Relaxation time `t_r` of a sticking joint, s (module doc).
    pub stick_time: f64,
}

impl DriveConstants {
    /// Reads the drives of `model`. Fails when the robot has more than [`MAX_DOF`] joints.
    pub fn from_model<M: RobotDynamics + ?Sized>(model: &M) -> Result<Self, SimError> {
        let n = model.dof();
        if n > MAX_DOF {
            return Err(SimError::TooManyJoints {
                dof: n,
                max: MAX_DOF,
            });
        }
        let mut c = DriveConstants {
            n,
            gear_ratio: [1.0; MAX_DOF],
            gear_efficiency: [1.0; MAX_DOF],
            rotor_inertia: [0.0; MAX_DOF],
            viscous_friction: [0.0; MAX_DOF],
            coulomb_friction: [0.0; MAX_DOF],
            driven: [false; MAX_DOF],
            gear_efficiency_backward: [1.0; MAX_DOF],
            joint_coulomb: [0.0; MAX_DOF],
            joint_viscous: [0.0; MAX_DOF],
            coulomb_band: [0.0; MAX_DOF],
            stick_time: 0.0,
        };
        for i in 0..n {
            let f = model.joint_friction(i);
            c.joint_coulomb[i] = f.coulomb;
            c.joint_viscous[i] = f.viscous;
            if let Some(Drive {
                gear_ratio,
                gear_efficiency,
                gear_efficiency_backward,
                motor,
                ..
            }) = model.drive(i)
            {
                c.gear_ratio[i] = gear_ratio;
                c.gear_efficiency[i] = gear_efficiency;
                c.gear_efficiency_backward[i] = gear_efficiency_backward;
                c.rotor_inertia[i] = motor.j;
                c.viscous_friction[i] = motor.b;
                c.coulomb_friction[i] = motor.tau_c;
                c.driven[i] = true;
            }
        }
        Ok(c)
    }

    /// Sets each joint's stick band for an RK4 step `h` (s): `v_b = 2 h coulomb / J`, with
    /// `J = B_ii + eta_f N^2 Jm` the joint's inertia (`b_diag`: the arm's `B_ii` at the start
    /// pose), twice the speed the full Coulomb torque changes in one step, so that a joint whose
    /// speed crosses zero lands in the band instead of jumping over it; and the relaxation time
    /// `t_r = 2 h`, so that the sticking joint's `qd' = -qd / t_r` is well inside RK4's
    /// stability region. Joints without Coulomb friction keep the band 0.
    pub fn set_coulomb_bands(&mut self, h: f64, b_diag: &[f64]) {
        self.stick_time = 2.0 * h;
        for i in 0..self.n {
            let c = self.joint_coulomb[i];
            if c == 0.0 {
                self.coulomb_band[i] = 0.0;
                continue;
            }
            let nr = self.gear_ratio[i];
            let rotor = if self.driven[i] {
                self.gear_efficiency[i] * nr * nr * self.rotor_inertia[i]
            } else {
                0.0
            };
            let j = (b_diag[i] + rotor).max(1e-12);
            self.coulomb_band[i] = 2.0 * h * c / j;
        }
    }

    /// True when some joint has joint-side friction.
    pub fn has_joint_friction(&self) -> bool {
        (0..self.n).any(|i| self.joint_coulomb[i] != 0.0 || self.joint_viscous[i] != 0.0)
    }

    /// True when joint `i` is inside its stick band at speed `qd` (module doc).
    #[inline]
    pub fn in_stick_band(&self, i: usize, qd: f64) -> bool {
        self.joint_coulomb[i] != 0.0 && qd.abs() < self.coulomb_band[i]
    }

    /// Joint-side friction torque of joint `i` at joint speed `qd` outside its stick band,
    /// `coulomb sign(qd) + viscous qd`, N m (inside it, [`forward_dynamics`] finds the Coulomb
    /// part; [`Workspace::joint_friction`] has the torque it used).
    #[inline]
    pub fn joint_friction_torque(&self, i: usize, qd: f64) -> f64 {
        let c = self.joint_coulomb[i];
        let v = self.joint_viscous[i];
        if c == 0.0 {
            return v * qd;
        }
        c * sign(qd) + v * qd
    }
}

/// Scratch buffers of [`forward_dynamics`]; make one per simulation and reuse it.
#[derive(Clone, Debug)]
pub struct Workspace {
    b: [f64; MAX_DOF * MAX_DOF],
    a: [f64; MAX_DOF * MAX_DOF],
    rhs: [f64; MAX_DOF],
    /// Transmission factor chosen per joint at the last call (see the module doc); kept so the
    /// next call starts from the mode that was right a moment ago.
    k: [f64; MAX_DOF],
    /// Joint-side friction torque of the last call, N m.
    tau_f: [f64; MAX_DOF],
}

impl Default for Workspace {
    fn default() -> Self {
        Workspace {
            b: [0.0; MAX_DOF * MAX_DOF],
            a: [0.0; MAX_DOF * MAX_DOF],
            rhs: [0.0; MAX_DOF],
            k: [1.0; MAX_DOF],
            tau_f: [0.0; MAX_DOF],
        }
    }
}

impl Workspace {
    /// The joint-side friction torque `tau_f` of the last [`forward_dynamics`] call, per
    /// joint, N m (the gear carries `tau + tau_f`).
    pub fn joint_friction(&self) -> &[f64; MAX_DOF] {
        &self.tau_f
    }
}

/// What [`forward_dynamics`] reports besides the accelerations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointSide {
    /// Torque the drive exerts on joint `i` through the gear, N m: `tau_j = tau + tau_f`, the
    /// rigid-body torque (`tau_i` of Eq. 6) plus the joint-side friction.
    pub tau_joint: [f64; MAX_DOF],
    /// Torque the gear takes from the motor, motor side, N m (`tau_load` of Eq. 9).
    pub tau_load: [f64; MAX_DOF],
}

/// Solves `A x = b` in place for a symmetric positive definite `n x n` matrix `a` (row-major,
/// stride [`MAX_DOF`]) by Cholesky factorisation `A = L L^T`; `b` becomes `x`. Returns `false`
/// when `A` is not positive definite (a pivot is not positive or not finite).
pub fn cholesky_solve(n: usize, a: &mut [f64; MAX_DOF * MAX_DOF], b: &mut [f64; MAX_DOF]) -> bool {
    if !cholesky_factor(n, a) {
        return false;
    }
    cholesky_substitute(n, a, b);
    true
}

/// Overwrites the lower triangle of `a` with `L`, `A = L L^T`; `false` when `A` is not positive
/// definite.
pub(super) fn cholesky_factor(n: usize, a: &mut [f64; MAX_DOF * MAX_DOF]) -> bool {
    debug_assert!(n <= MAX_DOF);
    const S: usize = MAX_DOF;
    // Lower triangle of `a` is overwritten with L.
    for j in 0..n {
        let mut d = a[j * S + j];
        for k in 0..j {
            d -= a[j * S + k] * a[j * S + k];
        }
        if d.is_nan() || d <= 0.0 || d.is_infinite() {
            return false;
        }
        let ljj = d.sqrt();
        a[j * S + j] = ljj;
        let inv = 1.0 / ljj;
        for i in (j + 1)..n {
            let mut s = a[i * S + j];
            for k in 0..j {
                s -= a[i * S + k] * a[j * S + k];
            }
            a[i * S + j] = s * inv;
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor of [`cholesky_factor`].
pub(super) fn cholesky_substitute(n: usize, a: &[f64; MAX_DOF * MAX_DOF], b: &mut [f64; MAX_DOF]) {
    const S: usize = MAX_DOF;
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * S + k] * b[k];
        }
        b[i] = s / a[i * S + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= a[k * S + i] * b[k];
        }
        b[i] = s / a[i * S + i];
    }
}

/// `(A^-1)_ii = |L^-1 e_i|^2` from the factor of [`cholesky_factor`].
fn inverse_diagonal(n: usize, a: &[f64; MAX_DOF * MAX_DOF], i: usize) -> f64 {
    const S: usize = MAX_DOF;
    let mut y = [0.0; MAX_DOF];
    let mut sum = 0.0;
    for r in i..n {
        let mut s = if r == i { 1.0 } else { 0.0 };
        for k in i..r {
            s -= a[r * S + k] * y[k];
        }
        y[r] = s / a[r * S + r];
        sum += y[r] * y[r];
    }
    sum
}

/// Joint accelerations `qdd` of the arm with its drives, for motor torques `tau_e` (N m, motor
/// side; for a joint without a drive, the joint torque), at state `(q, qd)` (see the module doc
/// for the equation and the gear convention). Allocation-free.
///
/// Slices have length `n = model.dof()` (at most [`MAX_DOF`]); the gear mode is found by at
/// most a few re-solves when a gear efficiency is below one.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics<M: RobotDynamics + ?Sized>(
    model: &M,
    drives: &DriveConstants,
    q: &[f64],
    qd: &[f64],
    tau_e: &[f64],
    payload: &Payload,
    ws: &mut Workspace,
    qdd: &mut [f64],
    side: &mut JointSide,
) -> Result<(), SimError> {
    let n = drives.n;
    robot_core::check_len("q", q.len(), n)?;
    robot_core::check_len("qd", qd.len(), n)?;
    robot_core::check_len("tau_e", tau_e.len(), n)?;
    robot_core::check_len("qdd", qdd.len(), n)?;
    // The rigid-body bias C qd + g, shared by every gear-mode attempt, is the inverse dynamics
    // at zero acceleration: one recursive pass instead of the n x n Coriolis matrix, fused
    // with the inertia matrix so that their common terms are computed once.
    let zero = [0.0; MAX_DOF];
    let mut bias = [0.0; MAX_DOF];
    model.mass_matrix_and_inverse_dynamics(
        q,
        qd,
        &zero[..n],
        payload,
        &mut ws.b[..n * n],
        &mut bias[..n],
    )?;
    let mut tau_m = [0.0; MAX_DOF];
    for i in 0..n {
        let w_m = drives.gear_ratio[i] * qd[i];
        tau_m[i] = tau_e[i] - drives.coulomb_friction[i] * sign(w_m);
    }
    let lossy = (0..n).any(|i| {
        drives.driven[i]
            && (drives.gear_efficiency[i] < 1.0 || drives.gear_efficiency_backward[i] < 1.0)
    });
    // Joint-side friction joins the rigid-body bias: `B qdd = tau_j - (C qd + g + tau_f)`;
    // a joint in its stick band gets its Coulomb part after the first solve.
    let friction = drives.has_joint_friction();
    let mut sticking = false;
    ws.tau_f = [0.0; MAX_DOF];
    if friction {
        for i in 0..n {
            let f = if drives.in_stick_band(i, qd[i]) {
                sticking = true;
                drives.joint_viscous[i] * qd[i]
            } else {
                drives.joint_friction_torque(i, qd[i])
            };
            ws.tau_f[i] = f;
            bias[i] += f;
        }
    }
    if !lossy {
        for i in 0..n {
            ws.k[i] = 1.0;
        }
    }
    // Each attempt fixes the gear mode of every joint; a mode is right when the power through
    // the gear flows the way it assumed. At most 1 + n attempts, since a flip is only ever
    // towards the mode the last solution asked for.
    let attempts = if lossy { n + 1 } else { 1 };
    for attempt in 0..attempts {
        for r in 0..n {
            for c in 0..n {
                ws.a[r * MAX_DOF + c] = ws.b[r * n + c];
            }
        }
        for i in 0..n {
            if drives.driven[i] {
                let nr = drives.gear_ratio[i];
                let k = ws.k[i];
                ws.a[i * MAX_DOF + i] += k * nr * nr * drives.rotor_inertia[i];
                ws.rhs[i] =
                    k * nr * tau_m[i] - k * nr * nr * drives.viscous_friction[i] * qd[i] - bias[i];
            } else {
                ws.rhs[i] = tau_e[i] - bias[i];
            }
        }
        if !cholesky_factor(n, &mut ws.a) {
            return Err(SimError::SingularMassMatrix);
        }
        let rhs0 = ws.rhs;
        cholesky_substitute(n, &ws.a, &mut ws.rhs);
        if sticking {
            // The Coulomb torque that stops each sticking joint over t_r, within +-coulomb,
            // taken off the right-hand side, then one more solve.
            let mut rhs = rhs0;
            for i in 0..n {
                if drives.in_stick_band(i, qd[i]) {
                    let g = inverse_diagonal(n, &ws.a, i);
                    let target = -qd[i] / drives.stick_time;
                    let c = drives.joint_coulomb[i];
                    let s = ((ws.rhs[i] - target) / g).clamp(-c, c);
                    ws.tau_f[i] = drives.joint_viscous[i] * qd[i] + s;
                    rhs[i] -= s;
                }
            }
            ws.rhs = rhs;
            cholesky_substitute(n, &ws.a, &mut ws.rhs);
        }
        let mut consistent = true;
        for i in 0..n {
            qdd[i] = ws.rhs[i];
            if drives.driven[i] {
                let nr = drives.gear_ratio[i];
                let tau_load = tau_m[i]
                    - drives.rotor_inertia[i] * nr * qdd[i]
                    - drives.viscous_friction[i] * nr * qd[i];
                side.tau_load[i] = tau_load;
                side.tau_joint[i] = ws.k[i] * nr * tau_load;
                if lossy {
                    let want = if tau_load * nr * qd[i] >= 0.0 {
                        drives.gear_efficiency[i]
                    } else {
                        1.0 / drives.gear_efficiency_backward[i]
                    };
                    if want != ws.k[i] {
                        consistent = false;
                        if attempt + 1 < attempts {
                            ws.k[i] = want;
                        }
                    }
                }
            } else {
                side.tau_load[i] = tau_e[i];
                side.tau_joint[i] = tau_e[i];
            }
        }
        if consistent {
            break;
        }
    }
    Ok(())
}

/// `sign(x)` with `sign(0) = 0`: a rotor at rest carries no Coulomb friction torque.
#[inline]
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
