//! One-parameter studies: the fixed design, or the optimum, as one problem parameter moves.

use rayon::prelude::*;

use crate::evaluate::Evaluation;
use crate::model::Variable;
use crate::optimize::{self, OptimizeSettings, Status};
use crate::problem::{Problem, ProblemError, Range};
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
    /// A design variable (`body_mass` included): set in the fixed design, or fixed in the
    /// bounds of an optimising sweep.
    Design(Variable),
}

/// Why a sweep cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The parameter name is not known.
    #[error(
        "unknown sweep parameter `{0}` (friction, body_mass, max_voltage, max_frequency, legs, max_leg_length, or a design variable)"
    )]
    Unknown(String),
    /// The parameter needs `--optimize`, or cannot have it.
    #[error("`{0}` moves a bound: it needs --optimize")]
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
}

impl SweepParameter {
    /// The parameter of a name.
    pub fn from_name(name: &str) -> Result<Self, SweepError> {
        Ok(match name {
            "friction" => SweepParameter::Friction,
            "legs" => SweepParameter::Legs,
            "max_voltage" => SweepParameter::MaxVoltage,
            "max_frequency" => SweepParameter::MaxFrequency,
            "max_leg_length" => SweepParameter::MaxLegLength,
            other => SweepParameter::Design(
                Variable::from_key(other).ok_or_else(|| SweepError::Unknown(other.to_string()))?,
            ),
        })
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            SweepParameter::Friction => "friction",
            SweepParameter::Legs => "legs",
            SweepParameter::MaxVoltage => "max_voltage",
            SweepParameter::MaxFrequency => "max_frequency",
            SweepParameter::MaxLegLength => "max_leg_length",
            SweepParameter::Design(v) => v.key(),
        }
    }

    /// The dimension of its values.
    pub fn dimension(self) -> Dimension {
        match self {
            SweepParameter::Friction | SweepParameter::Legs => Dimension::DIMENSIONLESS,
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
        let bad = |why: String| SweepError::Value {
            name: self.name(),
            value,
            why,
        };
        if !(value.is_finite() && value > 0.0) {
            return Err(bad("must be a positive finite number".into()));
        }
        let mut p = problem.clone();
        let raise_upper = |p: &mut Problem, v: Variable| -> Result<(), SweepError> {
            let b = p
                .bounds
                .as_mut()
                .ok_or(SweepError::NeedsOptimize(self.name()))?;
            let r = b
                .get(v)
                .ok_or_else(|| bad(format!("{} has no bound", v.key())))?;
            if value < r.low {
                return Err(bad(format!(
                    "below the lower bound {} of {}",
                    r.low,
                    v.key()
                )));
            }
            b.set(
                v,
                Range {
                    low: r.low,
                    high: value,
                },
            );
            Ok(())
        };
        match self {
            SweepParameter::Friction => {
                if value >= 10.0 {
                    return Err(bad("friction must be in (0, 10)".into()));
                }
                p.friction = value;
            }
            SweepParameter::Legs => {
                if value.fract() != 0.0 || value > 1000.0 {
                    return Err(bad("legs must be a whole number from 1 to 1000".into()));
                }
                p.model.legs = value as u32;
            }
            SweepParameter::MaxVoltage
            | SweepParameter::MaxFrequency
            | SweepParameter::MaxLegLength => {
                if !optimizing {
                    return Err(SweepError::NeedsOptimize(self.name()));
                }
                let v = match self {
                    SweepParameter::MaxVoltage => Variable::Voltage,
                    SweepParameter::MaxFrequency => Variable::Frequency,
                    _ => Variable::LegLength,
                };
                raise_upper(&mut p, v)?;
            }
            SweepParameter::Design(v) => {
                if v == Variable::MetalThickness
                    && p.model.thickness_rule == crate::model::ThicknessRule::Wang
                {
                    return Err(bad("the wang rule sets metal_thickness".into()));
                }
                if optimizing {
                    let b = p
                        .bounds
                        .as_mut()
                        .ok_or(SweepError::Problem(ProblemError::nowhere(
                            "bounds",
                            "the [bounds] table is required to optimise",
                        )))?;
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
                        .ok_or(SweepError::Problem(ProblemError::nowhere(
                            "design",
                            "the [design] table is required",
                        )))?;
                    d.set(v, value);
                }
            }
        }
        Ok(p)
    }
}

/// One step of a sweep.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    /// The parameter's value, SI.
    pub value: f64,
    /// The design (fixed or optimal) and its performance.
    pub evaluation: Evaluation,
    /// For an optimising sweep, how the optimisation ended.
    pub status: Option<Status>,
    /// For an optimising sweep, the active constraints and bounds.
    pub active: Vec<String>,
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
    if param == SweepParameter::Legs {
        v = v.into_iter().map(f64::round).collect();
        v.dedup();
    }
    v
}

/// Runs the sweep: evaluates the fixed design, or with `optimize` re-optimises, at each value.
pub fn sweep(
    problem: &Problem,
    param: SweepParameter,
    values: &[f64],
    optimize: Option<&OptimizeSettings>,
) -> Result<Vec<SweepPoint>, SweepError> {
    let problems: Vec<Problem> = values
        .iter()
        .map(|&v| param.apply(problem, v, optimize.is_some()))
        .collect::<Result<_, _>>()?;
    problems
        .par_iter()
        .zip(values.par_iter())
        .map(|(p, &value)| match optimize {
            None => {
                let d = p.require_design()?;
                Ok(SweepPoint {
                    value,
                    evaluation: Evaluation::new(p, d),
                    status: None,
                    active: vec![],
                })
            }
            Some(s) => {
                let o = optimize::optimize(p, s, &|| {})?;
                let active = o.certificate.active_names();
                Ok(SweepPoint {
                    value,
                    evaluation: o.evaluation,
                    status: Some(o.status),
                    active,
                })
            }
        })
        .collect()
}
