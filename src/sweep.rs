//! The paper's study: energy against duration (MODEL.md section 5, paper Table 1 and Fig. 9),
//! and the energy-optimal duration and acceleration fraction.
//!
//! A [`Motion`] is a path (waypoints, a profile, and how the duration is shared between the
//! segments) without a duration; a sweep builds its trajectory for each duration and
//! evaluates it with one [`EnergyEvaluator`]. A point is infeasible when the drives cannot do
//! it (voltage, current or speed limits) or when the acceleration limits cannot be met in
//! that duration; the reason is kept.

use crate::energy::{EnergyError, EnergyEvaluator, EnergyOptions, EnergyReport};
use crate::optimize::{bisect_threshold, brent_minimize};
use crate::trajectory::{AccelTime, Profile, Trajectory, TrajectoryError};
use robot_core::{JointLimits, RobotDynamics};

/// The paper's durations, s (Table 1).
pub const PAPER_DURATIONS: [f64; 6] = [1.3, 1.4, 1.5, 1.6, 1.7, 2.0];

/// A path to be timed: waypoints (at least two), the profile, and the share of the total
/// duration each segment gets.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Joint values of the waypoints, rad.
    pub waypoints: Vec<Vec<f64>>,
    /// Fraction of the total duration per segment (positive, summing to 1).
    pub shares: Vec<f64>,
    /// The profile of every segment.
    pub profile: Profile,
}

impl Motion {
    /// A point-to-point motion.
    pub fn ptp(from: &[f64], to: &[f64], profile: Profile) -> Motion {
        Motion {
            waypoints: vec![from.to_vec(), to.to_vec()],
            shares: vec![1.0],
            profile,
        }
    }

    /// A motion through `waypoints`, with the duration shared in proportion to each segment's
    /// largest joint displacement (a segment that does not move gets an equal share of the
    /// rest when all are still).
    pub fn through(waypoints: Vec<Vec<f64>>, profile: Profile) -> Motion {
        let spans: Vec<f64> = waypoints
            .windows(2)
            .map(|w| {
                w[0].iter()
                    .zip(&w[1])
                    .map(|(a, b)| (b - a).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let total: f64 = spans.iter().sum();
        let shares = if total > 0.0 && total.is_finite() {
            spans.iter().map(|s| s / total).collect()
        } else {
            vec![1.0 / spans.len().max(1) as f64; spans.len()]
        };
        Motion {
            waypoints,
            shares,
            profile,
        }
    }

    /// The same path with another profile.
    pub fn with_profile(&self, profile: Profile) -> Motion {
        Motion {
            profile,
            ..self.clone()
        }
    }

    /// The trajectory of total duration `duration`.
    pub fn trajectory(
        &self,
        duration: f64,
        limits: &[JointLimits],
    ) -> Result<Trajectory, TrajectoryError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(TrajectoryError::BadDuration(duration));
        }
        let d: Vec<f64> = self.shares.iter().map(|s| s * duration).collect();
        Trajectory::through(&self.waypoints, &d, self.profile, limits)
    }
}

/// The joint limits of a model, joint by joint.
pub fn joint_limits<M: RobotDynamics + ?Sized>(model: &M) -> Vec<JointLimits> {
    (0..model.dof())
        .map(|i| model.joint_limits(i).unwrap_or_default())
        .collect()
}

/// One duration of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Duration, s.
    pub duration_s: f64,
    /// The energy, when a trajectory exists for this duration (it may still be infeasible).
    pub report: Option<EnergyReport>,
    /// True when the motion is possible at this duration.
    pub feasible: bool,
    /// `"feasible"` or why not.
    pub reason: String,
}

/// What the optimum minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// `total_j`: the drives' energy plus the cabinet's auxiliary energy.
    Total,
    /// `energy_j`: the drives' energy alone (the paper's Eq. 18).
    Drives,
}

