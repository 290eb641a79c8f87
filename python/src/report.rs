//! Results as Python objects: an energy report (the command line's `energy --json`, field
//! for field), sweep points, the optimum and the sweep with its columns as numpy arrays.
//! `to_dict()` of each is the command line's JSON document.

use energy::drive::Violation as RustViolation;
use energy::energy::EnergyReport;
use energy::report::{dc_link_name, energy_json, optimum_json, point_document};
use energy::sweep::{Objective, Optimum as RustOptimum, PAPER_DURATIONS, SweepPoint as RustPoint};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::{Value, json};

use crate::errors::{self, guard};
use crate::motion::Session;
use crate::robot::Robot;

/// A JSON value as Python objects (dicts, lists, floats, ints, str, bool, None), with
/// negative zeros written as zeros, as the command line prints them.
pub fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                let x = n.as_f64().unwrap_or(f64::NAN);
                let x = if x == 0.0 { 0.0 } else { x };
                x.into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A limit the motion exceeds.
#[pyclass(frozen, get_all, module = "robot_energy")]
#[derive(Clone)]
pub struct Violation {
    /// 1-based joint number.
    pub joint: usize,
    /// `voltage` (V), `current` (A), `motor_speed`, `joint_speed` (rad/s) or `joint_accel`
    /// (rad/s^2).
    pub kind: &'static str,
    /// The peak the motion needs, in the kind's unit.
    pub needed: f64,
    /// The limit, in the kind's unit.
    pub limit: f64,
}

#[pymethods]
impl Violation {
    fn __repr__(&self) -> String {
        format!(
            "Violation(joint={}, kind={:?}, needed={}, limit={})",
            self.joint, self.kind, self.needed, self.limit
        )
    }
}

impl Violation {
    fn of(v: &RustViolation) -> Violation {
        Violation {
            joint: v.joint + 1,
            kind: v.kind.name(),
            needed: v.needed,
            limit: v.limit,
        }
    }
}

/// The energy of one drive over the motion (J), and its peaks.
#[pyclass(frozen, get_all, module = "robot_energy")]
#[derive(Clone)]
pub struct DriveEnergy {
    /// 1-based joint number.
    pub joint: usize,
    /// False for a joint without a drive (an ideal torque source).
    pub driven: bool,
    /// int P_i dt at this drive's DC link, no regeneration policy, J.
    pub energy_j: f64,
    /// Copper loss, J.
    pub copper_j: f64,
    /// Motor friction plus gear loss, J.
    pub friction_j: f64,
    /// Gear loss (part of friction_j), J.
    pub gear_j: f64,
    /// Joint-side friction loss, J.
    pub joint_friction_j: f64,
    /// Inverter loss, J.
    pub inverter_j: f64,
    /// Mechanical work on the arm by this joint, J.
    pub mechanical_j: f64,
    /// Peak |i_q|, A.
    pub peak_current_a: f64,
    /// Peak phase voltage, V.
    pub peak_voltage_v: f64,
    /// Peak |tau_e|, N m.
    pub peak_torque_nm: f64,
    /// Peak rotor speed, rad/s.
    pub peak_motor_speed_radps: f64,
    /// Peak joint speed, rad/s.
    pub peak_joint_speed_radps: f64,
}

#[pymethods]
impl DriveEnergy {
    fn __repr__(&self) -> String {
        format!(
            "DriveEnergy(joint={}, energy_j={}, copper_j={}, friction_j={}, mechanical_j={}, peak_current_a={})",
            self.joint,
            self.energy_j,
            self.copper_j,
            self.friction_j,
            self.mechanical_j,
            self.peak_current_a
        )
    }
}

/// The energy of a motion (J), its breakdown, and whether the drives can do it: the command
/// line's energy report, field for field (docs/cli-json.md). `to_dict()` gives the same
/// document as `robot-energy energy --json`.
#[pyclass(frozen, module = "robot_energy")]
#[derive(Clone)]
pub struct EnergyResult {
    pub report: EnergyReport,
    pub tags: Tags,
}

/// What every result of one call names: the robot, its model and the profile.
#[derive(Clone)]
pub struct Tags {
    pub robot: String,
    pub model: &'static str,
    pub profile: &'static str,
}

impl Tags {
    /// The tags of `robot` under `session`.
    pub fn of(robot: &Robot, session: &Session) -> Tags {
        Tags {
            robot: robot.robot.name.clone(),
            model: robot.model.kind(),
            profile: session.profile.name(),
        }
    }
}

