//! The small, `no_std`, allocation-free interface below everything else in robot-energy.
//!
//! A robot model is anything that implements [`RobotDynamics`]: the code that
//! `robot!("kr5_arc.yaml")` generates at compile time, and the numeric reference model that
//! `robot-spec` builds at run time from any YAML file. The energy runtime, the drive
//! simulation and the command line are generic over this trait, so every consumer can take
//! either, and the two can be checked against each other.
//!
//! Conventions (see the project's `docs/MODEL.md`):
//! - SI units, angles in radians, `n = dof()` revolute joints, base to tool.
//! - Matrices are passed as flat, row-major slices of length `n * n` (`m[i * n + j]`).
//! - Rigid-body quantities are those of the arm alone (paper Eq. 6):
//!   `B(q) qdd + C(q, qd) qd + g(q) = tau`, with `C` in the Christoffel form
//!   `C_ij = sum_k 1/2 (dB_ij/dq_k + dB_ik/dq_j - dB_jk/dq_i) qd_k`. Rotor inertia and motor
//!   friction are drive quantities ([`Drive`]) that the runtime adds on the joint side.
//! - The payload ([`Payload`]) is a rigid body fixed to the last frame and is a run-time
//!   argument of every dynamics function.
//!
//! Every trait method that takes slices checks their lengths and returns a
//! [`DimensionError`] instead of panicking. Non-finite inputs are not rejected on this hot
//! path: IEEE arithmetic propagates them into the outputs (NaN in, NaN out), and the callers
//! that face users (runtime, CLI) validate their inputs before calling.
//!
//! The PMSM equations are plain functions: the voltages that hold 2 A of q-axis current at
//! 100 rad/s rotor speed, in steady state (Eqs. 7-8 of the paper):
//!
//! ```
//! use robot_core::Motor;
//! use robot_core::pmsm::{PmsmState, voltages};
//!
//! let motor = Motor {
//!     pole_pairs: 4, rs: 0.6, ld: 0.003, lq: 0.003, psi_m: 0.1, j: 5e-5, b: 1e-4,
//!     tau_c: 0.0, i_max: None, speed_max: None,
//!     winding_temperature: 20.0, copper_coefficient: 0.00393,
//! };
//! let (u_d, u_q) = voltages(&motor, PmsmState { i_d: 0.0, i_q: 2.0 }, 0.0, 0.0, 100.0);
//! assert!((u_q - (0.6 * 2.0 + 0.1 * 400.0)).abs() < 1e-12); // rs i_q + psi_m p w
//! assert!((u_d + 0.003 * 400.0 * 2.0).abs() < 1e-12);       // -lq p w i_q
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub mod pmsm;
pub mod trig;

/// What generated code needs from this crate; not a public API.
#[doc(hidden)]
pub mod __private {
    /// `(sin x, cos x)`, reduced once and inlined (see [`crate::trig`]).
    #[inline(always)]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        crate::trig::sin_cos(x)
    }
    /// Square root.
    #[inline(always)]
    pub fn sqrt(x: f64) -> f64 {
        #[cfg(feature = "std")]
        {
            x.sqrt()
        }
        #[cfg(not(feature = "std"))]
        {
            libm::sqrt(x)
        }
    }
}

pub use pmsm::{PmsmDerivatives, PmsmState};

/// Symmetric inertia tensor entries about a body's centre of mass, in the axes of the frame the
/// body is attached to, kg m^2: `I = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]` (URDF's
/// `ixx`, `ixy`, ... convention: products of inertia are the off-diagonal entries themselves).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inertia {
    /// `I_xx`, kg m^2.
    pub xx: f64,
    /// `I_yy`, kg m^2.
    pub yy: f64,
    /// `I_zz`, kg m^2.
    pub zz: f64,
    /// `I_xy`, kg m^2.
    pub xy: f64,
    /// `I_xz`, kg m^2.
    pub xz: f64,
    /// `I_yz`, kg m^2.
    pub yz: f64,
}

impl Inertia {
    /// The zero tensor.
    pub const ZERO: Inertia = Inertia {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };

