//! Why a call failed, and the Python exception it raises (the classes of
//! `stickslip/errors.py`, so that they carry `key`, `line`, `column` and `path`).

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use stickslip::problem::{LoadError, ProblemError};

/// A failure of a call, by the exception it becomes.
#[derive(Debug)]
pub enum Failure {
    /// Bad input in a problem: `ProblemError` with its key, line and column.
    Problem(ProblemError),
    /// A problem file that could not be read: `ProblemFileError`.
    File {
        /// The path as given.
        path: String,
        /// What the system said.
        message: String,
    },
    /// A bad argument or option value: `ProblemError` naming the argument.
    Input {
        /// The argument, where one is to blame.
        key: Option<String>,
        /// What is wrong, with the value.
        message: String,
    },
    /// No feasible design: `InfeasibleError`.
    Infeasible(String),
}

impl Failure {
    /// A bad value of argument `key`.
    pub fn input(key: Option<&str>, e: impl std::fmt::Display) -> Self {
        Failure::Input {
            key: key.map(str::to_string),
            message: e.to_string(),
        }
    }

    /// A simulation that could not run on this input (as the command line's exit 2).
    pub fn simulation(e: stickslip::simulate::SimulationError) -> Self {
        Failure::input(None, e)
    }

    /// The Python exception.
    pub fn into_pyerr(self, py: Python<'_>) -> PyErr {
        let raised = match self {
            Failure::Problem(e) => problem_error(py, "ProblemError", &e, None),
            Failure::File { path, message } => raise(
                py,
                "ProblemFileError",
                (format!("cannot read {path}: {message}"), None::<String>),
                Some(path),
            ),
            Failure::Input { key, message } => {
                let text = match &key {
                    Some(k) => format!("{k}: {message}"),
                    None => message,
                };
                raise(py, "ProblemError", (text, key), None)
            }
            Failure::Infeasible(message) => raise(py, "InfeasibleError", (message,), None),
        };
        raised.unwrap_or_else(|e| e)
    }
}

impl From<ProblemError> for Failure {
    fn from(e: ProblemError) -> Self {
        Failure::Problem(e)
    }
}

impl From<LoadError> for Failure {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::Io { path, source } => Failure::File {
                path,
                message: source.to_string(),
            },
            LoadError::Invalid { path, error } => Failure::File {
                path,
                message: error.to_string(),
            },
        }
    }
}

/// A load failure: an invalid file keeps its key, line and column and gains its path.
pub fn load_error(py: Python<'_>, e: LoadError) -> PyErr {
    match e {
        LoadError::Invalid { path, error } => {
            problem_error(py, "ProblemError", &error, Some(path)).unwrap_or_else(|e| e)
        }
        io => Failure::from(io).into_pyerr(py),
    }
}

fn problem_error(
    py: Python<'_>,
    class: &str,
    e: &ProblemError,
    path: Option<String>,
) -> PyResult<PyErr> {
    let (line, column) = e.location.map(|l| (l.line, l.column)).unzip();
    let text = match &path {
        Some(p) => format!("{p}: {e}"),
        None => e.to_string(),
    };
    raise(py, class, (text, e.key.clone(), line, column), path)
}

/// An instance of `stickslip.errors.<class>` made from `args`, with `path` set.
fn raise<'py, A>(py: Python<'py>, class: &str, args: A, path: Option<String>) -> PyResult<PyErr>
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let cls = py.import("stickslip.errors")?.getattr(class)?;
    let value = cls.call1(args)?;
    value.setattr("path", path)?;
    Ok(PyErr::from_value(value))
}

/// A panic that is not a cancellation: a bug, reported without ending the interpreter.
pub fn internal(message: String) -> PyErr {
    PyRuntimeError::new_err(format!(
        "internal error in stickslip (please report it): {message}"
    ))
}
