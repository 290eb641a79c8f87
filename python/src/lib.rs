//! Python bindings of robot-energy: the module `robot_energy`.
//!
//! `Robot.load(name_or_path)` gives a robot (a shipped robot's generated closed-form code
//! through the same registry as the command line, or the numeric reference model of a file);
//! its dynamics take and return numpy arrays, single states or `(N, n)` batches looped in
//! Rust without the GIL; `energy`, `sweep` and `simulate` are the command line's commands,
//! with the same numbers and key names (`to_dict()` is the command's `--json`);
//! `Robot.energy_recorded` evaluates a logged motion, `Robot.identify` and `Robot.excite` are
//! the identification workflow, and `run_program` evaluates a cell's program. Errors are
//! Python exceptions with the command line's messages (python/robot_energy.pyi lists them).

use pyo3::prelude::*;

mod arrays;
mod errors;
mod identify;
mod motion;
mod program;
mod recorded;
mod report;
mod robot;
mod simulation;

#[pymodule(name = "robot_energy")]
fn robot_energy_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<robot::JointLimits>()?;
    m.add_class::<report::EnergyResult>()?;
    m.add_class::<report::DriveEnergy>()?;
    m.add_class::<report::Violation>()?;
    m.add_class::<report::SweepPoint>()?;
    m.add_class::<report::Optimum>()?;
    m.add_class::<report::SweepResult>()?;
    m.add_class::<simulation::SimulationResult>()?;
    m.add_class::<recorded::RecordedResult>()?;
    m.add_class::<program::ProgramResult>()?;
    m.add_class::<identify::IdentificationResult>()?;
    m.add_class::<identify::ExcitationResult>()?;
    m.add_function(wrap_pyfunction!(program::run_program, m)?)?;
    m.add(
        "RobotEnergyError",
        py.get_type::<errors::RobotEnergyError>(),
    )?;
    m.add("SpecError", py.get_type::<errors::SpecError>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("InfeasibleError", py.get_type::<errors::InfeasibleError>())?;
    m.add("InternalError", py.get_type::<errors::InternalError>())?;
    Ok(())
}