    /// The full 3x3 matrix, row-major.
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        [
            [self.xx, self.xy, self.xz],
            [self.xy, self.yy, self.yz],
            [self.xz, self.yz, self.zz],
        ]
    }

    /// The entries in the order of [`Inertia::from`] (`[xx, yy, zz, xy, xz, yz]`).
    pub fn to_array(&self) -> [f64; 6] {
        [self.xx, self.yy, self.zz, self.xy, self.xz, self.yz]
    }
}

/// From `[xx, yy, zz, xy, xz, yz]`, kg m^2 (the order of the description formats).
///
/// ```
/// let i = robot_core::Inertia::from([0.1, 0.2, 0.3, 0.01, 0.02, 0.03]);
/// assert_eq!((i.yy, i.xz), (0.2, 0.02));
/// assert_eq!(i.to_array(), [0.1, 0.2, 0.3, 0.01, 0.02, 0.03]);
/// ```
impl From<[f64; 6]> for Inertia {
    fn from(v: [f64; 6]) -> Inertia {
        Inertia {
            xx: v[0],
            yy: v[1],
            zz: v[2],
            xy: v[3],
            xz: v[4],
            yz: v[5],
        }
    }
}

/// A rigid body fixed to the last joint's frame (the tool or the workpiece).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Payload {
    /// Mass, kg (zero for no payload).
    pub mass: f64,
    /// Centre of mass in the last frame, m.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, last-frame axes.
    pub inertia: Inertia,
}

impl Payload {
    /// No payload: zero mass and inertia.
    pub const NONE: Payload = Payload {
        mass: 0.0,
        com: [0.0; 3],
        inertia: Inertia::ZERO,
    };

    /// True when the payload has no mass and no inertia (it changes nothing).
    pub fn is_none(&self) -> bool {
        self.mass == 0.0 && self.inertia == Inertia::ZERO
    }
}

/// A permanent-magnet synchronous motor, d-q model (MODEL.md section 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    /// Pole pairs `p` (electrical speed = `p` times mechanical speed).
    pub pole_pairs: u32,
    /// Phase resistance `Rs`, ohm.
    pub rs: f64,
    /// d-axis inductance `Ld`, H.
    pub ld: f64,
    /// q-axis inductance `Lq`, H.
    pub lq: f64,
    /// Permanent-magnet flux linkage `psi_m`, Wb.
    pub psi_m: f64,
    /// Rotor inertia `Jm`, kg m^2 (motor side).
    pub j: f64,
    /// Viscous friction `Bm` at the motor shaft, N m s/rad.
    pub b: f64,
    /// Coulomb friction at the motor shaft, N m (zero if not given).
    pub tau_c: f64,
    /// Peak phase current, A, if the description gives one.
    pub i_max: Option<f64>,
    /// Mechanical speed limit of the rotor, rad/s, if the description gives one.
    pub speed_max: Option<f64>,
    /// Winding temperature at which the motor runs, degrees C ([`Motor::REFERENCE_TEMPERATURE`]
    /// unless the description gives one).
    pub winding_temperature: f64,
    /// Temperature coefficient of the winding resistance, 1/K
    /// ([`Motor::COPPER_COEFFICIENT`] unless the description gives one).
    pub copper_coefficient: f64,
}

impl Motor {
    /// Temperature at which `rs` is given, degrees C.
    pub const REFERENCE_TEMPERATURE: f64 = 20.0;
    /// Temperature coefficient of the resistance of annealed copper at 20 C, 1/K.
    pub const COPPER_COEFFICIENT: f64 = 0.00393;

    /// Phase resistance at the winding temperature, ohm:
    /// `Rs(T) = rs (1 + copper_coefficient (T - 20 C))`, and exactly `rs` at 20 C.
    pub fn resistance(&self) -> f64 {
        // Exactly `rs` at the reference temperature, so that descriptions without a
        // temperature give bit-identical results.
        if self.winding_temperature == Self::REFERENCE_TEMPERATURE {
            self.rs
        } else {
            self.rs
                * (1.0
                    + self.copper_coefficient
                        * (self.winding_temperature - Self::REFERENCE_TEMPERATURE))
        }
    }

    /// Torque constant of the q current with `i_d = 0`: `tau_e = k_t i_q`, `k_t = 3/2 p psi_m`
    /// (N m/A, Eq. 10).
    pub fn torque_constant(&self) -> f64 {
        1.5 * self.pole_pairs as f64 * self.psi_m
    }
}

