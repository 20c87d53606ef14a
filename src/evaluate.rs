//! Evaluating one design: its performance and every constraint, in the shape reports use.

use serde::Serialize;

use crate::constraints::{self, ConstraintValue};
use crate::model::{Design, Performance, Variable};
use crate::problem::Problem;

/// A design in SI units with the metal thickness the thickness rule gives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct DesignReport {
    /// `h_p`, m.
    pub piezo_thickness: f64,
    /// `h_m`, m.
    pub metal_thickness: f64,
    /// `L`, m.
    pub leg_length: f64,
    /// `b` (one leg), m.
    pub leg_width: f64,
    /// `m_b`, kg.
    pub body_mass: f64,
    /// `V0`, V.
    pub voltage: f64,
    /// `f`, Hz.
    pub frequency: f64,
}

impl DesignReport {
    /// The design back in the model's form (the metal thickness as the rule set it).
    pub fn to_design(&self) -> Design<f64> {
        Design::from_array(Variable::ALL.map(|v| self.get(v)))
    }

    /// The value of one variable.
    pub fn get(&self, v: Variable) -> f64 {
        match v {
            Variable::PiezoThickness => self.piezo_thickness,
            Variable::MetalThickness => self.metal_thickness,
            Variable::LegLength => self.leg_length,
            Variable::LegWidth => self.leg_width,
            Variable::Voltage => self.voltage,
            Variable::Frequency => self.frequency,
            Variable::BodyMass => self.body_mass,
        }
    }
}

/// The figures of merit a user reads, in SI units (the field names of `evaluate --json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PerformanceReport {
    /// Average speed `v = d*f`, m/s; 0 without net motion.
    pub speed: f64,
    /// Step per period `d`, m; 0 without net motion.
    pub step_length: f64,
    /// Largest friction coefficient with net motion (eq. 44).
    pub mu_max: f64,
    /// `f0`, Hz (eq. 30).
    pub natural_frequency: f64,
    /// `f/f0`.
    pub frequency_ratio: f64,
    /// `zeta = m_leg/m`.
    pub zeta: f64,
    /// `alpha_F` (eq. 43).
    pub alpha_f: f64,
    /// `theta`, m/s (eq. 43).
    pub theta: f64,
    /// Quasi-static tip deflection at `V0`, m.
    pub tip_deflection: f64,
    /// Tip deflection at the end of the stick phase, `|Phi(1) psi(T/2)|`, m.
    pub tip_deflection_half_period: f64,
    /// `m_b + m_leg`, kg.
    pub total_mass: f64,
    /// All legs, kg.
    pub leg_mass: f64,
    /// `V0/h_p`, V/m.
    pub electric_field: f64,
    /// Modal stiffness `K`, N/m.
    pub modal_stiffness: f64,
    /// Modal mass `M`, kg.
    pub modal_mass: f64,
    /// `(EI)_eq` of all legs, N m^2.
    pub bending_stiffness: f64,
    /// Neutral axis above the interface, m.
    pub neutral_axis: f64,
    /// `mu < mu_max`.
    pub net_motion: bool,
}

impl PerformanceReport {
    /// From the model's output.
    pub fn new(p: &Performance<f64>) -> Self {
        PerformanceReport {
            speed: p.speed(),
            step_length: p.step_length(),
            mu_max: p.mu_max,
            natural_frequency: p.natural_frequency,
            frequency_ratio: p.frequency_ratio,
            zeta: p.zeta,
            alpha_f: p.alpha_f,
            theta: p.theta,
            tip_deflection: p.tip_deflection,
            tip_deflection_half_period: p.tip_deflection_half_period,
            total_mass: p.total_mass,
            leg_mass: p.leg_mass,
            electric_field: p.electric_field,
            modal_stiffness: p.modal_stiffness,
            modal_mass: p.modal_mass,
            bending_stiffness: p.bending_stiffness,
            neutral_axis: p.neutral_axis,
            net_motion: p.net_motion(),
        }
    }
}

/// A design, its performance and its constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The design as the model sees it.
    pub design: DesignReport,
    /// The model's figures.
    pub performance: PerformanceReport,
    /// Every constraint of the problem.
    pub constraints: Vec<ConstraintValue>,
}

impl Evaluation {
    /// Evaluates `design` under `problem`.
    pub fn new(problem: &Problem, design: &Design<f64>) -> Self {
        let perf = problem.model.evaluate(design, problem.friction);
        Evaluation {
            design: DesignReport {
                piezo_thickness: design.piezo_thickness,
                metal_thickness: perf.metal_thickness,
                leg_length: design.leg_length,
                leg_width: design.leg_width,
                body_mass: design.body_mass,
                voltage: design.voltage,
                frequency: design.frequency,
            },
            performance: PerformanceReport::new(&perf),
            constraints: constraints::evaluate(problem, design, &perf),
        }
    }

    /// Whether every constraint is met.
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(|c| c.satisfied)
    }
}
