//! The closed-form model of Kamali Eigoli and Vossoughi (2010): cross-section, modal mass and
//! stiffness, natural frequency, step length, speed and the net-motion condition.
//!
//! # Reference
//! A. Kamali Eigoli, G. Vossoughi, "Dynamic Modeling of Stick-Slip Motion in a Legged,
//! Piezoelectric Driven Microrobot", Int. J. Adv. Robotic Systems 7(3), 2010, pp. 201-208.
//! Equation numbers are the paper's; `docs/src/model.md` gives the reading used here.

use num_dual::DualNum;
use serde::Serialize;

use super::design::{Design, ThicknessRule};
use super::modes::constants;
use crate::materials::{Metal, Piezo};

/// Standard gravity, m/s^2.
pub const GRAVITY: f64 = 9.80665;

/// The fixed physical data of a robot: its materials, leg count and thickness rule.
#[derive(Debug, Clone, PartialEq)]
pub struct LegModel {
    /// The piezo layer.
    pub piezo: Piezo,
    /// The metal layer.
    pub metal: Metal,
    /// Number of identical legs moving in phase (`n` legs act as one of width `n*b`).
    pub legs: u32,
    /// How `h_m` is set.
    pub thickness_rule: ThicknessRule,
}

/// Everything the model computes for one design, generic in the number type.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Performance<T> {
    /// `h_m`, m (set by Wang's rule or the design).
    pub metal_thickness: T,
    /// Neutral axis, measured from the interface into the piezo layer, m (0 under Wang).
    pub neutral_axis: T,
    /// `(rhoA)_eq` of all legs together, kg/m (eq. 11 as corrected in docs/src/model.md).
    pub mass_per_length: T,
    /// `(EI)_eq` of all legs together, N m^2 (eq. 17; general neutral axis for `free`).
    pub bending_stiffness: T,
    /// Mass of all legs, kg.
    pub leg_mass: T,
    /// `m = m_b + m_leg`, kg.
    pub total_mass: T,
    /// `zeta = m_leg/m`.
    pub zeta: T,
    /// Modal mass `M = m*(a3*(1 - zeta) + a4*zeta)`, kg (eq. 28).
    pub modal_mass: T,
    /// Modal stiffness `K = (EI)_eq*beta_1^4/L^3`, N/m (eq. 29).
    pub modal_stiffness: T,
    /// `f0 = sqrt(K/M)/(2 pi)`, Hz (eq. 30).
    pub natural_frequency: T,
    /// `Q = |phi'(L)| * 2|M_p(V0)|`, the piezo-induced force scale, N.
    pub piezo_force: T,
    /// `theta = Q*f/K`, m/s (eq. 43).
    pub theta: T,
    /// `alpha_F = 2*m*g/Q` (eq. 43).
    pub alpha_f: T,
    /// `mu_max`, the largest friction coefficient with net forward motion (eq. 44).
    pub mu_max: T,
    /// The step per period `d` of eqs. 39-42, m; negative when `mu > mu_max`.
    pub step_formula: T,
    /// `v = d*f`, m/s; negative when `mu > mu_max`.
    pub speed_formula: T,
    /// Quasi-static tip deflection at `V0`, `Phi(1)*Q/(2K)`, m: the one to limit.
    pub tip_deflection: T,
    /// `|Phi(1)*psi(T/2)|`, the tip deflection at the end of the stick phase, m.
    pub tip_deflection_half_period: T,
    /// Peak electric field `V0/h_p`, V/m.
    pub electric_field: T,
    /// `f/f0`.
    pub frequency_ratio: T,
}

