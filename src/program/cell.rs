//! The energy of a cell at a given timing.
//!
//! Each move of each robot gets its own [`EnergyEvaluator`] (its payload is the one the program
//! carries during that move) and its path as a [`Motion`], exactly as `robot-energy energy`
//! builds it from `--from`, `--via`, `--to`, `--profile`, `--accel-fraction` and
//! `--payload-mass`, so a move's energy at a duration is that command's `energy_j`.
//!
//! While a robot stands still (a dwell, or a wait for the cycle or for another robot) its
//! drives hold the arm against gravity: the holding power at a pose is the evaluator's power of
//! a zero-motion interval there (copper loss of the holding currents, plus whatever else the
//! drive model charges at standstill), constant in time, so a rest of `w` seconds costs
//! `P_hold w`. Every robot's cabinet draws its auxiliary power over the whole cycle.

use super::{Entry, Program, RobotProgram};
use crate::energy::{EnergyError, EnergyEvaluator, EnergyOptions};
use crate::sweep::{Motion, joint_limits};
use crate::trajectory::{AccelTime, Profile, Trajectory, TrajectoryError};
use robot_core::{JointLimits, Payload, RobotDynamics};

/// Shortest duration a move is given, s: a move that is feasible however fast (a robot without
/// speed, acceleration, current or voltage limits, or a move that does not move) gets this.
pub const MIN_MOVE_DURATION_S: f64 = 1e-3;
/// The shortest feasible duration of a move is found to this relative tolerance.
const T_MIN_RTOL: f64 = 1e-6;

/// Why a cell could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum CellError {
    /// The program cannot be run (a move no duration makes feasible, a pose the drives cannot
    /// hold, a fixed duration that is too short, a cycle time shorter than the fastest cycle).
    Infeasible(String),
    /// A timing that does not fit the program (wrong shape, broken constraints).
    BadTiming(String),
    /// The energy could not be computed.
    Energy(String),
}

impl core::fmt::Display for CellError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CellError::Infeasible(m) | CellError::BadTiming(m) | CellError::Energy(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for CellError {}

/// A timing of the program: per robot, per entry, its duration and start time within the
/// cycle; and the cycle time.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// The cycle time, s.
    pub cycle_time: f64,
    /// `durations[r][e]`: entry `e` of robot `r`, s (a dwell's is its dwell time).
    pub durations: Vec<Vec<f64>>,
    /// `starts[r][e]`: its start time within the cycle, s.
    pub starts: Vec<Vec<f64>>,
}

/// One entry at a timing.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveReport {
    /// The robot's name in the cell.
    pub robot: String,
    /// Position in that robot's `moves` list (dwells counted).
    pub index: usize,
    /// True for a dwell.
    pub dwell: bool,
    /// Start within the cycle, s.
    pub start_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Acceleration fraction (`None` for a quintic move or a dwell).
    pub accel_fraction: Option<f64>,
    /// Drive energy, J (a dwell: holding power times its duration).
    pub energy_j: f64,
    /// Shortest feasible duration, s (a dwell or fixed move: its duration).
    pub min_duration_s: f64,
    /// True when the duration is set by the program (a dwell, or a move with `duration`).
    pub fixed: bool,
}

/// A robot standing still between entries because of the timing.
#[derive(Clone, Debug, PartialEq)]
pub struct WaitReport {
    /// The robot's name in the cell.
    pub robot: String,
    /// The entry after which it waits; the last entry's wait is the one at the start pose,
    /// which joins the next cycle's first entry.
    pub after: usize,
    /// Start, s (may be past the cycle end for the wrap-around wait's part before entry 0:
    /// the wait is reported in one piece from the last entry's end).
    pub start_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Holding energy, J.
    pub energy_j: f64,
}

