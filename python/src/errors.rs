//! The module's exceptions and how Rust errors become them: every error of the library is a
//! Python exception carrying the command line's message, and a panic (a bug) is an
//! `InternalError`, never a crash of the interpreter.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;

pyo3::create_exception!(
    robot_energy,
    RobotEnergyError,
    PyValueError,
    "Base class of the errors robot_energy raises for bad input (a ValueError)."
);
pyo3::create_exception!(
    robot_energy,
    SpecError,
    RobotEnergyError,
    "A robot description with errors. str() is the command line's message (every problem, \
     with file, line, column and key path); .file, .line, .column (1-based, 0 without a \
     position), .path (key path such as `joints[1].link.mass`), .message and .help describe \
     the first problem, .errors lists all of them as dicts with those keys."
);
pyo3::create_exception!(
    robot_energy,
    InputError,
    RobotEnergyError,
    "A bad argument: an unknown robot or pose, a wrong number of angles, an option out of \
     range, a result that would not be a finite number."
);
pyo3::create_exception!(
    robot_energy,
    InfeasibleError,
    RobotEnergyError,
    "No trajectory exists for the motion at that duration (e.g. the acceleration limits \
     cannot be met with accel_fraction='limits'). A motion that exists but exceeds a drive \
     limit is not an error: its result has feasible=False and the violations."
);
pyo3::create_exception!(
    robot_energy,
    InternalError,
    PyRuntimeError,
    "A bug in robot_energy (a Rust panic, caught): please report it with the call that \
     raised it."
);

/// An `InputError` with the command line's `error: ` prefix, as the CLI prints it.
pub fn input(message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(energy::text::escape_lines(&format!("error: {message}")).into_owned())
}

/// A `SpecError` for `errors`, its message exactly the command line's.
pub fn spec(py: Python<'_>, errors: &robot_spec::SpecErrors) -> PyErr {
    let err = SpecError::new_err(energy::text::escape_lines(&errors.to_string()).into_owned());
    if let Err(e) = fill_spec(py, &err, errors) {
        return e;
    }
    err
}

fn fill_spec(py: Python<'_>, err: &PyErr, errors: &robot_spec::SpecErrors) -> PyResult<()> {
    let value = err.value(py);
    let list = PyList::empty(py);
    for e in errors {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("file", &e.file)?;
        d.set_item("line", e.line)?;
        d.set_item("column", e.column)?;
        d.set_item("path", &e.path)?;
        d.set_item("message", &e.message)?;
        d.set_item("help", &e.help)?;
        list.append(d)?;
    }
    let first = &errors.errors[0];
    value.setattr("file", &first.file)?;
    value.setattr("line", first.line)?;
    value.setattr("column", first.column)?;
    value.setattr("path", &first.path)?;
    value.setattr("message", &first.message)?;
    value.setattr("help", &first.help)?;
    value.setattr("errors", list)?;
    Ok(())
}

/// Runs `f`, turning a panic into an `InternalError` (PyO3 would raise a `PanicException`,
/// which derives from `BaseException` and escapes `except Exception`).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(InternalError::new_err(format!(
                "internal error in robot_energy (please report): {what}"
            )))
        }
    }
}
