//! The full drive simulation: the arm and its PMSM drives integrated together, each drive with
//! a field-oriented cascade controller tracking the reference motion (the paper's Simulink
//! model, MODEL.md section 6).
//!
//! State: joint angles and speeds `q, qd`; per drive the d and q currents and three controller
//! integrators (d current, q current, speed); and the energy accumulators. Per derivative
//! evaluation:
//!
//! 1. reference `q_r, qd_r, qdd_r` and torque feed-forward `tau_ff` from the inverse dynamics
//!    of the reference, including the gear, rotor inertia and friction (motor side);
//! 2. per drive ([`control`]): position P loop, speed PI loop, `i_q_ref = tau_cmd / k_t`
//!    (clamped to the motor's peak current), `i_d_ref = 0`, d and q current PI loops with the
//!    cross terms `-Lq w_e i_q`, `Ld w_e i_d` and the back-EMF `psi_m w_e` fed forward;
//! 3. an average-value inverter: the commanded vector is limited to `|u| <= U_dc / sqrt(3)`
//!    (space-vector modulation), d axis first; integrators wind back by back-calculation;
//! 4. the d-q electrical dynamics of each motor (MODEL.md Eqs. 10-12, from
//!    [`RobotDynamics::pmsm_derivatives`]);
//! 5. the coupled forward dynamics ([`forward`]).
//!
//! The integrator is classic fixed-step RK4. Its default step is `0.2 / max(w_c + Rs/Lq,
//! w_c + Rs/Ld)` over the drives, i.e. a fifth of the fastest closed-loop electrical time
//! constant (with feed-forward decoupling the current-loop error decays at `w_c + Rs/L`),
//! stretched to divide the duration evenly.
//!
//! Energy comes from the exact input power `P = 3/2 sum(u_d i_d + u_q i_q)` (Eq. 14) on the
//! simulated voltages and currents; the accumulators integrate it with the same RK4, together
//! with the copper loss, friction loss, gear loss and the mechanical work on the joints, so the
//! balance `input = copper + friction (with gear) + mechanical + rotor kinetic + magnetic` holds to
//! integration accuracy. A motion for which any drive needed more voltage than its DC bus gives,
//! or more current than its peak current, is reported infeasible ([`SimResult::feasible`]).
//!
//! Nothing in [`Simulator::step`] allocates when the trace is off; the trace's buffers are
//! reserved up front.

mod cabinet;
pub mod compare;
pub mod control;
pub mod derivatives;
pub mod forward;
pub mod paper;
mod plant;
pub mod study;

use robot_core::{DcLink, DimensionError, Payload, RobotDynamics};

use crate::drive::{DriveConsts, LimitKind, Violation};
use crate::energy::{DriveEnergy, EnergyReport};
use crate::trajectory::{Trajectory, TrajectoryError};
use plant::{MotorConsts, electrics, joint_powers, rk4};

pub use crate::energy::Regen;

/// Most integration steps one simulation may take (at about a microsecond per step in an
/// optimised build, a quarter of an hour).
pub const MAX_STEPS: usize = 1_000_000_000;

/// Most values a trace may hold (samples times series, 8 bytes each: 400 MB).
pub const MAX_TRACE_VALUES: usize = 50_000_000;

pub use cabinet::WithCabinet;
pub use compare::{Comparison, compare};
pub use control::{Bandwidths, DEFAULT_PWM_HZ, DriveGains, default_gains};
pub use derivatives::{ForwardDerivatives, forward_dynamics_derivatives};
pub use forward::{
    DriveConstants, JointSide, MAX_DOF, Workspace, cholesky_solve, forward_dynamics,
};
pub use paper::{PaperConfig, PaperSummary, simulate_paper};
pub use study::{simulate_point, simulate_sweep};

/// Why a simulation could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// The robot has more joints than the simulator's fixed buffers hold.
    TooManyJoints {
        /// The robot's joints.
        dof: usize,
        /// [`MAX_DOF`].
        max: usize,
    },
    /// A slice had the wrong length.
    Dimension(DimensionError),
    /// `B(q) + diag(N^2 Jm)` was not positive definite at some state.
    SingularMassMatrix,
    /// A configuration value is out of range (the message says which).
    BadConfig(String),
    /// The motion could not be built (bad poses or duration).
    Trajectory(TrajectoryError),
    /// The model has no inverse-dynamics derivatives (it does not override
    /// [`RobotDynamics::inverse_dynamics_derivatives`]).
    NoDerivatives,
    /// A result was not finite (an input was not, or the state is out of the model's range).
    NonFinite,
    /// The state stopped being finite at time `t` (the step is too large for the gains, or the
    /// model returned NaN).
    Diverged {
        /// Simulated time, s.
        t: f64,
    },
}

impl core::fmt::Display for SimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SimError::TooManyJoints { dof, max } => write!(
                f,
                "the robot has {dof} joints; the simulation handles at most {max}"
            ),
            SimError::Dimension(e) => write!(f, "{e}"),
            SimError::SingularMassMatrix => {
                write!(f, "the mass matrix is not positive definite at some state")
            }
            SimError::NoDerivatives => write!(
                f,
                "this robot model has no inverse-dynamics derivatives (robot! types and the numeric model have them)"
            ),
            SimError::NonFinite => write!(
                f,
                "a result is not finite (an input is not, or the state is outside the range the \
                 model can represent)"
            ),
            SimError::BadConfig(m) => write!(f, "{m}"),
            SimError::Trajectory(e) => write!(f, "{e}"),
            SimError::Diverged { t } => write!(
                f,
                "the simulation diverged at t = {t} s (try a smaller --step or lower gains)"
            ),
        }
    }
}

impl std::error::Error for SimError {}

impl From<TrajectoryError> for SimError {
    fn from(e: TrajectoryError) -> Self {
        SimError::Trajectory(e)
    }
}

impl From<DimensionError> for SimError {
    fn from(e: DimensionError) -> Self {
        SimError::Dimension(e)
    }
}

/// A joint-space reference motion, evaluated analytically.
pub trait Reference {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Duration of the motion, s; the simulation runs over `[0, duration]`.
    fn duration(&self) -> f64;
    /// Position, speed and acceleration of the reference at time `t` (rad, rad/s, rad/s^2);
    /// past the end it holds the final pose.
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]);
    /// The reference as a [`Trajectory`], when it is one: the simulation then compares itself
    /// with the algebraic evaluator on it ([`SimResult::comparison`]).
    fn trajectory(&self) -> Option<&Trajectory> {
        None
    }
}

impl Reference for Trajectory {
    fn dof(&self) -> usize {
        Trajectory::dof(self)
    }
    fn duration(&self) -> f64 {
        Trajectory::duration(self)
    }
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        self.eval(t, q, qd, qdd)
    }
    fn trajectory(&self) -> Option<&Trajectory> {
        Some(self)
    }
}

