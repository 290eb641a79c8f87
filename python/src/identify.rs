//! Identification and excitation from Python: `Robot.identify(logs, ...)` is the command
//! line's `identify <robot> <log.csv>... --out calibrated.yaml --json` and `Robot.excite(...)`
//! its `excite --json` (docs/identification.md), through the library
//! (`robot_energy::identify`) and its documents (`robot_energy::report`).

use std::path::{Path, PathBuf};

use energy::identify::excite::{Excitation, ExciteOptions, excite};
use energy::identify::{self, IdentifyOptions, files};
use energy::recorded::{self, RecordedMotion, RecordedOptions};
use numpy::ndarray::Ix2;
use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::errors::{self, guard};
use crate::report::to_py;
use crate::robot::{Model, Robot};

/// An `InputError` with the library's message (which may carry its own `error: `).
fn input(message: impl std::fmt::Display) -> PyErr {
    let m = message.to_string();
    errors::input(m.strip_prefix("error: ").unwrap_or(&m))
}

/// A path argument (str or os.PathLike) as a string, named `what` in the error.
pub fn path_arg(py: Python<'_>, v: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    py.import("os")?
        .call_method1("fspath", (v,))
        .and_then(|p| p.extract())
        .map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "{what}: expected a path (str or os.PathLike)"
            ))
        })
}

/// Writes `bytes` to `out` the way the command line writes its outputs: staged beside the
/// target and moved into place, never over one of `inputs`.
fn write_output(out: &str, inputs: &[&Path], bytes: &[u8]) -> Result<(), String> {
    let (mut set, name) =
        energy::output::OutputSet::for_file(Path::new(out)).map_err(|e| e.to_string())?;
    for i in inputs {
        set.protect(i);
    }
    set.write(&name, bytes).map_err(|e| e.to_string())?;
    set.commit().map(|_| ()).map_err(|e| e.to_string())
}

/// The identification of a robot from recorded motions: the calibrated description and the
/// report (the command line's `identify --json`, key for key).
#[pyclass(frozen, module = "robot_energy")]
pub struct IdentificationResult {
    doc: Value,
    yaml: String,
    urdf: Option<String>,
    calibrated: robot_spec::Robot,
}

#[pymethods]
impl IdentificationResult {
    /// Every parameter, each a dict: name, kind, joint (1-based or None), nominal, value,
    /// std (in the parameter's unit), identified, sources, regrouping.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["parameters"])
    }
    /// The torque/current fit (rows, iterations, condition_number, signals), or None
    /// without torque or current columns.
    #[getter]
    fn rigid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["rigid"])
    }
    /// The drive-loss fit from `power_w` (rows, iterations, condition_number, rmse_w in W),
    /// or None without a power column.
    #[getter]
    fn power<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["power"])
    }
    /// The physical-consistency step (misfit in standard deviations, adjusted links), or
    /// None.
    #[getter]
    fn consistency<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["consistency"])
    }
    /// Per log: file, held_out, and the residual RMSEs (N m, A, W) and energy difference (J)
    /// of the nominal and the calibrated robot.
    #[getter]
    fn logs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["logs"])
    }
    /// What the identification could not determine or left nominal, as sentences.
    #[getter]
    fn notes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc["notes"])
    }
    /// The calibrated robot description (YAML text, what `out` receives).
    #[getter]
    fn yaml(&self) -> &str {
        &self.yaml
    }
    /// The calibrated URDF of an arm whose joints come from a URDF (what `out_urdf`
    /// receives; the YAML names it), or None for a DH robot.
    #[getter]
    fn urdf(&self) -> Option<&str> {
        self.urdf.as_deref()
    }
    /// Where the calibrated description was written, or None.
    #[getter]
    fn out(&self) -> Option<&str> {
        self.doc["out"].as_str()
    }
    /// Where the calibrated URDF was written (beside `out`, with its stem), or None.
    #[getter]
    fn out_urdf(&self) -> Option<&str> {
        self.doc["out_urdf"].as_str()
    }
    /// The calibrated robot, on the numeric model (as `Robot.load` of the written file).
    fn robot(&self) -> Robot {
        Robot {
            model: Model::Numeric(Box::new(robot_spec::numeric::NumericModel::new(
                self.calibrated.clone(),
            ))),
            source: self.doc["out"]
                .as_str()
                .unwrap_or("<calibrated>")
                .to_owned(),
            robot: self.calibrated.clone(),
        }
    }
    /// The command line's `identify --json` document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc)
    }
    fn __repr__(&self) -> String {
        let n = self.doc["parameters"].as_array().map_or(0, Vec::len);
        let identified = self.doc["parameters"].as_array().map_or(0, |p| {
            p.iter().filter(|p| p["identified"] == json!(true)).count()
        });
        format!(
            "IdentificationResult(robot={}, parameters={n}, identified={identified})",
            self.doc["robot"]
        )
    }
}

/// The options of `Robot.identify`, as the command line's.
pub struct IdentifyArgs {
    pub logs: Vec<String>,
    pub holdout: Option<String>,
    pub out: Option<String>,
    pub window: usize,
    pub max_samples: usize,
    pub stride: usize,
    pub regen: energy::energy::Regen,
    pub seed: u64,
    pub min_speed: f64,
}