/// The drive of one joint: a gear, a PMSM and optionally its inverter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// Gear ratio `N`: motor angle = `N` times joint angle (the sign gives the direction); for
    /// a prismatic joint motor radians per metre of travel, `2 pi / lead`.
    pub gear_ratio: f64,
    /// Gear efficiency in (0, 1] when the motor drives the load (`tau_j qd >= 0`); 1 for an
    /// ideal gear.
    pub gear_efficiency: f64,
    /// Gear efficiency in (0, 1] when the load drives the motor (`tau_j qd < 0`); equal to
    /// `gear_efficiency` unless the description gives it.
    pub gear_efficiency_backward: f64,
    /// The motor.
    pub motor: Motor,
    /// The inverter feeding the motor, `None` for a loss-free one.
    pub inverter: Option<Inverter>,
}

/// Loss data of a three-phase two-level inverter (one per drive), for the average-value loss
/// `P_inv = 3 [(2/pi) (v_threshold + switching_frequency switching_energy) I + r_on I^2 / 2]`
/// at phase-current amplitude `I` (docs/MODEL.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverter {
    /// Threshold (knee) voltage of a conducting device, V.
    pub v_threshold: f64,
    /// On-state resistance of a conducting device, ohm.
    pub r_on: f64,
    /// Switching energy (turn-on plus turn-off, plus diode recovery) per ampere of switched
    /// current at the cabinet's DC-link voltage, J/A.
    pub switching_energy: f64,
    /// Switching frequency, Hz.
    pub switching_frequency: f64,
}

/// Friction on the joint (output) side of a gear: `tau_f = coulomb sign(qd) + viscous qd`
/// with `sign(0) = 0`, added to the rigid-body torque before the gear.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointFriction {
    /// Coulomb friction torque, N m (>= 0).
    pub coulomb: f64,
    /// Viscous friction coefficient, N m s/rad (>= 0).
    pub viscous: f64,
}

impl JointFriction {
    /// No friction.
    pub const ZERO: JointFriction = JointFriction {
        coulomb: 0.0,
        viscous: 0.0,
    };

    /// The friction torque at joint speed `qd` (rad/s), N m: `coulomb sign(qd) + viscous qd`,
    /// `sign(0) = 0`.
    pub fn torque(&self, qd: f64) -> f64 {
        let sign = if qd > 0.0 {
            1.0
        } else if qd < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.coulomb * sign + self.viscous * qd
    }
}

/// Limits of one joint, as far as the description gives them.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointLimits {
    /// `[min, max]` joint position, rad.
    pub q: Option<[f64; 2]>,
    /// Maximum joint speed magnitude, rad/s.
    pub qd_max: Option<f64>,
    /// Maximum joint acceleration magnitude, rad/s^2.
    pub qdd_max: Option<f64>,
}

/// The controller cabinet that feeds the drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cabinet {
    /// DC bus voltage shared by the drives, V, if given (it bounds each drive's phase voltage
    /// to `U_dc / sqrt(3)`).
    pub dc_bus: Option<f64>,
    /// Constant power drawn by controller and electronics while the robot moves, W.
    pub auxiliary_power: f64,
    /// Whether the drives share one DC link or each has its own (with its own brake chopper).
    pub dc_link: DcLink,
    /// Efficiency in (0, 1] of the rectifier / power supply between grid and DC link (1 for a
    /// loss-free one).
    pub supply_efficiency: f64,
}

impl Default for Cabinet {
    /// No DC bus voltage, no auxiliary power, a shared DC link, a loss-free supply.
    fn default() -> Self {
        Cabinet {
            dc_bus: None,
            auxiliary_power: 0.0,
            dc_link: DcLink::Shared,
            supply_efficiency: 1.0,
        }
    }
}

/// How the drives' DC links are connected: where the regeneration policy acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DcLink {
    /// One DC link for all drives: the policy acts on the summed power.
    #[default]
    Shared,
    /// One DC link (and brake chopper) per drive: the policy acts on each drive's power.
    PerDrive,
}

