//! The drive and power model of one joint (MODEL.md sections 3-4, paper Eqs. 7-17).
//!
//! Joint `i` with joint-side friction `(coulomb, viscous)`, gear ratio `N`, forward and
//! backward gear efficiencies `eta_f`, `eta_b`, a PMSM with constants `Rs(T), Lq, psi_m, p,
//! Jm, Bm` (and Coulomb friction `tau_c`) and optionally an inverter turns the arm's
//! rigid-body joint torque `tau` (Eq. 6) at joint speed `qd` and acceleration `qdd` into:
//!
//! ```text
//! tau_f    = coulomb sign(qd) + viscous qd,  tau_j = tau + tau_f   joint friction, before the gear
//! w_m      = N qd,  dw_m/dt = N qdd                      rotor speed, rad/s
//! tau_load = tau_j / (N eta_f)  when motoring (tau_j qd >= 0)  the gear loss is on the driven side
//!          = tau_j eta_b / N    when braking  (tau_j qd <  0)
//! tau_e    = tau_load + Bm w_m + tau_c sign(w_m) + Jm dw_m/dt        (Eq. 9)
//! i_q      = tau_e / (3/2 p psi_m),  i_d = 0                          (Eqs. 10, 16)
//! u_d      = -Lq p w_m i_q,   u_q = Rs i_q + psi_m p w_m              (Eqs. 7-8, di/dt neglected)
//! P_motor  = 3/2 (u_d i_d + u_q i_q) = 3/2 Rs i_q^2 + w_m tau_e       (Eqs. 14, 17)
//! P_inv    = 3 [ (2/pi) (v_threshold + f_sw E_sw) |i_q| + r_on i_q^2 / 2 ]   inverter loss
//! P        = P_motor + P_inv                                          the drive's DC-link power
//! ```
//!
//! with `Rs(T) = rs (1 + alpha (T - 20 C))` ([`robot_core::Motor::resistance`]). `P` splits
//! into copper loss `3/2 Rs i_q^2`, motor friction loss `Bm w_m^2 + tau_c |w_m|`, gear loss
//! `w_m tau_load - tau_j qd` (never negative), joint friction loss `tau_f qd` (never
//! negative), inverter loss `P_inv`, the arm's mechanical power `tau qd`, and the rotor's
//! kinetic power `Jm w_m dw_m/dt`. At standstill (`qd = 0`) the motoring branch is used, the
//! conservative choice for a joint holding a load through its gear.
//!
//! For a prismatic joint (`qd` in m/s, `tau` a force in N) on a ball screw or rack of `lead`
//! m per motor turn, `N = 2 pi / lead` motor rad per m (the description's `lead`, converted by
//! `robot_spec` when it is read), so `w_m = 2 pi qd / lead` and `tau_load = tau_j lead /
//! (2 pi eta_f)`: the same equations.
//!
//! A joint without a drive is an ideal torque source: `P = tau_j qd`, its only loss the joint
//! friction.
//!
//! ```
//! # use robot_energy::{Drive, Motor, drive::drive_point};
//! let motor = Motor { pole_pairs: 4, rs: 0.5, ld: 1e-3, lq: 1e-3, psi_m: 0.1, j: 1e-4,
//!                     b: 1e-4, tau_c: 0.0, i_max: None, speed_max: None,
//!                     winding_temperature: 20.0, copper_coefficient: 0.00393 };
//! let d = Drive { gear_ratio: 100.0, gear_efficiency: 1.0, gear_efficiency_backward: 1.0,
//!                 motor, inverter: None };
//! let p = drive_point(Some(&d), 30.0, 1.0, 0.0);
//! // tau_e = 30/100 + 1e-4 * 100 = 0.31 N m, i_q = 0.31 / 0.6 A.
//! assert!((p.tau_e - 0.31).abs() < 1e-12 && (p.i_q - 0.31 / 0.6).abs() < 1e-12);
//! assert!((p.power_w - (p.copper_w + p.friction_w + p.gear_w + p.mechanical_w + p.rotor_w)).abs() < 1e-12);
//! ```

use robot_core::{Drive, JointFriction, RobotDynamics};

