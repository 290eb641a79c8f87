//! `Robot`: a robot description and its model (a shipped robot's generated closed-form code,
//! or the numeric reference model of a file), with the dynamics as numpy functions.

use std::path::Path;

use energy::{Payload, RobotDynamics};
use numpy::ndarray::IxDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use robot_generated::Shipped;
use robot_spec::numeric::NumericModel;

use crate::arrays::{self, Joints};
use crate::errors::{self, guard};

/// The model behind a robot: generated code of a shipped robot, or the numeric model.
pub enum Model {
    /// Generated closed-form code (a shipped robot, through `robot_generated::ROBOTS`).
    Generated(&'static (dyn RobotDynamics + Sync)),
    /// The numeric reference model (a file given by path).
    Numeric(Box<NumericModel>),
}

impl Model {
    /// The model as a trait object that may be shared with threads without the GIL.
    pub fn get(&self) -> &(dyn RobotDynamics + Sync) {
        match self {
            Model::Generated(m) => *m,
            Model::Numeric(m) => m.as_ref(),
        }
    }

    /// `generated` or `numeric`, as the command line's JSON names it.
    pub fn kind(&self) -> &'static str {
        match self {
            Model::Generated(_) => "generated",
            Model::Numeric(_) => "numeric",
        }
    }
}

/// True when `arg` can only be meant as a path (the command line's rule).
fn looks_like_path(arg: &str) -> bool {
    arg.contains('/')
        || arg.contains(std::path::MAIN_SEPARATOR)
        || Path::new(arg)
            .extension()
            .is_some_and(|e| e == "yaml" || e == "yml" || e.eq_ignore_ascii_case("urdf"))
}

/// A robot: its validated description and its model.
///
/// Load one with `Robot.load("kr5_arc")` (a shipped robot: generated closed-form code) or
/// `Robot.load("path/to/arm.yaml")` (any description: the numeric reference model). Units are
/// SI throughout: rad, rad/s, rad/s^2, N m, kg, m, s, J.
#[pyclass(frozen, module = "robot_energy")]
pub struct Robot {
    pub robot: robot_spec::Robot,
    pub model: Model,
    pub source: String,
}