/// A slice argument had the wrong length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DimensionError {
    /// Which argument (`"q"`, `"qd"`, `"out"`, ...).
    pub argument: &'static str,
    /// The length the robot needs.
    pub expected: usize,
    /// The length that was passed.
    pub got: usize,
}

impl core::fmt::Display for DimensionError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "argument `{}` has length {}, but this robot needs {}",
            self.argument, self.got, self.expected
        )
    }
}

impl core::error::Error for DimensionError {}

/// Why [`RobotDynamics::regressor`] gave no regressor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegressorError {
    /// A slice argument had the wrong length.
    Dimension(DimensionError),
    /// The model has no regressor (a model that does not override the method).
    Unavailable,
}

impl From<DimensionError> for RegressorError {
    fn from(e: DimensionError) -> Self {
        RegressorError::Dimension(e)
    }
}

impl core::fmt::Display for RegressorError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RegressorError::Dimension(e) => e.fmt(f),
            RegressorError::Unavailable => f.write_str("this robot model has no regressor"),
        }
    }
}

impl core::error::Error for RegressorError {}

/// Why [`RobotDynamics::inverse_dynamics_derivatives`] gave no derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivativesError {
    /// A slice argument had the wrong length.
    Dimension(DimensionError),
    /// The model has no derivatives (a model that does not override the method).
    Unavailable,
}

impl From<DimensionError> for DerivativesError {
    fn from(e: DimensionError) -> Self {
        DerivativesError::Dimension(e)
    }
}

impl core::fmt::Display for DerivativesError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            DerivativesError::Dimension(e) => e.fmt(f),
            DerivativesError::Unavailable => {
                f.write_str("this robot model has no inverse-dynamics derivatives")
            }
        }
    }
}

impl core::error::Error for DerivativesError {}

/// Checks that `slice` has length `expected`.
#[inline]
pub fn check_len(
    argument: &'static str,
    slice_len: usize,
    expected: usize,
) -> Result<(), DimensionError> {
    if slice_len == expected {
        Ok(())
    } else {
        Err(DimensionError {
            argument,
            expected,
            got: slice_len,
        })
    }
}

/// The interface every robot model implements: the generated closed-form code and the
/// numeric reference model alike. Object safe, so a command line can hold a
/// `&dyn RobotDynamics` chosen at run time.
pub trait RobotDynamics {
    /// The robot's name (the YAML `name`).
    fn name(&self) -> &str;
    /// Number of joints `n`.
    fn dof(&self) -> usize;
    /// Name of joint `i` (0-based), `None` past the last joint.
    fn joint_name(&self, i: usize) -> Option<&str>;
    /// Limits of joint `i`, `None` past the last joint.
    fn joint_limits(&self, i: usize) -> Option<JointLimits>;
    /// Drive of joint `i`; `None` past the last joint or when the joint is an ideal torque
    /// source.
    fn drive(&self, i: usize) -> Option<Drive>;
    /// Joint-side friction of joint `i`; [`JointFriction::ZERO`] past the last joint and for
    /// models without joint friction.
    fn joint_friction(&self, i: usize) -> JointFriction {
        let _ = i;
        JointFriction::ZERO
    }
    /// The cabinet (DC bus, auxiliary power, DC link, supply efficiency).
    fn cabinet(&self) -> Cabinet;
    /// Gravity acceleration in the base frame, m/s^2.
    fn gravity_vector(&self) -> [f64; 3];
    /// Tool centre point in the last frame, m.
    fn tcp(&self) -> [f64; 3];
    /// The payload the description declares (used when the caller has no other).
    fn default_payload(&self) -> Payload;