impl LegModel {
    /// The model of eqs. 6-46 for one design on a substrate of friction `mu`.
    ///
    /// Generic in `T` so that dual numbers give exact derivatives; `f64` gives values.
    pub fn evaluate<T: DualNum<Primitive = f64> + Copy>(
        &self,
        design: &Design<T>,
        friction: f64,
    ) -> Performance<T> {
        let c = constants();
        let (e_p, rho_p) = (self.piezo.youngs_modulus, self.piezo.density);
        let (e_m, rho_m) = (self.metal.youngs_modulus, self.metal.density);
        let e31 = (self.piezo.d31 * e_p).abs();
        let h_p = design.piezo_thickness;
        let h_m = match self.thickness_rule {
            // eq. 6: A*B^2 = 1
            ThicknessRule::Wang => h_p * (e_p / e_m).sqrt(),
            ThicknessRule::Free => design.metal_thickness,
        };
        let width = design.leg_width * f64::from(self.legs);
        let length = design.leg_length;

        // Neutral axis from the interface into the piezo; zero under Wang's rule.
        let z_n = match self.thickness_rule {
            ThicknessRule::Wang => T::from(0.0),
            ThicknessRule::Free => {
                (h_p * h_p * e_p - h_m * h_m * e_m) / ((h_p * e_p + h_m * e_m) * 2.0)
            }
        };
        let mass_per_length = width * (h_p * rho_p + h_m * rho_m);
        let cube = |x: T| x * x * x;
        let bending_stiffness = width
            * ((cube(h_p - z_n) + cube(z_n)) * e_p + (cube(h_m + z_n) - cube(z_n)) * e_m)
            / 3.0;
        // Q = |phi'(L)| * 2|M_p(V0)|, M_p = e31*V*b*(h_p/2 - z_n) (eq. 20)
        let piezo_force =
            design.voltage * width * (h_p * 0.5 - z_n) * (2.0 * c.tip_slope * e31) / length;

        let leg_mass = mass_per_length * length;
        let total_mass = design.body_mass + leg_mass;
        let zeta = leg_mass / total_mass;
        let tip_term = zeta * (c.a2 - c.a1) + c.a1; // a1(1 - zeta) + a2 zeta
        let mass_term = zeta * (c.a4 - c.a3) + c.a3; // a3(1 - zeta) + a4 zeta
        let modal_mass = total_mass * mass_term;
        let modal_stiffness = bending_stiffness * c.beta4 / cube(length);
        let natural_frequency =
            (modal_stiffness / modal_mass).sqrt() / (2.0 * std::f64::consts::PI);

        let theta = piezo_force * design.frequency / modal_stiffness;
        let alpha_f = total_mass * (2.0 * GRAVITY) / piezo_force;
        let mu_max = tip_term / (alpha_f * mass_term);
        let speed_formula = theta * (tip_term - alpha_f * mass_term * friction);
        let step_formula = speed_formula / design.frequency;
        let tip_deflection = piezo_force * (c.a1 * 0.5) / modal_stiffness;
        let tip_deflection_half_period =
            (tip_deflection * (-(mu_max.recip() * friction) + 1.0)).abs();
        Performance {
            metal_thickness: h_m,
            neutral_axis: z_n,
            mass_per_length,
            bending_stiffness,
            leg_mass,
            total_mass,
            zeta,
            modal_mass,
            modal_stiffness,
            natural_frequency,
            piezo_force,
            theta,
            alpha_f,
            mu_max,
            step_formula,
            speed_formula,
            tip_deflection,
            tip_deflection_half_period,
            electric_field: design.voltage / h_p,
            frequency_ratio: design.frequency / natural_frequency,
        }
    }
}

impl Performance<f64> {
    /// The average speed a user sees: the formula's `v`, or 0 without net motion.
    pub fn speed(&self) -> f64 {
        if self.net_motion() {
            self.speed_formula
        } else {
            0.0
        }
    }

    /// The step length per period a user sees (0 without net motion).
    pub fn step_length(&self) -> f64 {
        if self.net_motion() {
            self.step_formula
        } else {
            0.0
        }
    }

    /// Whether the robot moves forward: `v > 0` (eq. 44, `mu < mu_max`).
    pub fn net_motion(&self) -> bool {
        self.speed_formula > 0.0
    }
}

/// The paper's normalised speed `v/theta` (eq. 42) at leg-mass share `zeta` and
/// `alpha_F*mu`: what Fig. 4 plots.
pub fn normalised_speed(zeta: f64, alpha_mu: f64) -> f64 {
    let c = constants();
    c.a1 * (1.0 - zeta) + c.a2 * zeta - alpha_mu * (c.a3 * (1.0 - zeta) + c.a4 * zeta)
}

/// The paper's `alpha_F*mu_max` (eq. 44) at leg-mass share `zeta`: what Fig. 3 plots.
pub fn normalised_mu_max(zeta: f64) -> f64 {
    let c = constants();
    (c.a1 * (1.0 - zeta) + c.a2 * zeta) / (c.a3 * (1.0 - zeta) + c.a4 * zeta)
}

/// Fig. 4's common point (eqs. 45-46): the `alpha_F*mu` at which the speed does not depend
/// on `zeta`, and `v/theta` there.
pub fn zeta_independent_point() -> (f64, f64) {
    let c = constants();
    let alpha_mu = (c.a1 - c.a2) / (c.a3 - c.a4);
    (alpha_mu, (c.a2 * c.a3 - c.a1 * c.a4) / (c.a3 - c.a4))
}
