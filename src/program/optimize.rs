//! The energy-optimal timing of a cell at a cycle time, and the Pareto front of cycle time
//! against energy.
//!
//! # The problem
//! Variables: the duration `T_k` of every free move and the start time `s_e` of every entry
//! (moves and dwells) of every robot. Minimise the drives' energy over one cycle
//!
//! ```text
//! sum_k E_k(T_k)  +  sum_fixed E  +  sum_dwells P_hold d  +  sum_waits P_hold,e w_e
//! ```
//!
//! (`E_k` the move's energy-duration function from the evaluator, `w_e` the wait after entry
//! `e` at its end pose, the last entry's wait at the start pose running into the next cycle)
//! subject to, per robot, `s_0 >= 0`, `s_{e+1} >= s_e + T_e`, `s_last + T_last <= C` (so moves
//! plus dwells plus waits fill the cycle time `C` exactly), per constraint
//! `s_before >= s_after + T_after`, and `T_k >= T_min,k`. The auxiliary energy is
//! `sum P_aux C`, a constant at a given cycle time.
//!
//! # The method: outer approximation (Kelley's cutting planes) with an LP solver
//! The waits are linear in the start times and durations, so the only non-linear terms are
//! the separable `E_k`. Each is replaced by the maximum of cuts `E_k(T_i) + g_i (T - T_i)`,
//! `g_i` the slope of the secant over `[T_i, T_i + 1e-4 T_i]`: for a convex `E_k` each cut is
//! below `E_k` (up to `E'' h^2 / 8` inside that tiny interval), so the linear program over the
//! cuts (solved by Clarabel, an interior-point solver with its own primal-dual certificate)
//! gives a lower bound `LB` on the optimum. Its timing is feasible for the true problem, and
//! its true energy is an upper bound `UB`. Cuts are added at the LP's durations until
//! `UB - LB <= 1e-6 UB` (or nothing is left to add): the reported gap `UB - LB` is the
//! optimality certificate. Cuts stay valid for every cycle time, so the Pareto front reuses
//! them.
//!
//! Convexity is checked on the way: every evaluated point must lie above every cut. A move
//! whose points do not is not convex over the sampled range; its cuts are replaced by the lower
//! convex hull of a 32-point grid of its `E_k` (plus every point seen), the timing is optimal
//! for that convexified cost, the true energy is reported, and the move is named in the
//! certificate (its lower bound then holds for the convexified problem only).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

use super::cell::{Cell, CellError, CellReport, MoveFn, Timing};

/// The relative optimality gap the cutting-plane loop stops at.
pub const GAP_RTOL: f64 = 1e-6;
/// Most cutting-plane rounds per cycle time.
const MAX_ROUNDS: usize = 100;
/// Secant step of a cut, relative to its duration.
const SECANT_STEP: f64 = 1e-4;
/// Grid of the convex hull of a non-convex move.
const HULL_GRID: usize = 32;

/// What proves a timing optimal.
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// Lower bound on the least drive energy at this cycle time, J (the LP over the cuts).
    pub lower_bound_j: f64,
    /// The drive energy of the reported timing, J (evaluated).
    pub upper_bound_j: f64,
    /// `upper_bound_j - lower_bound_j` (at least 0), J.
    pub gap_j: f64,
    /// `gap_j / upper_bound_j`.
    pub relative_gap: f64,
    /// The LP solver's primal residual at its last solve.
    pub lp_primal_residual: f64,
    /// The LP solver's dual residual at its last solve.
    pub lp_dual_residual: f64,
    /// The LP solver's absolute duality gap at its last solve, J.
    pub lp_duality_gap_j: f64,
    /// Cutting-plane rounds (LP solves).
    pub rounds: usize,
    /// Cuts in the model at the end.
    pub cuts: usize,
    /// Moves (`robot.index`) whose energy-duration function is not convex over the sampled
    /// range (their convex hull was used).
    pub nonconvex_moves: Vec<String>,
}

/// The energy-optimal timing at one cycle time.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimized {
    /// The timing.
    pub timing: Timing,
    /// Its energy.
    pub report: CellReport,
    /// Why it is optimal.
    pub certificate: Certificate,
}