impl Objective {
    fn of(&self, r: &EnergyReport) -> f64 {
        match self {
            Objective::Total => r.total_j,
            Objective::Drives => r.energy_j,
        }
    }

    /// Field name of the minimised quantity (`total_j` or `energy_j`).
    pub fn field(&self) -> &'static str {
        match self {
            Objective::Total => "total_j",
            Objective::Drives => "energy_j",
        }
    }
}

/// The energy-optimal timing found by [`Sweeper::optimal_duration`] or
/// [`Sweeper::optimal_accel_fraction`].
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The optimal duration, s.
    pub duration_s: f64,
    /// The acceleration fraction at the optimum (`None` for quintic or limit-derived timing).
    pub accel_fraction: Option<f64>,
    /// The energy there.
    pub report: EnergyReport,
    /// What was minimised.
    pub objective: Objective,
    /// Shortest feasible duration in the searched interval, s (duration search only).
    pub min_feasible_duration_s: Option<f64>,
    /// The interval searched (duration or fraction).
    pub interval: [f64; 2],
    /// Energy evaluations spent.
    pub evaluations: usize,
}

/// Why an optimum could not be found.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimizeError {
    /// No feasible point in the interval.
    Infeasible(String),
    /// An interval that is empty, not finite, or outside the allowed range.
    BadInterval(String),
    /// An error that is not a matter of feasibility.
    Energy(EnergyError),
}

impl core::fmt::Display for OptimizeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            OptimizeError::Infeasible(m) | OptimizeError::BadInterval(m) => f.write_str(m),
            OptimizeError::Energy(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for OptimizeError {}

impl From<EnergyError> for OptimizeError {
    fn from(e: EnergyError) -> Self {
        OptimizeError::Energy(e)
    }
}

/// Evaluates one motion at many durations with one evaluator.
pub struct Sweeper<'m, M: RobotDynamics + ?Sized> {
    eval: EnergyEvaluator<'m, M>,
    limits: Vec<JointLimits>,
    motion: Motion,
}

impl<'m, M: RobotDynamics + ?Sized> Sweeper<'m, M> {
    /// A sweeper of `motion` on `model`. The waypoints are checked here (count, length,
    /// finite values, position limits).
    pub fn new(model: &'m M, motion: Motion, opts: EnergyOptions) -> Result<Self, EnergyError> {
        let limits = joint_limits(model);
        let eval = EnergyEvaluator::new(model, opts)?;
        let last = motion.waypoints.len().saturating_sub(1);
        for (k, w) in motion.waypoints.iter().enumerate() {
            if w.len() != model.dof() {
                return Err(TrajectoryError::WrongLength {
                    which: match k {
                        0 => "start".into(),
                        k if k == last => "goal".into(),
                        k => format!("via {k}"),
                    },
                    expected: model.dof(),
                    got: w.len(),
                }
                .into());
            }
        }
        if motion.shares.len() + 1 != motion.waypoints.len()
            || motion.shares.iter().any(|s| !(s.is_finite() && *s > 0.0))
        {
            return Err(TrajectoryError::BadWaypoints(
                "each segment needs a positive share of the duration".into(),
            )
            .into());
        }
        // Check the path once with a timing that cannot fail for feasibility reasons.
        // Acceleration limits depend on the duration; a given fraction does not, so it is
        // checked here.
        let probe = motion.with_profile(match motion.profile {
            Profile::Trapezoid(AccelTime::FromLimits) => Profile::trapezoid(0.25),
            Profile::SCurve {
                accel: AccelTime::FromLimits,
                jerk_fraction,
            } => Profile::SCurve {
                accel: AccelTime::Fraction(0.25),
                jerk_fraction,
            },
            p => p,
        });
        let tr = probe.trajectory(1.0, &limits)?;
        if tr.dof() != model.dof() {
            return Err(EnergyError::Dimension(robot_core::DimensionError {
                argument: "pose",
                expected: model.dof(),
                got: tr.dof(),
            }));
        }
        if let Profile::Trapezoid(AccelTime::FromLimits)
        | Profile::SCurve {
            accel: AccelTime::FromLimits,
            ..
        } = motion.profile
        {
            // A FromLimits profile without any limit is an argument error, not infeasibility.
            if let Err(e @ TrajectoryError::NoAccelLimits) = motion.trajectory(1e6, &limits) {
                return Err(e.into());
            }
        }
        Ok(Sweeper {
            eval,
            limits,
            motion,
        })
    }

