//! The `[tolerances]` of a problem: how far each built leg and each floor may differ from
//! the nominal ones, and how many samples of that spread a robustness figure takes.

use serde::Serialize;

use crate::model::{Design, LegModel, ThicknessRule, Variable};

pub use crate::problem::limits::MAX_SAMPLES;

/// The default number of samples.
pub const DEFAULT_SAMPLES: usize = 64;
/// The default seed of the sample.
pub const DEFAULT_SEED: u64 = 1;

/// The half-width of a design variable's spread, sampled uniformly about its value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "half_width", rename_all = "snake_case")]
pub enum Spread {
    /// A fraction of the value (`"5%"` is 0.05), below 1.
    Relative(f64),
    /// An amount in the variable's SI unit (`"0.1 mm"` is 1e-4).
    Absolute(f64),
}

impl Spread {
    /// The value at the offset `t` in [-1, 1] of the half-width about `x`.
    pub fn at(self, x: f64, t: f64) -> f64 {
        match self {
            Spread::Relative(r) => x * (1.0 + r * t),
            Spread::Absolute(a) => x + a * t,
        }
    }
}

/// The floor's friction coefficient's spread.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FloorSpread {
    /// `[low, high]`, sampled uniformly.
    Range([f64; 2]),
    /// A fraction of the substrate's coefficient (`"15%"` is 0.15), below 1.
    Relative(f64),
}

impl FloorSpread {
    /// The coefficient at the unit offset `u` in [0, 1], about the substrate's `mu`.
    pub fn at(self, mu: f64, u: f64) -> f64 {
        match self {
            FloorSpread::Range([low, high]) => low + (high - low) * u,
            FloorSpread::Relative(r) => mu * (1.0 + r * (2.0 * u - 1.0)),
        }
    }
}

/// The checked `[tolerances]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tolerances {
    /// The design variables that spread, in the order of [`Variable::ALL`].
    pub variables: Vec<(Variable, Spread)>,
    /// The floor's friction coefficient (static and kinetic move together).
    pub friction: Option<FloorSpread>,
    /// The modal damping ratio's range, sampled log-uniformly; it replaces `[simulation]`'s
    /// damping for these figures.
    pub damping_ratio: Option<[f64; 2]>,
    /// The speed a leg must reach to count in the yield, m/s (default 0).
    pub min_speed: f64,
    /// Samples of the spread, 1 to [`MAX_SAMPLES`].
    pub samples: usize,
    /// The seed of the sample.
    pub seed: u64,
}

impl Tolerances {
    /// The spread of one variable, if it has one.
    pub fn spread(&self, v: Variable) -> Option<Spread> {
        self.variables
            .iter()
            .find(|(w, _)| *w == v)
            .map(|&(_, s)| s)
    }

    /// The dimensions of the sample: one a spread variable, then the friction and the
    /// damping where they spread.
    pub fn dimensions(&self) -> usize {
        self.variables.len()
            + usize::from(self.friction.is_some())
            + usize::from(self.damping_ratio.is_some())
    }

    /// Whether a sample's section is free-rule: under Wang's rule, where either layer's
    /// thickness spreads (the metal keeps its nominal thickness unless it spreads itself).
    pub fn frees_section(&self, model: &LegModel) -> bool {
        model.thickness_rule == ThicknessRule::Wang
            && (self.spread(Variable::PiezoThickness).is_some()
                || self.spread(Variable::MetalThickness).is_some())
    }

    /// The first variable a sample could make zero or negative at `design`: its key, the
    /// nominal value and the lowest sample.
    pub fn nonpositive(
        &self,
        model: &LegModel,
        design: &Design<f64>,
    ) -> Option<(Variable, f64, f64)> {
        let nominal = nominal_section(model, design);
        self.variables.iter().find_map(|&(v, s)| {
            let x = nominal.get(v);
            let low = s.at(x, -1.0);
            (low <= 0.0).then_some((v, x, low))
        })
    }
}

/// `design` with the metal thickness its rule gives (Wang's `h_p sqrt(E_p/E_m)`).
pub fn nominal_section(model: &LegModel, design: &Design<f64>) -> Design<f64> {
    let mut d = *design;
    if model.thickness_rule == ThicknessRule::Wang {
        let ratio = model.piezo.youngs_modulus / model.metal.youngs_modulus;
        d.metal_thickness = design.piezo_thickness * ratio.sqrt();
    }
    d
}
