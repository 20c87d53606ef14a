//! The robust keywords of `evaluate` and `optimize`: `tolerances` (a dict shaped like a
//! problem file's `[tolerances]` table, turned into a TOML table and checked by the crate's
//! reader of that table, `Problem::tolerances_from_table`), `samples` (the command line's
//! `--samples`) and `objective` (its `--objective`), each refused as the command line
//! refuses its flag.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};

use stickslip::problem::limits::MAX_SAMPLES;
use stickslip::problem::{Problem, ProblemError, SpeedModel, Tolerances};
use stickslip::robust::Goal;

use crate::failure::Failure;
use crate::options::Options;

impl Options<'_> {
    /// The tolerances of a robustness figure: `tolerances` (checked against `problem` as
    /// its file's table is), else the file's `[tolerances]`; `samples` (1 to
    /// [`MAX_SAMPLES`]) is checked first, as the command line checks its flag, and applied
    /// by [`Options::sampled`].
    pub fn tolerances(&self, problem: &Problem) -> PyResult<Option<Tolerances>> {
        self.samples()?;
        let Some(given) = self.get("tolerances")? else {
            return Ok(problem.tolerances.clone());
        };
        let table = table(&given)?;
        let checked = problem
            .tolerances_from_table(&table)
            .map_err(|e| Failure::Problem(e).into_pyerr(given.py()))?;
        Ok(Some(checked))
    }

    /// `tol` with `samples` as its count; `samples` without tolerances is an error.
    pub fn sampled(&self, tol: Option<Tolerances>) -> PyResult<Option<Tolerances>> {
        match (tol, self.samples()?) {
            (None, Some(n)) => Err(self.bad(
                "samples",
                format!(
                    "the problem file has no [tolerances] table to sample (nor is a \
                     tolerances dict given), got {n}"
                ),
            )),
            (Some(t), Some(n)) => Ok(Some(Tolerances { samples: n, ..t })),
            (t, None) => Ok(t),
        }
    }

    /// `samples`, 1 to [`MAX_SAMPLES`].
    fn samples(&self) -> PyResult<Option<usize>> {
        Ok(self
            .count("samples", 1..=MAX_SAMPLES as u64)?
            .map(|n| n as usize))
    }

    /// The robust objective of `optimize` in `model` with the tolerances it spreads over
    /// (`problem`'s, those of the call), `None` for the nominal one: `objective`, else the
    /// file's `[optimize] objective`, else nominal; a robust one only in the simulation
    /// model, and over tolerances.
    pub fn goal(
        &self,
        problem: &Problem,
        model: SpeedModel,
    ) -> PyResult<Option<(Goal, Tolerances)>> {
        let given = match self.text("objective")? {
            None => None,
            Some(name) => Some(Goal::from_name(&name).ok_or_else(|| {
                self.bad(
                    "objective",
                    format!("must be \"nominal\", \"p10\" or \"yield\", got {name:?}"),
                )
            })?),
        };
        let goal = given.or(problem.objective).unwrap_or_default();
        let name = goal.name();
        if goal == Goal::Nominal {
            return Ok(None);
        }
        if model == SpeedModel::Formula {
            let message =
                format!("\"{name}\" is the simulation model's: leave out model=\"formula\"");
            return Err(self.bad("objective", message));
        }
        let Some(tol) = problem.tolerances.clone() else {
            let message = format!(
                "\"{name}\" is a spread over [tolerances], which the problem file has not \
                 (nor is a tolerances dict given)"
            );
            return Err(self.bad("objective", message));
        };
        Ok(Some((goal, tol)))
    }
}

/// The TOML table of a `tolerances` dict.
fn table(given: &Bound<'_, PyAny>) -> PyResult<toml::Table> {
    let Ok(dict) = given.cast::<PyDict>() else {
        let message = format!(
            "must be a dict shaped like a [tolerances] table, got {}",
            given.repr()?
        );
        return Err(in_table("tolerances", message, given.py()));
    };
    let mut table = toml::Table::new();
    for (key, v) in dict.iter() {
        let Ok(name) = key.extract::<String>() else {
            let message = format!("its keys must be texts, got {}", key.repr()?);
            return Err(in_table("tolerances", message, given.py()));
        };
        let value = value(&v, &format!("tolerances.{name}"))?;
        table.insert(name, value);
    }
    Ok(table)
}

/// The TOML value of a Python value: a bool, a text, a list, tuple or dict of values, a
/// whole number (an `int` or a numpy integer), or a number; anything else is refused naming
/// `key`.
fn value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let values = v.try_iter()?.map(|item| value(&item?, key));
        return Ok(toml::Value::Array(values.collect::<PyResult<_>>()?));
    }
    if let Ok(dict) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, item) in dict.iter() {
            let name: String = k.extract()?;
            let inner = value(&item, &format!("{key}.{name}"))?;
            table.insert(name, inner);
        }
        return Ok(toml::Value::Table(table));
    }
    if !v.is_instance_of::<PyFloat>()
        && let Ok(n) = v.extract::<i64>()
    {
        return Ok(toml::Value::Integer(n));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    let message = format!(
        "must be a number, a text with units or a [low, high] list, got {}",
        v.repr()?
    );
    Err(in_table(key, message, v.py()))
}

/// A bad entry `key` of a `tolerances` dict, worded as the reader's errors of the table.
fn in_table(key: &str, message: String, py: Python<'_>) -> PyErr {
    Failure::Problem(ProblemError::nowhere(key, message)).into_pyerr(py)
}