/// A [`Reference`] from a closure `f(t, q, qd, qdd)`.
pub struct FnReference<F> {
    /// Number of joints.
    pub dof: usize,
    /// Duration, s.
    pub duration: f64,
    /// The motion.
    pub f: F,
}

impl<F: Fn(f64, &mut [f64], &mut [f64], &mut [f64])> Reference for FnReference<F> {
    fn dof(&self) -> usize {
        self.dof
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        (self.f)(t, q, qd, qdd)
    }
}

/// What the drives are told to do.
pub enum Command<'a> {
    /// Track a reference motion with the full cascade (position, speed, current loops and
    /// torque feed-forward). The simulation starts on the reference at rest, with the currents
    /// and integrators at the values that hold the start pose.
    Track(&'a dyn Reference),
    /// Current control only: `i_q_ref(t)` per drive (`f(t, i_q_ref)`), `i_d_ref = 0`, no speed
    /// or position loop, starting at `q0` at rest with zero currents. For testing the inner
    /// loops.
    Current {
        /// Simulated time, s.
        duration: f64,
        /// Initial joint angles, rad.
        q0: &'a [f64],
        /// The q-current set-points, A.
        i_q_ref: &'a dyn Fn(f64, &mut [f64]),
    },
}

/// Simulation settings; [`SimConfig::default`] gives the documented defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Loop bandwidths the default gains follow from.
    pub bandwidths: Bandwidths,
    /// Gains per joint, replacing the defaults entirely when given.
    pub gains: Option<Vec<DriveGains>>,
    /// Integration step, s (default: see the module doc).
    pub step: Option<f64>,
    /// Keep every `decimation`-th step in the trace; 0 keeps no trace.
    pub decimation: usize,
    /// Payload (default: the robot's declared payload).
    pub payload: Option<Payload>,
    /// Regeneration policy of the energy result.
    pub regen: Regen,
    /// Whether the torque feed-forward from the reference's inverse dynamics is on (the
    /// feed-forward structure only).
    pub feed_forward: bool,
    /// Which drive structure is simulated. The DC-link topology (where the regeneration
    /// policy acts; in the paper structure, how many links are simulated), the supply
    /// efficiency and the bus voltage are the model's cabinet's ([`WithCabinet`] overrides
    /// them).
    pub structure: Structure,
}

/// The drive structure a simulation builds.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Structure {
    /// Position, speed and current loops in continuous time with the torque feed-forward from
    /// the reference's inverse dynamics, an ideal DC bus (the module doc).
    #[default]
    FeedForward,
    /// The paper's structure: sampled speed-controlled drives without feed-forward, fed from a
    /// rectifier and DC link with capacitor and brake chopper ([`paper`]).
    Paper(PaperConfig),
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            bandwidths: Bandwidths::default(),
            gains: None,
            step: None,
            decimation: 0,
            payload: None,
            regen: Regen::Net,
            feed_forward: true,
            structure: Structure::FeedForward,
        }
    }
}

/// Energies of the simulated motion, J. The names and the split follow the algebraic
/// evaluator's report (`regenerated_j` is what reaches the DC link(s), `recovered_j` the part
/// the policy credits; `friction_j` includes the gear loss `gear_j`), with
/// `net_j = copper_j + friction_j + joint_friction_j + inverter_j + mechanical_j + rotor_j +
/// magnetic_j` and `energy_j = net_j + chopper_j + supply_j`.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct SimEnergy {
    /// Energy drawn from the grid under the chosen regeneration policy, through the supply:
    /// `drawn_j - recovered_j` at the DC link(s), divided by the supply efficiency while drawing
    /// and multiplied by it while feeding back.
    pub energy_j: f64,
    /// `integral sum_i P_i dt` with `P_i = 3/2 (u_d i_d + u_q i_q) + P_inv` (Eq. 14 plus the
    /// inverter loss), full regeneration.
    pub net_j: f64,
    /// Integral of the positive part of the power the policy sees (the shared link's, or each
    /// drive's on per-drive links, summed): energy drawn at the DC link(s).
    pub drawn_j: f64,
    /// Integral of the negative part of that power, as a positive number (braking energy the
    /// drives fed back into their link).
    pub regenerated_j: f64,
    /// The part of `regenerated_j` that the policy credits.
    pub recovered_j: f64,
    /// Copper loss `3/2 sum Rs (i_d^2 + i_q^2)` integrated.
    pub copper_j: f64,
    /// Friction loss at the motor shafts, `Bm w_m^2 + tau_c |w_m|`, plus the gear loss.
    pub friction_j: f64,
    /// Gear loss `tau_load w_m - tau_i qd` integrated (part of `friction_j`).
    pub gear_j: f64,
    /// Joint-side friction loss `tau_f qd` integrated.
    pub joint_friction_j: f64,
    /// Inverter conduction and switching loss integrated.
    pub inverter_j: f64,
    /// Regenerated energy the policy does not credit (burnt in the brake chopper).
    pub chopper_j: f64,
    /// Supply (rectifier) loss between grid and DC link.
    pub supply_j: f64,
    /// Work on the arm's rigid bodies, `sum tau_i qd` integrated (`tau` the rigid-body torque,
    /// without the joint friction): the arm's change of kinetic plus potential energy.
    pub mechanical_j: f64,
    /// Change of the rotors' kinetic energy `1/2 sum Jm w_m^2` from start to end.
    pub rotor_j: f64,
    /// Change of the magnetic energy `3/4 sum (Ld i_d^2 + Lq i_q^2)` from start to end.
    pub magnetic_j: f64,
    /// Cabinet auxiliary power times the duration.
    pub auxiliary_j: f64,
    /// `energy_j + auxiliary_j`.
    pub total_j: f64,
}