impl EnergyResult {
    /// The result of `report` on `robot` under `session`.
    pub fn new(report: EnergyReport, robot: &Robot, session: &Session) -> EnergyResult {
        EnergyResult {
            report,
            tags: Tags::of(robot, session),
        }
    }

    /// The document, without the `robot`, `model` and `profile` tags.
    pub fn json(&self) -> Value {
        energy_json(&self.report)
    }

    /// The document with the tags, as `energy --json`.
    pub fn tagged_json(&self) -> Value {
        let mut v = self.json();
        v["robot"] = json!(self.tags.robot);
        v["model"] = json!(self.tags.model);
        v["profile"] = json!(self.tags.profile);
        v
    }
}

#[pymethods]
impl EnergyResult {
    /// Robot name.
    #[getter]
    fn robot(&self) -> &str {
        &self.tags.robot
    }
    /// `generated` or `numeric`.
    #[getter]
    fn model(&self) -> &str {
        self.tags.model
    }
    /// `trapezoid`, `scurve` or `quintic`.
    #[getter]
    fn profile(&self) -> &str {
        self.tags.profile
    }
    /// Duration T, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.report.duration_s
    }
    /// `net`, `none`, or the regeneration efficiency as a number in a string.
    #[getter]
    fn regen(&self) -> String {
        self.report.regen.label()
    }
    /// `shared` or `per_drive`: where the regeneration policy acted.
    #[getter]
    fn dc_link(&self) -> &'static str {
        dc_link_name(self.report.dc_link)
    }
    /// Energy drawn from the grid by the drives (paper Eq. 18 for `net`), J.
    #[getter]
    fn energy_j(&self) -> f64 {
        self.report.energy_j
    }
    /// Copper loss, J.
    #[getter]
    fn copper_j(&self) -> f64 {
        self.report.copper_j
    }
    /// Motor friction plus gear loss, J.
    #[getter]
    fn friction_j(&self) -> f64 {
        self.report.friction_j
    }
    /// Gear loss (part of friction_j), J.
    #[getter]
    fn gear_j(&self) -> f64 {
        self.report.gear_j
    }
    /// Joint-side friction loss, J.
    #[getter]
    fn joint_friction_j(&self) -> f64 {
        self.report.joint_friction_j
    }
    /// Inverter conduction and switching loss, J.
    #[getter]
    fn inverter_j(&self) -> f64 {
        self.report.inverter_j
    }
    /// Supply (rectifier) loss, J.
    #[getter]
    fn supply_j(&self) -> f64 {
        self.report.supply_j
    }
    /// Regenerated energy burnt in the brake chopper (regenerated_j - recovered_j), J.
    #[getter]
    fn chopper_j(&self) -> f64 {
        self.report.chopper_j
    }
    /// The arm's change of kinetic plus potential energy, J.
    #[getter]
    fn mechanical_j(&self) -> f64 {
        self.report.mechanical_j
    }
    /// Braking energy the drives feed back to the DC link (positive), J.
    #[getter]
    fn regenerated_j(&self) -> f64 {
        self.report.regenerated_j
    }
    /// The part of regenerated_j the policy credits, J.
    #[getter]
    fn recovered_j(&self) -> f64 {
        self.report.recovered_j
    }
    /// Cabinet auxiliary power times T, J.
    #[getter]
    fn auxiliary_j(&self) -> f64 {
        self.report.auxiliary_j
    }
    /// energy_j + auxiliary_j, J.
    #[getter]
    fn total_j(&self) -> f64 {
        self.report.total_j
    }
    /// Estimated absolute quadrature error of energy_j, J.
    #[getter]
    fn error_estimate_j(&self) -> f64 {
        self.report.error_estimate_j
    }
    /// Peak tool centre point speed, m/s.
    #[getter]
    fn tcp_speed_max_mps(&self) -> f64 {
        self.report.tcp_speed_max_mps
    }
    /// Time-averaged tool centre point speed, m/s.
    #[getter]
    fn tcp_speed_mean_mps(&self) -> f64 {
        self.report.tcp_speed_mean_mps
    }
    /// True when no voltage, current, speed or acceleration limit is exceeded.
    #[getter]
    fn feasible(&self) -> bool {
        self.report.feasible
    }
    /// `feasible`, or the violations as one line of text.
    #[getter]
    fn reason(&self) -> String {
        self.report.reason()
    }
    /// The limits exceeded.
    #[getter]
    fn violations(&self) -> Vec<Violation> {
        self.report.violations.iter().map(Violation::of).collect()
    }
    /// Per drive, base to tool.
    #[getter]
    fn drives(&self) -> Vec<DriveEnergy> {
        self.report
            .drives
            .iter()
            .map(|d| DriveEnergy {
                joint: d.joint + 1,
                driven: d.driven,
                energy_j: d.energy_j,
                copper_j: d.copper_j,
                friction_j: d.friction_j,
                gear_j: d.gear_j,
                joint_friction_j: d.joint_friction_j,
                inverter_j: d.inverter_j,
                mechanical_j: d.mechanical_j,
                peak_current_a: d.peak_current_a,
                peak_voltage_v: d.peak_voltage_v,
                peak_torque_nm: d.peak_torque_nm,
                peak_motor_speed_radps: d.peak_motor_speed,
                peak_joint_speed_radps: d.peak_joint_speed,
            })
            .collect()
    }
    /// Inverse-dynamics evaluations the quadrature spent.
    #[getter]
    fn evaluations(&self) -> usize {
        self.report.evaluations
    }

    /// The command line's `energy --json` document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.tagged_json())
    }

    fn __repr__(&self) -> String {
        format!(
            "EnergyResult(robot={:?}, duration_s={}, energy_j={}, total_j={}, feasible={})",
            self.tags.robot,
            self.report.duration_s,
            self.report.energy_j,
            self.report.total_j,
            if self.report.feasible {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// One duration of a sweep: its report, or none when no trajectory exists.
#[pyclass(frozen, get_all, module = "robot_energy")]
#[derive(Clone)]
pub struct SweepPoint {
    /// Duration, s.
    pub duration_s: f64,
    /// Whether the motion is feasible at this duration.
    pub feasible: bool,
    /// `feasible`, or why not.
    pub reason: String,
    /// The energy report, or None when no trajectory exists at this duration.
    pub report: Option<EnergyResult>,
}

fn point_json(p: &SweepPoint) -> Value {
    point_document(
        p.duration_s,
        p.report.as_ref().map(|r| &r.report),
        p.feasible,
        &p.reason,
    )
}

#[pymethods]
impl SweepPoint {
    /// The point as in the command line's `sweep --json` `points`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &point_json(self))
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepPoint(duration_s={}, feasible={}, energy_j={})",
            self.duration_s,
            if self.feasible { "True" } else { "False" },
            self.report
                .as_ref()
                .map_or("None".into(), |r| format!("{}", r.report.energy_j))
        )
    }
}

/// The energy-optimal timing.
#[pyclass(frozen, module = "robot_energy")]
#[derive(Clone)]
pub struct Optimum {
    /// The optimal duration, s.
    #[pyo3(get)]
    pub duration_s: f64,
    /// The acceleration fraction used (None for quintic or limit-derived timing).
    #[pyo3(get)]
    pub accel_fraction: Option<f64>,
    /// The minimised field: `total_j` or `energy_j`.
    #[pyo3(get)]
    pub objective: &'static str,
    /// Shortest feasible duration in the interval, s (None when none is feasible).
    #[pyo3(get)]
    pub min_feasible_duration_s: Option<f64>,
    /// The searched interval, s (or fractions, for the acceleration optimum).
    #[pyo3(get)]
    pub interval: (f64, f64),
    /// Energy evaluations spent.
    #[pyo3(get)]
    pub evaluations: usize,
    /// The energy report at the optimum.
    #[pyo3(get)]
    pub report: EnergyResult,
    /// The library's optimum, for the JSON document.
    inner: RustOptimum,
}

impl Optimum {
    fn of(o: &RustOptimum, tags: &Tags) -> Optimum {
        let report = EnergyResult {
            report: o.report.clone(),
            tags: tags.clone(),
        };
        Optimum {
            duration_s: o.duration_s,
            accel_fraction: o.accel_fraction,
            objective: o.objective.field(),
            min_feasible_duration_s: o.min_feasible_duration_s,
            interval: (o.interval[0], o.interval[1]),
            evaluations: o.evaluations,
            report,
            inner: o.clone(),
        }
    }

    fn json(&self) -> Value {
        optimum_json(&self.inner)
    }
}

#[pymethods]
impl Optimum {
    /// The optimum as in the command line's `sweep --json` `optimum`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.json())
    }

    fn __repr__(&self) -> String {
        format!(
            "Optimum(duration_s={}, objective={:?}, {}={})",
            self.duration_s,
            self.objective,
            self.objective,
            if self.objective == "total_j" {
                self.report.report.total_j
            } else {
                self.report.report.energy_j
            }
        )
    }
}