impl Robot {
    /// Resolves a shipped robot's name or a path, as the command line's `<robot>` argument.
    pub fn resolve(
        py: Python<'_>,
        arg: &str,
        is_path: bool,
        urdf: &robot_spec::urdf::UrdfOptions,
    ) -> PyResult<Robot> {
        let path = Path::new(arg);
        if robot_spec::urdf::is_urdf_path(path) {
            if path.exists() {
                energy::caps::check_input_file(path, "robot description", u64::MAX, None)
                    .map_err(errors::input)?;
            }
            let u = robot_spec::urdf::load(path, urdf).map_err(|e| errors::spec(py, &e))?;
            return Ok(Robot {
                model: Model::Numeric(Box::new(NumericModel::new(u.robot.clone()))),
                robot: u.robot,
                source: arg.to_owned(),
            });
        }
        if urdf != &robot_spec::urdf::UrdfOptions::default() {
            return Err(errors::input(format!(
                "tip and off_chain apply to a URDF robot, and `{}` is not a `.urdf` file",
                arg.escape_debug()
            )));
        }
        let shipped: Option<&'static Shipped> = if is_path || looks_like_path(arg) {
            None
        } else {
            robot_generated::find(arg)
        };
        if let Some(s) = shipped {
            let source = format!("generated/{}", s.file);
            let robot = robot_spec::load_str(s.yaml, &source).map_err(|e| errors::spec(py, &e))?;
            return Ok(Robot {
                robot,
                model: Model::Generated(s.model),
                source,
            });
        }
        if is_path || looks_like_path(arg) || path.exists() {
            if path.exists() {
                // Only regular files: a FIFO without a writer would block forever.
                energy::caps::check_input_file(path, "robot description", u64::MAX, None)
                    .map_err(errors::input)?;
            }
            let robot = robot_spec::load(path).map_err(|e| errors::spec(py, &e))?;
            return Ok(Robot {
                model: Model::Numeric(Box::new(NumericModel::new(robot.clone()))),
                robot,
                source: arg.to_owned(),
            });
        }
        let names: Vec<&str> = robot_generated::ROBOTS.iter().map(|r| r.name).collect();
        let list = names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let suggestion = robot_spec::error::nearest(arg, &names)
            .map(|n| format!("did you mean `{n}`? "))
            .unwrap_or_default();
        Err(errors::input(format!(
            "unknown robot `{}`: not a shipped robot and no such file\n  = help: {suggestion}shipped robots: {list}; or give the path to a YAML description or a URDF",
            arg.escape_debug()
        )))
    }

    pub fn dof_(&self) -> usize {
        self.robot.dof()
    }

    /// The payload of a call: `None` for the description's; a number for one of that many kg
    /// at the description's payload centre of mass (the tool centre point when it has none),
    /// as the command line's `--payload-mass`; or a dict as the description's `payload`
    /// mapping (docs/robot-format.md): `mass` in kg, `com` `[x, y, z]` in m in the last frame
    /// (default `[0, 0, 0]`), `inertia` a dict `xx, yy, zz, xy, xz, yz` in kg m^2 about the
    /// centre of mass (default zero), the key names from the format's tables.
    pub fn payload(&self, arg: Option<&Bound<'_, PyAny>>) -> PyResult<Payload> {
        let m = self.model.get();
        let mut p = m.default_payload();
        let Some(arg) = arg else { return Ok(p) };
        if let Ok(d) = arg.cast::<PyDict>() {
            p = payload_dict(d)?;
        } else {
            let mass: f64 = arg.extract().map_err(|_| {
                errors::input(
                    "payload: a mass in kg, or a dict {mass, com, inertia} as the robot \
                     description's `payload`",
                )
            })?;
            if !(mass.is_finite() && mass >= 0.0) {
                return Err(errors::input(format!(
                    "payload must be a non-negative number of kg, got {mass}"
                )));
            }
            if p.is_none() {
                p.com = m.tcp();
            }
            p.mass = mass;
        }
        if p.mass > MAX_PAYLOAD_KG {
            return Err(errors::input(format!(
                "payload must be at most {MAX_PAYLOAD_KG:e} kg, got {} kg",
                p.mass
            )));
        }
        energy::energy::check_payload(&p).map_err(errors::input)?;
        Ok(p)
    }

    /// One dynamics call on `K` joint arrays named `inputs`: the single-state fast path when
    /// it applies, else every input read as `(n,)` or `(N, n)` with the same `N` and `f`
    /// evaluated per state (a batch without the GIL). `f` gets one row of each input.
    fn call<'py, const K: usize, F>(
        &self,
        py: Python<'py>,
        inputs: [(&Bound<'py, PyAny>, &'static str); K],
        shape: &[usize],
        what: &'static str,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn([&[f64]; K], &mut [f64]) -> Result<(), String> + Send + Sync,
    {
        let n = self.dof_();
        if let Some(a) = arrays::fast(py, inputs.map(|(obj, _)| obj), n, shape, what, &f)? {
            return Ok(a);
        }
        let joints = inputs
            .iter()
            .map(|(obj, name)| arrays::joints(obj, name, n))
            .collect::<PyResult<Vec<_>>>()?;
        let named: Vec<(&str, &Joints)> = inputs
            .iter()
            .zip(&joints)
            .map(|((_, name), j)| (*name, j))
            .collect();
        arrays::same_rows(&named)?;
        self.each(py, &joints[0], shape, what, |k, out| {
            f(std::array::from_fn(|i| row(&joints[i], k, n)), out)
        })
    }

    /// Evaluates `f(state, out)` for each state (without the GIL for a batch) and returns the
    /// results as an array of shape `shape` or `(N, *shape)`.
    fn each<'py, F>(
        &self,
        py: Python<'py>,
        first: &Joints,
        shape: &[usize],
        what: &'static str,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(usize, &mut [f64]) -> Result<(), String> + Send + Sync,
    {
        let len: usize = shape.iter().product();
        let rows = first.rows;
        let run = || -> Result<Vec<f64>, String> {
            let mut out = vec![0.0; rows * len];
            for (k, chunk) in out.chunks_mut(len).enumerate() {
                f(k, chunk)?;
                if let Some(i) = chunk.iter().position(|x| !x.is_finite()) {
                    let at = if first.batched {
                        format!(" at state {k}")
                    } else {
                        String::new()
                    };
                    return Err(format!(
                        "{what}{at} is not a finite number (entry {i}: {}): the inputs are too \
                         large for floating point",
                        chunk[i]
                    ));
                }
            }
            Ok(out)
        };
        let out = guard(|| {
            if first.batched {
                Ok(py.detach(run))
            } else {
                Ok(run())
            }
        })?
        .map_err(errors::input)?;
        let mut dims = Vec::with_capacity(shape.len() + 1);
        if first.batched {
            dims.push(rows);
        }
        dims.extend_from_slice(shape);
        arrays::array(py, IxDyn(&dims), out)
    }
}