/// One point of the Pareto front.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParetoPoint {
    /// Cycle time, s.
    pub cycle_time_s: f64,
    /// Least drive energy at that cycle time, J.
    pub energy_j: f64,
    /// Plus every cabinet's auxiliary energy, J.
    pub total_j: f64,
}

#[derive(Clone, Copy, Debug)]
struct Cut {
    t: f64,
    e: f64,
    g: f64,
}

impl Cut {
    fn at(&self, t: f64) -> f64 {
        self.e + self.g * (t - self.t)
    }
}

/// A free move's model: its cuts and every point evaluated.
struct FreeMove {
    r: usize,
    e: usize,
    cuts: Vec<Cut>,
    points: Vec<(f64, f64)>,
    convex: bool,
}

#[derive(Clone, Copy, Debug)]
enum Cycle {
    Fixed(f64),
    Free(f64),
}

struct LpSolution {
    x: Vec<f64>,
    objective: f64,
    primal_residual: f64,
    dual_residual: f64,
    duality_gap: f64,
}

/// The optimiser of a cell: the cut model of every free move, kept across cycle times.
pub struct Optimizer<'c, 'a> {
    cell: &'c mut Cell<'a>,
    free: Vec<FreeMove>,
    /// Variable index of each entry's start time: `s_off[r] + e`.
    s_off: Vec<usize>,
    n_starts: usize,
    /// `free_of[r][e]`: index into `free`.
    free_of: Vec<Vec<Option<usize>>>,
    /// Longest cycle time asked about so far (bounds the durations and the hull grids).
    horizon: f64,
    /// Energy of each fixed move (0 for other entries), by start variable index.
    fixed_e: Vec<f64>,
}

impl<'c, 'a> Optimizer<'c, 'a> {
    /// An optimiser of `cell` (evaluates every fixed move once).
    pub fn new(cell: &'c mut Cell<'a>) -> Result<Self, CellError> {
        let p = cell.program;
        let mut s_off = Vec::new();
        let mut n = 0;
        let mut free = Vec::new();
        let mut free_of = Vec::new();
        for (r, rp) in p.robots.iter().enumerate() {
            s_off.push(n);
            n += rp.entries.len();
            let mut row = Vec::new();
            for e in 0..rp.entries.len() {
                let is_free = cell.robots[r].moves[e]
                    .as_ref()
                    .is_some_and(|f| f.fixed.is_none());
                if is_free {
                    row.push(Some(free.len()));
                    free.push(FreeMove {
                        r,
                        e,
                        cuts: Vec::new(),
                        points: Vec::new(),
                        convex: true,
                    });
                } else {
                    row.push(None);
                }
            }
            free_of.push(row);
        }
        let mut fixed_e = vec![0.0; n];
        for (r, &off) in s_off.iter().enumerate() {
            for e in 0..p.robots[r].entries.len() {
                let t = cell.min_duration(r, e);
                if let Some(f) = cell.move_fn(r, e)
                    && f.fixed.is_some()
                {
                    fixed_e[off + e] = f.energy(t)?.0;
                }
            }
        }
        Ok(Optimizer {
            cell,
            free,
            s_off,
            n_starts: n,
            free_of,
            horizon: 0.0,
            fixed_e,
        })
    }