/// Energy against duration and the optimal duration: the command line's `sweep`. Columns
/// (`duration_s`, `energy_j`, ...) are numpy arrays over the points, NaN where a point has
/// no trajectory; `to_dict()` is `sweep --json`.
#[pyclass(frozen, module = "robot_energy")]
pub struct SweepResult {
    tags: Tags,
    regen: String,
    points: Vec<SweepPoint>,
    optimum: Option<Optimum>,
    optimum_error: Option<String>,
    accel_optimum: Option<Optimum>,
}

/// The report fields that are columns of a sweep.
const COLUMNS: &[(&str, fn(&EnergyReport) -> f64)] = &[
    ("energy_j", |r| r.energy_j),
    ("copper_j", |r| r.copper_j),
    ("friction_j", |r| r.friction_j),
    ("gear_j", |r| r.gear_j),
    ("joint_friction_j", |r| r.joint_friction_j),
    ("inverter_j", |r| r.inverter_j),
    ("supply_j", |r| r.supply_j),
    ("chopper_j", |r| r.chopper_j),
    ("mechanical_j", |r| r.mechanical_j),
    ("regenerated_j", |r| r.regenerated_j),
    ("recovered_j", |r| r.recovered_j),
    ("auxiliary_j", |r| r.auxiliary_j),
    ("total_j", |r| r.total_j),
    ("error_estimate_j", |r| r.error_estimate_j),
    ("tcp_speed_max_mps", |r| r.tcp_speed_max_mps),
    ("tcp_speed_mean_mps", |r| r.tcp_speed_mean_mps),
];