/// A payload given as the description's `payload` mapping (see [`Robot::payload`]); the
/// keys and units are the robot format's tables' (`robot_spec::schema::robot::PAYLOAD`).
fn payload_dict(d: &Bound<'_, PyDict>) -> PyResult<Payload> {
    use robot_spec::schema::robot::{INERTIA, PAYLOAD};
    let unknown = |key: &str, table: &robot_spec::schema::Table, path: &str| {
        errors::input(format!(
            "payload{path}: unknown key `{}`\n  = help: {}",
            key.escape_debug(),
            robot_spec::error::suggestion(key, &table.names(), "keys")
        ))
    };
    let number = |v: &Bound<'_, PyAny>, name: &str, unit: &str| -> PyResult<f64> {
        v.extract::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                errors::input(format!(
                    "payload.{name}: expected a finite number in {unit}"
                ))
            })
    };
    let mut p = Payload::NONE;
    let mut mass = None;
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| errors::input("payload: the keys of the dict are strings"))?;
        match key.as_str() {
            "mass" => mass = Some(number(&v, "mass", PAYLOAD.unit("mass"))?),
            "com" => {
                let c: Vec<f64> = v
                    .extract()
                    .map_err(|_| errors::input("payload.com: expected 3 numbers [x, y, z] in m"))?;
                p.com = c.try_into().map_err(|c: Vec<f64>| {
                    errors::input(format!(
                        "payload.com: expected 3 numbers [x, y, z] in m, got {}",
                        c.len()
                    ))
                })?;
            }
            "inertia" => {
                let i = v.cast::<PyDict>().map_err(|_| {
                    errors::input(
                        "payload.inertia: expected a dict with xx, yy, zz, xy, xz, yz in kg m^2",
                    )
                })?;
                for (k, v) in i.iter() {
                    let name: String = k.extract().map_err(|_| {
                        errors::input("payload.inertia: the keys of the dict are strings")
                    })?;
                    let x = number(&v, &format!("inertia.{name}"), "kg m^2");
                    let slot = match name.as_str() {
                        "xx" => &mut p.inertia.xx,
                        "yy" => &mut p.inertia.yy,
                        "zz" => &mut p.inertia.zz,
                        "xy" => &mut p.inertia.xy,
                        "xz" => &mut p.inertia.xz,
                        "yz" => &mut p.inertia.yz,
                        _ => return Err(unknown(&name, &INERTIA, ".inertia")),
                    };
                    *slot = x?;
                }
            }
            _ => return Err(unknown(&key, &PAYLOAD, "")),
        }
    }
    p.mass = mass.ok_or_else(|| {
        errors::input(format!(
            "payload: missing key `mass`\n  = help: {}",
            robot_spec::schema::missing_help(&PAYLOAD, Some(&PAYLOAD), "mass")
        ))
    })?;
    Ok(p)
}

/// Heaviest payload accepted, kg (the command line's bound).
pub const MAX_PAYLOAD_KG: f64 = 1e6;

fn row(v: &Joints, k: usize, n: usize) -> &[f64] {
    if v.batched {
        &v.values[k * n..(k + 1) * n]
    } else {
        &v.values
    }
}

/// Limits of one joint, as far as the description gives them (`None` where it does not).
#[pyclass(frozen, get_all, module = "robot_energy")]
pub struct JointLimits {
    /// Joint name.
    pub name: String,
    /// `(min, max)` position, rad.
    pub q: Option<(f64, f64)>,
    /// Largest speed magnitude, rad/s.
    pub qd_max: Option<f64>,
    /// Largest acceleration magnitude, rad/s^2.
    pub qdd_max: Option<f64>,
}

#[pymethods]
impl JointLimits {
    fn __repr__(&self) -> String {
        let o = |v: Option<f64>| v.map_or("None".into(), |x| format!("{x}"));
        format!(
            "JointLimits(name={:?}, q={}, qd_max={}, qdd_max={})",
            self.name,
            self.q.map_or("None".into(), |(a, b)| format!("({a}, {b})")),
            o(self.qd_max),
            o(self.qdd_max)
        )
    }
}

