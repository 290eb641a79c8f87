//! `Robot.simulate`: the full drive simulation, as the command line's `simulate` runs it,
//! with the traces as numpy arrays.

use energy::simulate::{
    Bandwidths, Command, DEFAULT_PWM_HZ, SimConfig, SimError, SimResult, Simulator, Structure,
};
use energy::{caps, mass_matrix_check};
use numpy::ndarray::Ix2;
use pyo3::prelude::*;
use serde_json::{Value, json};

use crate::errors::{self, InfeasibleError, guard};
use crate::motion::Session;
use crate::report::{EnergyResult, to_py};
use crate::robot::Robot;

/// The simulation options of one call.
pub struct Settings {
    pub step: Option<f64>,
    pub pwm_hz: Option<f64>,
    pub decimate: Option<usize>,
    pub feed_forward: bool,
    pub max_steps: Option<u64>,
}

/// A simulated motion: the energy report from the simulated voltages and currents, the
/// comparison with the algebraic evaluator, and the sampled traces (numpy arrays; per-joint
/// traces have shape (samples, n)). `to_dict()` is the command line's `simulate --json`.
#[pyclass(frozen, module = "robot_energy")]
pub struct SimulationResult {
    result: SimResult,
    report: EnergyResult,
    algebraic_j: f64,
}

macro_rules! per_joint {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {
        impl SimulationResult {
            fn trace_field<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
                let tr = &self.result.trace;
                let v = match name {
                    $(stringify!($name) => &tr.$name,)*
                    _ => return Ok(None),
                };
                Ok(Some(crate::arrays::array(py, Ix2(tr.len(), tr.n), v.clone())?))
            }
        }
        /// Names of the per-joint traces.
        const PER_JOINT: &[&str] = &[$(stringify!($name)),*];
    };
}

per_joint!(q_ref, q, qd, i_d, i_q, i_q_ref, u_d, u_q, tau_e, power);

impl SimulationResult {
    fn simulation_json(&self) -> Value {
        energy::report::simulation_json(&self.result, self.algebraic_j, &[])
    }
}

#[pymethods]
impl SimulationResult {
    /// The energy report from the simulated voltages and currents (the `energy` keys).
    #[getter]
    fn report(&self) -> EnergyResult {
        self.report.clone()
    }
    /// Shorthand for report.energy_j: the drives' input energy, J.
    #[getter]
    fn energy_j(&self) -> f64 {
        self.report.report.energy_j
    }
    /// The algebraic evaluator's energy_j for the same motion, J.
    #[getter]
    fn algebraic_energy_j(&self) -> f64 {
        self.algebraic_j
    }
    /// Whether no drive hit a limit.
    #[getter]
    fn feasible(&self) -> bool {
        self.result.feasible
    }
    /// RK4 step, s.
    #[getter]
    fn step_s(&self) -> f64 {
        self.result.step_s
    }
    /// Number of RK4 steps.
    #[getter]
    fn steps(&self) -> usize {
        self.result.steps
    }
    /// Largest |q_ref - q| over joints and time, rad.
    #[getter]
    fn max_tracking_error_rad(&self) -> f64 {
        self.result.max_tracking_error
    }
    /// Sample times, s, shape (samples,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, &self.result.trace.t)
    }
    /// Total bus power, W, shape (samples,).
    #[getter]
    fn bus_power<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, &self.result.trace.bus_power)
    }

    /// Per-joint traces by attribute, shape (samples, n): q_ref, q (rad), qd (rad/s), i_d,
    /// i_q, i_q_ref (A), u_d, u_q (V), tau_e (N m, motor side), power (W, per drive).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.trace_field(py, name)? {
            Some(a) => Ok(a),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "'SimulationResult' object has no attribute '{name}' (traces: t, bus_power, {})",
                PER_JOINT.join(", ")
            ))),
        }
    }

    /// The command line's `simulate --json` document as a dict (`files` empty).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut doc = self.report.tagged_json();
        doc["method"] = json!("simulate");
        doc["simulation"] = self.simulation_json();
        to_py(py, &doc)
    }

    fn __repr__(&self) -> String {
        format!(
            "SimulationResult(robot={:?}, duration_s={}, energy_j={}, algebraic_energy_j={}, steps={})",
            self.report.tags.robot,
            self.result.duration_s,
            self.result.report.energy_j,
            self.algebraic_j,
            self.result.steps
        )
    }
}