/// The cell's energy at one timing.
#[derive(Clone, Debug, PartialEq)]
pub struct CellReport {
    /// Cycle time, s.
    pub cycle_time_s: f64,
    /// Drive energy of all robots over one cycle (moves, dwells, waits), J.
    pub energy_j: f64,
    /// Every cabinet's auxiliary power times the cycle time, J.
    pub auxiliary_j: f64,
    /// `energy_j + auxiliary_j`, J.
    pub total_j: f64,
    /// Every entry, robot by robot, in program order.
    pub moves: Vec<MoveReport>,
    /// Every non-zero wait.
    pub waits: Vec<WaitReport>,
}

/// One move's energy-duration function and what it is computed with.
pub(crate) struct MoveFn<'a> {
    motion: Motion,
    limits: Vec<JointLimits>,
    eval: EnergyEvaluator<'a, dyn RobotDynamics + Sync + 'a>,
    /// Shortest feasible duration (the fixed one for a fixed move), s.
    pub t_min: f64,
    /// The program's fixed duration.
    pub fixed: Option<f64>,
    /// The acceleration fraction, for the report (the one in `motion`).
    pub accel_fraction: Option<f64>,
    /// The fraction is chosen per duration (`accel_fraction: optimize`).
    pub optimize_accel: bool,
    /// With `optimize_accel`: the fraction the shortest feasible duration was found with.
    f_tmin: f64,
    /// Evaluator calls spent.
    pub calls: usize,
}

/// Fractions tried for the shortest feasible duration of a move whose fraction is optimised.
const T_MIN_FRACTIONS: [f64; 6] = [0.1, 0.2, 0.25, 0.3, 0.4, 0.5];
/// The grid of fractions an optimised fraction is bracketed on before Brent's method.
const F_GRID: [f64; 10] = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5];

/// One energy evaluation of a move.
pub(crate) struct MovePoint {
    pub energy_j: f64,
    pub feasible: bool,
    pub reason: String,
}

impl<'a> MoveFn<'a> {
    /// The move's energy at duration `t` (infeasible points are points).
    pub(crate) fn point(&mut self, t: f64) -> Result<MovePoint, CellError> {
        self.calls += 1;
        match self.motion.trajectory(t, &self.limits) {
            Ok(tr) => {
                let r = self
                    .eval
                    .evaluate(&tr)
                    .map_err(|e| CellError::Energy(e.to_string()))?;
                Ok(MovePoint {
                    energy_j: r.energy_j,
                    feasible: r.feasible,
                    reason: r.reason(),
                })
            }
            Err(e @ TrajectoryError::AccelLimitsTooLow { .. }) => Ok(MovePoint {
                energy_j: f64::NAN,
                feasible: false,
                reason: e.to_string(),
            }),
            Err(e) => Err(CellError::Energy(e.to_string())),
        }
    }

    /// The shortest feasible duration: the fixed one (an error when it is infeasible), or the
    /// shortest of any.
    fn find_t_min(&mut self, what: &str) -> Result<f64, CellError> {
        let Some(t) = self.fixed else {
            return self.shortest_any(what);
        };
        let ok = if self.optimize_accel {
            self.energy(t).is_ok()
        } else {
            self.point(t)?.feasible
        };
        if !ok {
            let p = self.point(t)?;
            return Err(CellError::Infeasible(format!(
                "{what} is infeasible at its fixed duration {t} s ({})",
                p.reason
            )));
        }
        Ok(t)
    }

    fn set_fraction(&mut self, f: f64) {
        self.motion.profile = self.motion.profile.with_accel(AccelTime::Fraction(f));
        self.accel_fraction = Some(f);
    }

    /// The energy at duration `t` with acceleration fraction `f` (infeasible: `+inf`).
    fn energy_with(&mut self, t: f64, f: f64) -> Result<f64, CellError> {
        self.set_fraction(f);
        let p = self.point(t)?;
        Ok(if p.feasible && p.energy_j.is_finite() {
            p.energy_j
        } else {
            f64::INFINITY
        })
    }