/// The state of one drive at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DrivePoint {
    /// Rigid-body joint torque from the arm's dynamics (Eq. 6), N m.
    pub tau: f64,
    /// Joint-side friction torque `tau_f`, N m; the gear carries `tau + tau_f`.
    pub tau_f: f64,
    /// Rotor speed `w_m = N qd`, rad/s (`qd` for an ideal torque source).
    pub w_m: f64,
    /// Load torque at the motor shaft after the gear, N m.
    pub tau_load: f64,
    /// Electromagnetic torque `tau_e` (Eq. 9), N m (`tau + tau_f` for an ideal torque source).
    pub tau_e: f64,
    /// q-axis current, A (0 for an ideal torque source).
    pub i_q: f64,
    /// d-axis voltage, V.
    pub u_d: f64,
    /// q-axis voltage, V.
    pub u_q: f64,
    /// Electric input power of the drive at its DC link, `P_motor + P_inv`, W (negative while
    /// braking).
    pub power_w: f64,
    /// Copper loss `3/2 Rs(T) i_q^2`, W.
    pub copper_w: f64,
    /// Motor friction loss `Bm w_m^2 + tau_c |w_m|`, W.
    pub friction_w: f64,
    /// Gear loss, W (never negative).
    pub gear_w: f64,
    /// Joint-side friction loss `tau_f qd`, W (never negative).
    pub joint_friction_w: f64,
    /// Inverter conduction and switching loss, W.
    pub inverter_w: f64,
    /// Mechanical power delivered to the arm, `tau qd`, W.
    pub mechanical_w: f64,
    /// Rate of change of the rotor's kinetic energy, `Jm w_m dw_m/dt`, W.
    pub rotor_w: f64,
}

impl DrivePoint {
    /// Phase voltage magnitude `sqrt(u_d^2 + u_q^2)`, V.
    pub fn voltage(&self) -> f64 {
        self.u_d.hypot(self.u_q)
    }
}

/// The constants of one joint's drive, flattened for the hot loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveConsts {
    /// Whether the joint has a drive (otherwise an ideal torque source).
    pub driven: bool,
    /// Gear ratio `N`.
    pub n: f64,
    /// Gear efficiency `eta_f` (motor drives the load).
    pub eta: f64,
    /// Gear efficiency `eta_b` (load drives the motor).
    pub eta_backward: f64,
    /// Phase resistance at the winding temperature, ohm.
    pub rs: f64,
    /// q inductance, H.
    pub lq: f64,
    /// Pole pairs.
    pub p: f64,
    /// Flux linkage, Wb.
    pub psi_m: f64,
    /// Torque constant `3/2 p psi_m`, N m/A.
    pub kt: f64,
    /// Rotor inertia, kg m^2.
    pub jm: f64,
    /// Viscous friction, N m s/rad.
    pub bm: f64,
    /// Coulomb friction, N m.
    pub tau_c: f64,
    /// Joint-side friction.
    pub joint_friction: JointFriction,
    /// Inverter loss `inv_linear |i_q| + inv_quadratic i_q^2`: `inv_linear = 3 (2/pi)
    /// (v_threshold + f_sw E_sw)` V, `inv_quadratic = 3 r_on / 2` ohm (both 0 without one).
    pub inv_linear: f64,
    /// See [`Self::inv_linear`].
    pub inv_quadratic: f64,
    has_inverter: bool,
    has_joint_friction: bool,
    // Reciprocals for the hot loop: 1 / k_t, 1 / (N eta_f), eta_b / N.
    inv_kt: f64,
    load_motoring: f64,
    load_braking: f64,
}

