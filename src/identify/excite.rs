//! Excitation trajectories for identification (Swevers, Ganseman, Tukel, De Schutter, Van
//! Brussel, IEEE Trans. Robotics and Automation 13(5), 1997): per joint a finite Fourier
//! series of period `T = 2 pi / w_f`,
//!
//! ```text
//! qd_j(t)  = sum_k a_jk cos(k w_f t) + b_jk sin(k w_f t),       k = 1 .. K
//! q_j(t)   = q0_j + sum_k (a_jk sin(k w_f t) - b_jk cos(k w_f t)) / (k w_f)
//! ```
//!
//! periodic, so a log of several periods can be averaged, and band-limited to `K w_f`. The
//! first harmonic's coefficients are set so that speed and acceleration are zero at `t = 0`
//! (`sum_k a_jk = 0`, `sum_k k b_jk = 0`): the arm starts the motion from rest at `q(0)`.
//!
//! The coefficients are chosen to minimise the condition number of the column-normalised
//! base regressor of the torque model (base inertial parameters and joint friction) stacked
//! over the period, by a (1+1) evolution strategy with the one-fifth success rule (a simple,
//! seeded, derivative-free optimiser). The limits are enforced by scaling, not by penalties:
//! for every candidate each joint's series is scaled and offset so that its tightest limit
//! (the position range less 5 % at each end, 95 % of the speed and of the acceleration
//! limit, checked on a grid of the period) is exactly reached, so every candidate is
//! feasible on the grid and as large as the limits allow.
//!
//! The drive limits count too: a motor's `speed_max` is a joint speed limit of
//! `speed_max / |N|` (the tighter of it and `qd_max`), and a candidate whose peak q-axis
//! current or phase voltage on the grid, from the energy evaluator's drive model
//! ([`crate::drive`], the file's payload), exceeds [`DRIVE_MARGIN`] of `i_max` or of
//! `U_dc / sqrt(3)` is scaled down as a whole (bisection on one factor on every joint's series,
//! about the centres of the position ranges) until it does not. [`Excitation::peaks`] reports
//! per joint the peak joint and motor speed, motor torque, current and voltage with the
//! limits.

use robot_spec::Robot;
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::{IA, PER_JOINT, base_parameters};

use robot_core::RobotDynamics;

use super::lsq;
use crate::drive::{DriveConsts, DriveLimits};
use crate::recorded::synthetic::Normal;

/// Speed limit assumed for a revolute joint whose file gives none, rad/s.
pub const DEFAULT_QD_MAX: f64 = 2.0;

/// Speed limit assumed for a prismatic joint whose file gives none, m/s.
pub const DEFAULT_PRISMATIC_QD_MAX: f64 = 0.5;

fn is_prismatic(j: &robot_spec::Joint) -> bool {
    j.frame
        .is_some_and(|f| f.kind == robot_spec::JointKind::Prismatic)
}

/// Without an acceleration limit in the file: the acceleration that reaches `qd_max` in this
/// time, s (the KR 5 arc file sizes its gears on the same 0.3 s).
pub const DEFAULT_RAMP_S: f64 = 0.3;

/// What to make.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExciteOptions {
    /// Period `T`, s.
    pub period: f64,
    /// Harmonics `K` (at least 2).
    pub harmonics: usize,
    /// Seed of the start point and the optimiser.
    pub seed: u64,
    /// Candidates tried by the optimiser.
    pub iterations: usize,
    /// Samples of the period on which limits and the condition number are evaluated.
    pub grid: usize,
}

impl Default for ExciteOptions {
    fn default() -> Self {
        ExciteOptions {
            period: 10.0,
            harmonics: 5,
            seed: 1,
            iterations: 300,
            grid: 200,
        }
    }
}

