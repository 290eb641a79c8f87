//! Robot programs from Python: `robot_energy.run_program(file)`, the command line's
//! `program` (docs/program-format.md): a cell's energy at the fastest timing, the
//! energy-optimal timing at the line's cycle time, and the Pareto front.

use energy::program::study::{Study, study};
use pyo3::prelude::*;
use serde_json::Value;

use crate::errors::{self, guard};
use crate::report::to_py;

/// A program's study: fastest cycle, optimised timing, Pareto front.
#[pyclass(frozen, module = "robot_energy")]
pub struct ProgramResult {
    study: Study,
    doc: Value,
}

#[pymethods]
impl ProgramResult {
    /// Shortest cycle (every move at its shortest feasible duration), s.
    #[getter]
    fn fastest_cycle_s(&self) -> f64 {
        self.study.fastest_cycle
    }
    /// The cell's total energy (drives plus every cabinet) at the fastest timing, J.
    #[getter]
    fn fastest_total_j(&self) -> f64 {
        self.study.fastest.total_j
    }
    /// The total energy at the energy-optimal timing for the program's cycle time, J (None
    /// without a cycle time).
    #[getter]
    fn optimized_total_j(&self) -> Option<f64> {
        self.study.optimized.as_ref().map(|o| o.report.total_j)
    }
    /// Energy the optimised timing saves against the fastest, J (None without a cycle time).
    #[getter]
    fn saving_j(&self) -> Option<f64> {
        self.study.saving().map(|s| s.0)
    }
    /// The Pareto front: (cycle time s, total energy J) pairs from the fastest cycle on.
    #[getter]
    fn pareto(&self) -> Vec<(f64, f64)> {
        self.study
            .pareto
            .iter()
            .map(|p| (p.cycle_time_s, p.total_j))
            .collect()
    }
    /// The command line's `program --json` document as a dict (moves, waits, certificate).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc)
    }
    fn __repr__(&self) -> String {
        format!(
            "ProgramResult(fastest_cycle_s={}, fastest_total_j={}, optimized_total_j={})",
            self.study.fastest_cycle,
            self.study.fastest.total_j,
            self.optimized_total_j()
                .map_or("None".into(), |x| format!("{x}"))
        )
    }
}

/// Loads the program at `file` (str or os.PathLike; robot paths in it are relative to its
/// directory) and runs the command line's `program` study with a Pareto front of
/// `pareto_points` points (2 to 200).
///
/// Raises SpecError (a program file with errors, located), InfeasibleError (a cycle time
/// shorter than the fastest cycle, or a move no duration makes feasible), InputError.
#[pyfunction]
#[pyo3(signature = (file, *, pareto_points=20))]
pub fn run_program(
    py: Python<'_>,
    file: &Bound<'_, PyAny>,
    pareto_points: usize,
) -> PyResult<ProgramResult> {
    let path: String = py
        .import("os")?
        .call_method1("fspath", (file,))
        .and_then(|p| p.extract())
        .map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "run_program: expected the path of a program file (str or os.PathLike)",
            )
        })?;
    guard(|| {
        let program =
            energy::program::load(std::path::Path::new(&path)).map_err(|e| errors::spec(py, &e))?;
        let s = py
            .detach(|| study(&program, pareto_points))
            .map_err(|e| match e {
                energy::program::CellError::Infeasible(m) => {
                    errors::InfeasibleError::new_err(format!("error: infeasible: {m}"))
                }
                other => errors::input(format!("error: {other}")),
            })?;
        let doc = energy::report::program_json(&program, &s);
        Ok(ProgramResult { study: s, doc })
    })
}