    /// The motion.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// The trajectory at `duration`.
    pub fn trajectory(&self, duration: f64) -> Result<Trajectory, TrajectoryError> {
        self.motion.trajectory(duration, &self.limits)
    }

    /// The energy at `duration` (an infeasible point is a point, not an error; a bad duration
    /// is an error).
    pub fn point(&mut self, duration: f64) -> Result<SweepPoint, EnergyError> {
        point_of(&mut self.eval, &self.limits, &self.motion, duration)
    }

    fn point_with(&mut self, motion: &Motion, duration: f64) -> Result<SweepPoint, EnergyError> {
        point_of(&mut self.eval, &self.limits, motion, duration)
    }

    /// The energy at each of `durations`.
    pub fn sweep(&mut self, durations: &[f64]) -> Result<Vec<SweepPoint>, EnergyError> {
        durations.iter().map(|&d| self.point(d)).collect()
    }

    /// The duration in `[lo, hi]` that minimises `objective`, restricted to the feasible
    /// part: the shortest feasible duration is found by bisection (to `tol`; feasibility is
    /// taken to be monotone, as holds when longer durations only lower speeds, accelerations
    /// and torques), then Brent's method searches `[T_min, hi]` to `tol`.
    pub fn optimal_duration(
        &mut self,
        lo: f64,
        hi: f64,
        objective: Objective,
        tol: f64,
    ) -> Result<Optimum, OptimizeError> {
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(OptimizeError::BadInterval(format!(
                "the duration interval must satisfy 0 < LO < HI, got {lo}..{hi}"
            )));
        }
        let tol = if tol.is_finite() && tol > 0.0 {
            tol
        } else {
            1e-4
        };
        let mut evals = 0;
        let mut err: Option<EnergyError> = None;
        let (tmin, calls) = bisect_threshold(
            |t| match self.point(t) {
                Ok(p) => p.feasible,
                Err(e) => {
                    err.get_or_insert(e);
                    false
                }
            },
            lo,
            hi,
            tol,
        );
        evals += calls;
        if let Some(e) = err {
            return Err(e.into());
        }
        let Some(tmin) = tmin else {
            let why = self.point(hi).map(|p| p.reason).unwrap_or_default();
            return Err(OptimizeError::Infeasible(format!(
                "no feasible duration in {lo}..{hi} s (at {hi} s: {why})"
            )));
        };
        let mut err: Option<EnergyError> = None;
        let m = brent_minimize(
            |t| match self.point(t) {
                Ok(p) if p.feasible => objective.of(p.report.as_ref().expect("feasible")),
                Ok(_) => f64::INFINITY,
                Err(e) => {
                    err.get_or_insert(e);
                    f64::INFINITY
                }
            },
            tmin,
            hi,
            tol,
        );
        evals += m.evaluations;
        if let Some(e) = err {
            return Err(e.into());
        }
        // Brent never evaluates the ends; the optimum may sit at T_min (energy still falling).
        let mut best_t = m.x;
        let mut best = self.point(m.x)?;
        for t in [tmin, hi] {
            let p = self.point(t)?;
            evals += 1;
            if p.feasible
                && (!best.feasible
                    || objective.of(p.report.as_ref().expect("feasible"))
                        < objective.of(best.report.as_ref().expect("feasible")))
            {
                best = p;
                best_t = t;
            }
        }
        let report = best.report.filter(|_| best.feasible).ok_or_else(|| {
            OptimizeError::Infeasible(format!("no feasible duration in {lo}..{hi} s"))
        })?;
        Ok(Optimum {
            duration_s: best_t,
            accel_fraction: match self.motion.profile {
                Profile::Trapezoid(AccelTime::Fraction(f))
                | Profile::SCurve {
                    accel: AccelTime::Fraction(f),
                    ..
                } => Some(f),
                _ => None,
            },
            report,
            objective,
            min_feasible_duration_s: Some(tmin),
            interval: [lo, hi],
            evaluations: evals,
        })
    }

    /// The acceleration fraction in `[lo, hi]` (within `(0, 0.5]`) that minimises `objective`
    /// at `duration`, for a trapezoidal or S-curve motion: a grid of 11 fractions picks the
    /// best feasible one, then Brent's method refines it between its grid neighbours
    /// (infeasible fractions count as infinitely expensive).
    pub fn optimal_accel_fraction(
        &mut self,
        duration: f64,
        lo: f64,
        hi: f64,
        objective: Objective,
        tol: f64,
    ) -> Result<Optimum, OptimizeError> {
        let profile0 = self.motion.profile;
        let make = move |f: f64| -> Result<Profile, OptimizeError> {
            match profile0 {
                Profile::Trapezoid(_) => Ok(Profile::trapezoid(f)),
                Profile::SCurve { jerk_fraction, .. } => Ok(Profile::SCurve {
                    accel: AccelTime::Fraction(f),
                    jerk_fraction,
                }),
                Profile::Quintic => Err(OptimizeError::BadInterval(
                    "a quintic profile has no acceleration fraction to optimise".into(),
                )),
            }
        };
        make(0.25)?;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi <= 0.5 && hi > lo) {
            return Err(OptimizeError::BadInterval(format!(
                "the acceleration-fraction interval must satisfy 0 < LO < HI <= 0.5, got \
                 {lo}..{hi}"
            )));
        }
        let tol = if tol.is_finite() && tol > 0.0 {
            tol
        } else {
            1e-5
        };
        let base = self.motion.clone();
        let mut evals = 0;
        let eval_f = |s: &mut Self, f: f64| -> Result<(f64, SweepPoint), OptimizeError> {
            let p = s.point_with(&base.with_profile(make(f)?), duration)?;
            let v = match (&p.report, p.feasible) {
                (Some(r), true) => objective.of(r),
                _ => f64::INFINITY,
            };
            Ok((v, p))
        };
        let grid: Vec<f64> = (0..11).map(|k| lo + (hi - lo) * k as f64 / 10.0).collect();
        let mut vals = Vec::with_capacity(grid.len());
        for &f in &grid {
            vals.push(eval_f(self, f)?.0);
            evals += 1;
        }
        let (kbest, &vbest) = vals
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("grid");
        if !vbest.is_finite() {
            let why = eval_f(self, grid[kbest])?.1.reason;
            return Err(OptimizeError::Infeasible(format!(
                "no feasible acceleration fraction in {lo}..{hi} at {duration} s ({why})"
            )));
        }
        let a = grid[kbest.saturating_sub(1)];
        let b = grid[(kbest + 1).min(grid.len() - 1)];
        let mut err: Option<OptimizeError> = None;
        let m = brent_minimize(
            |f| match eval_f(self, f) {
                Ok((v, _)) => v,
                Err(e) => {
                    err.get_or_insert(e);
                    f64::INFINITY
                }
            },
            a,
            b,
            tol,
        );
        evals += m.evaluations;
        if let Some(e) = err {
            return Err(e);
        }
        let (f_opt, v_opt) = if m.f <= vbest {
            (m.x, m.f)
        } else {
            (grid[kbest], vbest)
        };
        let _ = v_opt;
        let (_, p) = eval_f(self, f_opt)?;
        evals += 1;
        Ok(Optimum {
            duration_s: duration,
            accel_fraction: Some(f_opt),
            report: p.report.expect("feasible at the optimum"),
            objective,
            min_feasible_duration_s: None,
            interval: [lo, hi],
            evaluations: evals,
        })
    }
}

