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

use robot_spec::Robot;
use robot_spec::numeric::NumericModel;
use robot_spec::numeric::regressor::{IA, PER_JOINT, base_parameters};

use super::lsq;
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

fn limits(robot: &Robot) -> Limits {
    let mut l = Limits {
        lo: Vec::new(),
        hi: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
    };
    for j in &robot.joints {
        let [a, b] = j
            .limits
            .q
            .unwrap_or([-core::f64::consts::PI, core::f64::consts::PI]);
        let m = 0.05 * (b - a);
        l.lo.push(a + m);
        l.hi.push(b - m);
        let v = j.limits.qd_max.unwrap_or(if is_prismatic(j) {
            DEFAULT_PRISMATIC_QD_MAX
        } else {
            DEFAULT_QD_MAX
        });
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
    let mut best = build(&x, n, kk, opts.period, &lim, grid);
    let mut fbest = objective(&best);
    let initial = fbest;
    let mut step = 0.3;
    let mut evaluations = 1;
    for _ in 0..opts.iterations {
        let cand: Vec<f64> = x.iter().map(|v| v + step * rng.sample()).collect();
        let e = build(&cand, n, kk, opts.period, &lim, grid);
        let f = objective(&e);
        evaluations += 1;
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
    best.initial_condition = initial;
    best.condition = fbest;
    best.base_parameters = base.len();
    best.evaluations = evaluations;
    Ok(best)
}