    /// The cell.
    pub fn cell(&mut self) -> &mut Cell<'a> {
        self.cell
    }

    /// The fastest cycle: every free move at its shortest feasible duration, earliest starts.
    pub fn fastest_cycle(&self) -> f64 {
        self.cell
            .fastest_timing(None)
            .map(|t| t.cycle_time)
            .unwrap_or(f64::NAN)
    }

    /// Cuts in the model.
    pub fn cuts(&self) -> usize {
        self.free.iter().map(|f| f.cuts.len()).sum()
    }

    fn busy_min(&self, r: usize) -> f64 {
        (0..self.cell.robots[r].moves.len())
            .map(|e| self.cell.min_duration(r, e))
            .sum()
    }

    /// Adds the cuts `wanted` (free move `k`, the durations to cut it at, in order; each move
    /// at most once), the moves in parallel on the cell's threads; returns each cut's energy.
    /// Each move's cuts are added, and its convexity checked, in the given order, so the
    /// model is the same for any thread count; the first error in `wanted`'s order is the one
    /// returned.
    fn add_cuts(&mut self, wanted: Vec<(usize, Vec<f64>)>) -> Result<Vec<Vec<f64>>, CellError> {
        let caps: Vec<f64> = wanted
            .iter()
            .map(|&(k, _)| self.duration_cap(self.free[k].r, self.free[k].e))
            .collect();
        let threads = self.cell.threads;
        let mut models: Vec<Option<&mut FreeMove>> = self.free.iter_mut().map(Some).collect();
        let mut fns: Vec<Vec<Option<&mut MoveFn<'a>>>> = self
            .cell
            .robots
            .iter_mut()
            .map(|rc| rc.moves.iter_mut().map(|m| m.as_mut()).collect())
            .collect();
        let jobs: Vec<_> = wanted
            .into_iter()
            .zip(caps)
            .map(|((k, ts), cap)| {
                let fm = models[k].take().expect("each free move at most once");
                let f = fns[fm.r][fm.e].take().expect("a free move has a function");
                (fm, f, cap, ts)
            })
            .collect();
        crate::parallel::map(jobs, threads, |(fm, f, cap, ts)| {
            ts.into_iter().map(|t| add_cut(fm, f, cap, t)).collect()
        })
        .into_iter()
        .collect()
    }

    /// Longest duration entry `(r, e)` can have within the horizon.
    fn duration_cap(&self, r: usize, e: usize) -> f64 {
        let t_min = self.cell.min_duration(r, e);
        t_min + (self.horizon - self.busy_min(r)).max(0.0)
    }

    fn ensure_initial_cuts(&mut self) -> Result<(), CellError> {
        let mut wanted = Vec::new();
        for k in 0..self.free.len() {
            if !self.free[k].cuts.is_empty() {
                continue;
            }
            let (r, e) = (self.free[k].r, self.free[k].e);
            let t_min = self.cell.min_duration(r, e);
            let cap = self.duration_cap(r, e);
            let mut ts = vec![t_min];
            if cap > t_min * (1.0 + 1e-6) {
                ts.extend([0.5 * (t_min + cap), cap]);
            }
            wanted.push((k, ts));
        }
        self.add_cuts(wanted)?;
        Ok(())
    }

    /// The LP over the cuts. Variables: starts, then `T_k`, then `z_k` (the cut epigraphs),
    /// then the cycle time when it is free.
    fn solve_lp(&self, cycle: Cycle) -> Result<LpSolution, CellError> {
        let cell = &*self.cell;
        let p = cell.program;
        let ns = self.n_starts;
        let nf = self.free.len();
        let tv = |k: usize| ns + k;
        let zv = |k: usize| ns + nf + k;
        let cv = ns + 2 * nf;
        let n = ns + 2 * nf + usize::from(matches!(cycle, Cycle::Free(_)));
        let (c_fixed, c_max) = match cycle {
            Cycle::Fixed(c) => (c, c),
            Cycle::Free(c) => (0.0, c),
        };
        let mut q = vec![0.0; n];
        let mut konst = 0.0;
        let (mut ri, mut ci, mut vals, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut row = 0usize;
        let mut push = |terms: &[(usize, f64)], rhs: f64, b: &mut Vec<f64>| {
            for &(j, v) in terms {
                if v != 0.0 {
                    ri.push(row);
                    ci.push(j);
                    vals.push(v);
                }
            }
            b.push(rhs);
            row += 1;
        };
        for k in 0..nf {
            q[zv(k)] = 1.0;
        }
        for (r, rp) in p.robots.iter().enumerate() {
            let rc = &cell.robots[r];
            let m = rp.entries.len();
            let sv = |e: usize| self.s_off[r] + e;
            // Duration of entry e: a variable, or a constant.
            let dur = |e: usize| -> Result<usize, f64> {
                match self.free_of[r][e] {
                    Some(k) => Ok(tv(k)),
                    None => Err(cell.min_duration(r, e)),
                }
            };
            for e in 0..m {
                if self.free_of[r][e].is_none() {
                    konst += match &rc.moves[e] {
                        Some(_) => self.fixed_energy(r, e)?,
                        None => rc.hold_before(e) * rc.dwell[e],
                    };
                }
                // Wait after e, at rest with holding power h: next start - (s_e + D_e).
                let h = rc.hold_w[e];
                let next = if e + 1 < m { sv(e + 1) } else { sv(0) };
                q[next] += h;
                q[sv(e)] -= h;
                match dur(e) {
                    Ok(j) => q[j] -= h,
                    Err(d) => konst -= h * d,
                }
                if e + 1 == m {
                    match cycle {
                        Cycle::Fixed(c) => konst += h * c,
                        Cycle::Free(_) => q[cv] += h,
                    }
                }
                // Order: s_e + D_e <= s_{e+1}, or <= C for the last entry.
                let (mut terms, mut rhs) = (vec![(sv(e), 1.0)], 0.0);
                match dur(e) {
                    Ok(j) => terms.push((j, 1.0)),
                    Err(d) => rhs -= d,
                }
                if e + 1 < m {
                    terms.push((sv(e + 1), -1.0));
                } else {
                    match cycle {
                        Cycle::Fixed(c) => rhs += c,
                        Cycle::Free(_) => terms.push((cv, -1.0)),
                    }
                }
                push(&terms, rhs, &mut b);
            }
            push(&[(sv(0), -1.0)], 0.0, &mut b);
        }
        for s in &p.sync {
            let (ra, ea) = s.after;
            let (rb, eb) = s.before;
            let mut terms = vec![(self.s_off[ra] + ea, 1.0), (self.s_off[rb] + eb, -1.0)];
            let mut rhs = 0.0;
            match self.free_of[ra][ea] {
                Some(k) => terms.push((tv(k), 1.0)),
                None => rhs -= cell.min_duration(ra, ea),
            }
            push(&terms, rhs, &mut b);
        }
        for (k, fm) in self.free.iter().enumerate() {
            push(&[(tv(k), -1.0)], -cell.min_duration(fm.r, fm.e), &mut b);
            push(&[(tv(k), 1.0)], c_max, &mut b);
            for c in &fm.cuts {
                push(&[(tv(k), c.g), (zv(k), -1.0)], c.g * c.t - c.e, &mut b);
            }
        }
        if let Cycle::Free(c) = cycle {
            push(&[(cv, 1.0)], c, &mut b);
        }
        let _ = c_fixed;
        let m = b.len();
        let a = CscMatrix::new_from_triplets(m, n, ri, ci, vals);
        let pm = CscMatrix::<f64>::zeros((n, n));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(400)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .build()
            .map_err(|e| CellError::Energy(format!("LP solver settings: {e:?}")))?;
        let cones = [NonnegativeConeT(m)];
        let mut solver = DefaultSolver::new(&pm, &q, &a, &b, &cones, settings)
            .map_err(|e| CellError::Energy(format!("LP solver: {e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(CellError::Infeasible(
                    "no timing meets the cycle time and the precedence constraints".into(),
                ));
            }
            other => {
                return Err(CellError::Energy(format!(
                    "the LP solver stopped with status {other:?}"
                )));
            }
        }
        Ok(LpSolution {
            x: sol.x.clone(),
            objective: sol.obj_val + konst,
            primal_residual: solver.info.res_primal,
            dual_residual: solver.info.res_dual,
            duality_gap: solver.info.gap_abs,
        })
    }

    fn fixed_energy(&self, r: usize, e: usize) -> Result<f64, CellError> {
        Ok(self.fixed_e[self.s_off[r] + e])
    }

    /// The timing of an LP solution: durations clamped to their minimum, starts moved later
    /// where the solver's tolerance left an overlap (a forward pass in precedence order).
    fn timing_of(&self, x: &[f64], cycle: f64) -> Timing {
        let cell = &*self.cell;
        let p = cell.program;
        let ns = self.n_starts;
        let durations: Vec<Vec<f64>> = (0..p.robots.len())
            .map(|r| {
                (0..p.robots[r].entries.len())
                    .map(|e| match self.free_of[r][e] {
                        Some(k) => x[ns + k].max(cell.min_duration(r, e)),
                        None => cell.min_duration(r, e),
                    })
                    .collect()
            })
            .collect();
        let lower: Vec<Vec<f64>> = (0..p.robots.len())
            .map(|r| {
                (0..p.robots[r].entries.len())
                    .map(|e| x[self.s_off[r] + e].max(0.0))
                    .collect()
            })
            .collect();
        let starts = cell.starts_at_least(&durations, &lower);
        Timing {
            cycle_time: cycle,
            durations,
            starts,
        }
    }

    /// The drive energy of `timing`, from the cut model's linear terms and the true move
    /// energies (evaluating each free move once).
    fn true_energy(&mut self, timing: &Timing) -> Result<f64, CellError> {
        let r = self.cell.evaluate(timing)?;
        for (k, fm) in self.free.iter_mut().enumerate() {
            let _ = k;
            let m = r
                .moves
                .iter()
                .find(|m| m.robot == self.cell.program.robots[fm.r].name && m.index == fm.e)
                .expect("every entry is reported");
            fm.points.push((m.duration_s, m.energy_j));
        }
        Ok(r.energy_j)
    }

    /// The energy-optimal timing at cycle time `cycle` (module docs).
    pub fn optimize(&mut self, cycle: f64) -> Result<Optimized, CellError> {
        let fastest = self.cell.fastest_timing(Some(cycle))?;
        self.horizon = self.horizon.max(cycle);
        self.ensure_initial_cuts()?;
        // The fastest timing is feasible: the incumbent to beat.
        let mut best_e = self.cell.evaluate(&fastest)?.energy_j;
        let mut best = fastest;
        let mut lb = f64::NEG_INFINITY;
        let mut last = None;
        let mut rounds = 0;
        while rounds < MAX_ROUNDS {
            rounds += 1;
            let lp = self.solve_lp(Cycle::Fixed(cycle))?;
            lb = lb.max(lp.objective);
            let timing = self.timing_of(&lp.x, cycle);
            let ub = self.true_energy(&timing)?;
            if ub < best_e {
                best_e = ub;
                best = timing.clone();
            }
            let done = best_e - lb <= GAP_RTOL * best_e.abs().max(1e-9);
            let x = lp.x.clone();
            last = Some(lp);
            if done {
                break;
            }
            // New cuts where the model is below the true energy.
            let ns = self.n_starts;
            let nf = self.free.len();
            let mut wanted = Vec::new();
            for k in 0..nf {
                let t = timing.durations[self.free[k].r][self.free[k].e];
                let z = x[ns + nf + k];
                let fm = &self.free[k];
                let model_low = fm
                    .points
                    .iter()
                    .rev()
                    .find(|(tp, _)| *tp == t)
                    .is_some_and(|&(_, ep)| ep - z > 1e-12 * ep.abs().max(1.0));
                let new = fm.cuts.iter().all(|c| (c.t - t).abs() > 1e-9 * t);
                if model_low && new && fm.convex {
                    wanted.push((k, vec![t]));
                }
            }
            if wanted.is_empty() {
                break;
            }
            self.add_cuts(wanted)?;
        }
        let lp = last.expect("at least one round");
        let report = self.cell.evaluate(&best)?;
        let ub = report.energy_j;
        let gap = (ub - lb).max(0.0);
        let certificate = Certificate {
            lower_bound_j: lb,
            upper_bound_j: ub,
            gap_j: gap,
            relative_gap: gap / ub.abs().max(1e-300),
            lp_primal_residual: lp.primal_residual,
            lp_dual_residual: lp.dual_residual,
            lp_duality_gap_j: lp.duality_gap,
            rounds,
            cuts: self.cuts(),
            nonconvex_moves: self
                .free
                .iter()
                .filter(|f| !f.convex)
                .map(|f| self.cell.program.entry_name((f.r, f.e)))
                .collect(),
        };
        Ok(Optimized {
            timing: best,
            report,
            certificate,
        })
    }

    /// The cycle time, at most `c_max`, at which the least drive energy is lowest (the LP over
    /// the cuts with the cycle time free, refined like [`Self::optimize`]).
    pub fn energy_minimising_cycle(&mut self, c_max: f64) -> Result<f64, CellError> {
        self.horizon = self.horizon.max(c_max);
        self.ensure_initial_cuts()?;
        let ns = self.n_starts;
        let nf = self.free.len();
        let mut c = c_max;
        for _ in 0..MAX_ROUNDS {
            let lp = self.solve_lp(Cycle::Free(c_max))?;
            c = lp.x[ns + 2 * nf];
            let mut wanted = Vec::new();
            let mut lp_z = Vec::new();
            for k in 0..nf {
                let (r, e) = (self.free[k].r, self.free[k].e);
                let t = lp.x[ns + k].max(self.cell.min_duration(r, e));
                let new = self.free[k]
                    .cuts
                    .iter()
                    .all(|cu| (cu.t - t).abs() > 1e-9 * t);
                if new && self.free[k].convex {
                    wanted.push((k, vec![t]));
                    lp_z.push(lp.x[ns + nf + k]);
                }
            }
            let evs = self.add_cuts(wanted)?;
            let added = evs
                .iter()
                .zip(lp_z)
                .any(|(ev, z)| ev[0] - z > GAP_RTOL * ev[0].abs().max(1.0));
            if !added {
                break;
            }
        }
        Ok(c)
    }

    /// `points` cycle times evenly spaced from the fastest cycle to the one where the least
    /// drive energy stops falling (at most `c_max`), each with its least drive energy and
    /// total energy.
    pub fn pareto(&mut self, points: usize, c_max: f64) -> Result<Vec<ParetoPoint>, CellError> {
        let fastest = self.cell.fastest_timing(None)?;
        let c0 = fastest.cycle_time;
        let c_end = self
            .energy_minimising_cycle(c_max.max(c0))?
            .clamp(c0, c_max.max(c0));
        let aux = self.cell.auxiliary_power();
        let points = points.max(2);
        let mut out = Vec::with_capacity(points);
        for i in 0..points {
            let c = if i == 0 {
                c0
            } else {
                c0 + (c_end - c0) * i as f64 / (points - 1) as f64
            };
            let e = if i == 0 || c_end <= c0 * (1.0 + 1e-9) {
                self.cell.evaluate(&fastest)?.energy_j
            } else {
                self.optimize(c)?.report.energy_j
            };
            out.push(ParetoPoint {
                cycle_time_s: c,
                energy_j: e,
                total_j: e + aux * c,
            });
            if c_end <= c0 * (1.0 + 1e-9) {
                break;
            }
        }
        Ok(out)
    }
}