/// Runs the simulation of `session`'s motion at `t` as the command line does.
pub fn run(
    py: Python<'_>,
    robot: &Robot,
    session: &Session,
    t: f64,
    s: &Settings,
) -> PyResult<SimulationResult> {
    let bandwidths = Bandwidths {
        pwm_hz: s.pwm_hz.unwrap_or(DEFAULT_PWM_HZ),
        ..Bandwidths::default()
    };
    bandwidths.resolve().map_err(errors::input)?;
    if let Some(h) = s.step
        && !(h.is_finite() && h > 0.0)
    {
        return Err(errors::input(format!(
            "step must be a positive number of seconds, got {h}"
        )));
    }
    if s.decimate == Some(0) {
        return Err(errors::input("decimate must be at least 1"));
    }
    let mut config = SimConfig {
        bandwidths,
        gains: None,
        step: s.step,
        decimation: 0,
        payload: session.opts.payload,
        regen: session.opts.regen,
        feed_forward: s.feed_forward,
        structure: Structure::FeedForward,
    };
    let max_steps = s.max_steps.unwrap_or(caps::MAX_SIM_STEPS);
    let m = robot.model.get();
    let (result, algebraic_j) = guard(|| {
        py.detach(|| -> PyResult<(SimResult, f64)> {
            let mut sweeper = session.sweeper(m)?;
            let point = sweeper.point(t).map_err(errors::input)?;
            let Some(alg) = point.report else {
                return Err(InfeasibleError::new_err(format!(
                    "error: the motion is infeasible in {t} s: {}",
                    point.reason
                )));
            };
            let traj = sweeper.trajectory(t).map_err(errors::input)?;
            let payload = session.opts.payload.unwrap_or_else(|| m.default_payload());
            let n = m.dof();
            let (mut q0, mut qd0, mut qdd0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            traj.eval(0.0, &mut q0, &mut qd0, &mut qdd0);
            if let Some(why) =
                mass_matrix_check::diagnose(m, &q0, &payload).map_err(errors::input)?
            {
                return Err(errors::input(why));
            }
            let sim = Simulator::new(m, Command::Track(&traj), &config).map_err(errors::input)?;
            caps::check_count(
                &format!("simulation steps ({t} s / step {} s)", sim.step_size()),
                sim.steps() as u64,
                max_steps,
                Some("max_steps"),
            )
            .map_err(errors::input)?;
            config.decimation = s.decimate.unwrap_or((sim.steps() / 2000).max(1));
            caps::check_count(
                &format!("trace samples (steps / decimate {})", config.decimation),
                (sim.steps() / config.decimation) as u64,
                caps::MAX_TRACE_SAMPLES,
                Some("a larger decimate"),
            )
            .map_err(errors::input)?;
            let sim = Simulator::new(m, Command::Track(&traj), &config).map_err(errors::input)?;
            let r = sim.run().map_err(|e| match e {
                // Between states the inertia check above did not see.
                SimError::SingularMassMatrix => errors::input(format!(
                    "{e} (the start pose is fine; check the links' inertias over the motion)"
                )),
                e => errors::input(e),
            })?;
            energy::finite::check_sim_result(&r, m).map_err(errors::input)?;
            Ok((r, alg.energy_j))
        })
    })?;
    Ok(SimulationResult {
        report: EnergyResult::new(result.report.clone(), robot, session),
        result,
        algebraic_j,
    })
}