    /// Inertia matrix `B(q)` of the arm (without rotor inertia), `n x n` row-major into `b`.
    fn mass_matrix(
        &self,
        q: &[f64],
        payload: &Payload,
        b: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Christoffel-form Coriolis/centrifugal matrix `C(q, qd)`, `n x n` row-major into `c`.
    fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
        c: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Gravity torques `g(q) = dE_p/dq`, into `g`.
    fn gravity(&self, q: &[f64], payload: &Payload, g: &mut [f64]) -> Result<(), DimensionError>;
    /// Inverse dynamics `tau = B qdd + C qd + g` of the arm, into `tau`.
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Homogeneous transform `T_0n(q)` of the last frame in the base frame, row-major.
    fn forward_kinematics(&self, q: &[f64], t: &mut [[f64; 4]; 4]) -> Result<(), DimensionError>;
    /// Linear velocity of the tool centre point in base coordinates, m/s.
    fn tcp_velocity(&self, q: &[f64], qd: &[f64], v: &mut [f64; 3]) -> Result<(), DimensionError>;

    /// [`Self::inverse_dynamics`] and [`Self::tcp_velocity`] at one state, as the energy
    /// evaluator needs them at every quadrature node. Generated models override it with one
    /// function that computes the shared trigonometry and kinematics once.
    fn inverse_dynamics_and_tcp_velocity(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
        v: &mut [f64; 3],
    ) -> Result<(), DimensionError> {
        self.inverse_dynamics(q, qd, qdd, payload, tau)?;
        self.tcp_velocity(q, qd, v)
    }
    /// [`Self::mass_matrix`] and [`Self::inverse_dynamics`] at one state: with `qdd = 0`,
    /// the inertia matrix and the bias `C qd + g` that forward dynamics solves with. Generated
    /// models override it with one function sharing their common terms.
    fn mass_matrix_and_inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        b: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.mass_matrix(q, payload, b)?;
        self.inverse_dynamics(q, qd, qdd, payload, tau)
    }
    /// [`Self::mass_matrix`], [`Self::coriolis_matrix`] and [`Self::gravity`] at one state.
    /// One call for the caller; generated models do not fuse it (a second copy of the
    /// Coriolis matrix, the largest generated function, would cost more compile time than
    /// the trigonometry it shares saves at run time).
    fn mass_coriolis_gravity(
        &self,
        q: &[f64],
        qd: &[f64],
        payload: &Payload,
        b: &mut [f64],
        c: &mut [f64],
        g: &mut [f64],
    ) -> Result<(), DimensionError> {
        self.mass_matrix(q, payload, b)?;
        self.coriolis_matrix(q, qd, payload, c)?;
        self.gravity(q, payload, g)
    }

    /// The PMSM update of drive `i` (MODEL.md Eqs. 10-12): current derivatives and
    /// electromagnetic torque for the given currents, phase voltages and rotor speed `w_m`
    /// (rad/s, mechanical). `None` when joint `i` has no drive. Generated models override this
    /// with each motor's constants folded in.
    fn pmsm_derivatives(
        &self,
        i: usize,
        state: PmsmState,
        u_d: f64,
        u_q: f64,
        w_m: f64,
    ) -> Option<PmsmDerivatives> {
        self.drive(i)
            .map(|d| pmsm::derivatives(&d.motor, state, u_d, u_q, w_m))
    }

    /// The regressor `Y(q, qd, qdd)`, `n x 13 n` row-major into `y`: `tau = Y pi` with per
    /// joint `i` the parameters `m, m c (3), I_O (XX, XY, XZ, YY, YZ, ZZ)` of link `i` about
    /// the origin of link frame `i` (its axes), the rotor inertia `N^2 Jm` and viscous and
    /// Coulomb friction referred to the joint (columns `qdd_i`, `qd_i`, `sign(qd_i)` in row
    /// `i`). Generated models and the numeric model override it; the default is
    /// [`RegressorError::Unavailable`].
    fn regressor(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64],
    ) -> Result<(), RegressorError> {
        let _ = (q, qd, qdd, y);
        Err(RegressorError::Unavailable)
    }

    /// The inverse dynamics and its exact partial derivatives at one state: `tau` (`n`),
    /// `d tau / d q` and `d tau / d qd` (`n x n` row-major, entry `i * n + j` the derivative of
    /// `tau_i` with respect to `q_j` or `qd_j`); `d tau / d qdd` is [`Self::mass_matrix`].
    /// The rigid-body torque of [`Self::inverse_dynamics`] (no friction, no rotor inertia),
    /// the quantity Pinocchio's `computeRNEADerivatives` differentiates. Generated models
    /// override it; the default is [`DerivativesError::Unavailable`].
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        payload: &Payload,
        tau: &mut [f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) -> Result<(), DerivativesError> {
        let _ = (q, qd, qdd, payload, tau, dtau_dq, dtau_dqd);
        Err(DerivativesError::Unavailable)
    }
}
