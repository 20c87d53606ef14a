//! The design constraints of a problem, as values against limits and as scaled slacks.
//!
//! An upper limit `value <= limit` has the slack `1 - value/limit`; a lower limit
//! `value >= limit` has `value/limit - 1`. Both are order one and non-negative when met.

use num_dual::DualNum;
use serde::Serialize;

use crate::model::{Design, Performance};
use crate::problem::Problem;
use crate::units::Dimension;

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
    /// Every constraint, in the order a problem lists them.
    pub const ALL: [ConstraintKind; 6] = [
        ConstraintKind::FrictionMargin,
        ConstraintKind::MinFrequencyRatio,
        ConstraintKind::MaxFrequencyRatio,
        ConstraintKind::MaxField,
        ConstraintKind::MaxTipDeflection,
        ConstraintKind::MinMuMax,
    ];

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

    /// The dimension of the value and the limit.
    pub fn dimension(self) -> Dimension {
        match self {
            ConstraintKind::FrictionMargin
            | ConstraintKind::MinFrequencyRatio
            | ConstraintKind::MaxFrequencyRatio
            | ConstraintKind::MinMuMax => Dimension::DIMENSIONLESS,
            ConstraintKind::MaxField => Dimension::FIELD,
            ConstraintKind::MaxTipDeflection => Dimension::LENGTH,
        }
    }

    /// The value of this constraint's key in `problem`, or `None` where the problem does not
    /// impose it (an optional limit left out).
    pub fn key(self, problem: &Problem) -> Option<f64> {
        let c = &problem.constraints;
        match self {
            ConstraintKind::FrictionMargin => Some(c.friction_margin),
            ConstraintKind::MinFrequencyRatio => Some(c.min_frequency_ratio),
            ConstraintKind::MaxFrequencyRatio => c.max_frequency_ratio,
            ConstraintKind::MaxField => Some(c.max_field),
            ConstraintKind::MaxTipDeflection => c.max_tip_deflection,
            ConstraintKind::MinMuMax => c.min_mu_max,
        }
    }
}

/// A constraint a problem imposes: which, and the value of its key (the limit itself, or
/// what the limit is made of: the margin of `margin * mu`, the fraction of `fraction * L`).
/// A constraint the problem leaves out has no `Constraint`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// Which constraint.
    pub kind: ConstraintKind,
    /// The value of its key.
    pub key: f64,
}

/// The constraints a problem imposes, in the order of [`ConstraintKind::ALL`].
pub fn imposed(problem: &Problem) -> Vec<Constraint> {
    ConstraintKind::ALL
        .into_iter()
        .filter_map(|kind| kind.key(problem).map(|key| Constraint { kind, key }))
        .collect()
}

impl Constraint {
    /// The value and the limit at a design, generic for differentiation.
    pub fn value_and_limit<T: DualNum<Primitive = f64> + Copy>(
        self,
        problem: &Problem,
        design: &Design<T>,
        perf: &Performance<T>,
    ) -> (T, T) {
        let key = self.key;
        match self.kind {
            ConstraintKind::FrictionMargin => (perf.mu_max, T::from(key * problem.friction)),
            ConstraintKind::MinFrequencyRatio | ConstraintKind::MaxFrequencyRatio => {
                (perf.frequency_ratio, T::from(key))
            }
            ConstraintKind::MaxField => (perf.electric_field, T::from(key)),
            ConstraintKind::MaxTipDeflection => (perf.tip_deflection, design.leg_length * key),
            ConstraintKind::MinMuMax => (perf.mu_max, T::from(key)),
        }
    }

    /// The scaled slack at a design (see [`slack`]).
    pub fn slack_at<T: DualNum<Primitive = f64> + Copy>(
        self,
        problem: &Problem,
        design: &Design<T>,
        perf: &Performance<T>,
    ) -> T {
        let (value, limit) = self.value_and_limit(problem, design, perf);
        slack(self.kind, value, limit)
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
    imposed(problem)
        .into_iter()
        .map(|c| {
            let (value, limit) = c.value_and_limit(problem, design, perf);
            let kind = c.kind;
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