/// Per-drive summary of a simulation.
#[derive(Clone, Copy, Debug, PartialEq, Default, serde::Serialize)]
pub struct DriveSummary {
    /// `integral P_i dt` of this drive at its DC link (`3/2 (u_d i_d + u_q i_q)` plus the
    /// inverter loss), J (`tau_j qd` for a joint without a drive).
    pub input_j: f64,
    /// Copper loss of this drive, J.
    pub copper_j: f64,
    /// Motor friction plus gear loss of this drive, J.
    pub friction_j: f64,
    /// Gear loss of this drive (part of `friction_j`), J.
    pub gear_j: f64,
    /// Joint-side friction loss of this joint, J.
    pub joint_friction_j: f64,
    /// Inverter loss of this drive, J.
    pub inverter_j: f64,
    /// Work on the arm's rigid bodies at this joint, `integral tau_i qd dt`, J.
    pub mechanical_j: f64,
    /// Largest `|tau_e|`, N m (joint torque for a joint without a drive).
    pub max_torque: f64,
    /// Largest `|i_q|` the speed loop asked for, before the peak-current clamp, A.
    pub max_current_demand: f64,
    /// Largest joint speed magnitude, rad/s.
    pub max_joint_speed: f64,
    /// Largest reference joint acceleration magnitude, rad/s^2.
    pub max_reference_accel: f64,
    /// Largest joint tracking error `|q_ref - q|`, rad.
    pub max_tracking_error: f64,
    /// Largest phase voltage magnitude the controller asked for, V.
    pub max_voltage_demand: f64,
    /// Largest current magnitude `sqrt(i_d^2 + i_q^2)`, A.
    pub max_current: f64,
    /// Largest rotor speed magnitude, rad/s.
    pub max_speed: f64,
    /// The controller asked for more than `U_dc / sqrt(3)` at some step.
    pub voltage_limit_hit: bool,
    /// The q-current set-point was clamped to the peak current, or the current exceeded it.
    pub current_limit_hit: bool,
    /// The rotor exceeded its speed limit.
    pub speed_limit_hit: bool,
}

/// Sampled time series of a simulation; per-joint series are row-major, `samples x n`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Trace {
    /// Number of joints.
    pub n: usize,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Reference joint angles, rad.
    pub q_ref: Vec<f64>,
    /// Joint angles, rad.
    pub q: Vec<f64>,
    /// Joint speeds, rad/s.
    pub qd: Vec<f64>,
    /// d currents, A.
    pub i_d: Vec<f64>,
    /// q currents, A.
    pub i_q: Vec<f64>,
    /// q-current set-points, A.
    pub i_q_ref: Vec<f64>,
    /// d voltages (after the inverter limit), V.
    pub u_d: Vec<f64>,
    /// q voltages (after the inverter limit), V.
    pub u_q: Vec<f64>,
    /// Electromagnetic torques, N m (motor side; joint torque for a joint without a drive).
    pub tau_e: Vec<f64>,
    /// Input power per drive, W.
    pub power: Vec<f64>,
    /// Total bus power, W.
    pub bus_power: Vec<f64>,
}