    /// The energy at a feasible duration `t`, J, and the acceleration fraction used: the
    /// move's own, or with `optimize_accel` the feasible fraction in `[0.05, 0.5]` of least
    /// energy (a grid of ten fractions and the one the shortest duration was found with, then
    /// Brent's method between the best grid point's neighbours to 1e-5).
    pub(crate) fn energy(&mut self, t: f64) -> Result<(f64, Option<f64>), CellError> {
        if !self.optimize_accel {
            let p = self.point(t)?;
            return if p.energy_j.is_finite() {
                Ok((p.energy_j, self.accel_fraction))
            } else {
                Err(CellError::Energy(format!(
                    "the energy at {t} s is not finite ({})",
                    p.reason
                )))
            };
        }
        let mut best = (self.energy_with(t, self.f_tmin)?, self.f_tmin);
        let mut vals = [f64::INFINITY; F_GRID.len()];
        for (k, &f) in F_GRID.iter().enumerate() {
            vals[k] = self.energy_with(t, f)?;
            if vals[k] < best.0 {
                best = (vals[k], f);
            }
        }
        let k = (0..F_GRID.len())
            .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
            .expect("grid");
        if vals[k].is_finite() {
            let (a, b) = (
                F_GRID[k.saturating_sub(1)],
                F_GRID[(k + 1).min(F_GRID.len() - 1)],
            );
            let mut err = None;
            let m = crate::optimize::brent_minimize(
                |f| match self.energy_with(t, f) {
                    Ok(v) => v,
                    Err(e) => {
                        err.get_or_insert(e);
                        f64::INFINITY
                    }
                },
                a,
                b,
                1e-5,
            );
            if let Some(e) = err {
                return Err(e);
            }
            if m.f < best.0 {
                best = (m.f, m.x);
            }
        }
        if !best.0.is_finite() {
            return Err(CellError::Energy(format!(
                "no acceleration fraction is feasible at {t} s"
            )));
        }
        self.set_fraction(best.1);
        Ok((best.0, Some(best.1)))
    }

    /// The energy at `t` with fraction `f` (`None`: the move's own), J, for a cut's slope.
    pub(crate) fn energy_at_fraction(&mut self, t: f64, f: Option<f64>) -> Result<f64, CellError> {
        if let Some(f) = f {
            self.set_fraction(f);
        }
        let p = self.point(t)?;
        if p.energy_j.is_finite() {
            Ok(p.energy_j)
        } else {
            Err(CellError::Energy(format!(
                "the energy at {t} s is not finite ({})",
                p.reason
            )))
        }
    }

    /// The shortest feasible duration; with `optimize_accel` the shortest over the fractions
    /// 0.1, 0.2, 0.25, 0.3, 0.4 and 0.5.
    fn shortest_any(&mut self, what: &str) -> Result<f64, CellError> {
        if !self.optimize_accel {
            return self.shortest(what);
        }
        let mut best: Option<(f64, f64)> = None;
        let mut last_err = None;
        for f in T_MIN_FRACTIONS {
            self.set_fraction(f);
            match self.shortest(what) {
                Ok(t) => {
                    if best.is_none_or(|(bt, _)| t < bt) {
                        best = Some((t, f));
                    }
                }
                Err(e @ CellError::Infeasible(_)) => last_err = Some(e),
                Err(e) => return Err(e),
            }
        }
        match best {
            Some((t, f)) => {
                self.f_tmin = f;
                self.set_fraction(f);
                Ok(t)
            }
            None => Err(last_err.expect("an error for every fraction")),
        }
    }

    fn feasible(&mut self, t: f64) -> Result<bool, CellError> {
        Ok(self.point(t)?.feasible)
    }