/// `Robot.identify`: the command line's `identify` run.
pub fn run_identify(
    py: Python<'_>,
    robot: &Robot,
    a: &IdentifyArgs,
) -> PyResult<IdentificationResult> {
    let r = &robot.robot;
    if a.logs.is_empty() {
        return Err(input("identify: give at least one log"));
    }
    if !(1..=1000).contains(&a.stride) {
        return Err(input(format!(
            "stride: every N-th sample with N in 1..=1000, got {}",
            a.stride
        )));
    }
    if !(a.min_speed.is_finite() && a.min_speed >= 0.0) {
        return Err(input(format!(
            "min_speed: a speed >= 0 rad/s, got {}",
            a.min_speed
        )));
    }
    // As the command line (src/cli/identify.rs): an arm whose joints come from a URDF is
    // written as a URDF of its chain beside the YAML that names it.
    let referenced = files::referenced_urdf(Path::new(&robot.source));
    let mut inputs: Vec<PathBuf> = a.logs.iter().chain(&a.holdout).map(PathBuf::from).collect();
    inputs.push(PathBuf::from(&robot.source));
    inputs.extend(referenced);
    let urdf_name = files::urdf_name_beside(
        a.out
            .as_deref()
            .and_then(|o| Path::new(o).file_name())
            .and_then(|n| n.to_str())
            .unwrap_or("calibrated.yaml"),
    );
    let out_urdf: Option<PathBuf> = match &a.out {
        Some(o) if r.has_joint_frames() => Some(Path::new(o).with_file_name(&urdf_name)),
        _ => None,
    };
    if let Some(out) = &a.out {
        for i in &inputs {
            for (w, what) in [
                (Some(Path::new(out)), "that file"),
                (out_urdf.as_deref(), "the URDF written beside it"),
            ] {
                let Some(w) = w else { continue };
                if let (Ok(x), Ok(y)) = (std::fs::canonicalize(w), std::fs::canonicalize(i))
                    && x == y
                {
                    return Err(input(format!(
                        "out {out}: {what}, {}, is an input of this run; choose another file",
                        w.display()
                    )));
                }
            }
        }
    }
    let names: Vec<String> = r.joints.iter().map(|j| j.name.clone()).collect();
    let ropts = RecordedOptions {
        window: a.window,
        max_samples: a.max_samples,
    };
    let opts = IdentifyOptions {
        payload: None,
        regen: a.regen,
        stride: a.stride,
        seed: a.seed,
        min_speed: a.min_speed,
    };
    let (doc, yaml, urdf, calibrated) = guard(|| {
        py.detach(|| {
            let load = |p: &str| -> Result<RecordedMotion, String> {
                recorded::load(Path::new(p), &names, &ropts).map_err(|e| e.to_string())
            };
            let logs: Vec<RecordedMotion> =
                a.logs.iter().map(|p| load(p)).collect::<Result<_, _>>()?;
            let holdout = match &a.holdout {
                Some(p) => Some((p.as_str(), load(p)?)),
                None => None,
            };
            let pairs: Vec<(&str, &RecordedMotion)> =
                a.logs.iter().map(String::as_str).zip(logs.iter()).collect();
            let id = identify::identify(r, &pairs, holdout.as_ref().map(|(n, m)| (*n, m)), &opts)
                .map_err(|e| e.to_string())?;
            let (yaml, urdf) = identify::yaml::write_with_urdf(
                &id.robot,
                &identify::notes(&id, &robot.source),
                &urdf_name,
            )?;
            let shown = a.out.as_deref().unwrap_or("<calibrated>");
            let calibrated = files::load_written(&yaml, urdf.as_deref(), &urdf_name, shown)
                .map_err(|e| {
                    format!(
                        "the calibrated description does not validate (a bug, please report):\n{e}"
                    )
                })?;
            let mut doc = energy::report::identification_json(&id);
            doc["robot"] = json!(r.name);
            doc["nominal"] = json!(robot.source);
            doc["out"] = json!(a.out);
            doc["out_urdf"] = json!(out_urdf.as_ref().map(|p| p.display().to_string()));
            Ok::<_, String>((doc, yaml, urdf, calibrated))
        })
        .map_err(input)
    })?;
    if let Some(out) = &a.out {
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        // The URDF first: the YAML names it, so it is never in place without it.
        if let (Some(u), Some(path)) = (&urdf, &out_urdf) {
            write_output(&path.display().to_string(), &inputs, u.as_bytes()).map_err(input)?;
        }
        write_output(out, &inputs, yaml.as_bytes()).map_err(input)?;
    }
    Ok(IdentificationResult {
        doc,
        yaml,
        urdf,
        calibrated,
    })
}

/// A periodic excitation motion: its samples as numpy arrays and the command line's
/// `excite --json` document.
#[pyclass(frozen, module = "robot_energy")]
pub struct ExcitationResult {
    doc: Value,
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    n: usize,
}