impl Trace {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Writes the trace as CSV: `t_s`, `bus_power_w`, then per joint `<j>` the columns
    /// `q_ref_<j>_rad`, `q_<j>_rad`, `error_<j>_rad`, `qd_<j>_radps`, `i_d_<j>_a`,
    /// `i_q_<j>_a`, `i_q_ref_<j>_a`, `u_d_<j>_v`, `u_q_<j>_v`, `tau_e_<j>_nm`, `power_<j>_w`.
    /// Numbers are the shortest form that reads back exactly (`1.5e-7` below 1e-5), never
    /// `-0`.
    pub fn write_csv<W: std::io::Write>(&self, mut w: W, names: &[String]) -> std::io::Result<()> {
        fn cell(x: f64) -> String {
            if x == 0.0 {
                "0".to_owned()
            } else if x.is_finite() && (x.abs() < 1e-5 || x.abs() >= 1e16) {
                format!("{x:e}")
            } else {
                format!("{x}")
            }
        }
        write!(w, "t_s,bus_power_w")?;
        for name in names.iter().take(self.n) {
            for (col, unit) in [
                ("q_ref", "rad"),
                ("q", "rad"),
                ("error", "rad"),
                ("qd", "radps"),
                ("i_d", "a"),
                ("i_q", "a"),
                ("i_q_ref", "a"),
                ("u_d", "v"),
                ("u_q", "v"),
                ("tau_e", "nm"),
                ("power", "w"),
            ] {
                write!(w, ",{col}_{name}_{unit}")?;
            }
        }
        writeln!(w)?;
        let n = self.n;
        for k in 0..self.len() {
            write!(w, "{},{}", cell(self.t[k]), cell(self.bus_power[k]))?;
            for j in 0..n {
                let x = k * n + j;
                for v in [
                    self.q_ref[x],
                    self.q[x],
                    self.q_ref[x] - self.q[x],
                    self.qd[x],
                    self.i_d[x],
                    self.i_q[x],
                    self.i_q_ref[x],
                    self.u_d[x],
                    self.u_q[x],
                    self.tau_e[x],
                    self.power[x],
                ] {
                    write!(w, ",{}", cell(v))?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// The outcome of a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct SimResult {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Integration step, s.
    pub step_s: f64,
    /// Number of steps.
    pub steps: usize,
    /// Energies.
    pub energy: SimEnergy,
    /// Per joint.
    pub drives: Vec<DriveSummary>,
    /// Largest tracking error over joints and time, rad.
    pub max_tracking_error: f64,
    /// Largest tool-centre-point speed of the simulated motion, m/s.
    pub tcp_speed_max_mps: f64,
    /// Mean tool-centre-point speed of the simulated motion (time average of its magnitude),
    /// m/s.
    pub tcp_speed_mean_mps: f64,
    /// No drive hit a limit: the inverter's voltage, the motor's peak current or speed, the
    /// joint's speed or acceleration limit (`violations` lists them).
    pub feasible: bool,
    /// The limits hit, with the peak the motion needed (for the voltage, the controller's
    /// demand before the inverter limited it; for the current, the speed loop's demand before
    /// the clamp).
    pub violations: Vec<Violation>,
    /// The same numbers as the algebraic evaluator's report, for tables and sweeps
    /// (`error_estimate_j` is the difference between the RK4 energy and a trapezoid rule on
    /// the bus power at the step points, an upper estimate of the quadrature error; the
    /// magnetic energy change, which that report has no field for, is in `energy`).
    pub report: EnergyReport,
    /// The gains used, per joint.
    pub gains: Vec<DriveGains>,
    /// The sampled time series (empty when the configuration asked for none).
    pub trace: Trace,
    /// What the paper-structure simulation adds (`None` for the feed-forward structure).
    pub paper: Option<PaperSummary>,
    /// The algebraic evaluator on the same motion, with the simulation's regeneration policy,
    /// payload and the model's cabinet, and the difference split by part ([`mod@compare`]); `None`
    /// when the reference is not a [`Trajectory`] or the evaluator failed.
    pub comparison: Option<Comparison>,
}

impl SimResult {
    /// `"feasible"`, or the limits hit, one per `; `-separated item.
    pub fn reason(&self) -> String {
        self.report.reason()
    }
}

// Layout of the flat state vector.
const S: usize = MAX_DOF;
const Q: usize = 0;
const QD: usize = S;
const ID: usize = 2 * S;
const IQ: usize = 3 * S;
const XD: usize = 4 * S;
const XQ: usize = 5 * S;
const XW: usize = 6 * S;
// Energy accumulators per drive: input, copper, motor friction, gear, work on the arm, joint
// friction, inverter.
const EIN: usize = 7 * S;
const ECU: usize = 8 * S;
const EFR: usize = 9 * S;
const EGEAR: usize = 10 * S;
const EMECH: usize = 11 * S;
const EJF: usize = 12 * S;
const EINV: usize = 13 * S;
// Positive and negative parts of the power the policy sees (the shared link's, or each drive's,
// summed), and of the summed power after the policy (for a lossy supply on per-drive links).
const EPOS: usize = 14 * S;
const ENEG: usize = EPOS + 1;
const EAPOS: usize = EPOS + 2;
const EANEG: usize = EPOS + 3;
const NS: usize = EPOS + 4;

/// The reference (or set-point) at one instant, with its feed-forward.
#[derive(Clone, Copy)]
struct RefPoint {
    q: [f64; S],
    qd: [f64; S],
    qdd: [f64; S],
    /// Motor-side torque feed-forward (joint torque for a joint without a drive), or the
    /// q-current set-point in current mode.
    ff: [f64; S],
}

/// Outputs of one derivative evaluation (recorded at the start of each step).
#[derive(Clone, Copy)]
struct Outputs {
    i_q_ref: [f64; S],
    u_d: [f64; S],
    u_q: [f64; S],
    u_demand: [f64; S],
    tau_e: [f64; S],
    power: [f64; S],
    qdd: [f64; S],
    i_demand: [f64; S],
    bus_power: f64,
    v_sat: [bool; S],
    i_sat: [bool; S],
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            i_q_ref: [0.0; S],
            u_d: [0.0; S],
            u_q: [0.0; S],
            u_demand: [0.0; S],
            tau_e: [0.0; S],
            power: [0.0; S],
            qdd: [0.0; S],
            i_demand: [0.0; S],
            bus_power: 0.0,
            v_sat: [false; S],
            i_sat: [false; S],
        }
    }
}

/// A simulation in progress: [`Simulator::new`] sets it up (and allocates), [`Simulator::step`]
/// advances one integration step without allocating, [`Simulator::finish`] gives the result.
pub struct Simulator<'a, M: RobotDynamics + ?Sized> {
    model: &'a M,
    command: Command<'a>,
    n: usize,
    drives: DriveConstants,
    consts: [DriveConsts; S],
    limits: [crate::drive::DriveLimits; S],
    motors: [MotorConsts; S],
    gains: Vec<DriveGains>,
    u_max: f64,
    payload: Payload,
    feed_forward: bool,
    regen: Regen,
    dc_link: DcLink,
    supply_efficiency: f64,
    auxiliary_power: f64,
    duration: f64,
    h: f64,
    steps: usize,
    k: usize,
    x: [f64; NS],
    x0: [f64; NS],
    ref_now: RefPoint,
    ws: Workspace,
    summary: [DriveSummary; S],
    tcp_max: f64,
    tcp_integral: f64,
    tcp_last: f64,
    bus_trapezoid: f64,
    bus_last: f64,
    decimation: usize,
    trace: Trace,
}

impl<'a, M: RobotDynamics + ?Sized> Simulator<'a, M> {
    /// Sets up a simulation of `model` under `command` with `config`.
    pub fn new(model: &'a M, command: Command<'a>, config: &SimConfig) -> Result<Self, SimError> {
        if let Structure::Paper(_) = config.structure {
            return Err(SimError::BadConfig(
                "the paper structure is simulated by `simulate` or `simulate_paper`, not stepped \
                 by `Simulator`"
                    .into(),
            ));
        }
        let n = model.dof();
        let drives = DriveConstants::from_model(model)?;
        if let Some(p) = &config.payload {
            crate::energy::check_payload(p).map_err(SimError::BadConfig)?;
        }
        let payload = config.payload.unwrap_or_else(|| model.default_payload());
        let (duration, q0) = match &command {
            Command::Track(r) => {
                if r.dof() != n {
                    return Err(DimensionError {
                        argument: "reference",
                        expected: n,
                        got: r.dof(),
                    }
                    .into());
                }
                let mut q = vec![0.0; n];
                let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
                r.sample(0.0, &mut q, &mut qd, &mut qdd);
                (r.duration(), q)
            }
            Command::Current { duration, q0, .. } => {
                robot_core::check_len("q0", q0.len(), n)?;
                (*duration, q0.to_vec())
            }
        };
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::BadConfig(format!(
                "the duration must be positive and finite, got {duration}"
            )));
        }
        if q0.iter().any(|v| !v.is_finite()) {
            return Err(SimError::BadConfig(
                "the start pose is not finite".to_string(),
            ));
        }
        let gains = match &config.gains {
            Some(g) => {
                robot_core::check_len("gains", g.len(), n)?;
                g.clone()
            }
            None => default_gains(model, &q0, &payload, &config.bandwidths)?,
        };
        let mut motors = [MotorConsts::default(); S];
        let mut fastest: f64 = 0.0;
        for (i, m) in motors.iter_mut().enumerate().take(n) {
            if let Some(d) = model.drive(i) {
                let mo = d.motor;
                *m = MotorConsts::of(&d);
                let g = &gains[i];
                let wc = g.current_bandwidth.max(g.kp_q / mo.lq).max(g.kp_d / mo.ld);
                fastest = fastest.max(wc + m.rs / mo.lq.min(mo.ld));
            }
            // The speed loop's own time constant matters when no drive is faster.
            let g = &gains[i];
            fastest = fastest.max(g.speed_bandwidth);
        }
        let h0 = match config.step {
            Some(h) if h.is_finite() && h > 0.0 => h,
            Some(h) => {
                return Err(SimError::BadConfig(format!(
                    "the integration step must be positive and finite, got {h}"
                )));
            }
            None => 0.2 / fastest.max(1e-3),
        };
        let steps_f = (duration / h0).ceil().max(1.0);
        // A run that would not end in reasonable time, or whose trace would not fit in memory,
        // is refused up front rather than discovered by the user.
        if steps_f > MAX_STEPS as f64 {
            return Err(SimError::BadConfig(format!(
                "{duration} s at a step of {h0:e} s needs {steps_f:e} steps, more than the \
                 limit of {MAX_STEPS:e} (use a larger step)"
            )));
        }
        let steps = steps_f as usize;
        if let Some(samples) = steps.checked_div(config.decimation)
            && samples.saturating_mul(10 * n + 2) > MAX_TRACE_VALUES
        {
            return Err(SimError::BadConfig(format!(
                "recording every {} steps of {steps} keeps {samples} samples, more than the \
                 trace limit of {MAX_TRACE_VALUES:e} values (record fewer samples)",
                config.decimation
            )));
        }
        let h = duration / steps as f64;
        let u_max = model
            .cabinet()
            .dc_bus
            .map(|u| u / 3f64.sqrt())
            .unwrap_or(f64::INFINITY);
        if let Regen::Efficiency(e) = config.regen
            && !(0.0..=1.0).contains(&e)
        {
            return Err(SimError::BadConfig(format!(
                "the regeneration efficiency must be in [0, 1], got {e}"
            )));
        }
        let mut consts = [DriveConsts::new(None); S];
        let mut limits = [crate::drive::DriveLimits::default(); S];
        for i in 0..n {
            consts[i] = DriveConsts::of(model, i);
            limits[i] = crate::drive::DriveLimits::of(model, i);
        }
        let mut drives = drives;
        if drives.has_joint_friction() {
            let mut b = [0.0; S * S];
            model.mass_matrix(&q0, &payload, &mut b[..n * n])?;
            let diag: Vec<f64> = (0..n).map(|i| b[i * n + i]).collect();
            drives.set_coulomb_bands(h, &diag);
        }
        let cabinet = model.cabinet();
        let mut sim = Simulator {
            model,
            command,
            n,
            drives,
            consts,
            limits,
            motors,
            gains,
            u_max,
            payload,
            feed_forward: config.feed_forward,
            regen: config.regen,
            dc_link: cabinet.dc_link,
            supply_efficiency: cabinet.supply_efficiency,
            auxiliary_power: cabinet.auxiliary_power,
            duration,
            h,
            steps,
            k: 0,
            x: [0.0; NS],
            x0: [0.0; NS],
            ref_now: RefPoint {
                q: [0.0; S],
                qd: [0.0; S],
                qdd: [0.0; S],
                ff: [0.0; S],
            },
            ws: Workspace::default(),
            summary: [DriveSummary::default(); S],
            tcp_max: 0.0,
            tcp_integral: 0.0,
            tcp_last: 0.0,
            bus_trapezoid: 0.0,
            bus_last: 0.0,
            decimation: config.decimation,
            trace: Trace {
                n,
                ..Trace::default()
            },
        };
        sim.x[Q..Q + n].copy_from_slice(&q0);
        sim.ref_now = sim.reference(0.0)?;
        if let Command::Track(_) = sim.command {
            // Start in the steady state that holds the start pose: the q current carries the
            // feed-forward torque and its integrator the matching resistive voltage.
            for i in 0..n {
                sim.x[QD + i] = sim.ref_now.qd[i];
                if drives.driven[i] {
                    let m = &sim.motors[i];
                    let iq = sim.ref_now.ff[i] / m.kt;
                    sim.x[IQ + i] = iq;
                    sim.x[XQ + i] = m.rs * iq;
                } else {
                    sim.x[XW + i] = 0.0;
                }
            }
        }
        sim.x0 = sim.x;
        if let Some(samples) = steps.checked_div(sim.decimation) {
            let samples = samples + 2;
            let t = &mut sim.trace;
            t.t.reserve_exact(samples);
            t.bus_power.reserve_exact(samples);
            for v in [
                &mut t.q_ref,
                &mut t.q,
                &mut t.qd,
                &mut t.i_d,
                &mut t.i_q,
                &mut t.i_q_ref,
                &mut t.u_d,
                &mut t.u_q,
                &mut t.tau_e,
                &mut t.power,
            ] {
                v.reserve_exact(samples * n);
            }
        }
        Ok(sim)
    }

    /// Integration step, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Total number of steps.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// True when every step has been taken.
    pub fn done(&self) -> bool {
        self.k >= self.steps
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// Joint angles now, rad.
    pub fn q(&self) -> &[f64] {
        &self.x[Q..Q + self.n]
    }

    /// `(i_d, i_q)` of drive `i` now, A. `i` is a joint index below the robot's number of
    /// joints (a precondition, checked in debug builds).
    pub fn currents(&self, i: usize) -> (f64, f64) {
        debug_assert!(i < self.n, "drive {i} of a robot with {} joints", self.n);
        (self.x[ID + i], self.x[IQ + i])
    }

    /// At the ends of the motion, the feed-forward of a joint at rest as the one-sided limit
    /// from inside the motion (at `0+` and `T-`): the gear branch and the Coulomb friction of
    /// the direction the joint moves in just after the start or just before the end (as the
    /// evaluator's peak takes them), not those of a joint at rest. At rest, the gear's
    /// motoring branch with the first or last phase's acceleration holds at no instant of the
    /// motion: starting there put the KR 5 arc's A3 at 0.70 A where the motion needs 0.47 A.
    /// A joint that does not move keeps its value at rest.
    fn limit_from_inside(&self, t: f64, tau: &[f64], r: &mut RefPoint) {
        let n = self.n;
        let Command::Track(reference) = &self.command else {
            return;
        };
        let inside = if t < 0.5 * self.h {
            self.h
        } else if t > self.duration - 0.5 * self.h {
            self.duration - self.h
        } else {
            return;
        };
        let (mut q, mut qd, mut qdd) = ([0.0; S], [0.0; S], [0.0; S]);
        reference.sample(inside, &mut q[..n], &mut qd[..n], &mut qdd[..n]);
        for i in 0..n {
            let dir = if qd[i] > 0.0 {
                1.0
            } else if qd[i] < 0.0 {
                -1.0
            } else {
                0.0
            };
            // At rest there: a speed of zero, or a rounding error of either sign.
            if dir != 0.0 && r.qd[i] * dir <= 0.0 {
                r.ff[i] = self.consts[i]
                    .point_moving(tau[i], dir * f64::MIN_POSITIVE, r.qdd[i], dir)
                    .tau_e;
            }
        }
    }

    /// The reference at `t` with the torque feed-forward (or the current set-point).
    fn reference(&self, t: f64) -> Result<RefPoint, SimError> {
        let n = self.n;
        let mut r = RefPoint {
            q: [0.0; S],
            qd: [0.0; S],
            qdd: [0.0; S],
            ff: [0.0; S],
        };
        match &self.command {
            Command::Track(reference) => {
                let mut qdd = [0.0; S];
                reference.sample(t, &mut r.q[..n], &mut r.qd[..n], &mut qdd[..n]);
                r.qdd = qdd;
                if !self.feed_forward {
                    return Ok(r);
                }
                let mut tau = [0.0; S];
                self.model.inverse_dynamics(
                    &r.q[..n],
                    &r.qd[..n],
                    &qdd[..n],
                    &self.payload,
                    &mut tau[..n],
                )?;
                // The drive model of the algebraic evaluator turns the arm's torque into the
                // motor torque (gear with its loss on the driven side, rotor inertia, friction).
                for i in 0..n {
                    r.ff[i] = self.consts[i].point(tau[i], r.qd[i], qdd[i]).tau_e;
                    r.qdd[i] = qdd[i];
                }
                self.limit_from_inside(t, &tau[..n], &mut r);
                return Ok(r);
            }
            Command::Current { i_q_ref, q0, .. } => {
                r.q[..n].copy_from_slice(q0);
                i_q_ref(t, &mut r.ff[..n]);
            }
        }
        Ok(r)
    }

    /// State derivative at `x` for the reference `r`; fills `out` with the drive outputs.
    fn derivative(
        &mut self,
        r: &RefPoint,
        x: &[f64; NS],
        dx: &mut [f64; NS],
        out: &mut Outputs,
    ) -> Result<(), SimError> {
        let n = self.n;
        let tracking = matches!(self.command, Command::Track(_));
        let d = self.drives;
        let mut tau_e = [0.0; S];
        for i in 0..n {
            let g = &self.gains[i];
            let qd = x[QD + i];
            if !d.driven[i] {
                // An ideal torque source: the speed/position cascade acts on the joint torque.
                let e_w = r.qd[i] + g.kp_position * (r.q[i] - x[Q + i]) - qd;
                let tau = r.ff[i] + g.kp_speed * e_w + x[XW + i];
                tau_e[i] = tau;
                dx[XW + i] = g.ki_speed * e_w;
                dx[ID + i] = 0.0;
                dx[IQ + i] = 0.0;
                dx[XD + i] = 0.0;
                dx[XQ + i] = 0.0;
                out.power[i] = tau * qd;
                out.tau_e[i] = tau;
                dx[ECU + i] = 0.0;
                dx[EFR + i] = 0.0;
                dx[EINV + i] = 0.0;
                continue;
            }
            let m = self.motors[i];
            let nr = d.gear_ratio[i];
            let w_m = nr * qd;
            let w_e = m.p * w_m;
            let (i_d, i_q) = (x[ID + i], x[IQ + i]);
            let i_q_ref = if tracking {
                let w_ref = nr * (r.qd[i] + g.kp_position * (r.q[i] - x[Q + i]));
                let e_w = w_ref - w_m;
                let tau_cmd = r.ff[i] + g.kp_speed * e_w + x[XW + i];
                let cmd = tau_cmd / m.kt;
                let lim = cmd.clamp(-m.i_max, m.i_max);
                out.i_sat[i] = lim != cmd;
                out.i_demand[i] = cmd.abs();
                dx[XW + i] = g.ki_speed * e_w + g.speed_bandwidth * (m.kt * lim - tau_cmd);
                lim
            } else {
                dx[XW + i] = 0.0;
                out.i_sat[i] = false;
                out.i_demand[i] = r.ff[i].abs();
                r.ff[i]
            };
            let e_d = -i_d;
            let e_q = i_q_ref - i_q;
            let ud_cmd = g.kp_d * e_d + x[XD + i] - m.lq * w_e * i_q;
            let uq_cmd = g.kp_q * e_q + x[XQ + i] + m.ld * w_e * i_d + m.psi * w_e;
            let demand = (ud_cmd * ud_cmd + uq_cmd * uq_cmd).sqrt();
            // d axis first: it keeps the field orientation; q gets what is left of the vector.
            let (u_d, u_q) = if demand > self.u_max {
                let ud = ud_cmd.clamp(-self.u_max, self.u_max);
                let uq_max = (self.u_max * self.u_max - ud * ud).max(0.0).sqrt();
                (ud, uq_cmd.clamp(-uq_max, uq_max))
            } else {
                (ud_cmd, uq_cmd)
            };
            out.v_sat[i] = demand > self.u_max;
            let wc = g.current_bandwidth;
            dx[XD + i] = g.ki_d * e_d + wc * (u_d - ud_cmd);
            dx[XQ + i] = g.ki_q * e_q + wc * (u_q - uq_cmd);
            let el = electrics(self.model, i, &m, i_d, i_q, u_d, u_q, w_m)?;
            dx[ID + i] = el.di_d;
            dx[IQ + i] = el.di_q;
            tau_e[i] = el.tau_e;
            out.i_q_ref[i] = i_q_ref;
            out.u_d[i] = u_d;
            out.u_q[i] = u_q;
            out.u_demand[i] = demand;
            out.tau_e[i] = el.tau_e;
            out.power[i] = el.power;
            dx[ECU + i] = el.copper;
            dx[EINV + i] = el.inverter;
            dx[EFR + i] = d.viscous_friction[i] * w_m * w_m + d.coulomb_friction[i] * w_m.abs();
        }
        let mut qdd = [0.0; S];
        let mut side = JointSide {
            tau_joint: [0.0; S],
            tau_load: [0.0; S],
        };
        forward_dynamics(
            self.model,
            &d,
            &x[Q..Q + n],
            &x[QD..QD + n],
            &tau_e[..n],
            &self.payload,
            &mut self.ws,
            &mut qdd[..n],
            &mut side,
        )?;
        for i in 0..n {
            let qd = x[QD + i];
            dx[Q + i] = qd;
            dx[QD + i] = qdd[i];
            dx[EIN + i] = out.power[i];
            let jp = joint_powers(&d, &side, self.ws.joint_friction()[i], i, qd);
            dx[EGEAR + i] = jp.gear;
            dx[EJF + i] = jp.joint_friction;
            dx[EMECH + i] = jp.mechanical;
            out.qdd[i] = qdd[i];
        }
        let mut bus = 0.0;
        for i in 0..n {
            bus += out.power[i];
        }
        // The regeneration policy acts on the shared link's power or on each drive's.
        match self.dc_link {
            DcLink::Shared => {
                dx[EPOS] = bus.max(0.0);
                dx[ENEG] = bus.min(0.0);
                dx[EAPOS] = 0.0;
                dx[EANEG] = 0.0;
            }
            DcLink::PerDrive => {
                let eta = self.regen.efficiency();
                let (mut pos, mut neg, mut after) = (0.0, 0.0, 0.0);
                for i in 0..n {
                    let p = out.power[i];
                    if p >= 0.0 {
                        pos += p;
                        after += p;
                    } else {
                        neg += p;
                        after += eta * p;
                    }
                }
                dx[EPOS] = pos;
                dx[ENEG] = neg;
                dx[EAPOS] = after.max(0.0);
                dx[EANEG] = after.min(0.0);
            }
        }
        out.bus_power = bus;
        Ok(())
    }

    fn record(&mut self, t: f64, r: &RefPoint, out: &Outputs) {
        let n = self.n;
        let x = &self.x;
        let tr = &mut self.trace;
        tr.t.push(t);
        tr.bus_power.push(out.bus_power);
        for i in 0..n {
            tr.q_ref.push(r.q[i]);
            tr.q.push(x[Q + i]);
            tr.qd.push(x[QD + i]);
            tr.i_d.push(x[ID + i]);
            tr.i_q.push(x[IQ + i]);
            tr.i_q_ref.push(out.i_q_ref[i]);
            tr.u_d.push(out.u_d[i]);
            tr.u_q.push(out.u_q[i]);
            tr.tau_e.push(out.tau_e[i]);
            tr.power.push(out.power[i]);
        }
    }

    /// Updates the limit flags and extremes from the outputs at the current state.
    fn observe(&mut self, r: &RefPoint, out: &Outputs) -> Result<(), SimError> {
        let n = self.n;
        let mut v = [0.0; 3];
        self.model
            .tcp_velocity(&self.x[Q..Q + n], &self.x[QD..QD + n], &mut v)?;
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        self.tcp_max = self.tcp_max.max(speed);
        // Trapezoid rule over the step points (the first call only sets the left end).
        if self.k > 0 {
            self.tcp_integral += 0.5 * self.h * (self.tcp_last + speed);
        }
        self.tcp_last = speed;
        if self.k > 0 {
            self.bus_trapezoid += 0.5 * self.h * (self.bus_last + out.bus_power);
        }
        self.bus_last = out.bus_power;
        let tracking = matches!(self.command, Command::Track(_));
        for i in 0..self.n {
            let s = &mut self.summary[i];
            if tracking {
                s.max_tracking_error = s.max_tracking_error.max((r.q[i] - self.x[Q + i]).abs());
            }
            s.max_torque = s.max_torque.max(out.tau_e[i].abs());
            s.max_joint_speed = s.max_joint_speed.max(self.x[QD + i].abs());
            s.max_reference_accel = s.max_reference_accel.max(r.qdd[i].abs());
            if !self.drives.driven[i] {
                continue;
            }
            let m = &self.motors[i];
            s.max_current_demand = s.max_current_demand.max(out.i_demand[i]);
            let (i_d, i_q) = (self.x[ID + i], self.x[IQ + i]);
            let cur = (i_d * i_d + i_q * i_q).sqrt();
            let w = (self.drives.gear_ratio[i] * self.x[QD + i]).abs();
            s.max_voltage_demand = s.max_voltage_demand.max(out.u_demand[i]);
            s.max_current = s.max_current.max(cur);
            s.max_speed = s.max_speed.max(w);
            s.voltage_limit_hit |= out.v_sat[i];
            // A small relative margin: the loop holds the current at the clamp, and RK4 may
            // overshoot it by its local error.
            s.current_limit_hit |= out.i_sat[i] || cur > m.i_max * (1.0 + 1e-6);
            s.speed_limit_hit |= w > m.speed_max * (1.0 + 1e-6);
        }
        Ok(())
    }

    /// Advances one RK4 step. Allocation-free (trace buffers are reserved by
    /// [`Simulator::new`]). Does nothing once [`Simulator::done`].
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.done() {
            return Ok(());
        }
        let h = self.h;
        let t = self.k as f64 * h;
        let r0 = self.ref_now;
        let rm = self.reference(t + 0.5 * h)?;
        let r1 = self.reference(t + h)?;
        let x = self.x;
        let mut out = Outputs::default();
        let mut k1 = [0.0; NS];
        self.derivative(&r0, &x, &mut k1, &mut out)?;
        self.observe(&r0, &out)?;
        if self.decimation > 0 && self.k.is_multiple_of(self.decimation) {
            self.record(t, &r0, &out);
        }
        let mut scratch = Outputs::default();
        let mut xn = x;
        let finite = rk4(&mut xn, h, &k1, |stage, xs, dx| {
            let r = if stage < 3 { &rm } else { &r1 };
            self.derivative(r, xs, dx, &mut scratch)
        })?;
        self.x = xn;
        self.k += 1;
        self.ref_now = r1;
        if !finite {
            return Err(SimError::Diverged { t: t + h });
        }
        Ok(())
    }

    /// Runs the remaining steps and returns the result.
    pub fn run(mut self) -> Result<SimResult, SimError> {
        while !self.done() {
            self.step()?;
        }
        self.finish()
    }

    /// The result, after the last step (observes the final state too).
    pub fn finish(mut self) -> Result<SimResult, SimError> {
        let n = self.n;
        let r = self.ref_now;
        let x = self.x;
        let mut dx = [0.0; NS];
        let mut out = Outputs::default();
        self.derivative(&r, &x, &mut dx, &mut out)?;
        self.observe(&r, &out)?;
        if self.decimation > 0 {
            let t = self.time();
            self.record(t, &r, &out);
        }
        let (x0, x1) = (self.x0, self.x);
        let mut magnetic = 0.0;
        let mut rotor = 0.0;
        for i in 0..n {
            if !self.drives.driven[i] {
                continue;
            }
            let m = &self.motors[i];
            let em = |x: &[f64; NS]| 0.75 * (m.ld * x[ID + i].powi(2) + m.lq * x[IQ + i].powi(2));
            magnetic += em(&x1) - em(&x0);
            let nr = self.drives.gear_ratio[i];
            let ek = |x: &[f64; NS]| 0.5 * self.drives.rotor_inertia[i] * (nr * x[QD + i]).powi(2);
            rotor += ek(&x1) - ek(&x0);
        }
        let drawn = x1[EPOS];
        let regenerated = -x1[ENEG];
        let recovered = self.regen.efficiency() * regenerated;
        let at_link = drawn - recovered;
        let eta_s = self.supply_efficiency;
        // Through the supply, as the evaluator does: on a shared link the power after the
        // policy has the link power's sign; on per-drive links its parts were integrated.
        let (energy_j, supply_j) = if eta_s == 1.0 {
            (at_link, 0.0)
        } else {
            let (after_pos, after_neg) = match self.dc_link {
                DcLink::Shared => (drawn, recovered),
                DcLink::PerDrive => (x1[EAPOS], -x1[EANEG]),
            };
            let e = after_pos / eta_s - eta_s * after_neg;
            (e, e - at_link)
        };
        let auxiliary_j = self.auxiliary_power * self.duration;
        let sum = |base: usize| (0..n).map(|i| x1[base + i]).sum::<f64>();
        let energy = SimEnergy {
            energy_j,
            net_j: drawn - regenerated,
            drawn_j: drawn,
            regenerated_j: regenerated,
            recovered_j: recovered,
            copper_j: sum(ECU),
            friction_j: sum(EFR) + sum(EGEAR),
            gear_j: sum(EGEAR),
            joint_friction_j: sum(EJF),
            inverter_j: sum(EINV),
            chopper_j: regenerated - recovered,
            supply_j,
            mechanical_j: sum(EMECH),
            magnetic_j: magnetic,
            rotor_j: rotor,
            auxiliary_j,
            total_j: energy_j + auxiliary_j,
        };
        let mut drives: Vec<DriveSummary> = self.summary[..n].to_vec();
        for (i, d) in drives.iter_mut().enumerate() {
            d.input_j = x1[EIN + i];
            d.copper_j = x1[ECU + i];
            d.friction_j = x1[EFR + i] + x1[EGEAR + i];
            d.gear_j = x1[EGEAR + i];
            d.joint_friction_j = x1[EJF + i];
            d.inverter_j = x1[EINV + i];
            d.mechanical_j = x1[EMECH + i];
        }
        let max_tracking_error = drives
            .iter()
            .map(|d| d.max_tracking_error)
            .fold(0.0, f64::max);
        let violations = self.violations(&drives);
        let feasible = violations.is_empty();
        let report = sim_report(
            &energy,
            &drives,
            ReportContext {
                duration: self.duration,
                regen: self.regen,
                dc_link: self.dc_link,
                error_estimate_j: (self.bus_trapezoid - energy.net_j).abs(),
                tcp_speed_max_mps: self.tcp_max,
                tcp_speed_mean_mps: self.tcp_integral / self.duration,
                violations: &violations,
                driven: &self.drives.driven[..n],
                u_max: self.u_max,
                evaluations: 4 * self.steps + 1,
            },
        );
        let mut result = SimResult {
            duration_s: self.duration,
            step_s: self.h,
            steps: self.steps,
            energy,
            drives,
            max_tracking_error,
            tcp_speed_max_mps: self.tcp_max,
            tcp_speed_mean_mps: self.tcp_integral / self.duration,
            feasible,
            violations,
            report,
            gains: self.gains,
            trace: self.trace,
            paper: None,
            comparison: None,
        };
        if let Command::Track(reference) = &self.command {
            result.comparison = compare::against_evaluator(
                self.model,
                *reference,
                self.regen,
                &self.payload,
                &result,
            );
        }
        Ok(result)
    }

    /// The limits the simulated motion hit (see [`SimResult::violations`]).
    fn violations(&self, drives: &[DriveSummary]) -> Vec<Violation> {
        build_violations(drives, &self.limits[..self.n])
    }
}