impl DriveConsts {
    /// From an optional [`Drive`], without joint friction ([`Self::of`] for a model's joint).
    pub fn new(d: Option<&Drive>) -> DriveConsts {
        match d {
            Some(d) => {
                let (inv_linear, inv_quadratic) = match &d.inverter {
                    Some(v) => (
                        3.0 * core::f64::consts::FRAC_2_PI
                            * (v.v_threshold + v.switching_frequency * v.switching_energy),
                        1.5 * v.r_on,
                    ),
                    None => (0.0, 0.0),
                };
                DriveConsts {
                    driven: true,
                    n: d.gear_ratio,
                    eta: d.gear_efficiency,
                    eta_backward: d.gear_efficiency_backward,
                    rs: d.motor.resistance(),
                    lq: d.motor.lq,
                    p: d.motor.pole_pairs as f64,
                    psi_m: d.motor.psi_m,
                    kt: d.motor.torque_constant(),
                    jm: d.motor.j,
                    bm: d.motor.b,
                    tau_c: d.motor.tau_c,
                    joint_friction: JointFriction::ZERO,
                    inv_linear,
                    inv_quadratic,
                    has_inverter: d.inverter.is_some(),
                    has_joint_friction: false,
                    inv_kt: 1.0 / d.motor.torque_constant(),
                    load_motoring: 1.0 / (d.gear_ratio * d.gear_efficiency),
                    load_braking: d.gear_efficiency_backward / d.gear_ratio,
                }
            }
            None => DriveConsts {
                driven: false,
                n: 1.0,
                eta: 1.0,
                eta_backward: 1.0,
                rs: 0.0,
                lq: 0.0,
                p: 0.0,
                psi_m: 0.0,
                kt: 1.0,
                jm: 0.0,
                bm: 0.0,
                tau_c: 0.0,
                joint_friction: JointFriction::ZERO,
                inv_linear: 0.0,
                inv_quadratic: 0.0,
                has_inverter: false,
                has_joint_friction: false,
                inv_kt: 1.0,
                load_motoring: 1.0,
                load_braking: 1.0,
            },
        }
    }

    /// With joint-side friction `f`.
    pub fn with_joint_friction(mut self, f: JointFriction) -> DriveConsts {
        self.joint_friction = f;
        self.has_joint_friction = f != JointFriction::ZERO;
        self
    }

    /// Joint `i` of `model`: its drive and its joint-side friction.
    pub fn of<M: RobotDynamics + ?Sized>(model: &M, i: usize) -> DriveConsts {
        DriveConsts::new(model.drive(i).as_ref()).with_joint_friction(model.joint_friction(i))
    }

    /// True when the gear has losses, so the power has a kink where `tau_j qd` changes sign.
    pub fn lossy_gear(&self) -> bool {
        self.driven && (self.eta != 1.0 || self.eta_backward != 1.0)
    }

    /// True when the drive has an inverter loss, whose `|i_q|` has a kink where `tau_e`
    /// changes sign.
    pub fn has_inverter(&self) -> bool {
        self.has_inverter
    }

    /// True when the joint has joint-side friction.
    pub fn has_joint_friction(&self) -> bool {
        self.has_joint_friction
    }

    /// True when some torque jumps where the joint speed changes sign (Coulomb friction, or a
    /// lossy gear switching direction).
    pub fn kink_at_rest(&self) -> bool {
        self.joint_friction.coulomb != 0.0
            || (self.driven && self.tau_c != 0.0)
            || self.lossy_gear()
    }

    /// The drive at rigid-body joint torque `tau`, speed `qd`, acceleration `qdd` (module docs).
    #[inline]
    pub fn point(&self, tau: f64, qd: f64, qdd: f64) -> DrivePoint {
        self.point_moving(tau, qd, qdd, 0.0)
    }

