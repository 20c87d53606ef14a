//! The problem file as TOML gives it: every value kept with its span, nothing checked yet.

use serde::Deserialize;
use toml::{Spanned, Value};

/// A value with its place in the file.
pub type Item = Spanned<Value>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProblem {
    pub name: Option<Spanned<String>>,
    pub materials: Option<Spanned<RawMaterials>>,
    pub robot: Option<Spanned<RawRobot>>,
    pub substrate: Option<Spanned<RawSubstrate>>,
    pub bounds: Option<Spanned<RawVariables>>,
    pub constraints: Option<Spanned<RawConstraints>>,
    pub design: Option<Spanned<RawVariables>>,
    pub simulation: Option<Spanned<RawSimulation>>,
    pub optimize: Option<Spanned<RawOptimize>>,
    pub tolerances: Option<Spanned<RawTolerances>>,
}

/// `[materials]`: each a library name or an inline table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMaterials {
    pub piezo: Option<Item>,
    pub metal: Option<Item>,
}

/// An inline piezo table (its values carry no spans of their own: errors point at the table).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPiezo {
    pub name: Option<String>,
    pub youngs_modulus: Option<Value>,
    pub density: Option<Value>,
    pub d31: Option<Value>,
    pub max_field: Option<Value>,
}

/// An inline metal table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMetal {
    pub name: Option<String>,
    pub youngs_modulus: Option<Value>,
    pub density: Option<Value>,
}

/// `[robot]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    pub legs: Option<Item>,
    pub body_mass: Option<Item>,
    pub thickness_rule: Option<Item>,
}

/// `[substrate]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSubstrate {
    pub friction: Option<Item>,
}

/// `[bounds]` and `[design]`: the design variables.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariables {
    pub piezo_thickness: Option<Item>,
    pub metal_thickness: Option<Item>,
    pub leg_length: Option<Item>,
    pub leg_width: Option<Item>,
    pub voltage: Option<Item>,
    pub frequency: Option<Item>,
    pub body_mass: Option<Item>,
}

impl RawVariables {
    /// The entries in the order of `Variable::ALL`.
    pub fn entries(&self) -> [&Option<Item>; 7] {
        [
            &self.piezo_thickness,
            &self.metal_thickness,
            &self.leg_length,
            &self.leg_width,
            &self.voltage,
            &self.frequency,
            &self.body_mass,
        ]
    }
}

/// `[constraints]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConstraints {
    pub friction_margin: Option<Item>,
    pub min_frequency_ratio: Option<Item>,
    pub max_frequency_ratio: Option<Item>,
    pub max_field: Option<Item>,
    pub max_tip_deflection: Option<Item>,
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSimulation {
    pub modes: Option<Item>,
    pub damping_ratio: Option<Item>,
    pub static_friction: Option<Item>,
    pub kinetic_friction: Option<Item>,
    pub cycles: Option<Item>,
    pub max_cycles: Option<Item>,
    pub settle: Option<Item>,
    pub require_settled: Option<Item>,
    pub vertical: Option<Item>,
    pub damping_model: Option<Item>,
    pub rayleigh_ratios: Option<Item>,
    pub rayleigh_frequencies: Option<Item>,
}

/// `[optimize]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOptimize {
    pub model: Option<Item>,
    pub objective: Option<Item>,
}

/// `[tolerances]`: a half-width for any design variable, the floor's friction, the damping
/// ratio's range, and the sample.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerances {
    pub piezo_thickness: Option<Item>,
    pub metal_thickness: Option<Item>,
    pub leg_length: Option<Item>,
    pub leg_width: Option<Item>,
    pub voltage: Option<Item>,
    pub frequency: Option<Item>,
    pub body_mass: Option<Item>,
    pub friction: Option<Item>,
    pub damping_ratio: Option<Item>,
    pub min_speed: Option<Item>,
    pub samples: Option<Item>,
    pub seed: Option<Item>,
}

impl RawTolerances {
    /// The design variables' entries in the order of `Variable::ALL`.
    pub fn variables(&self) -> [&Option<Item>; 7] {
        [
            &self.piezo_thickness,
            &self.metal_thickness,
            &self.leg_length,
            &self.leg_width,
            &self.voltage,
            &self.frequency,
            &self.body_mass,
        ]
    }
}