/// What [`sim_report`] needs besides the energies.
pub(crate) struct ReportContext<'a> {
    pub duration: f64,
    pub regen: Regen,
    pub dc_link: DcLink,
    pub error_estimate_j: f64,
    pub tcp_speed_max_mps: f64,
    pub tcp_speed_mean_mps: f64,
    pub violations: &'a [Violation],
    pub driven: &'a [bool],
    /// Largest phase voltage the inverter gives, V (the reported peak voltage is capped by it).
    pub u_max: f64,
    pub evaluations: usize,
}

/// The evaluator-shaped report of a simulation (both structures), from its energies and
/// per-drive summaries.
pub(crate) fn sim_report(
    e: &SimEnergy,
    drives: &[DriveSummary],
    c: ReportContext<'_>,
) -> EnergyReport {
    EnergyReport {
        duration_s: c.duration,
        regen: c.regen,
        dc_link: c.dc_link,
        energy_j: e.energy_j,
        copper_j: e.copper_j,
        friction_j: e.friction_j,
        gear_j: e.gear_j,
        joint_friction_j: e.joint_friction_j,
        inverter_j: e.inverter_j,
        supply_j: e.supply_j,
        chopper_j: e.chopper_j,
        mechanical_j: e.mechanical_j,
        rotor_j: e.rotor_j,
        regenerated_j: e.regenerated_j,
        recovered_j: e.recovered_j,
        auxiliary_j: e.auxiliary_j,
        total_j: e.total_j,
        error_estimate_j: c.error_estimate_j,
        tcp_speed_max_mps: c.tcp_speed_max_mps,
        tcp_speed_mean_mps: c.tcp_speed_mean_mps,
        feasible: c.violations.is_empty(),
        violations: c.violations.to_vec(),
        drives: drives
            .iter()
            .enumerate()
            .map(|(i, d)| DriveEnergy {
                joint: i,
                driven: c.driven[i],
                energy_j: d.input_j,
                copper_j: d.copper_j,
                friction_j: d.friction_j,
                gear_j: d.gear_j,
                joint_friction_j: d.joint_friction_j,
                inverter_j: d.inverter_j,
                mechanical_j: d.mechanical_j,
                peak_current_a: d.max_current,
                peak_voltage_v: d.max_voltage_demand.min(c.u_max),
                peak_torque_nm: d.max_torque,
                peak_motor_speed: d.max_speed,
                peak_joint_speed: d.max_joint_speed,
            })
            .collect(),
        evaluations: c.evaluations,
    }
}