/// A periodic excitation (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// Period, s.
    pub period: f64,
    /// Offsets `q0_j`, rad.
    pub q0: Vec<f64>,
    /// `a_jk`, rad/s, per joint and harmonic.
    pub a: Vec<Vec<f64>>,
    /// `b_jk`, rad/s.
    pub b: Vec<Vec<f64>>,
    /// Condition number of the first candidate (after scaling).
    pub initial_condition: f64,
    /// Condition number reached.
    pub condition: f64,
    /// Base parameters of the torque model.
    pub base_parameters: usize,
    /// Candidates evaluated.
    pub evaluations: usize,
    /// Per joint, the peaks of the drive along the motion (on the grid), with the limits.
    pub peaks: Vec<DrivePeaks>,
}

/// The peaks of one joint's drive along an excitation, from the drive model of the energy
/// evaluator (`crate::drive`) with the robot file's payload, on the limits' grid; the limits
/// the excitation was scaled into, `None` where the file gives none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivePeaks {
    /// Largest `|qd|`, rad/s (m/s for a prismatic joint).
    pub joint_speed: f64,
    /// The joint speed limit: the file's `qd_max`, or the motor's `speed_max / |N|` when lower
    /// or alone, or the default; the motion keeps to 95 % of it.
    pub joint_speed_max: f64,
    /// Largest rotor speed `|N qd|`, rad/s (the joint speed for an ideal torque source).
    pub motor_speed: f64,
    /// The motor's `speed_max`, rad/s.
    pub motor_speed_max: Option<f64>,
    /// Largest electromagnetic torque `|tau_e|`, N m (the joint torque for an ideal torque
    /// source).
    pub motor_torque: f64,
    /// Largest q-axis current `|i_q|`, A (0 without a drive).
    pub current: f64,
    /// The motor's `i_max`, A.
    pub current_max: Option<f64>,
    /// Largest phase voltage, V.
    pub voltage: f64,
    /// `U_dc / sqrt(3)` of the cabinet's DC bus, V.
    pub voltage_max: Option<f64>,
}

impl Excitation {
    /// Position, speed and acceleration at time `t`.
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let wf = 2.0 * core::f64::consts::PI / self.period;
        for j in 0..self.q0.len() {
            let (mut p, mut v, mut a) = (self.q0[j], 0.0, 0.0);
            for k in 0..self.a[j].len() {
                let kw = (k + 1) as f64 * wf;
                let (s, c) = (kw * t).sin_cos();
                let (ak, bk) = (self.a[j][k], self.b[j][k]);
                p += (ak * s - bk * c) / kw;
                v += ak * c + bk * s;
                a += kw * (bk * c - ak * s);
            }
            q[j] = p;
            qd[j] = v;
            qdd[j] = a;
        }
    }

    /// The motion as a log (docs/recorded-format.md): `t`, `q_`, `qd_`, `qdd_` per joint,
    /// `periods` periods at `rate_hz`.
    pub fn csv(&self, names: &[String], rate_hz: f64, periods: usize) -> String {
        let n = self.q0.len();
        let mut out = String::from("t");
        for nm in names {
            out.push_str(&format!(",q_{nm},qd_{nm},qdd_{nm}"));
        }
        out.push('\n');
        let count = (self.period * periods as f64 * rate_hz).round() as usize + 1;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..count {
            let t = i as f64 / rate_hz;
            self.eval(t, &mut q, &mut qd, &mut qdd);
            out.push_str(&format!("{t}"));
            for j in 0..n {
                out.push_str(&format!(",{},{},{}", q[j], qd[j], qdd[j]));
            }
            out.push('\n');
        }
        out
    }
}