#[pymethods]
impl Robot {
    /// Loads a robot: a shipped robot's name (`"kr5_arc"`, `"panda"`, `"planar2"`; generated
    /// closed-form code), the path to a YAML description, or the path to a URDF file
    /// (`.urdf`: the arm's dynamics, no drives) (str or os.PathLike; files use the numeric
    /// reference model). A name wins over a file of the same name in the working directory
    /// unless the argument looks like a path (contains `/` or ends in `.yaml`/`.yml`/`.urdf`).
    ///
    /// tip (URDF only): the tip link, the end of the chain (default: the single leaf).
    /// off_chain (URDF only): "refuse" (default) a file with movable joints off the chain, or
    /// "merge": lock them at 0 and merge their links as fixed bodies (a gripper's fingers).
    ///
    /// Raises SpecError (a description with errors, located), InputError (unknown name).
    #[staticmethod]
    #[pyo3(signature = (robot, *, tip=None, off_chain=None))]
    fn load(
        py: Python<'_>,
        robot: &Bound<'_, PyAny>,
        tip: Option<String>,
        off_chain: Option<&str>,
    ) -> PyResult<Robot> {
        let (text, is_path) = match robot.extract::<String>() {
            Ok(s) => (s, false),
            Err(_) => {
                let os = py.import("os")?;
                let p = os.call_method1("fspath", (robot,)).map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "Robot.load: expected a shipped robot's name or a path (str or os.PathLike)",
                    )
                })?;
                (p.extract::<String>()?, true)
            }
        };
        let off_chain = match off_chain {
            None => robot_spec::urdf::OffChain::default(),
            Some(s) => robot_spec::urdf::OffChain::parse(s).ok_or_else(|| {
                errors::input(format!(
                    "off_chain: `{}` is not a valid value\n  = help: valid values: refuse, merge",
                    s.escape_debug()
                ))
            })?,
        };
        let urdf = robot_spec::urdf::UrdfOptions { tip, off_chain };
        guard(|| Robot::resolve(py, &text, is_path, &urdf))
    }

    /// Names of the shipped robots (generated code).
    #[staticmethod]
    fn shipped() -> Vec<&'static str> {
        robot_generated::ROBOTS.iter().map(|r| r.name).collect()
    }

    /// The robot's name (the YAML `name`).
    #[getter]
    fn name(&self) -> &str {
        &self.robot.name
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// `"generated"` (shipped robot, closed-form code) or `"numeric"` (file by path).
    #[getter]
    fn model(&self) -> &'static str {
        self.model.kind()
    }

    /// Where the description came from (`generated/robots/kr5_arc.yaml`, or the path).
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// Joint names, base to tool.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Per joint: position range (rad), speed and acceleration limits (rad/s, rad/s^2).
    #[getter]
    fn limits(&self) -> Vec<JointLimits> {
        self.robot
            .joints
            .iter()
            .map(|j| JointLimits {
                name: j.name.clone(),
                q: j.limits.q.map(|[a, b]| (a, b)),
                qd_max: j.limits.qd_max,
                qdd_max: j.limits.qdd_max,
            })
            .collect()
    }

    /// Named poses: name -> joint angles (rad), as a dict of float64 arrays.
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in &self.robot.poses {
            d.set_item(&p.name, numpy::PyArray1::from_slice(py, &p.q))?;
        }
        Ok(d)
    }

    /// Mass of the description's payload, kg (0 without one).
    #[getter]
    fn payload_mass(&self) -> f64 {
        self.model.get().default_payload().mass
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, dof={}, model={:?})",
            self.robot.name,
            self.robot.dof(),
            self.model.kind()
        )
    }

    /// Inertia matrix B(q) of the arm (no rotor inertia), kg m^2.
    ///
    /// q: joint angles, rad, shape (n,) or a batch (N, n). payload: default the
    /// description's payload; a mass in kg (at the description's payload centre of mass, or
    /// the tool centre point), or a dict as the description's `payload`: `mass` kg, `com`
    /// [x, y, z] m in the last frame, `inertia` {xx, yy, zz, xy, xz, yz} kg m^2 about the
    /// centre of mass. Returns shape (n, n), or (N, n, n) for a batch (computed without
    /// the GIL).
    #[pyo3(signature = (q, payload=None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dof_();
        let p = self.payload(payload)?;
        let m = self.model.get();
        self.call(py, [(q, "q")], &[n, n], "the mass matrix", |[q], out| {
            m.mass_matrix(q, &p, out).map_err(|e| e.to_string())
        })
    }

    /// Coriolis/centrifugal matrix C(q, qd), Christoffel form, kg m^2/s.
    ///
    /// q (rad), qd (rad/s): shape (n,) or both (N, n). Returns (n, n) or (N, n, n).
    #[pyo3(signature = (q, qd, payload=None))]
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dof_();
        let p = self.payload(payload)?;
        let m = self.model.get();
        self.call(
            py,
            [(q, "q"), (qd, "qd")],
            &[n, n],
            "the Coriolis matrix",
            |[q, qd], out| m.coriolis_matrix(q, qd, &p, out).map_err(|e| e.to_string()),
        )
    }

    /// Gravity torques g(q), N m. q: rad, (n,) or (N, n). Returns (n,) or (N, n).
    #[pyo3(signature = (q, payload=None))]
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dof_();
        let p = self.payload(payload)?;
        let m = self.model.get();
        self.call(py, [(q, "q")], &[n], "the gravity vector", |[q], out| {
            m.gravity(q, &p, out).map_err(|e| e.to_string())
        })
    }

    /// Inverse dynamics tau = B(q) qdd + C(q, qd) qd + g(q) of the arm (paper Eq. 6), N m.
    ///
    /// q (rad), qd (rad/s), qdd (rad/s^2): each (n,), or all (N, n) for a batch (looped in
    /// Rust without the GIL). Returns (n,) or (N, n).
    #[pyo3(signature = (q, qd, qdd, payload=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dof_();
        let p = self.payload(payload)?;
        let m = self.model.get();
        let inputs = [(q, "q"), (qd, "qd"), (qdd, "qdd")];
        self.call(py, inputs, &[n], "the joint torque", |[q, qd, qdd], out| {
            m.inverse_dynamics(q, qd, qdd, &p, out)
                .map_err(|e| e.to_string())
        })
    }

    /// The exact partial derivatives of the inverse dynamics: d tau/d q (N m/rad) and
    /// d tau/d qd (N m s/rad), row i the derivatives of tau_i (d tau/d qdd is the mass matrix).
    ///
    /// Inputs as for `inverse_dynamics`. Returns (2, n, n), unpacked as `dq, dqd = ...`, or
    /// (N, 2, n, n) for a batch. Shipped robots use their generated code; a robot loaded from a
    /// file interprets the same derivation (slower, the same numbers to rounding).
    #[pyo3(signature = (q, qd, qdd, payload=None))]
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.dof_();
        let p = self.payload(payload)?;
        let m = self.model.get();
        let inputs = [(q, "q"), (qd, "qd"), (qdd, "qdd")];
        self.call(
            py,
            inputs,
            &[2, n, n],
            "the torque derivatives",
            |[q, qd, qdd], out| {
                let mut tau = vec![0.0; n];
                let (dq, dqd) = out.split_at_mut(n * n);
                m.inverse_dynamics_derivatives(q, qd, qdd, &p, &mut tau, dq, dqd)
                    .map_err(|e| e.to_string())
            },
        )
    }

    /// Homogeneous transform T_0n(q) of the last frame in the base frame (rotation and
    /// translation in m). q: rad, (n,) or (N, n). Returns (4, 4) or (N, 4, 4).
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let m = self.model.get();
        self.call(py, [(q, "q")], &[4, 4], "the transform", |[q], out| {
            let mut t = [[0.0; 4]; 4];
            m.forward_kinematics(q, &mut t).map_err(|e| e.to_string())?;
            for (r, dst) in t.iter().zip(out.chunks_mut(4)) {
                dst.copy_from_slice(r);
            }
            Ok(())
        })
    }

    /// Linear velocity of the tool centre point in base coordinates, m/s. q (rad), qd (rad/s):
    /// (n,) or both (N, n). Returns (3,) or (N, 3).
    fn tcp_velocity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let m = self.model.get();
        self.call(
            py,
            [(q, "q"), (qd, "qd")],
            &[3],
            "the TCP velocity",
            |[q, qd], out| {
                let mut v = [0.0; 3];
                m.tcp_velocity(q, qd, &mut v).map_err(|e| e.to_string())?;
                out.copy_from_slice(&v);
                Ok(())
            },
        )
    }

    /// For python/bench.py: seconds a plain Rust loop of `inverse_dynamics` over the (N, n)
    /// states takes (preallocated output, timed inside Rust without the GIL), the reference
    /// the batched call is compared with.
    #[pyo3(signature = (q, qd, qdd, payload=None))]
    fn _rust_loop_inverse_dynamics(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        qdd: &Bound<'_, PyAny>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        let n = self.dof_();
        let q = arrays::joints(q, "q", n)?;
        let qd = arrays::joints(qd, "qd", n)?;
        let qdd = arrays::joints(qdd, "qdd", n)?;
        arrays::same_rows(&[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
        let p = self.payload(payload)?;
        let m = self.model.get();
        let mut out = vec![0.0; q.rows * n];
        let seconds = py.detach(|| {
            let start = std::time::Instant::now();
            for (k, tau) in out.chunks_mut(n).enumerate() {
                let r = k * n..(k + 1) * n;
                let _ = m.inverse_dynamics(
                    &q.values[r.clone()],
                    &qd.values[r.clone()],
                    &qdd.values[r],
                    &p,
                    tau,
                );
            }
            let s = start.elapsed().as_secs_f64();
            std::hint::black_box(&out);
            s
        });
        Ok(seconds)
    }

    /// Energy of one point-to-point motion (paper Eq. 18), its breakdown and feasibility:
    /// the command line's `energy`, same numbers and key names (`to_dict()` is its `--json`).
    ///
    /// from_, to: a named pose (see `poses`) or joint angles in rad. duration: s.
    /// via: intermediate poses (stopping at each). profile: "trapezoid", "scurve" or
    /// "quintic". accel_fraction: acceleration time per segment duration in (0, 0.5], or
    /// "limits". jerk_fraction: S-curve jerk time per acceleration time in (0, 0.5].
    /// regen: "net", "none" or an efficiency in [0, 1]. dc_link: None (the description's),
    /// "shared" or "per_drive". payload: a mass in kg or a dict {mass, com, inertia} (as
    /// for `mass_matrix`).
    ///
    /// A motion that exceeds a drive limit returns a result with feasible=False; a motion
    /// for which no trajectory exists raises InfeasibleError.
    #[pyo3(signature = (from_, to, duration, *, via=None, profile="trapezoid", accel_fraction=None, jerk_fraction=0.25, regen=None, dc_link=None, payload=None))]
    #[allow(clippy::too_many_arguments)]
    fn energy(
        &self,
        py: Python<'_>,
        from_: &Bound<'_, PyAny>,
        to: &Bound<'_, PyAny>,
        duration: f64,
        via: Option<Vec<Bound<'_, PyAny>>>,
        profile: &str,
        accel_fraction: Option<&Bound<'_, PyAny>>,
        jerk_fraction: f64,
        regen: Option<&Bound<'_, PyAny>>,
        dc_link: Option<&str>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::report::EnergyResult> {
        let s = crate::motion::Session::new(
            self,
            &crate::motion::MotionArgs {
                from: from_,
                to,
                via: via.as_deref().unwrap_or(&[]),
                profile,
                accel_fraction,
                jerk_fraction,
                regen,
                dc_link,
                payload,
            },
        )?;
        let t = crate::motion::duration(duration, "duration")?;
        let report = guard(|| py.detach(|| s.point(self, t)))?;
        Ok(crate::report::EnergyResult::new(report, self, &s))
    }

    /// Energy of a recorded motion: the command line's `energy --trajectory log.csv`
    /// (docs/recorded-format.md: column `t` in s, `q_<joint>` in rad, optional measured
    /// `tau_<joint>`, `iq_<joint>`, `power_w`), with the model's power trace and its
    /// comparison with the measured columns (`to_dict()` is the command's `--json`).
    ///
    /// log: path of the CSV file. window: samples of the Savitzky-Golay differentiator (odd,
    /// default 21). regen, dc_link, payload as for `energy`.
    ///
    /// Raises InputError with the file, line and column for a bad log.
    #[pyo3(signature = (log, *, window=21, regen=None, dc_link=None, payload=None))]
    fn energy_recorded(
        &self,
        py: Python<'_>,
        log: &Bound<'_, PyAny>,
        window: usize,
        regen: Option<&Bound<'_, PyAny>>,
        dc_link: Option<&str>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::recorded::RecordedResult> {
        let path: String = py
            .import("os")?
            .call_method1("fspath", (log,))
            .and_then(|p| p.extract())
            .map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(
                    "energy_recorded: expected the path of a CSV log (str or os.PathLike)",
                )
            })?;
        energy::recorded::smooth::check_window(window)
            .map_err(|e| errors::input(format!("window: {e}")))?;
        let opts = crate::motion::energy_options(self, regen, dc_link, payload)?;
        crate::recorded::run(py, self, &path, window, opts)
    }

    /// Energy against duration (the paper's Table 1 and Fig. 9) and the energy-optimal
    /// duration: the command line's `sweep` (`to_dict()` is its `--json`).
    ///
    /// from_, to: default the poses named "start" and "goal". durations: s, default the paper's 1.3, 1.4, 1.5, 1.6, 1.7, 2.0. optimize: (lo, hi) in
    /// s for the optimal duration, default the range of durations. objective: "total"
    /// (drives plus cabinet) or "drives". optimize_accel: also optimise the acceleration
    /// fraction at the optimal duration. Motion options as for `energy`.
    #[pyo3(signature = (from_=None, to=None, durations=None, *, optimize=None, objective="total", optimize_accel=false, via=None, profile="trapezoid", accel_fraction=None, jerk_fraction=0.25, regen=None, dc_link=None, payload=None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &self,
        py: Python<'_>,
        from_: Option<&Bound<'_, PyAny>>,
        to: Option<&Bound<'_, PyAny>>,
        durations: Option<Vec<f64>>,
        optimize: Option<(f64, f64)>,
        objective: &str,
        optimize_accel: bool,
        via: Option<Vec<Bound<'_, PyAny>>>,
        profile: &str,
        accel_fraction: Option<&Bound<'_, PyAny>>,
        jerk_fraction: f64,
        regen: Option<&Bound<'_, PyAny>>,
        dc_link: Option<&str>,
        payload: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::report::SweepResult> {
        // The command line's defaults: the poses named `start` and `goal`.
        let start = pyo3::types::PyString::new(py, "start").into_any();
        let goal = pyo3::types::PyString::new(py, "goal").into_any();
        let s = crate::motion::Session::new(
            self,
            &crate::motion::MotionArgs {
                from: from_.unwrap_or(&start),
                to: to.unwrap_or(&goal),
                via: via.as_deref().unwrap_or(&[]),
                profile,
                accel_fraction,
                jerk_fraction,
                regen,
                dc_link,
                payload,
            },
        )?;
        crate::report::sweep(py, self, &s, durations, optimize, objective, optimize_accel)
    }

    /// The full drive simulation of one motion (arm, PMSM drives, cascade control,
    /// voltage-limited inverter): the command line's `simulate`, with numpy traces.
    ///
    /// Motion options as for `energy`. step: RK4 step, s (default from the current loop).
    /// pwm_hz: inverter PWM frequency, Hz (the loops' bandwidths follow from it).
    /// decimate: keep every k-th step in the traces (default about 2000 samples).
    /// feed_forward: torque feed-forward from the reference's inverse dynamics (the
    /// continuous cascade with an ideal DC bus; the paper's structure is the command line's
    /// `--structure paper`).
    /// max_steps: most integration steps (a guard against a mistyped duration or step).
    #[pyo3(signature = (from_, to, duration, *, via=None, profile="trapezoid", accel_fraction=None, jerk_fraction=0.25, regen=None, dc_link=None, payload=None, step=None, pwm_hz=None, decimate=None, feed_forward=true, max_steps=None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        from_: &Bound<'_, PyAny>,
        to: &Bound<'_, PyAny>,
        duration: f64,
        via: Option<Vec<Bound<'_, PyAny>>>,
        profile: &str,
        accel_fraction: Option<&Bound<'_, PyAny>>,
        jerk_fraction: f64,
        regen: Option<&Bound<'_, PyAny>>,
        dc_link: Option<&str>,
        payload: Option<&Bound<'_, PyAny>>,
        step: Option<f64>,
        pwm_hz: Option<f64>,
        decimate: Option<usize>,
        feed_forward: bool,
        max_steps: Option<u64>,
    ) -> PyResult<crate::simulation::SimulationResult> {
        let s = crate::motion::Session::new(
            self,
            &crate::motion::MotionArgs {
                from: from_,
                to,
                via: via.as_deref().unwrap_or(&[]),
                profile,
                accel_fraction,
                jerk_fraction,
                regen,
                dc_link,
                payload,
            },
        )?;
        let t = crate::motion::duration(duration, "duration")?;
        crate::simulation::run(
            py,
            self,
            &s,
            t,
            &crate::simulation::Settings {
                step,
                pwm_hz,
                decimate,
                feed_forward,
                max_steps,
            },
        )
    }

    /// Identifies the robot's parameters from recorded motions: the command line's
    /// `identify <robot> <log.csv>... --out calibrated.yaml --json` (docs/identification.md),
    /// with the same report (`to_dict()` is its JSON, key for key).
    ///
    /// logs: one CSV log or a list of them (docs/recorded-format.md; `tau_<joint>` in N m and
    /// `iq_<joint>` in A give the inertial and friction parameters, `power_w` in W the drive
    /// losses). out: where to write the calibrated description (YAML), default nowhere (the
    /// text is `yaml`). holdout: a log not fitted, on which the residuals are reported.
    /// window: samples of the differentiator for speeds and accelerations the logs lack (odd,
    /// >= 5, default 21). max_samples: most samples read per log. stride: fit every N-th
    /// sample. regen: the policy of the cabinet behind `power_w`. seed: of the random states
    /// that find the base parameters. min_speed: samples of a joint slower than this (rad/s,
    /// default 0.01) are not fitted.
    ///
    /// Raises InputError for a bad log (with file, line and column) or option.
    #[pyo3(signature = (logs, *, out=None, holdout=None, window=None, max_samples=None, stride=1, regen=None, seed=1, min_speed=None))]
    #[allow(clippy::too_many_arguments)]
    fn identify(
        &self,
        py: Python<'_>,
        logs: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
        holdout: Option<&Bound<'_, PyAny>>,
        window: Option<usize>,
        max_samples: Option<usize>,
        stride: usize,
        regen: Option<&Bound<'_, PyAny>>,
        seed: u64,
        min_speed: Option<f64>,
    ) -> PyResult<crate::identify::IdentificationResult> {
        use crate::identify::path_arg;
        let logs: Vec<String> = match path_arg(py, logs, "logs") {
            Ok(one) => vec![one],
            Err(_) => logs
                .try_iter()
                .map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "logs: expected a path or a list of paths (str or os.PathLike)",
                    )
                })?
                .map(|p| path_arg(py, &p?, "logs"))
                .collect::<PyResult<_>>()?,
        };
        let args = crate::identify::IdentifyArgs {
            logs,
            holdout: holdout.map(|h| path_arg(py, h, "holdout")).transpose()?,
            out: out.map(|o| path_arg(py, o, "out")).transpose()?,
            window: window.unwrap_or(energy::recorded::smooth::DEFAULT_WINDOW),
            max_samples: max_samples.unwrap_or(energy::recorded::MAX_RECORDED_SAMPLES),
            stride,
            regen: crate::motion::regen(regen)?,
            seed,
            min_speed: min_speed.unwrap_or(energy::identify::DEFAULT_MIN_SPEED),
        };
        crate::identify::run_identify(py, self, &args)
    }

    /// A periodic excitation motion for identification (a Fourier series from rest inside
    /// the joint limits, optimised for the condition number of the base regressor): the
    /// command line's `excite --duration T --harmonics K --json`, with the samples as numpy
    /// arrays (`t` in s; `q`, `qd`, `qdd` in rad, rad/s, rad/s^2, shape (samples, dof)).
    ///
    /// duration: period, s. harmonics: 2 to 50. seed: of the start point and the optimiser.
    /// iterations: candidates tried. rate: sample rate, Hz. periods: periods sampled (and
    /// written). out: where to write the motion as a CSV log (`t`, `q_`, `qd_`, `qdd_` per
    /// joint), default nowhere.
    #[pyo3(signature = (duration, harmonics=5, *, seed=1, iterations=300, rate=100.0, periods=1, out=None))]
    #[allow(clippy::too_many_arguments)]
    fn excite(
        &self,
        py: Python<'_>,
        duration: f64,
        harmonics: usize,
        seed: u64,
        iterations: usize,
        rate: f64,
        periods: usize,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::identify::ExcitationResult> {
        let args = crate::identify::ExciteArgs {
            duration,
            harmonics,
            seed,
            iterations,
            rate,
            periods,
            out: out
                .map(|o| crate::identify::path_arg(py, o, "out"))
                .transpose()?,
        };
        crate::identify::run_excite(py, self, &args)
    }
}