    /// [`Self::point`], with the joint's Coulomb friction at `qd = 0` taken with the sign of
    /// `dir` (the direction the joint moves in next to that instant: the one-sided limit a
    /// quadrature piece that starts or ends at rest needs); `dir = 0` gives `sign(0) = 0`.
    #[inline]
    pub fn point_moving(&self, tau: f64, qd: f64, qdd: f64, dir: f64) -> DrivePoint {
        let tau_f = if self.has_joint_friction {
            let s = if qd != 0.0 { qd } else { dir };
            let sign = if s > 0.0 {
                1.0
            } else if s < 0.0 {
                -1.0
            } else {
                0.0
            };
            self.joint_friction.coulomb * sign + self.joint_friction.viscous * qd
        } else {
            0.0
        };
        // Bit-identical to the friction-free model when there is no joint friction.
        let (tau_j, joint_friction_w) = if self.has_joint_friction {
            (tau + tau_f, tau_f * qd)
        } else {
            (tau, 0.0)
        };
        let mech = tau * qd;
        let gear_mech = if self.has_joint_friction {
            tau_j * qd
        } else {
            mech
        };
        if !self.driven {
            return DrivePoint {
                tau,
                tau_f,
                w_m: qd,
                tau_load: tau_j,
                tau_e: tau_j,
                power_w: gear_mech,
                joint_friction_w,
                mechanical_w: mech,
                ..DrivePoint::default()
            };
        }
        let w = self.n * qd;
        let dw = self.n * qdd;
        let tau_load = if gear_mech >= 0.0 {
            tau_j * self.load_motoring
        } else {
            tau_j * self.load_braking
        };
        let coulomb = if w > 0.0 {
            self.tau_c
        } else if w < 0.0 {
            -self.tau_c
        } else {
            0.0
        };
        let tau_e = tau_load + self.bm * w + coulomb + self.jm * dw;
        let i_q = tau_e * self.inv_kt;
        let w_e = self.p * w;
        let copper = 1.5 * self.rs * i_q * i_q;
        let p_motor = copper + w * tau_e;
        let (inverter_w, power_w) = if self.has_inverter {
            let l = self.inv_linear * i_q.abs() + self.inv_quadratic * i_q * i_q;
            (l, p_motor + l)
        } else {
            (0.0, p_motor)
        };
        DrivePoint {
            tau,
            tau_f,
            w_m: w,
            tau_load,
            tau_e,
            i_q,
            u_d: -self.lq * w_e * i_q,
            u_q: self.rs * i_q + self.psi_m * w_e,
            power_w,
            copper_w: copper,
            friction_w: self.bm * w * w + coulomb * w,
            // Exactly zero for an ideal gear, not the rounding of a difference.
            gear_w: if !self.lossy_gear() {
                0.0
            } else {
                w * tau_load - gear_mech
            },
            joint_friction_w,
            inverter_w,
            mechanical_w: mech,
            rotor_w: self.jm * w * dw,
        }
    }

    /// `dP/dtau` at the point `d` (for error propagation): `(3 Rs i_q / k_t + w_m + dP_inv/di_q
    /// / k_t) dtau_e/dtau`.
    #[inline]
    pub fn dpower_dtau(&self, d: &DrivePoint, qd: f64) -> f64 {
        if !self.driven {
            return qd;
        }
        let motoring = if self.has_joint_friction {
            (d.tau + d.tau_f) * qd >= 0.0
        } else {
            d.mechanical_w >= 0.0
        };
        let g = if motoring {
            self.load_motoring
        } else {
            self.load_braking
        };
        if self.has_inverter {
            let di = self.inv_linear * d.i_q.signum() + 2.0 * self.inv_quadratic * d.i_q;
            (3.0 * self.rs * d.i_q * self.inv_kt + d.w_m + di * self.inv_kt) * g
        } else {
            (3.0 * self.rs * d.i_q * self.inv_kt + d.w_m) * g
        }
    }
}

/// [`DriveConsts::point`] for an optional drive.
pub fn drive_point(drive: Option<&Drive>, tau: f64, qd: f64, qdd: f64) -> DrivePoint {
    DriveConsts::new(drive).point(tau, qd, qdd)
}

/// The limits one drive must respect, as far as the robot description gives them.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DriveLimits {
    /// Largest phase voltage magnitude, `U_dc / sqrt(3)` (space-vector modulation), V.
    pub u_max: Option<f64>,
    /// Peak phase current, A.
    pub i_max: Option<f64>,
    /// Rotor speed limit, rad/s.
    pub speed_max: Option<f64>,
    /// Joint speed limit, rad/s.
    pub qd_max: Option<f64>,
    /// Joint acceleration limit, rad/s^2.
    pub qdd_max: Option<f64>,
}

impl DriveLimits {
    /// The limits of joint `i` of a model.
    pub fn of<M: robot_core::RobotDynamics + ?Sized>(model: &M, i: usize) -> DriveLimits {
        let drive = model.drive(i);
        let jl = model.joint_limits(i).unwrap_or_default();
        DriveLimits {
            u_max: drive.and(model.cabinet().dc_bus).map(|u| u / 3f64.sqrt()),
            i_max: drive.and_then(|d| d.motor.i_max),
            speed_max: drive.and_then(|d| d.motor.speed_max),
            qd_max: jl.qd_max,
            qdd_max: jl.qdd_max,
        }
    }
}

/// A limit that a motion exceeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// 0-based joint index.
    pub joint: usize,
    /// Which limit.
    pub kind: LimitKind,
    /// The peak the motion needs.
    pub needed: f64,
    /// The limit.
    pub limit: f64,
}