#[pymethods]
impl ExcitationResult {
    /// Sample times, s, shape (samples,): `periods` periods at `rate` Hz, both ends included
    /// (the written CSV's rows).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, &self.t)
    }
    /// Joint angles, rad, shape (samples, dof).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::arrays::array(py, Ix2(self.t.len(), self.n), self.q.clone())
    }
    /// Joint speeds, rad/s, shape (samples, dof).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::arrays::array(py, Ix2(self.t.len(), self.n), self.qd.clone())
    }
    /// Joint accelerations, rad/s^2, shape (samples, dof).
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::arrays::array(py, Ix2(self.t.len(), self.n), self.qdd.clone())
    }
    /// Period of the motion, s.
    #[getter]
    fn period_s(&self) -> f64 {
        self.doc["period_s"].as_f64().unwrap_or(f64::NAN)
    }
    /// Condition number of the column-normalised base regressor on the motion (lower is
    /// better).
    #[getter]
    fn condition_number(&self) -> f64 {
        self.doc["condition_number"].as_f64().unwrap_or(f64::NAN)
    }
    /// Base parameters of the torque model the motion excites.
    #[getter]
    fn base_parameters(&self) -> u64 {
        self.doc["base_parameters"].as_u64().unwrap_or(0)
    }
    /// Where the CSV was written, or None.
    #[getter]
    fn out(&self) -> Option<&str> {
        self.doc["out"].as_str()
    }
    /// The command line's `excite --json` document as a dict (period, harmonics, condition
    /// numbers, the Fourier coefficients `q0` in rad and `a`, `b` in rad/s).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.doc)
    }
    fn __repr__(&self) -> String {
        format!(
            "ExcitationResult(robot={}, period_s={}, samples={}, condition_number={})",
            self.doc["robot"],
            self.doc["period_s"],
            self.t.len(),
            self.doc["condition_number"]
        )
    }
}

/// The options of `Robot.excite`, as the command line's.
pub struct ExciteArgs {
    pub duration: f64,
    pub harmonics: usize,
    pub seed: u64,
    pub iterations: usize,
    pub rate: f64,
    pub periods: usize,
    pub out: Option<String>,
}

/// The samples of `e` the CSV holds: `t_i = i / rate`, `i = 0 ..= round(T periods rate)`.
fn samples(e: &Excitation, rate: f64, periods: usize) -> [Vec<f64>; 4] {
    let n = e.q0.len();
    let count = (e.period * periods as f64 * rate).round() as usize + 1;
    let (mut t, mut q, mut qd, mut qdd) = (
        Vec::with_capacity(count),
        vec![0.0; count * n],
        vec![0.0; count * n],
        vec![0.0; count * n],
    );
    for i in 0..count {
        let ti = i as f64 / rate;
        let r = i * n..(i + 1) * n;
        e.eval(ti, &mut q[r.clone()], &mut qd[r.clone()], &mut qdd[r]);
        t.push(ti);
    }
    [t, q, qd, qdd]
}

/// `Robot.excite`: the command line's `excite` run.
pub fn run_excite(py: Python<'_>, robot: &Robot, a: &ExciteArgs) -> PyResult<ExcitationResult> {
    if !(a.rate.is_finite() && a.rate > 0.0 && a.rate <= 100_000.0) {
        return Err(input(format!(
            "rate: the sample rate must be in (0, 100000] Hz, got {}",
            a.rate
        )));
    }
    if !(1..=100).contains(&a.periods) {
        return Err(input(format!(
            "periods: 1 to 100 periods, got {}",
            a.periods
        )));
    }
    if a.iterations > 100_000 {
        return Err(input(format!(
            "iterations: at most 100000 candidates, got {}",
            a.iterations
        )));
    }
    let count = a.duration * a.periods as f64 * a.rate;
    if !(count <= recorded::MAX_RECORDED_SAMPLES as f64) {
        return Err(input(format!(
            "duration, periods, rate: {count} samples exceed the {} a log may have",
            recorded::MAX_RECORDED_SAMPLES
        )));
    }
    let opts = ExciteOptions {
        period: a.duration,
        harmonics: a.harmonics,
        seed: a.seed,
        iterations: a.iterations,
        ..Default::default()
    };
    let r = &robot.robot;
    let (e, [t, q, qd, qdd]) = guard(|| {
        py.detach(|| {
            let e = excite(r, &opts)?;
            let s = samples(&e, a.rate, a.periods);
            Ok::<_, String>((e, s))
        })
        .map_err(input)
    })?;
    if let Some(out) = &a.out {
        let names: Vec<String> = r.joints.iter().map(|j| j.name.clone()).collect();
        let csv = e.csv(&names, a.rate, a.periods);
        write_output(out, &[Path::new(&robot.source)], csv.as_bytes()).map_err(input)?;
    }
    let names: Vec<String> = r.joints.iter().map(|j| j.name.clone()).collect();
    let mut doc = energy::report::excitation_json(&e, a.harmonics, &names);
    doc["robot"] = json!(r.name);
    doc["out"] = json!(a.out);
    Ok(ExcitationResult {
        doc,
        t,
        q,
        qd,
        qdd,
        n: r.dof(),
    })
}