    /// The shortest feasible duration: bracketed by halving or doubling from 1 s, then
    /// bisection on feasibility (taken to be monotone in the duration, as for `sweep`) to a
    /// relative tolerance of 1e-6; the result is feasible.
    fn shortest(&mut self, what: &str) -> Result<f64, CellError> {
        // (infeasible, feasible)
        let (mut lo, mut hi);
        if self.feasible(1.0)? {
            hi = 1.0;
            loop {
                let t = hi * 0.5;
                if t <= MIN_MOVE_DURATION_S {
                    if self.feasible(MIN_MOVE_DURATION_S)? {
                        return Ok(MIN_MOVE_DURATION_S);
                    }
                    lo = MIN_MOVE_DURATION_S;
                    break;
                }
                if !self.feasible(t)? {
                    lo = t;
                    break;
                }
                hi = t;
            }
        } else {
            lo = 1.0;
            loop {
                let t = lo * 2.0;
                if t > super::MAX_TIME_S {
                    let why = self.point(super::MAX_TIME_S)?.reason;
                    return Err(CellError::Infeasible(format!(
                        "{what} is infeasible at every duration up to {} s ({why})",
                        super::MAX_TIME_S
                    )));
                }
                if self.feasible(t)? {
                    hi = t;
                    break;
                }
                lo = t;
            }
        }
        while hi - lo > T_MIN_RTOL * hi {
            let m = 0.5 * (lo + hi);
            if self.feasible(m)? {
                hi = m;
            } else {
                lo = m;
            }
        }
        Ok(hi)
    }
}

/// A robot of the cell: its moves' functions, holding powers, auxiliary power.
pub(crate) struct RobotCell<'a> {
    /// Per entry: the move's function (`None` for a dwell).
    pub moves: Vec<Option<MoveFn<'a>>>,
    /// Per entry: holding power at rest after it (its end pose, the payload after it), W.
    pub hold_w: Vec<f64>,
    /// Per entry: the dwell time (0 for a move).
    pub dwell: Vec<f64>,
    /// The cabinet's auxiliary power, W.
    pub aux_w: f64,
}

impl RobotCell<'_> {
    /// Holding power during entry `e` if it is a dwell (at rest after the previous entry).
    pub fn hold_before(&self, e: usize) -> f64 {
        let n = self.hold_w.len();
        self.hold_w[(e + n - 1) % n]
    }
}

/// A program with a model per robot, ready to evaluate timings.
pub struct Cell<'a> {
    /// The program.
    pub program: &'a Program,
    pub(crate) robots: Vec<RobotCell<'a>>,
    /// Threads the moves are evaluated on.
    pub(crate) threads: usize,
}

/// The payload `robot-energy energy --payload-mass m` uses: the description's payload with its
/// mass replaced (at the tool centre point when the description has none).
pub fn payload_with_mass(model: &dyn RobotDynamics, mass: Option<f64>) -> Payload {
    let mut p = model.default_payload();
    if let Some(m) = mass {
        if p.is_none() {
            p.com = model.tcp();
        }
        p.mass = m;
    }
    p
}

/// The path of a move as the `energy` command builds it (`Motion::ptp` without via poses).
pub fn move_motion(from: &[f64], m: &super::Move) -> Motion {
    if m.via.is_empty() {
        Motion::ptp(from, &m.to, m.profile)
    } else {
        let mut w = vec![from.to_vec()];
        w.extend(m.via.iter().cloned());
        w.push(m.to.clone());
        Motion::through(w, m.profile)
    }
}

/// Entry `e` of robot `r` in `timing`: its end, and the wait after it until the next entry
/// starts (the first entry of the next cycle, after the last).
fn end_and_wait(timing: &Timing, r: usize, e: usize) -> (f64, f64) {
    let (d, s) = (&timing.durations[r], &timing.starts[r]);
    let end = s[e] + d[e];
    let next = if e + 1 < d.len() {
        s[e + 1]
    } else {
        timing.cycle_time + s[0]
    };
    (end, next - end)
}