/// The kinds of limit a motion can exceed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// Phase voltage above `U_dc / sqrt(3)`, V.
    Voltage,
    /// Phase current above `i_max`, A.
    Current,
    /// Rotor speed above `speed_max`, rad/s.
    MotorSpeed,
    /// Joint speed above `qd_max`, rad/s.
    JointSpeed,
    /// Joint acceleration above `qdd_max`, rad/s^2.
    JointAccel,
}

impl LimitKind {
    /// Short name (`voltage`, `current`, `motor_speed`, `joint_speed`, `joint_accel`).
    pub fn name(&self) -> &'static str {
        match self {
            LimitKind::Voltage => "voltage",
            LimitKind::Current => "current",
            LimitKind::MotorSpeed => "motor_speed",
            LimitKind::JointSpeed => "joint_speed",
            LimitKind::JointAccel => "joint_accel",
        }
    }

    fn unit(&self) -> &'static str {
        match self {
            LimitKind::Voltage => "V",
            LimitKind::Current => "A",
            LimitKind::MotorSpeed | LimitKind::JointSpeed => "rad/s",
            LimitKind::JointAccel => "rad/s^2",
        }
    }
}

impl core::fmt::Display for Violation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let what = match self.kind {
            LimitKind::Voltage => "phase voltage",
            LimitKind::Current => "current",
            LimitKind::MotorSpeed => "motor speed",
            LimitKind::JointSpeed => "joint speed",
            LimitKind::JointAccel => "joint acceleration",
        };
        write!(
            f,
            "joint {}: {what} {:.4} {u} exceeds the limit {:.4} {u}",
            self.joint + 1,
            self.needed,
            self.limit,
            u = self.kind.unit()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot_core::Motor;

    fn drive(eta: f64, tau_c: f64) -> Drive {
        Drive {
            gear_ratio: 80.0,
            gear_efficiency: eta,
            gear_efficiency_backward: eta,
            inverter: None,
            motor: Motor {
                pole_pairs: 3,
                rs: 0.7,
                ld: 2e-3,
                lq: 3e-3,
                psi_m: 0.08,
                j: 2e-4,
                b: 3e-4,
                tau_c,
                i_max: None,
                speed_max: None,
                winding_temperature: 20.0,
                copper_coefficient: 0.00393,
            },
        }
    }

    #[test]
    fn power_is_voltage_times_current_and_splits() {
        for eta in [1.0, 0.85] {
            let c = DriveConsts::new(Some(&drive(eta, 0.02)));
            for (tau, qd, qdd) in [(40.0, 1.5, 3.0), (40.0, -1.5, 3.0), (-12.0, 0.7, -2.0)] {
                let d = c.point(tau, qd, qdd);
                let p_uv = 1.5 * (d.u_d * 0.0 + d.u_q * d.i_q);
                assert!((d.power_w - p_uv).abs() < 1e-9 * d.power_w.abs().max(1.0));
                let sum = d.copper_w + d.friction_w + d.gear_w + d.mechanical_w + d.rotor_w;
                assert!((d.power_w - sum).abs() < 1e-9 * d.power_w.abs().max(1.0));
                assert!(d.gear_w >= -1e-12 && d.friction_w >= 0.0);
                // dP/dtau against a difference quotient (away from the kink).
                let h = 1e-6;
                let fd = (c.point(tau + h, qd, qdd).power_w - c.point(tau - h, qd, qdd).power_w)
                    / (2.0 * h);
                assert!((fd - c.dpower_dtau(&d, qd)).abs() < 1e-5 * fd.abs().max(1.0));
            }
        }
    }

    #[test]
    fn ideal_torque_source() {
        let d = drive_point(None, 5.0, 2.0, 1.0);
        assert_eq!(d.power_w, 10.0);
        assert_eq!(d.copper_w + d.friction_w + d.gear_w, 0.0);
    }

    #[test]
    fn gear_loss_on_driven_side() {
        let c = DriveConsts::new(Some(&drive(0.8, 0.0)));
        // Motoring: the motor supplies more than tau / N; braking: it receives less.
        assert!((c.point(10.0, 1.0, 0.0).tau_load - 10.0 / (80.0 * 0.8)).abs() < 1e-15);
        assert!((c.point(10.0, -1.0, 0.0).tau_load - 10.0 * 0.8 / 80.0).abs() < 1e-15);
    }
}
