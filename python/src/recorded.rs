//! Recorded motions from Python: `Robot.energy_recorded(log.csv)`, the command line's
//! `energy --trajectory` (docs/recorded-format.md), with the model's power trace as numpy
//! arrays and the comparison with the log's measured columns.

use energy::recorded::energy::RecordedEnergy;
use energy::recorded::{self, RecordedMotion, RecordedOptions};
use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::errors::{self, guard};
use crate::report::{EnergyResult, Tags, to_py};
use crate::robot::Robot;

/// The energy of a recorded motion, its power trace and its comparison with the log.
#[pyclass(frozen, module = "robot_energy")]
pub struct RecordedResult {
    energy: RecordedEnergy,
    doc: Value,
    tags: Tags,
}

#[pymethods]
impl RecordedResult {
    /// The energy report of the recorded motion (the `energy` keys; profile "recorded").
    #[getter]
    fn report(&self) -> EnergyResult {
        EnergyResult {
            report: self.energy.report.clone(),
            tags: self.tags.clone(),
        }
    }
    /// Shorthand for report.energy_j: the drives' input energy, J.
    #[getter]
    fn energy_j(&self) -> f64 {
        self.energy.report.energy_j
    }
    /// Sample times, s, shape (samples,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.energy.trace.iter().map(|p| p.t).collect();
        numpy::PyArray1::from_vec(py, v)
    }
    /// The model's electrical power per sample (drives after the policy and supply, plus the
    /// cabinet's auxiliary power), W: what a `power_w` column measures.
    #[getter]
    fn power_w<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.energy.trace.iter().map(|p| p.total_w).collect();
        numpy::PyArray1::from_vec(py, v)
    }
    /// Tool centre point speed per sample, m/s.
    #[getter]
    fn tcp_speed_mps<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.energy.trace.iter().map(|p| p.tcp_speed_mps).collect();
        numpy::PyArray1::from_vec(py, v)
    }
    /// The comparison with the log's measured columns (torque, current, power; each None
    /// when the log has no such column), as in the command line's JSON `comparison`.
    #[getter]
    fn comparison<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["comparison"])
    }
    /// The command line's `energy --trajectory FILE --json` document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc)
    }
    fn __repr__(&self) -> String {
        format!(
            "RecordedResult(robot={:?}, samples={}, energy_j={})",
            self.tags.robot,
            self.energy.trace.len(),
            self.energy.report.energy_j
        )
    }
}

/// Reads the log at `path` and evaluates it on `robot` (see `Robot.energy_recorded`).
pub fn run(
    py: Python<'_>,
    robot: &Robot,
    path: &str,
    window: usize,
    opts: energy::energy::EnergyOptions,
) -> PyResult<RecordedResult> {
    let m = robot.model.get();
    let names = recorded::joint_names(m);
    let ropts = RecordedOptions {
        window,
        ..Default::default()
    };
    let (motion, energy): (RecordedMotion, RecordedEnergy) = guard(|| {
        py.detach(|| {
            let motion = recorded::load(std::path::Path::new(path), &names, &ropts)
                .map_err(|e| e.to_string())?;
            let energy =
                recorded::energy::evaluate(m, &motion, &opts).map_err(|e| format!("error: {e}"))?;
            Ok::<_, String>((motion, energy))
        })
        .map_err(errors::input)
    })?;
    let mut doc = energy::report::recorded_json(&energy, &motion, path);
    doc["robot"] = json!(robot.robot.name);
    doc["model"] = json!(robot.model.kind());
    Ok(RecordedResult {
        energy,
        doc,
        tags: Tags {
            robot: robot.robot.name.clone(),
            model: robot.model.kind(),
            profile: "recorded",
        },
    })
}