/// The limits a simulated motion hit, from the per-drive summaries and the drives' limits.
pub(crate) fn build_violations(
    drives: &[DriveSummary],
    limits: &[crate::drive::DriveLimits],
) -> Vec<Violation> {
    let mut out = Vec::new();
    for (joint, d) in drives.iter().enumerate() {
        let l = &limits[joint];
        let mut push = |kind, needed: f64, limit: Option<f64>, hit: bool| {
            if let Some(limit) = limit
                && hit
            {
                out.push(Violation {
                    joint,
                    kind,
                    needed,
                    limit,
                });
            }
        };
        push(
            LimitKind::Voltage,
            d.max_voltage_demand,
            l.u_max,
            d.voltage_limit_hit,
        );
        push(
            LimitKind::Current,
            d.max_current_demand.max(d.max_current),
            l.i_max,
            d.current_limit_hit,
        );
        push(
            LimitKind::MotorSpeed,
            d.max_speed,
            l.speed_max,
            d.speed_limit_hit,
        );
        // Joint speed: the simulated speed, with the margin of the tracking accuracy.
        push(
            LimitKind::JointSpeed,
            d.max_joint_speed,
            l.qd_max,
            l.qd_max
                .is_some_and(|m| d.max_joint_speed > m * (1.0 + 1e-6)),
        );
        // Joint acceleration: a property of the reference, as in the algebraic evaluator.
        push(
            LimitKind::JointAccel,
            d.max_reference_accel,
            l.qdd_max,
            l.qdd_max
                .is_some_and(|m| d.max_reference_accel > m * (1.0 + 1e-9)),
        );
    }
    out
}

/// Simulates `model` under `command` with `config` from start to end.
pub fn simulate<M: RobotDynamics + ?Sized>(
    model: &M,
    command: Command<'_>,
    config: &SimConfig,
) -> Result<SimResult, SimError> {
    match (&config.structure, command) {
        (Structure::FeedForward, command) => Simulator::new(model, command, config)?.run(),
        (Structure::Paper(p), Command::Track(r)) => paper::simulate_paper(model, r, config, p),
        (Structure::Paper(_), Command::Current { .. }) => Err(SimError::BadConfig(
            "the paper structure is speed-controlled: it tracks a reference motion, not current \
             set-points"
                .into(),
        )),
    }
}
