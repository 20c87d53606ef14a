//! A call's keyword arguments (each a parameter of the native function's signature) to the
//! engine's settings, each checked as the command line checks its flag, within the limits of
//! `stickslip::problem::limits`; a bad one raises `ProblemError` naming the argument.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use stickslip::front_end::SimulationOverrides;
use stickslip::model::{Design, ThicknessRule, Variable};
use stickslip::problem::limits::{MAX_CYCLES, MAX_MODES, MAX_STARTS, MAX_THREADS};
use stickslip::problem::{Damping, DampingModel, Problem, SimulationSettings, SpeedModel};
use stickslip::units::{Dimension, parse_quantity};

use crate::commands::Run;
use crate::failure::Failure;

/// The keyword arguments of one call, by name (`None`: not given).
pub struct Options<'py> {
    py: Python<'py>,
    given: Vec<(&'static str, Option<Bound<'py, PyAny>>)>,
}

impl<'py> Options<'py> {
    /// The arguments `given`, each with its keyword.
    pub fn new(py: Python<'py>, given: Vec<(&'static str, Option<Bound<'py, PyAny>>)>) -> Self {
        Options { py, given }
    }

    /// A bad value of `key`, as `ProblemError`.
    pub fn bad(&self, key: &str, message: impl std::fmt::Display) -> PyErr {
        Failure::input(Some(key), message).into_pyerr(self.py)
    }

    /// The argument `key`, unless missing or `None`.
    pub fn get(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let value = self.given.iter().find(|(k, _)| *k == key);
        Ok(value.and_then(|(_, v)| v.clone()).filter(|v| !v.is_none()))
    }

    /// A whole number in `range`.
    pub fn count(&self, key: &str, range: std::ops::RangeInclusive<u64>) -> PyResult<Option<u64>> {
        let Some(v) = self.get(key)? else {
            return Ok(None);
        };
        let n: i128 = v.extract()?;
        match u64::try_from(n) {
            Ok(n) if range.contains(&n) => Ok(Some(n)),
            _ => Err(self.bad(
                key,
                format!(
                    "must be a whole number from {} to {}, got {n}",
                    range.start(),
                    range.end()
                ),
            )),
        }
    }

    /// A number.
    pub fn number(&self, key: &str) -> PyResult<Option<f64>> {
        self.get(key)?.map(|v| v.extract::<f64>()).transpose()
    }

    /// A flag with its default.
    pub fn flag(&self, key: &str, default: bool) -> PyResult<bool> {
        Ok(self
            .get(key)?
            .map(|v| v.is_truthy())
            .transpose()?
            .unwrap_or(default))
    }

    /// A text.
    pub fn text(&self, key: &str) -> PyResult<Option<String>> {
        self.get(key)?.map(|v| v.extract::<String>()).transpose()
    }

    /// A quantity: a number in SI, or a text with units (`"127 um"`).
    pub fn quantity(&self, key: &str, dimension: Dimension) -> PyResult<Option<f64>> {
        self.get(key)?
            .map(|v| quantity(&v, key, dimension))
            .transpose()
    }

    /// A list of texts (a single text counts as a list of one).
    pub fn texts(&self, key: &str) -> PyResult<Vec<String>> {
        match self.get(key)? {
            None => Ok(Vec::new()),
            Some(v) if v.is_instance_of::<PyString>() => Ok(vec![v.extract()?]),
            Some(v) => v.extract(),
        }
    }

    /// `bless`: `None` or `False` checks, `True` blesses every problem, a name only that one.
    pub fn bless(&self) -> PyResult<Option<Option<String>>> {
        match self.get("bless")? {
            None => Ok(None),
            Some(b) if b.is_instance_of::<pyo3::types::PyBool>() => {
                Ok(b.is_truthy()?.then_some(None))
            }
            Some(b) => Ok(Some(Some(b.extract()?))),
        }
    }

    /// The worker threads (default: all cores).
    pub fn threads(&self) -> PyResult<Option<usize>> {
        Ok(self
            .count("threads", 1..=MAX_THREADS as u64)?
            .map(|t| t as usize))
    }

    /// `starts`, `seed`, `model` and `validate`.
    pub fn run(&self) -> PyResult<Run> {
        let model = match self.text("model")? {
            None => None,
            Some(name) => Some(SpeedModel::from_name(&name).ok_or_else(|| {
                self.bad(
                    "model",
                    format!("must be \"simulation\" or \"formula\", got {name:?}"),
                )
            })?),
        };
        Ok(Run {
            starts: self.count("starts", 1..=MAX_STARTS as u64)?.unwrap_or(32) as usize,
            seed: self.count("seed", 0..=u64::MAX)?.unwrap_or(0),
            model,
            validate: self.flag("validate", true)?,
        })
    }

    /// The problem's `[simulation]` with the arguments' overrides, by the command line's
    /// rules ([`SimulationOverrides::apply`]).
    pub fn simulation(&self, problem: &Problem) -> PyResult<SimulationSettings> {
        let count = |key, high| Ok::<_, PyErr>(self.count(key, 1..=high)?.map(|n| n as usize));
        let overrides = SimulationOverrides {
            modes: count("modes", MAX_MODES as u64)?,
            damping_ratio: self.damping_ratio()?,
            damping_model: self.damping_model(&problem.simulation.damping_model)?,
            static_friction: self.number("static_friction")?,
            kinetic_friction: self.number("kinetic_friction")?,
            cycles: count("cycles", MAX_CYCLES as u64)?,
            max_cycles: count("max_cycles", MAX_CYCLES as u64)?,
            settle: self.number("settle")?,
            require_settled: self.flag("require_settled", false)?,
            vertical: self.flag("vertical", false)?,
        };
        overrides
            .apply(&problem.simulation)
            .map_err(|e| self.bad(e.key, format!("must be {}, got {}", e.rule, e.value)))
    }

