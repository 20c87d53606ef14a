//! One-parameter studies: the fixed design, or the optimum, as one problem parameter moves.

use rayon::prelude::*;

use crate::model::Variable;
use crate::problem::limits::{self, MAX_MODES, SettingsError};
use crate::problem::{Damping, Problem, ProblemError, Range};
use crate::study::{self, Optimiser, Plan, Point, PointByPoint, StudyError};
use crate::units::Dimension;

/// What a sweep moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepParameter {
    /// The substrate's friction coefficient.
    Friction,
    /// The number of legs (whole numbers).
    Legs,
    /// The upper end of the voltage bound (optimising sweeps).
    MaxVoltage,
    /// The upper end of the frequency bound (optimising sweeps).
    MaxFrequency,
    /// The upper end of the leg-length bound (optimising sweeps).
    MaxLegLength,
    /// The simulation's modal damping ratio (changes the simulation, not the formula).
    DampingRatio,
    /// The simulation's number of modes (whole numbers).
    Modes,
    /// A design variable (`body_mass` included): set in the fixed design, or fixed in the
    /// bounds of an optimising sweep.
    Design(Variable),
}

/// Why a sweep cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The parameter name is not known.
    #[error("unknown sweep parameter `{0}` ({known})", known = known_names())]
    Unknown(String),
    /// The parameter moves a bound, so only an optimising sweep can move it.
    #[error("`{0}` moves a bound: it needs an optimising sweep")]
    NeedsOptimize(&'static str),
    /// A value is out of range.
    #[error("{name} = {value} is not allowed: {why}")]
    Value {
        /// the parameter
        name: &'static str,
        /// the value
        value: f64,
        /// why
        why: String,
    },
    /// The problem lacks a table the sweep needs.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

/// A settings rule as a sweep value's reason: `must be RULE`.
fn rule(e: &SettingsError) -> String {
    format!("must be {}", e.rule)
}

/// The parameters that are not design variables, by name.
const NAMED: [(&str, SweepParameter); 7] = [
    ("friction", SweepParameter::Friction),
    ("legs", SweepParameter::Legs),
    ("max_voltage", SweepParameter::MaxVoltage),
    ("max_frequency", SweepParameter::MaxFrequency),
    ("max_leg_length", SweepParameter::MaxLegLength),
    ("damping_ratio", SweepParameter::DampingRatio),
    ("modes", SweepParameter::Modes),
];

/// Every parameter's name, for the error of an unknown one.
fn known_names() -> String {
    let named = NAMED.map(|(n, _)| n).join(", ");
    let design = Variable::ALL.map(Variable::key).join(", ");
    format!("{named}, or a design variable: {design}")
}

impl SweepParameter {
    /// The parameter of a name, as problem files name it: in any case, with `-` for `_`,
    /// and with a table's prefix (`substrate.friction`, `design.voltage`) dropped.
    pub fn from_name(name: &str) -> Result<Self, SweepError> {
        let key = name.trim().to_ascii_lowercase().replace('-', "_");
        let key = key.rsplit_once('.').map_or(key.as_str(), |(_, k)| k);
        NAMED
            .iter()
            .find(|(n, _)| *n == key)
            .map(|&(_, p)| p)
            .or_else(|| Variable::from_key(key).map(SweepParameter::Design))
            .ok_or_else(|| SweepError::Unknown(name.to_string()))
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            SweepParameter::Design(v) => v.key(),
            named => NAMED
                .iter()
                .find(|(_, p)| *p == named)
                .map_or("", |(n, _)| n),
        }
    }

    /// The dimension of its values.
    pub fn dimension(self) -> Dimension {
        match self {
            SweepParameter::Friction
            | SweepParameter::Legs
            | SweepParameter::DampingRatio
            | SweepParameter::Modes => Dimension::DIMENSIONLESS,
            SweepParameter::MaxVoltage => Dimension::VOLTAGE,
            SweepParameter::MaxFrequency => Dimension::FREQUENCY,
            SweepParameter::MaxLegLength => Dimension::LENGTH,
            SweepParameter::Design(v) => v.dimension(),
        }
    }

    /// `problem` with this parameter set to `value`.
    pub fn apply(
        self,
        problem: &Problem,
        value: f64,
        optimizing: bool,
    ) -> Result<Problem, SweepError> {
        let bad = |why: String| self.bad(value, why);
        if !(value.is_finite() && value > 0.0) {
            return Err(bad("must be a positive finite number".into()));
        }
        let mut p = problem.clone();
        match self {
            SweepParameter::Friction => {
                limits::friction("friction", value).map_err(|e| bad(rule(&e)))?;
                // the simulation's coefficients follow the floor's where they are its own
                let sim = &mut p.simulation;
                if (sim.static_friction, sim.kinetic_friction)
                    == (problem.friction, problem.friction)
                {
                    *sim = sim.with_friction(value);
                }
                p.friction = value;
            }
            SweepParameter::Legs => {
                p.model.legs = limits::legs(value).map_err(|e| bad(rule(&e)))?;
            }
            SweepParameter::DampingRatio => {
                p.simulation.damping_ratio = Damping::Ratio(value);
                p.simulation.validate().map_err(|e| bad(rule(&e)))?;
            }
            SweepParameter::Modes => {
                if value.fract() != 0.0 {
                    return Err(bad(format!("must be {}", limits::whole_rule(1, MAX_MODES))));
                }
                p.simulation.modes = value as usize;
                p.simulation.validate().map_err(|e| bad(rule(&e)))?;
            }
            SweepParameter::MaxVoltage => {
                self.raise_upper(&mut p, Variable::Voltage, value, optimizing)?
            }
            SweepParameter::MaxFrequency => {
                self.raise_upper(&mut p, Variable::Frequency, value, optimizing)?
            }
            SweepParameter::MaxLegLength => {
                self.raise_upper(&mut p, Variable::LegLength, value, optimizing)?
            }
            SweepParameter::Design(v) => self.set_design(&mut p, v, value, optimizing)?,
        }
        Ok(p)
    }

    /// A value this parameter cannot take, and why.
    fn bad(self, value: f64, why: String) -> SweepError {
        SweepError::Value {
            name: self.name(),
            value,
            why,
        }
    }

    /// Raises the upper end of `v`'s bound to `value` (an optimising sweep's).
    fn raise_upper(
        self,
        p: &mut Problem,
        v: Variable,
        value: f64,
        optimizing: bool,
    ) -> Result<(), SweepError> {
        let needs = SweepError::NeedsOptimize(self.name());
        let b = p.bounds.as_mut().filter(|_| optimizing).ok_or(needs)?;
        let r = b
            .get(v)
            .ok_or_else(|| self.bad(value, format!("{} has no bound", v.key())))?;
        if value < r.low {
            let why = format!("below the lower bound {} of {}", r.low, v.key());
            return Err(self.bad(value, why));
        }
        b.set(
            v,
            Range {
                low: r.low,
                high: value,
            },
        );
        Ok(())
    }

    /// Sets design variable `v` to `value`: in the fixed design, or by fixing its bound in
    /// an optimising sweep.
    fn set_design(
        self,
        p: &mut Problem,
        v: Variable,
        value: f64,
        optimizing: bool,
    ) -> Result<(), SweepError> {
        if v == Variable::MetalThickness
            && p.model.thickness_rule == crate::model::ThicknessRule::Wang
        {
            return Err(self.bad(value, "the wang rule sets metal_thickness".into()));
        }
        let end = p.end;
        let missing = |key, why| SweepError::Problem(ProblemError::missing_table(end, key, why));
        if optimizing {
            let b = p
                .bounds
                .as_mut()
                .ok_or_else(|| missing("bounds", "the [bounds] table is required to optimise"))?;
            b.set(
                v,
                Range {
                    low: value,
                    high: value,
                },
            );
            if v == Variable::BodyMass {
                p.body_mass = Some(value);
            }
        } else {
            let d = p
                .design
                .as_mut()
                .ok_or_else(|| missing("design", "the [design] table is required"))?;
            d.set(v, value);
        }
        Ok(())
    }
}

