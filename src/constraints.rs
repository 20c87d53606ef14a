//! The design constraints of a problem, as values against limits and as scaled slacks.
//!
//! An upper limit `value <= limit` has the slack `1 - value/limit`; a lower limit
//! `value >= limit` has `value/limit - 1`. Both are order one and non-negative when met.

use num_dual::DualNum;
use serde::Serialize;

use crate::model::{Design, Performance};
use crate::problem::Problem;

/// Which constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// `mu_max >= friction_margin * mu`: net motion with a margin (eq. 44).
    FrictionMargin,
    /// `f/f0 >= min_frequency_ratio`: the stick phase holds (eq. 34).
    MinFrequencyRatio,
    /// `f/f0 <= max_frequency_ratio`: the user's ceiling on the drive frequency.
    MaxFrequencyRatio,
    /// `V0/h_p <= max_field`: the ceramic does not depole.
    MaxField,
    /// `delta <= max_tip_deflection * L`: the quasi-static tip deflection at `V0`.
    MaxTipDeflection,
    /// `mu_max >= tau`: a roughness tolerance target (the Pareto sweep's epsilon constraint).
    MinMuMax,
}

/// Whether a constraint bounds its value from above or from below.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    /// `value >= limit`.
    Lower,
    /// `value <= limit`.
    Upper,
}

impl ConstraintKind {
    /// The name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            ConstraintKind::FrictionMargin => "friction_margin",
            ConstraintKind::MinFrequencyRatio => "min_frequency_ratio",
            ConstraintKind::MaxFrequencyRatio => "max_frequency_ratio",
            ConstraintKind::MaxField => "max_field",
            ConstraintKind::MaxTipDeflection => "max_tip_deflection",
            ConstraintKind::MinMuMax => "min_mu_max",
        }
    }

    /// Lower or upper limit.
    pub fn sense(self) -> Sense {
        match self {
            ConstraintKind::FrictionMargin
            | ConstraintKind::MinFrequencyRatio
            | ConstraintKind::MinMuMax => Sense::Lower,
            _ => Sense::Upper,
        }
    }

    /// The unit of the value and the limit.
    pub fn unit(self) -> &'static str {
        match self {
            ConstraintKind::FrictionMargin
            | ConstraintKind::MinFrequencyRatio
            | ConstraintKind::MaxFrequencyRatio
            | ConstraintKind::MinMuMax => "1",
            ConstraintKind::MaxField => "V/m",
            ConstraintKind::MaxTipDeflection => "m",
        }
    }
}

/// The constraints a problem imposes, in a fixed order.
pub fn active_kinds(problem: &Problem) -> Vec<ConstraintKind> {
    let c = &problem.constraints;
    let mut kinds = vec![
        ConstraintKind::FrictionMargin,
        ConstraintKind::MinFrequencyRatio,
    ];
    if c.max_frequency_ratio.is_some() {
        kinds.push(ConstraintKind::MaxFrequencyRatio);
    }
    kinds.push(ConstraintKind::MaxField);
    if c.max_tip_deflection.is_some() {
        kinds.push(ConstraintKind::MaxTipDeflection);
    }
    if c.min_mu_max.is_some() {
        kinds.push(ConstraintKind::MinMuMax);
    }
    kinds
}

/// The value and the limit of one constraint, generic for differentiation.
pub fn value_and_limit<T: DualNum<Primitive = f64> + Copy>(
    kind: ConstraintKind,
    problem: &Problem,
    design: &Design<T>,
    perf: &Performance<T>,
) -> (T, T) {
    let c = &problem.constraints;
    match kind {
        ConstraintKind::FrictionMargin => {
            (perf.mu_max, T::from(c.friction_margin * problem.friction))
        }
        ConstraintKind::MinFrequencyRatio => (perf.frequency_ratio, T::from(c.min_frequency_ratio)),
        ConstraintKind::MaxFrequencyRatio => (
            perf.frequency_ratio,
            T::from(c.max_frequency_ratio.unwrap_or(f64::INFINITY)),
        ),
        ConstraintKind::MaxField => (perf.electric_field, T::from(c.max_field)),
        ConstraintKind::MaxTipDeflection => (
            perf.tip_deflection,
            design.leg_length * c.max_tip_deflection.unwrap_or(f64::INFINITY),
        ),
        ConstraintKind::MinMuMax => (perf.mu_max, T::from(c.min_mu_max.unwrap_or(0.0))),
    }
}

/// The scaled slack: `1 - value/limit` for an upper limit, `value/limit - 1` for a lower.
pub fn slack<T: DualNum<Primitive = f64> + Copy>(kind: ConstraintKind, value: T, limit: T) -> T {
    match kind.sense() {
        Sense::Upper => -(value / limit) + 1.0,
        Sense::Lower => value / limit - 1.0,
    }
}

/// A constraint whose scaled slack is at least `-1e-12` counts as met: a design sitting on a
/// limit is there only to rounding.
pub const SATISFIED_TOLERANCE: f64 = 1e-12;

/// One constraint evaluated at a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintValue {
    /// Which constraint.
    pub kind: ConstraintKind,
    /// Its value (SI).
    pub value: f64,
    /// Its limit (SI).
    pub limit: f64,
    /// Scaled slack, non-negative when met.
    pub slack: f64,
    /// Whether it is met.
    pub satisfied: bool,
    /// How far the limit moves per unit of the file's key (SI): `mu` for
    /// `friction_margin` (limit `margin*mu`), `L` for `max_tip_deflection` (limit
    /// `fraction*L`), 1 where the key is the limit.
    pub limit_per_key: f64,
}

impl ConstraintKind {
    /// The unit the file's key is best read in, and its size in SI units: `V/um` for
    /// `max_field`, otherwise the key's own (a pure number).
    pub fn key_unit(self) -> (&'static str, f64) {
        match self {
            ConstraintKind::MaxField => ("V/um", 1e6),
            _ => ("unit", 1.0),
        }
    }

    /// `d limit / d key` at a design of leg length `leg_length` (see
    /// [`ConstraintValue::limit_per_key`]).
    fn limit_per_key(self, problem: &Problem, leg_length: f64) -> f64 {
        match self {
            ConstraintKind::FrictionMargin => problem.friction,
            ConstraintKind::MaxTipDeflection => leg_length,
            _ => 1.0,
        }
    }
}

/// Every constraint of the problem at one design.
pub fn evaluate(
    problem: &Problem,
    design: &Design<f64>,
    perf: &Performance<f64>,
) -> Vec<ConstraintValue> {
    active_kinds(problem)
        .into_iter()
        .map(|kind| {
            let (value, limit) = value_and_limit(kind, problem, design, perf);
            let s = slack(kind, value, limit);
            ConstraintValue {
                kind,
                value,
                limit,
                slack: s,
                satisfied: s >= -SATISFIED_TOLERANCE,
                limit_per_key: kind.limit_per_key(problem, design.leg_length),
            }
        })
        .collect()
}