struct Limits {
    lo: Vec<f64>,
    hi: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

/// The fraction of a drive limit (current, voltage, motor speed) the excitation may use.
pub const DRIVE_MARGIN: f64 = 0.95;

fn limits(robot: &Robot) -> Limits {
    let mut l = Limits {
        lo: Vec::new(),
        hi: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
    };
    for j in &robot.joints {
        // The motor's speed limit, referred to the joint.
        let motor = j.drive.as_ref().and_then(|d| {
            d.motor
                .speed_max
                .filter(|_| d.gear_ratio != 0.0)
                .map(|w| w / d.gear_ratio.abs())
        });
        let [a, b] = j
            .limits
            .q
            .unwrap_or([-core::f64::consts::PI, core::f64::consts::PI]);
        let m = 0.05 * (b - a);
        l.lo.push(a + m);
        l.hi.push(b - m);
        let v = j.limits.qd_max.or(motor).unwrap_or(if is_prismatic(j) {
            DEFAULT_PRISMATIC_QD_MAX
        } else {
            DEFAULT_QD_MAX
        });
        let v = motor.map_or(v, |m| v.min(m));
        l.qd.push(0.95 * v);
        l.qdd
            .push(0.95 * j.limits.qdd_max.unwrap_or(v / DEFAULT_RAMP_S));
    }
    l
}

/// Free coefficients (harmonics 2..K of a and b, per joint) to the full series, scaled into
/// the limits on the grid.
fn build(x: &[f64], n: usize, kk: usize, period: f64, lim: &Limits, grid: usize) -> Excitation {
    let free = kk - 1;
    let mut a = vec![vec![0.0; kk]; n];
    let mut b = vec![vec![0.0; kk]; n];
    for j in 0..n {
        for k in 1..kk {
            a[j][k] = x[j * 2 * free + (k - 1)];
            b[j][k] = x[j * 2 * free + free + (k - 1)];
        }
        a[j][0] = -a[j][1..].iter().sum::<f64>();
        b[j][0] = -(1..kk).map(|k| (k + 1) as f64 * b[j][k]).sum::<f64>();
    }
    let mut e = Excitation {
        period,
        q0: vec![0.0; n],
        a,
        b,
        initial_condition: 0.0,
        condition: 0.0,
        base_parameters: 0,
        evaluations: 0,
        peaks: Vec::new(),
    };
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut qmin = vec![f64::INFINITY; n];
    let mut qmax = vec![f64::NEG_INFINITY; n];
    let mut vmax = vec![0.0f64; n];
    let mut amax = vec![0.0f64; n];
    for i in 0..grid {
        e.eval(period * i as f64 / grid as f64, &mut q, &mut qd, &mut qdd);
        for j in 0..n {
            qmin[j] = qmin[j].min(q[j]);
            qmax[j] = qmax[j].max(q[j]);
            vmax[j] = vmax[j].max(qd[j].abs());
            amax[j] = amax[j].max(qdd[j].abs());
        }
    }
    for j in 0..n {
        let range = qmax[j] - qmin[j];
        let mut s = f64::INFINITY;
        if range > 0.0 {
            s = s.min((lim.hi[j] - lim.lo[j]) / range);
        }
        if vmax[j] > 0.0 {
            s = s.min(lim.qd[j] / vmax[j]);
        }
        if amax[j] > 0.0 {
            s = s.min(lim.qdd[j] / amax[j]);
        }
        if !s.is_finite() {
            s = 0.0;
        }
        for k in 0..kk {
            e.a[j][k] *= s;
            e.b[j][k] *= s;
        }
        e.q0[j] = 0.5 * (lim.lo[j] + lim.hi[j]) - s * 0.5 * (qmax[j] + qmin[j]);
    }
    e
}

/// The drive model's view of a robot for the excitation's drive limits.
struct DriveCheck {
    model: NumericModel,
    consts: Vec<DriveConsts>,
    limits: Vec<DriveLimits>,
    payload: robot_core::Payload,
    qd_max: Vec<f64>,
}

impl DriveCheck {
    fn new(robot: &Robot, lim: &Limits) -> DriveCheck {
        let model = NumericModel::new(robot.clone());
        let n = robot.dof();
        DriveCheck {
            consts: (0..n).map(|j| DriveConsts::of(&model, j)).collect(),
            limits: (0..n).map(|j| DriveLimits::of(&model, j)).collect(),
            payload: robot.payload,
            qd_max: lim.qd.clone(),
            model,
        }
    }

    /// Whether any drive limit (current, voltage) is given: otherwise nothing to check.
    fn any(&self) -> bool {
        self.limits
            .iter()
            .any(|l| l.i_max.is_some() || l.u_max.is_some())
    }