fn energy_err(e: EnergyError) -> CellError {
    CellError::Energy(e.to_string())
}

impl<'a> Cell<'a> {
    /// The cell of `program` with `models[r]` for robot `r` (any [`RobotDynamics`] with the
    /// robot's joint count). Finds every free move's shortest feasible duration and every
    /// resting state's holding power; errors when a move is infeasible at every duration, a
    /// fixed duration is infeasible, or a pose cannot be held. The moves are evaluated on all
    /// the machine's threads ([`Cell::with_threads`] to choose).
    pub fn new(
        program: &'a Program,
        models: &[&'a (dyn RobotDynamics + Sync)],
    ) -> Result<Self, CellError> {
        Self::with_threads(program, models, crate::parallel::default_threads())
    }

    /// [`Cell::new`] evaluating independent moves on up to `threads` threads (the calling
    /// one included; at least one). Every result is the same for any thread count: each
    /// move keeps its own evaluator, called in the same order.
    pub fn with_threads(
        program: &'a Program,
        models: &[&'a (dyn RobotDynamics + Sync)],
        threads: usize,
    ) -> Result<Self, CellError> {
        if models.len() != program.robots.len() {
            return Err(CellError::BadTiming(format!(
                "{} models for {} robots",
                models.len(),
                program.robots.len()
            )));
        }
        let mut robots = Vec::with_capacity(models.len());
        let mut failed = None;
        for (rp, &model) in program.robots.iter().zip(models) {
            match Self::robot(program, rp, model) {
                Ok(r) => robots.push(r),
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
        }
        // The shortest feasible durations, the moves in parallel; the first error in program
        // order is the one reported.
        let jobs: Vec<(String, &mut MoveFn<'a>)> = robots
            .iter_mut()
            .zip(&program.robots)
            .flat_map(|(rc, rp)| {
                rc.moves.iter_mut().enumerate().filter_map(move |(e, m)| {
                    m.as_mut().map(|f| (format!("move {}.{e}", rp.name), f))
                })
            })
            .collect();
        let threads = threads.max(1);
        let found = crate::parallel::map(jobs, threads, |(what, f)| {
            f.t_min = f.find_t_min(&what)?;
            Ok::<(), CellError>(())
        });
        for r in found {
            r?;
        }
        if let Some(e) = failed {
            return Err(e);
        }
        Ok(Cell {
            program,
            robots,
            threads,
        })
    }

    /// Sets the threads independent moves are evaluated on (at least one).
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
    }

    fn robot(
        program: &Program,
        rp: &RobotProgram,
        model: &'a (dyn RobotDynamics + Sync),
    ) -> Result<RobotCell<'a>, CellError> {
        if model.dof() != rp.robot.dof() {
            return Err(CellError::BadTiming(format!(
                "robot `{}`: the model has {} joints, the description {}",
                rp.name,
                model.dof(),
                rp.robot.dof()
            )));
        }
        let limits = joint_limits(model);
        let n = rp.entries.len();
        let opts = |mass: Option<f64>| EnergyOptions {
            regen: program.regen,
            payload: Some(payload_with_mass(model, mass)),
            ..Default::default()
        };
        let mut hold_w = Vec::with_capacity(n);
        // Resting states repeat (a pick and a place pose, two payloads): one evaluation each.
        let mut seen: Vec<(Vec<f64>, Option<f64>, f64)> = Vec::new();
        for e in 0..n {
            let q = rp.pose_before(e + 1).to_vec();
            let mass = rp.payload_after(e);
            if let Some((_, _, w)) = seen.iter().find(|(sq, sm, _)| *sq == q && *sm == mass) {
                hold_w.push(*w);
                continue;
            }
            let mut ev = EnergyEvaluator::new(model, opts(mass)).map_err(energy_err)?;
            let tr = Trajectory::ptp(&q, &q, 1.0, Profile::trapezoid(0.25), &limits)
                .map_err(|e| CellError::Energy(e.to_string()))?;
            let r = ev.evaluate(&tr).map_err(energy_err)?;
            if !r.feasible {
                return Err(CellError::Infeasible(format!(
                    "robot `{}` cannot hold the pose after entry {e} ({})",
                    rp.name,
                    r.reason()
                )));
            }
            let w = r.energy_j / r.duration_s;
            seen.push((q, mass, w));
            hold_w.push(w);
        }
        let mut moves = Vec::with_capacity(n);
        let mut dwell = Vec::with_capacity(n);
        for (e, entry) in rp.entries.iter().enumerate() {
            match entry {
                Entry::Dwell(d) => {
                    moves.push(None);
                    dwell.push(*d);
                }
                Entry::Move(m) => {
                    let motion = move_motion(rp.pose_before(e), m);
                    let eval = EnergyEvaluator::new(model, opts(rp.payload_during(e)))
                        .map_err(energy_err)?;
                    let accel_fraction = match m.profile {
                        Profile::Trapezoid(AccelTime::Fraction(f))
                        | Profile::SCurve {
                            accel: AccelTime::Fraction(f),
                            ..
                        } => Some(f),
                        _ => None,
                    };
                    let f = MoveFn {
                        motion,
                        limits: limits.clone(),
                        eval,
                        t_min: 0.0, // found by `Cell::with_threads`, all moves together
                        fixed: m.duration,
                        accel_fraction,
                        optimize_accel: m.optimize_accel && accel_fraction.is_some(),
                        f_tmin: accel_fraction.unwrap_or(0.25),
                        calls: 0,
                    };
                    moves.push(Some(f));
                    dwell.push(0.0);
                }
            }
        }
        Ok(RobotCell {
            moves,
            hold_w,
            dwell,
            aux_w: model.cabinet().auxiliary_power,
        })
    }

    /// Shortest duration of entry `e` of robot `r` (its fixed duration, or a dwell's time).
    pub fn min_duration(&self, r: usize, e: usize) -> f64 {
        match &self.robots[r].moves[e] {
            Some(f) => f.t_min,
            None => self.robots[r].dwell[e],
        }
    }

    /// Holding power at rest after entry `e` of robot `r`, W.
    pub fn holding_power(&self, r: usize, e: usize) -> f64 {
        self.robots[r].hold_w[e]
    }

    /// Sum of every cabinet's auxiliary power, W.
    pub fn auxiliary_power(&self) -> f64 {
        self.robots.iter().map(|r| r.aux_w).sum()
    }

    /// Evaluator calls spent so far (shortest durations, holding powers excluded).
    pub fn evaluations(&self) -> usize {
        self.robots
            .iter()
            .flat_map(|r| r.moves.iter().flatten())
            .map(|f| f.calls)
            .sum()
    }

    /// The earliest-start schedule for `durations`: every entry starts as soon as its robot's
    /// previous entry and every constraint's `after` entry have ended. Returns the starts and
    /// the makespan.
    pub fn earliest_starts(&self, durations: &[Vec<f64>]) -> (Vec<Vec<f64>>, f64) {
        let zeros: Vec<Vec<f64>> = durations.iter().map(|d| vec![0.0; d.len()]).collect();
        let starts = self.starts_at_least(durations, &zeros);
        let makespan = starts
            .iter()
            .zip(durations)
            .map(|(s, d)| s.last().unwrap_or(&0.0) + d.last().unwrap_or(&0.0))
            .fold(0.0, f64::max);
        (starts, makespan)
    }

    /// The earliest starts no earlier than `lower` that keep every robot's order and every
    /// constraint for `durations`.
    pub fn starts_at_least(&self, durations: &[Vec<f64>], lower: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let p = self.program;
        let mut starts: Vec<Vec<f64>> = p
            .robots
            .iter()
            .map(|r| vec![f64::NAN; r.entries.len()])
            .collect();
        // The precedence graph is acyclic (checked when parsing): relax until every entry
        // has its start; each pass settles at least one entry.
        let total: usize = starts.iter().map(Vec::len).sum();
        let mut done = 0;
        while done < total {
            let before = done;
            for r in 0..starts.len() {
                for e in 0..starts[r].len() {
                    if !starts[r][e].is_nan() {
                        continue;
                    }
                    let mut t: f64 = lower[r][e];
                    let mut ready = true;
                    if e > 0 {
                        let s = starts[r][e - 1];
                        if s.is_nan() {
                            ready = false;
                        } else {
                            t = t.max(s + durations[r][e - 1]);
                        }
                    }
                    for c in p.sync.iter().filter(|c| c.before == (r, e)) {
                        let (ra, ea) = c.after;
                        let s = starts[ra][ea];
                        if s.is_nan() {
                            ready = false;
                        } else {
                            t = t.max(s + durations[ra][ea]);
                        }
                    }
                    if ready {
                        starts[r][e] = t;
                        done += 1;
                    }
                }
            }
            assert!(done > before, "the precedence graph is acyclic");
        }
        starts
    }

    /// The fastest timing: every free move at its shortest feasible duration, earliest starts;
    /// the cycle time is `cycle_time` if given (the robots wait at their start poses for the
    /// rest), else the makespan. Errors when `cycle_time` is shorter than the makespan.
    pub fn fastest_timing(&self, cycle_time: Option<f64>) -> Result<Timing, CellError> {
        let durations: Vec<Vec<f64>> = (0..self.robots.len())
            .map(|r| {
                (0..self.robots[r].moves.len())
                    .map(|e| self.min_duration(r, e))
                    .collect()
            })
            .collect();
        let (starts, makespan) = self.earliest_starts(&durations);
        let c = cycle_time.unwrap_or(makespan);
        if c < makespan * (1.0 - 1e-12) {
            return Err(CellError::Infeasible(format!(
                "the cycle time {c} s is shorter than the fastest cycle {makespan:.6} s by {:.6} s",
                makespan - c
            )));
        }
        Ok(Timing {
            cycle_time: c,
            durations,
            starts,
        })
    }

    /// The cell's energy at `timing` (checked against the program: every duration at least the
    /// entry's shortest, fixed durations as given, order, constraints and cycle time, each to
    /// `1e-7` s times the cycle time).
    pub fn evaluate(&mut self, timing: &Timing) -> Result<CellReport, CellError> {
        let tol = 1e-7 * timing.cycle_time.max(1.0);
        let p = self.program;
        let shape_ok = timing.durations.len() == p.robots.len()
            && timing.starts.len() == p.robots.len()
            && p.robots.iter().enumerate().all(|(r, rp)| {
                timing.durations[r].len() == rp.entries.len()
                    && timing.starts[r].len() == rp.entries.len()
            });
        if !shape_ok {
            return Err(CellError::BadTiming(
                "the timing has not one duration and start per entry".into(),
            ));
        }
        let c = timing.cycle_time;
        if !(c.is_finite() && c > 0.0) {
            return Err(CellError::BadTiming(format!("cycle time {c} s")));
        }
        for s in &p.sync {
            let (ra, ea) = s.after;
            let (rb, eb) = s.before;
            let end = timing.starts[ra][ea] + timing.durations[ra][ea];
            if timing.starts[rb][eb] < end - tol {
                return Err(CellError::BadTiming(format!(
                    "{} starts at {} s, before {} ends at {end} s",
                    p.entry_name(s.before),
                    timing.starts[rb][eb],
                    p.entry_name(s.after)
                )));
            }
        }
        // The whole timing is checked first, then the moves are evaluated (in parallel), then
        // the energies are summed in program order.
        for (r, rp) in p.robots.iter().enumerate() {
            let cell = &self.robots[r];
            let n = rp.entries.len();
            let (d, s) = (&timing.durations[r], &timing.starts[r]);
            for e in 0..n {
                let (_, wait) = end_and_wait(timing, r, e);
                if wait < -tol || s[e] < -tol || !(d[e].is_finite() && s[e].is_finite()) {
                    return Err(CellError::BadTiming(format!(
                        "robot `{}`: entry {e} ({} s from {} s) overlaps what follows it or \
                         leaves the cycle of {c} s",
                        rp.name, d[e], s[e]
                    )));
                }
                match &cell.moves[e] {
                    Some(f) => {
                        if d[e] < f.t_min * (1.0 - 1e-12) {
                            return Err(CellError::BadTiming(format!(
                                "move {}.{e}: {} s is shorter than its shortest feasible \
                                 duration {} s",
                                rp.name, d[e], f.t_min
                            )));
                        }
                        if let Some(t) = f.fixed
                            && (d[e] - t).abs() > tol
                        {
                            return Err(CellError::BadTiming(format!(
                                "move {}.{e} has the fixed duration {t} s, not {} s",
                                rp.name, d[e]
                            )));
                        }
                    }
                    None => {
                        let dw = cell.dwell[e];
                        if (d[e] - dw).abs() > tol {
                            return Err(CellError::BadTiming(format!(
                                "entry {}.{e} is a dwell of {dw} s, not {} s",
                                rp.name, d[e]
                            )));
                        }
                    }
                }
            }
        }
        let jobs: Vec<(&mut MoveFn<'a>, f64)> = self
            .robots
            .iter_mut()
            .zip(&timing.durations)
            .flat_map(|(rc, d)| {
                rc.moves
                    .iter_mut()
                    .zip(d)
                    .filter_map(|(m, &d)| m.as_mut().map(|f| (f, d)))
            })
            .collect();
        let mut energies =
            crate::parallel::map(jobs, self.threads, |(f, d)| f.energy(d)).into_iter();
        let mut moves = Vec::new();
        let mut waits = Vec::new();
        let mut energy = 0.0;
        for (r, rp) in p.robots.iter().enumerate() {
            let cell = &self.robots[r];
            let n = rp.entries.len();
            let (d, s) = (&timing.durations[r], &timing.starts[r]);
            for e in 0..n {
                let (end, wait) = end_and_wait(timing, r, e);
                let (ej, min, fixed, af, dwell) = match &cell.moves[e] {
                    Some(f) => {
                        let (ej, af) = energies.next().expect("one energy per move")?;
                        (ej, f.t_min, f.fixed.is_some(), af, false)
                    }
                    None => {
                        let dw = cell.dwell[e];
                        (cell.hold_before(e) * dw, dw, true, None, true)
                    }
                };
                energy += ej;
                moves.push(MoveReport {
                    robot: rp.name.clone(),
                    index: e,
                    dwell,
                    start_s: s[e],
                    duration_s: d[e],
                    accel_fraction: af,
                    energy_j: ej,
                    min_duration_s: min,
                    fixed,
                });
                let w = wait.max(0.0);
                if w > tol {
                    let ew = cell.hold_w[e] * w;
                    energy += ew;
                    waits.push(WaitReport {
                        robot: rp.name.clone(),
                        after: e,
                        start_s: end,
                        duration_s: w,
                        energy_j: ew,
                    });
                }
            }
        }
        let aux = self.auxiliary_power() * c;
        let report = CellReport {
            cycle_time_s: c,
            energy_j: energy,
            auxiliary_j: aux,
            total_j: energy + aux,
            moves,
            waits,
        };
        if !report.total_j.is_finite() {
            return Err(CellError::Energy("the cell's energy is not finite".into()));
        }
        Ok(report)
    }

    pub(crate) fn move_fn(&mut self, r: usize, e: usize) -> Option<&mut MoveFn<'a>> {
        self.robots[r].moves[e].as_mut()
    }
}
