//! A program's whole study, as `robot-energy program` runs it: the fastest cycle, the
//! energy at the fastest timing, the energy-optimal timing at the line's cycle time, and the
//! Pareto front of cycle time against energy. The CLI and the Python bindings both call
//! [`study`]; [`crate::report::program_json`] is its JSON document.

use super::optimize::Optimizer;
use super::{Cell, CellError, CellReport, Optimized, ParetoPoint, Program};

/// The Pareto front spans the fastest cycle to where the drive energy stops falling, at most
/// this many times the fastest cycle (or the line's cycle time if longer).
pub const PARETO_SPAN: f64 = 3.0;

/// Fewest and most points of the Pareto front.
pub const PARETO_POINTS: core::ops::RangeInclusive<usize> = 2..=200;

/// What [`study`] finds.
#[derive(Clone, Debug)]
pub struct Study {
    /// Model kind per robot (`generated` or `numeric`), in program order.
    pub kinds: Vec<&'static str>,
    /// Shortest cycle: every move at its shortest feasible duration, s.
    pub fastest_cycle: f64,
    /// The cell at the fastest timing (stretched to the cycle time, when one is given).
    pub fastest: CellReport,
    /// The energy-optimal timing at the program's cycle time (`None` without one).
    pub optimized: Option<Optimized>,
    /// Cycle time against least energy, from the fastest cycle on.
    pub pareto: Vec<ParetoPoint>,
    /// Every cabinet's auxiliary power together, W.
    pub auxiliary_w: f64,
    /// The longest cycle time the Pareto front may reach, s.
    pub pareto_limit_s: f64,
}

impl Study {
    /// Energy saved by the optimised timing against the fastest one: joules and percent.
    pub fn saving(&self) -> Option<(f64, f64)> {
        self.optimized.as_ref().map(|o| {
            let s = self.fastest.total_j - o.report.total_j;
            (s, 100.0 * s / self.fastest.total_j)
        })
    }
}

/// Runs the study of `program` with a Pareto front of `pareto_points` points (in
/// [`PARETO_POINTS`]). A cycle time shorter than the fastest cycle is
/// [`CellError::Infeasible`], with the shortfall in the message.
pub fn study(program: &Program, pareto_points: usize) -> Result<Study, CellError> {
    study_on(program, pareto_points, crate::parallel::default_threads())
}

/// [`study`] with the moves evaluated on up to `threads` threads (the same numbers for any
/// count, see [`Cell::with_threads`]).
pub fn study_on(
    program: &Program,
    pareto_points: usize,
    threads: usize,
) -> Result<Study, CellError> {
    if !PARETO_POINTS.contains(&pareto_points) {
        return Err(CellError::BadTiming(format!(
            "the Pareto front needs {} to {} points, got {pareto_points}",
            PARETO_POINTS.start(),
            PARETO_POINTS.end()
        )));
    }
    let handles = program.models();
    let models: Vec<&(dyn crate::RobotDynamics + Sync)> = handles.iter().map(|h| h.get()).collect();
    let mut cell = Cell::with_threads(program, &models, threads)?;
    let fastest_cycle = cell.fastest_timing(None)?.cycle_time;
    if let Some(c) = program.cycle_time
        && c < fastest_cycle
    {
        return Err(CellError::Infeasible(format!(
            "the cycle time {c} s is shorter than the fastest cycle {fastest_cycle:.4} s by \
             {:.4} s (every move at its shortest feasible duration)",
            fastest_cycle - c
        )));
    }
    let fastest_timing = cell.fastest_timing(program.cycle_time)?;
    let fastest = cell.evaluate(&fastest_timing)?;
    let mut opt = Optimizer::new(&mut cell)?;
    let optimized = match program.cycle_time {
        Some(c) => Some(opt.optimize(c)?),
        None => None,
    };
    let pareto_limit_s = program
        .cycle_time
        .unwrap_or(0.0)
        .max(PARETO_SPAN * fastest_cycle);
    let pareto = opt.pareto(pareto_points, pareto_limit_s)?;
    let auxiliary_w = opt.cell().auxiliary_power();
    Ok(Study {
        kinds: handles.iter().map(|h| h.kind()).collect(),
        fastest_cycle,
        fastest,
        optimized,
        pareto,
        auxiliary_w,
        pareto_limit_s,
    })
}