impl<'m, M: RobotDynamics + Sync + ?Sized> Sweeper<'m, M> {
    /// [`Self::sweep`] spread over `threads` threads (the calling one included), each with its
    /// own evaluator of the same model and options: the same points, bit for bit, in the
    /// same order, and on a failure the error of the first failing duration, as the
    /// sequential sweep gives. The threads take the next duration as they finish one, so
    /// slow and fast points balance. `progress` is called on the calling thread with the
    /// number of points done so far.
    pub fn sweep_parallel(
        &mut self,
        durations: &[f64],
        threads: usize,
        mut progress: impl FnMut(usize),
    ) -> Result<Vec<SweepPoint>, EnergyError> {
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        let threads = threads.clamp(1, durations.len().max(1));
        if threads == 1 {
            let mut out = Vec::with_capacity(durations.len());
            for (k, &d) in durations.iter().enumerate() {
                out.push(self.point(d)?);
                progress(k + 1);
            }
            return Ok(out);
        }
        let next = AtomicUsize::new(0);
        let done = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        let (model, opts) = (self.eval.model(), *self.eval.options());
        let (limits, motion) = (&self.limits, &self.motion);
        // Each worker's points with their indices; merged in order below.
        let work = |eval: &mut EnergyEvaluator<'_, M>, tick: &mut dyn FnMut(usize)| {
            let mut got = Vec::new();
            while !failed.load(Ordering::Relaxed) {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&d) = durations.get(k) else { break };
                let r = point_of(eval, limits, motion, d);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                got.push((k, r));
                tick(done.fetch_add(1, Ordering::Relaxed) + 1);
            }
            got
        };
        let mut all = std::thread::scope(|scope| {
            let workers: Vec<_> = (1..threads)
                .map(|_| {
                    scope.spawn(|| match EnergyEvaluator::new(model, opts) {
                        Ok(mut eval) => Ok(work(&mut eval, &mut |_| {})),
                        Err(e) => Err(e),
                    })
                })
                .collect();
            let mut mine = work(&mut self.eval, &mut progress);
            for w in workers {
                // A worker's panic is the evaluator's bug: pass it on as it is.
                match w.join() {
                    Ok(Ok(got)) => mine.extend(got),
                    Ok(Err(e)) => return Err(e),
                    Err(panic) => std::panic::resume_unwind(panic),
                }
                progress(done.load(Ordering::Relaxed));
            }
            Ok(mine)
        })?;
        all.sort_unstable_by_key(|(k, _)| *k);
        // The points before the first failure are all there (every index below a taken one
        // was taken and finished); return that failure, as the sequential sweep would.
        let mut out = Vec::with_capacity(durations.len());
        for (_, r) in all {
            out.push(r?);
        }
        Ok(out)
    }
}

fn point_of<M: RobotDynamics + ?Sized>(
    eval: &mut EnergyEvaluator<'_, M>,
    limits: &[JointLimits],
    motion: &Motion,
    duration: f64,
) -> Result<SweepPoint, EnergyError> {
    match motion.trajectory(duration, limits) {
        Ok(tr) => {
            let r = eval.evaluate(&tr)?;
            Ok(SweepPoint {
                duration_s: duration,
                feasible: r.feasible,
                reason: r.reason(),
                report: Some(r),
            })
        }
        Err(e @ TrajectoryError::AccelLimitsTooLow { .. }) => Ok(SweepPoint {
            duration_s: duration,
            report: None,
            feasible: false,
            reason: e.to_string(),
        }),
        Err(e) => Err(e.into()),
    }
}
