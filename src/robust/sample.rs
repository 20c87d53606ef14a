//! The sample of a tolerance box: a seeded Latin hypercube of unit offsets, the same for
//! every design, so that two designs are compared on the same legs and floors; and each
//! offset made into a leg, a floor and a damping ratio about a nominal design.

use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::tolerances::{Tolerances, nominal_section};
use crate::model::{Design, ThicknessRule, Variable};
use crate::problem::{Damping, Problem, SimulationSettings};

/// `count` points of a Latin hypercube in `[0, 1)^dimensions` from `seed`: in each
/// dimension, one point in each of `count` equal cells.
pub fn latin_hypercube(dimensions: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(dimensions);
    for _ in 0..dimensions {
        let mut cells: Vec<usize> = (0..count).collect();
        cells.shuffle(&mut rng);
        let column = cells
            .into_iter()
            .map(|c| (c as f64 + rng.random::<f64>()) / count as f64)
            .collect();
        columns.push(column);
    }
    (0..count)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// One sampled robot: its legs' design and section rule, its floor and its damping.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Draw {
    /// The design, SI, the metal thickness always given.
    pub design: Design<f64>,
    /// `wang`, or `free` where a thickness spreads under Wang's rule.
    pub thickness_rule: ThicknessRule,
    /// The static friction coefficient.
    pub static_friction: f64,
    /// The kinetic friction coefficient.
    pub kinetic_friction: f64,
    /// The damping ratio (the `[simulation]` one where it does not spread).
    pub damping_ratio: Damping,
    /// What sets this robot apart, in words: `thin piezo, mu 0.35, damping 0.005`.
    pub description: String,
}

/// The words of a variable's low and high ends.
fn ends(v: Variable) -> (&'static str, &'static str) {
    match v {
        Variable::PiezoThickness => ("thin piezo", "thick piezo"),
        Variable::MetalThickness => ("thin metal", "thick metal"),
        Variable::LegLength => ("short leg", "long leg"),
        Variable::LegWidth => ("narrow leg", "wide leg"),
        Variable::Voltage => ("low voltage", "high voltage"),
        Variable::Frequency => ("low frequency", "high frequency"),
        Variable::BodyMass => ("light body", "heavy body"),
    }
}

/// A coefficient scaled with the floor: the floor's own where it is the substrate's.
fn scaled(coefficient: f64, mu: f64, floor: f64) -> f64 {
    if coefficient == mu {
        floor
    } else {
        coefficient * floor / mu
    }
}

/// The robot at the unit offsets `u` (of [`Tolerances::dimensions`]) about `design`, under
/// `problem` and `settings`.
pub fn draw(
    tol: &Tolerances,
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    u: &[f64],
) -> Draw {
    let mut d = nominal_section(&problem.model, design);
    let mut words = Vec::new();
    for (k, &(v, spread)) in tol.variables.iter().enumerate() {
        let t = 2.0 * u[k] - 1.0;
        d.set(v, spread.at(d.get(v), t));
        if t.abs() > 1.0 / 3.0 {
            let (low, high) = ends(v);
            words.push(if t < 0.0 { low } else { high }.to_string());
        }
    }
    let mut k = tol.variables.len();
    let (mut static_friction, mut kinetic_friction) =
        (settings.static_friction, settings.kinetic_friction);
    if let Some(floor) = tol.friction {
        let mu = floor.at(problem.friction, u[k]);
        static_friction = scaled(static_friction, problem.friction, mu);
        kinetic_friction = scaled(kinetic_friction, problem.friction, mu);
        words.push(format!("mu {}", round3(static_friction)));
        k += 1;
    }
    let mut damping_ratio = settings.damping_ratio;
    if let Some([low, high]) = tol.damping_ratio {
        let xi = (low.ln() + (high.ln() - low.ln()) * u[k]).exp();
        damping_ratio = Damping::Ratio(xi);
        words.push(format!("damping {}", round3(xi)));
    }
    let thickness_rule = if tol.frees_section(&problem.model) {
        ThicknessRule::Free
    } else {
        problem.model.thickness_rule
    };
    Draw {
        design: d,
        thickness_rule,
        static_friction,
        kinetic_friction,
        damping_ratio,
        description: if words.is_empty() {
            "near nominal".to_string()
        } else {
            words.join(", ")
        },
    }
}

/// `x` to three significant digits, for words.
fn round3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let d = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.d$}")
}

impl Draw {
    /// The problem and settings `simulate` runs this robot with.
    pub fn problem_and_settings(
        &self,
        problem: &Problem,
        settings: &SimulationSettings,
    ) -> (Problem, SimulationSettings) {
        let mut p = problem.clone();
        p.model.thickness_rule = self.thickness_rule;
        let s = SimulationSettings {
            static_friction: self.static_friction,
            kinetic_friction: self.kinetic_friction,
            damping_ratio: self.damping_ratio,
            ..*settings
        };
        (p, s)
    }
}