#[pymethods]
impl SweepResult {
    /// Robot name.
    #[getter]
    fn robot(&self) -> &str {
        &self.tags.robot
    }
    /// `generated` or `numeric`.
    #[getter]
    fn model(&self) -> &str {
        self.tags.model
    }
    /// The velocity profile.
    #[getter]
    fn profile(&self) -> &str {
        self.tags.profile
    }
    /// The regeneration policy.
    #[getter]
    fn regen(&self) -> &str {
        &self.regen
    }
    /// `algebraic` (the energy evaluator).
    #[getter]
    fn method(&self) -> &'static str {
        "algebraic"
    }
    /// One point per duration, in the order given.
    #[getter]
    fn points(&self) -> Vec<SweepPoint> {
        self.points.clone()
    }
    /// The optimal duration, or None (see optimum_error).
    #[getter]
    fn optimum(&self) -> Option<Optimum> {
        self.optimum.clone()
    }
    /// Why there is no optimum, or None.
    #[getter]
    fn optimum_error(&self) -> Option<String> {
        self.optimum_error.clone()
    }
    /// The optimal acceleration fraction at the optimal duration (optimize_accel=True).
    #[getter]
    fn accel_optimum(&self) -> Option<Optimum> {
        self.accel_optimum.clone()
    }
    /// Durations, s.
    #[getter]
    fn duration_s<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let v: Vec<f64> = self.points.iter().map(|p| p.duration_s).collect();
        numpy::PyArray1::from_vec(py, v)
    }
    /// Feasibility of each point.
    #[getter]
    fn feasible<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<bool>> {
        let v: Vec<bool> = self.points.iter().map(|p| p.feasible).collect();
        numpy::PyArray1::from_vec(py, v)
    }

    /// The column `name` (a report field such as `energy_j`, `total_j`,
    /// `tcp_speed_mean_mps`) over the points, NaN where a point has no trajectory.
    fn column<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let Some((_, f)) = COLUMNS.iter().find(|(k, _)| *k == name) else {
            let names: Vec<&str> = COLUMNS.iter().map(|(k, _)| *k).collect();
            return Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "no column `{name}`; columns: duration_s, feasible, {}",
                names.join(", ")
            )));
        };
        let v: Vec<f64> = self
            .points
            .iter()
            .map(|p| p.report.as_ref().map_or(f64::NAN, |r| f(&r.report)))
            .collect();
        Ok(numpy::PyArray1::from_vec(py, v))
    }

    /// Columns by attribute: `sweep.energy_j` is `sweep.column("energy_j")`.
    fn __getattr__<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        if COLUMNS.iter().any(|(k, _)| *k == name) {
            return self.column(py, name);
        }
        Err(pyo3::exceptions::PyAttributeError::new_err(format!(
            "'SweepResult' object has no attribute '{name}'"
        )))
    }

    /// The command line's `sweep --json` document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let doc = json!({
            "robot": self.tags.robot,
            "model": self.tags.model,
            "profile": self.tags.profile,
            "regen": self.regen,
            "method": "algebraic",
            "points": self.points.iter().map(point_json).collect::<Vec<_>>(),
            "optimum": self.optimum.as_ref().map_or(Value::Null, Optimum::json),
            "optimum_error": self.optimum_error,
            "accel_optimum": self.accel_optimum.as_ref().map_or(Value::Null, Optimum::json),
        });
        to_py(py, &doc)
    }

    fn __len__(&self) -> usize {
        self.points.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepResult(robot={:?}, points={}, optimum={})",
            self.tags.robot,
            self.points.len(),
            self.optimum
                .as_ref()
                .map_or("None".into(), |o| format!("{} s", o.duration_s))
        )
    }
}

