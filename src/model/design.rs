//! The design variables of a leg and the robot it carries.

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::units::Dimension;

/// How the metal layer's thickness is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ThicknessRule {
    /// Wang's condition (the paper's eq. 6), `h_m = h_p*sqrt(E_p/E_m)`: the neutral axis on
    /// the interface, the bender's electromechanical coupling at its best.
    Wang,
    /// `h_m` is a design variable of its own; the neutral axis is wherever it falls.
    Free,
}

/// One design variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// `h_p`, m.
    PiezoThickness,
    /// `h_m`, m (a variable under the free rule only).
    MetalThickness,
    /// `L`, m.
    LegLength,
    /// `b`, the width of one leg, m.
    LegWidth,
    /// `V0`, the sawtooth amplitude, V.
    Voltage,
    /// `f = 1/T`, Hz.
    Frequency,
    /// `m_b`, kg.
    BodyMass,
}

impl Variable {
    /// All variables in their fixed order (the order of [`Design::to_array`]).
    pub const ALL: [Variable; 7] = [
        Variable::PiezoThickness,
        Variable::MetalThickness,
        Variable::LegLength,
        Variable::LegWidth,
        Variable::Voltage,
        Variable::Frequency,
        Variable::BodyMass,
    ];

    /// The key used in problem files and JSON.
    pub fn key(self) -> &'static str {
        match self {
            Variable::PiezoThickness => "piezo_thickness",
            Variable::MetalThickness => "metal_thickness",
            Variable::LegLength => "leg_length",
            Variable::LegWidth => "leg_width",
            Variable::Voltage => "voltage",
            Variable::Frequency => "frequency",
            Variable::BodyMass => "body_mass",
        }
    }

    /// The variable of a problem-file key.
    pub fn from_key(key: &str) -> Option<Variable> {
        Variable::ALL.into_iter().find(|v| v.key() == key)
    }

    /// The physical dimension of the variable.
    pub fn dimension(self) -> Dimension {
        match self {
            Variable::PiezoThickness
            | Variable::MetalThickness
            | Variable::LegLength
            | Variable::LegWidth => Dimension::LENGTH,
            Variable::Voltage => Dimension::VOLTAGE,
            Variable::Frequency => Dimension::FREQUENCY,
            Variable::BodyMass => Dimension::MASS,
        }
    }

    /// Index into [`Design::to_array`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Variable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// A full design, generic in its number type so that the model can be differentiated.
/// Under the Wang rule `metal_thickness` is ignored by the model (it follows from `h_p`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Design<T> {
    /// `h_p`, m.
    pub piezo_thickness: T,
    /// `h_m`, m.
    pub metal_thickness: T,
    /// `L`, m.
    pub leg_length: T,
    /// `b`, width of one leg, m.
    pub leg_width: T,
    /// `V0`, V.
    pub voltage: T,
    /// `f`, Hz.
    pub frequency: T,
    /// `m_b`, kg.
    pub body_mass: T,
}

impl<T: Copy> Design<T> {
    /// The variables in the order of [`Variable::ALL`].
    pub fn to_array(&self) -> [T; 7] {
        [
            self.piezo_thickness,
            self.metal_thickness,
            self.leg_length,
            self.leg_width,
            self.voltage,
            self.frequency,
            self.body_mass,
        ]
    }

    /// The inverse of [`Design::to_array`].
    pub fn from_array(a: [T; 7]) -> Self {
        Design {
            piezo_thickness: a[0],
            metal_thickness: a[1],
            leg_length: a[2],
            leg_width: a[3],
            voltage: a[4],
            frequency: a[5],
            body_mass: a[6],
        }
    }

    /// The value of one variable.
    pub fn get(&self, v: Variable) -> T {
        self.to_array()[v.index()]
    }

    /// Sets one variable.
    pub fn set(&mut self, v: Variable, value: T) {
        let mut a = self.to_array();
        a[v.index()] = value;
        *self = Design::from_array(a);
    }
}