    /// The peaks of `e` on `grid` points of its period.
    fn peaks(&self, e: &Excitation, grid: usize) -> Vec<DrivePeaks> {
        let n = self.consts.len();
        let mut peaks: Vec<DrivePeaks> = (0..n)
            .map(|j| DrivePeaks {
                joint_speed: 0.0,
                joint_speed_max: self.qd_max[j] / 0.95,
                motor_speed: 0.0,
                motor_speed_max: self.limits[j].speed_max,
                motor_torque: 0.0,
                current: 0.0,
                current_max: self.limits[j].i_max,
                voltage: 0.0,
                voltage_max: self.limits[j].u_max,
            })
            .collect();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut tau = vec![0.0; n];
        for i in 0..grid {
            e.eval(e.period * i as f64 / grid as f64, &mut q, &mut qd, &mut qdd);
            // Lengths are the model's own.
            let _ = self
                .model
                .inverse_dynamics(&q, &qd, &qdd, &self.payload, &mut tau);
            for j in 0..n {
                let d = self.consts[j].point(tau[j], qd[j], qdd[j]);
                let p = &mut peaks[j];
                p.joint_speed = p.joint_speed.max(qd[j].abs());
                p.motor_speed = p.motor_speed.max(d.w_m.abs());
                p.motor_torque = p.motor_torque.max(d.tau_e.abs());
                p.current = p.current.max(d.i_q.abs());
                p.voltage = p.voltage.max(d.voltage());
            }
        }
        peaks
    }