/// Adds a cut at `t` to the free move `fm` of function `f` (and checks convexity against it);
/// `cap` is the move's longest duration within the horizon.
fn add_cut(fm: &mut FreeMove, f: &mut MoveFn, cap: f64, t: f64) -> Result<f64, CellError> {
    let t = t.max(f.t_min);
    let (ev, frac) = f.energy(t)?;
    if !fm.convex {
        fm.points.push((t, ev));
        return Ok(ev);
    }
    let h = SECANT_STEP * t;
    // With an optimised fraction, the slope at the optimal fraction (the envelope's).
    let e2 = f.energy_at_fraction(t + h, frac)?;
    let cut = Cut {
        t,
        e: ev,
        g: (e2 - ev) / h,
    };
    fm.points.push((t, ev));
    fm.points.push((t + h, e2));
    fm.cuts.push(cut);
    let tol = |a: f64, b: f64| 1e-6 * (a.abs() + b.abs()) + 1e-9;
    let violated = fm.points.iter().any(|&(tp, ep)| {
        fm.cuts
            .iter()
            .any(|c| (tp < c.t || tp > c.t * (1.0 + SECANT_STEP)) && ep < c.at(tp) - tol(ep, c.e))
    });
    if violated {
        convexify(fm, f, cap)?;
    }
    Ok(ev)
}

/// Replaces the cuts of `fm` (function `f`, longest duration `hi`) by the lower convex hull
/// of a grid of its energy plus every point seen.
fn convexify(fm: &mut FreeMove, f: &mut MoveFn, hi: f64) -> Result<(), CellError> {
    let lo = f.t_min;
    let mut pts = std::mem::take(&mut fm.points);
    for i in 0..HULL_GRID {
        let t = lo + (hi - lo) * i as f64 / (HULL_GRID - 1) as f64;
        pts.push((t, f.energy(t)?.0));
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-12 * a.0.abs());
    // Andrew's monotone chain, lower half.
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            if cross <= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    fm.convex = false;
    fm.points = pts;
    fm.cuts = hull
        .windows(2)
        .map(|w| Cut {
            t: w[0].0,
            e: w[0].1,
            g: (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
        })
        .collect();
    if fm.cuts.is_empty() {
        fm.cuts.push(Cut {
            t: hull[0].0,
            e: hull[0].1,
            g: 0.0,
        });
    }
    Ok(())
}