/// `steps` values from `from` to `to` (whole numbers for `legs`).
pub fn values(param: SweepParameter, from: f64, to: f64, steps: usize) -> Vec<f64> {
    let n = steps.max(1);
    let mut v: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                from
            } else {
                from + (to - from) * i as f64 / (n - 1) as f64
            }
        })
        .collect();
    if matches!(param, SweepParameter::Legs | SweepParameter::Modes) {
        v = v.into_iter().map(f64::round).collect();
        v.dedup();
    }
    v
}

/// A sweep ready to run: the problem at each value, and how each is answered.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The parameter's values, SI.
    values: Vec<f64>,
    /// The problem at each value.
    problems: Vec<Problem>,
    /// How the optimised steps continue along the values (none for a fixed design).
    plan: Option<Plan>,
    /// Whether every answer is also simulated.
    validate: bool,
}

impl Sweep {
    /// The sweep of `param` over `values`: the fixed design evaluated, or with an optimiser
    /// re-optimised, at each value; with `validate` every answer is also simulated. The
    /// formula model's steps are continued along branches from both ends, the simulation
    /// model's in order, each also starting from its neighbour's optimum, then back
    /// ([`study::continue_along`]).
    pub fn new(
        problem: &Problem,
        param: SweepParameter,
        values: &[f64],
        optimiser: Option<&Optimiser>,
        validate: bool,
    ) -> Result<Self, SweepError> {
        let problems: Vec<Problem> = values
            .iter()
            .map(|&v| param.apply(problem, v, optimiser.is_some()))
            .collect::<Result<_, _>>()?;
        let plan = optimiser.map(|o| match o {
            Optimiser::Formula(s) => Plan::Branches {
                settings: *s,
                ends: Box::default(),
            },
            Optimiser::Simulation(w) => Plan::PointByPoint(PointByPoint {
                settings: *w,
                given: Vec::new(),
                hints: Vec::new(),
                parameters: Vec::new(),
                shared_runs: false,
                pipelined: false,
                backward: true,
            }),
        });
        Ok(Sweep {
            values: values.to_vec(),
            problems,
            plan,
            validate,
        })
    }

