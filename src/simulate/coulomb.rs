//! Coulomb's law at the tip, written once for both models: the floor holds the tip while
//! the force holding it is within `mu_s N`; a sliding tip feels `mu_k N` against its slip.

use super::Phase;

/// The floor's friction coefficients and the weight on the tip.
#[derive(Debug, Clone, Copy)]
pub(super) struct Coulomb {
    /// The static coefficient `mu_s`.
    pub static_friction: f64,
    /// The kinetic coefficient `mu_k`.
    pub kinetic_friction: f64,
    /// The weight on the tip, N.
    pub weight: f64,
}

impl Coulomb {
    /// The largest friction force the floor can hold with the normal force `normal`, N.
    pub fn static_limit(&self, normal: f64) -> f64 {
        self.static_friction * normal
    }

    /// Whether the floor holds the tip against the holding force `hold` with the normal
    /// force `normal` (which must push).
    pub fn holds(&self, hold: f64, normal: f64) -> bool {
        normal >= 0.0 && hold.abs() <= self.static_limit(normal)
    }

    /// The kinetic friction force (or impulse) of the normal force (or impulse) `normal`,
    /// in the direction of `direction`: the holding force's, or against the slip.
    pub fn kinetic(&self, normal: f64, direction: f64) -> f64 {
        self.kinetic_friction * normal * direction.signum()
    }

    /// Slip with the kinetic friction force of the weight in the direction of the holding
    /// force `hold`.
    pub fn slip_against(&self, hold: f64) -> Phase {
        Phase::Slip(self.kinetic(self.weight, hold))
    }

    /// The phase that follows an event where the tip (at rest or stuck) is held by `hold`,
    /// without the vertical model: stick when the weight's static limit holds the tip, else
    /// slip against the holding force.
    pub fn next_phase(&self, hold: f64) -> Phase {
        if self.holds(hold, self.weight) {
            Phase::Stick
        } else {
            self.slip_against(hold)
        }
    }
}