/// The command line's `sweep` (algebraic method).
pub fn sweep(
    py: Python<'_>,
    robot: &Robot,
    session: &Session,
    durations: Option<Vec<f64>>,
    optimize: Option<(f64, f64)>,
    objective: &str,
    optimize_accel: bool,
) -> PyResult<SweepResult> {
    let durations = match durations {
        Some(d) => {
            if d.is_empty() {
                return Err(errors::input("durations: give at least one duration"));
            }
            for &t in &d {
                crate::motion::duration(t, "durations")?;
            }
            d
        }
        None => PAPER_DURATIONS.to_vec(),
    };
    energy::caps::check_count(
        "durations: number of values",
        durations.len() as u64,
        energy::caps::MAX_SWEEP_POINTS as u64,
        None,
    )
    .map_err(errors::input)?;
    let (lo, hi) = match optimize {
        Some((lo, hi)) => {
            crate::motion::duration(lo, "optimize")?;
            crate::motion::duration(hi, "optimize")?;
            if hi <= lo {
                return Err(errors::input(format!(
                    "optimize: LO must be below HI, got ({lo}, {hi})"
                )));
            }
            (lo, hi)
        }
        None => {
            let lo = durations.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = durations.iter().copied().fold(0.0, f64::max);
            (lo, if hi > lo { hi } else { lo * 2.0 })
        }
    };
    let objective = match objective {
        "total" => Objective::Total,
        "drives" | "energy" => Objective::Drives,
        o => {
            return Err(errors::input(format!(
                "objective: `{}` is not a valid value\n  = help: valid values: total, drives",
                o.escape_debug()
            )));
        }
    };
    let tags = Tags::of(robot, session);
    type Outcome = (
        Vec<RustPoint>,
        Result<RustOptimum, String>,
        Option<Result<RustOptimum, String>>,
    );
    let (points, optimum, accel): Outcome = guard(|| {
        py.detach(|| {
            let mut sweeper = session.sweeper(robot.model.get())?;
            let points = durations
                .iter()
                .map(|&d| sweeper.point(d).map_err(errors::input))
                .collect::<PyResult<Vec<_>>>()?;
            let optimum = sweeper
                .optimal_duration(lo, hi, objective, 1e-4)
                .map_err(|e| e.to_string());
            let accel = optimize_accel.then(|| match &optimum {
                Ok(o) => sweeper
                    .optimal_accel_fraction(o.duration_s, 0.02, 0.5, objective, 1e-5)
                    .map_err(|e| e.to_string()),
                Err(e) => Err(e.clone()),
            });
            Ok((points, optimum, accel))
        })
    })?;
    let points = points
        .into_iter()
        .map(|p| SweepPoint {
            duration_s: p.duration_s,
            feasible: p.feasible,
            reason: p.reason,
            report: p.report.map(|report| EnergyResult {
                report,
                tags: tags.clone(),
            }),
        })
        .collect();
    Ok(SweepResult {
        regen: session.opts.regen.label(),
        points,
        optimum: optimum.as_ref().ok().map(|o| Optimum::of(o, &tags)),
        optimum_error: optimum.err(),
        accel_optimum: match accel {
            Some(Ok(o)) => Some(Optimum::of(&o, &tags)),
            _ => None,
        },
        tags,
    })
}