    /// `damping_ratio`: a ratio, or a `(low, high)` range.
    fn damping_ratio(&self) -> PyResult<Option<Damping>> {
        let Some(d) = self.get("damping_ratio")? else {
            return Ok(None);
        };
        Ok(Some(match d.extract::<f64>() {
            Ok(x) => Damping::Ratio(x),
            Err(_) => Damping::Range(d.extract::<[f64; 2]>()?),
        }))
    }

    /// `damping_model` (`"modal"` or `"rayleigh"`) with `rayleigh_ratios` and
    /// `rayleigh_frequencies`; a pair not given is the file's (`file`), when it has one.
    fn damping_model(&self, file: &DampingModel) -> PyResult<Option<DampingModel>> {
        let name = self.text("damping_model")?;
        let ratios = self.pair("rayleigh_ratios", Dimension::DIMENSIONLESS)?;
        let frequencies = self.pair("rayleigh_frequencies", Dimension::FREQUENCY)?;
        let rayleigh = ratios.is_some() || frequencies.is_some();
        match name.as_deref() {
            None if !rayleigh => return Ok(None),
            Some("modal") if rayleigh => {
                return Err(self.bad(
                    "damping_model",
                    "\"modal\" takes no rayleigh_ratios or rayleigh_frequencies",
                ));
            }
            Some("modal") => return Ok(Some(DampingModel::Modal)),
            None | Some("rayleigh") => {}
            Some(other) => {
                return Err(self.bad(
                    "damping_model",
                    format!("must be \"modal\" or \"rayleigh\", got {other:?}"),
                ));
            }
        }
        let (file_ratios, file_frequencies) = match *file {
            DampingModel::Rayleigh {
                ratios,
                frequencies,
            } => (Some(ratios), Some(frequencies)),
            DampingModel::Modal => (None, None),
        };
        let needed = |key: &str| {
            self.bad(
                key,
                "is required with damping_model=\"rayleigh\" (the problem has none)",
            )
        };
        Ok(Some(DampingModel::Rayleigh {
            ratios: ratios
                .or(file_ratios)
                .ok_or_else(|| needed("rayleigh_ratios"))?,
            frequencies: frequencies
                .or(file_frequencies)
                .ok_or_else(|| needed("rayleigh_frequencies"))?,
        }))
    }

    /// Two quantities of `dimension` (SI numbers or texts with units).
    fn pair(&self, key: &str, dimension: Dimension) -> PyResult<Option<[f64; 2]>> {
        let Some(v) = self.get(key)? else {
            return Ok(None);
        };
        let items: Vec<Bound<'py, PyAny>> = v.extract()?;
        match items.as_slice() {
            [a, b] => Ok(Some([
                quantity(a, key, dimension)?,
                quantity(b, key, dimension)?,
            ])),
            _ => Err(self.bad(key, format!("must be two values, got {}", items.len()))),
        }
    }

    /// The design to evaluate or simulate: `design`'s values (SI numbers or texts with
    /// units), else the problem's `[design]`, else what `[robot]` or `[bounds]` fixes.
    pub fn design(&self, problem: &Problem) -> PyResult<Design<f64>> {
        let Some(given) = self.get("design")? else {
            return problem
                .require_design()
                .copied()
                .map_err(|e| Failure::Problem(e).into_pyerr(self.py));
        };
        let given = given.cast_into::<PyDict>()?;
        for key in given.keys() {
            let key: String = key.extract()?;
            if Variable::from_key(&key).is_none() {
                return Err(self.bad("design", format!("unknown design variable `{key}`")));
            }
        }
        let mut values = [f64::NAN; 7];
        for v in Variable::ALL {
            let key = format!("design.{}", v.key());
            values[v.index()] = match given.get_item(v.key())? {
                Some(x) => match quantity(&x, &key, v.dimension())? {
                    x if x > 0.0 => x,
                    x => return Err(self.bad(&key, format!("must be positive, got {x}"))),
                },
                None => fallback(problem, v).ok_or_else(|| {
                    self.bad(&key, "missing (not in the problem's [design], nor fixed)")
                })?,
            };
        }
        Ok(Design::from_array(values))
    }
}

/// A variable's value when a given design omits it.
fn fallback(problem: &Problem, v: Variable) -> Option<f64> {
    let fixed = problem
        .bounds
        .as_ref()
        .and_then(|b| b.get(v))
        .filter(|r| r.is_fixed())
        .map(|r| r.low);
    problem
        .design
        .map(|d| d.get(v))
        .or(fixed)
        .or(if v == Variable::BodyMass {
            problem.body_mass
        } else {
            None
        })
        // the wang rule sets h_m itself
        .or(
            (v == Variable::MetalThickness && problem.model.thickness_rule == ThicknessRule::Wang)
                .then_some(0.0),
        )
}

/// A number in SI or a text with units, of `dimension`.
fn quantity(v: &Bound<'_, PyAny>, key: &str, dimension: Dimension) -> PyResult<f64> {
    let x = match v.extract::<f64>() {
        Ok(x) => x,
        Err(_) => {
            let text: String = v.extract()?;
            parse_quantity(&text, dimension)
                .map_err(|e| Failure::input(Some(key), e).into_pyerr(v.py()))?
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Failure::input(Some(key), format!("must be finite, got {x}")).into_pyerr(v.py()))
    }
}