    /// The largest share of a current or voltage limit `e` uses (1 = at [`DRIVE_MARGIN`] of
    /// it), and the peaks.
    fn ratio(&self, e: &Excitation, grid: usize) -> (f64, Vec<DrivePeaks>) {
        let peaks = self.peaks(e, grid);
        let mut r = 0.0f64;
        for p in &peaks {
            if let Some(m) = p.current_max {
                r = r.max(p.current / (DRIVE_MARGIN * m));
            }
            if let Some(m) = p.voltage_max {
                r = r.max(p.voltage / (DRIVE_MARGIN * m));
            }
        }
        (r, peaks)
    }
}

/// `e` with every joint's series scaled by `s` about the centre of its position range (on
/// `grid`), so positions, speeds and accelerations stay inside the limits they were scaled to.
fn shrink(e: &Excitation, s: f64, grid: usize) -> Excitation {
    let n = e.q0.len();
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 0..grid {
        e.eval(e.period * i as f64 / grid as f64, &mut q, &mut qd, &mut qdd);
        for j in 0..n {
            lo[j] = lo[j].min(q[j] - e.q0[j]);
            hi[j] = hi[j].max(q[j] - e.q0[j]);
        }
    }
    let mut out = e.clone();
    for j in 0..n {
        for k in 0..e.a[j].len() {
            out.a[j][k] *= s;
            out.b[j][k] *= s;
        }
        out.q0[j] += (1.0 - s) * 0.5 * (lo[j] + hi[j]);
    }
    out
}

/// `e` within the drive limits: as is when it is, else scaled down (bisection on the common
/// factor of every joint's series; torques are not proportional to it, gravity is not
/// scaled) until the peak current and voltage are at most [`DRIVE_MARGIN`] of their limits.
/// `None` when even the arm nearly at rest in the centre of the ranges exceeds them.
fn within_drive_limits(e: Excitation, check: &DriveCheck, grid: usize) -> Option<Excitation> {
    let (r, peaks) = check.ratio(&e, grid);
    if r <= 1.0 {
        return Some(Excitation { peaks, ..e });
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut best: Option<(Excitation, Vec<DrivePeaks>)> = None;
    for _ in 0..14 {
        let s = 0.5 * (lo + hi);
        let cand = shrink(&e, s, grid);
        let (r, peaks) = check.ratio(&cand, grid);
        if r <= 1.0 {
            lo = s;
            best = Some((cand, peaks));
        } else {
            hi = s;
        }
    }
    best.map(|(e, peaks)| Excitation { peaks, ..e })
}

/// Makes the excitation of `robot` (module docs). `Err` for options out of range.
pub fn excite(robot: &Robot, opts: &ExciteOptions) -> Result<Excitation, String> {
    if !(opts.period.is_finite() && opts.period > 0.0 && opts.period <= 3600.0) {
        return Err(format!(
            "--duration: the period must be in (0, 3600] s, got {}",
            opts.period
        ));
    }
    if !(2..=50).contains(&opts.harmonics) {
        return Err(format!(
            "--harmonics: between 2 and 50 harmonics, got {} (two are the fewest with which \
             the motion starts at rest)",
            opts.harmonics
        ));
    }
    if let Some(j) = robot
        .joints
        .iter()
        .find(|j| is_prismatic(j) && j.limits.q.is_none())
    {
        return Err(format!(
            "prismatic joint {} of robot {} has no position limits: the excitation needs its \
             travel (give the joint's `lower` and `upper` limits in the URDF)",
            j.name, robot.name
        ));
    }
    let n = robot.dof();
    let kk = opts.harmonics;
    let lim = limits(robot);
    let model = NumericModel::new(robot.clone());
    let considered: Vec<usize> = (0..n * PER_JOINT).filter(|c| c % PER_JOINT != IA).collect();
    let base = base_parameters(&model, &considered, 60, opts.seed);
    let grid = opts.grid.max(4 * kk).max(20);
    // The condition number is evaluated on fewer points than the limits.
    let obj_points = (grid / 2).max(2 * kk);
    let cols = PER_JOINT * n;
    let objective = |e: &Excitation| -> f64 {
        let r = base.len();
        let mut a = Vec::with_capacity(obj_points * n * r);
        let mut y = vec![0.0; n * cols];
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..obj_points {
            e.eval(
                e.period * (i as f64 + 0.5) / obj_points as f64,
                &mut q,
                &mut qd,
                &mut qdd,
            );
            let _ = model.regressor(&q, &qd, &qdd, &mut y);
            for j in 0..n {
                let row = &y[j * cols..(j + 1) * cols];
                a.extend(base.independent.iter().map(|&c| row[c]));
            }
        }
        let c = lsq::condition_number(&a, obj_points * n, r);
        if c.is_finite() { c } else { 1e300 }
    };
    let dim = 2 * (kk - 1) * n;
    let mut rng = Normal::new(opts.seed);
    let mut x: Vec<f64> = (0..dim)
        .map(|i| {
            let k = (i % (kk - 1)) + 2;
            rng.sample() / k as f64
        })
        .collect();
    let check = DriveCheck::new(robot, &lim);
    let drives = check.any();
    let make = |x: &[f64]| -> Option<Excitation> {
        let e = build(x, n, kk, opts.period, &lim, grid);
        if drives {
            within_drive_limits(e, &check, grid)
        } else {
            Some(e)
        }
    };
    let Some(mut best) = make(&x) else {
        return Err(format!(
            "robot {}: even slow, the excitation needs more current or voltage than the drives \
             allow ({} % of i_max, U_dc / sqrt(3)) in the middle of the joint ranges; check \
             the drives' i_max and the cabinet's dc_bus, or the payload",
            robot.name,
            (DRIVE_MARGIN * 100.0).round()
        ));
    };
    let mut fbest = objective(&best);
    let initial = fbest;
    let mut step = 0.3;
    let mut evaluations = 1;
    for _ in 0..opts.iterations {
        let cand: Vec<f64> = x.iter().map(|v| v + step * rng.sample()).collect();
        evaluations += 1;
        let Some(e) = make(&cand) else {
            step *= 1.5f64.powf(-0.25);
            step = step.clamp(1e-4, 2.0);
            continue;
        };
        let f = objective(&e);
        if f < fbest {
            x = cand;
            best = e;
            fbest = f;
            step *= 1.5;
        } else {
            // One success in five keeps the step: exp(1/4 ln 1.5) per failure.
            step *= 1.5f64.powf(-0.25);
        }
        step = step.clamp(1e-4, 2.0);
    }
    if !drives {
        best.peaks = check.peaks(&best, grid);
    }
    best.initial_condition = initial;
    best.condition = fbest;
    best.base_parameters = base.len();
    best.evaluations = evaluations;
    Ok(best)
}