    /// How many times [`Sweep::run`] calls its `progress`: as its plan says (none for a
    /// fixed design).
    pub fn steps(&self) -> usize {
        self.plan
            .as_ref()
            .map_or(0, |p| p.steps(self.problems.len()))
    }

    /// The answer at each value, in order; `progress` is called as each optimised step ends
    /// ([`Sweep::steps`] times).
    pub fn run(self, progress: &(dyn Fn() + Sync)) -> Result<Vec<Point<f64>>, SweepError> {
        let problems = &self.problems;
        let mut answers: Vec<Point> = match self.plan {
            None => problems
                .par_iter()
                .map(|p| Ok(Point::of_design(p, p.require_design()?)))
                .collect::<Result<_, ProblemError>>()?,
            Some(plan) => study::continue_along(problems, plan, progress)
                .map_err(StudyError::into_error::<SweepError>)?,
        };
        if self.validate {
            let mut pairs: Vec<(&Problem, &mut Point)> =
                problems.iter().zip(answers.iter_mut()).collect();
            study::judge_all(&mut pairs);
        }
        Ok(self
            .values
            .iter()
            .zip(answers)
            .map(|(&value, answer)| answer.at(value))
            .collect())
    }
}

/// Runs the sweep ([`Sweep::new`], then [`Sweep::run`]): each step at its value.
pub fn sweep(
    problem: &Problem,
    param: SweepParameter,
    values: &[f64],
    optimiser: Option<&Optimiser>,
    validate: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point<f64>>, SweepError> {
    Sweep::new(problem, param, values, optimiser, validate)?.run(progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_is_found_by_its_own_name() {
        let design = Variable::ALL.map(SweepParameter::Design);
        for p in NAMED.map(|(_, p)| p).into_iter().chain(design) {
            assert_eq!(SweepParameter::from_name(p.name()), Ok(p));
        }
        let p = SweepParameter::from_name("Substrate.Friction");
        assert_eq!(p, Ok(SweepParameter::Friction));
        assert_eq!(
            SweepParameter::from_name("design.body-mass"),
            Ok(SweepParameter::Design(Variable::BodyMass))
        );
        assert!(SweepParameter::from_name("nope").is_err());
    }
}
