//! Coulomb's law at the tip, written once for both models: the floor holds the tip while
//! the force holding it is within `mu_s N`; a sliding tip feels `mu_k N` against its slip.

use super::{Phase, Simulator, State};

impl Simulator {
    /// The largest friction force the floor can hold with the normal force `normal`, N.
    pub(super) fn static_limit(&self, normal: f64) -> f64 {
        self.settings.static_friction * normal
    }

    /// Whether the floor holds the tip against the holding force `hold` with the normal
    /// force `normal` (which must push).
    pub(super) fn holds(&self, hold: f64, normal: f64) -> bool {
        normal >= 0.0 && hold.abs() <= self.static_limit(normal)
    }

    /// The kinetic friction force (or impulse) of the normal force (or impulse) `normal`,
    /// in the direction of `direction`: the holding force's, or against the slip.
    pub(super) fn kinetic(&self, normal: f64, direction: f64) -> f64 {
        self.settings.kinetic_friction * normal * direction.signum()
    }

    /// Slip with the kinetic friction force of the weight in the direction of the holding
    /// force `hold`.
    pub(super) fn slip_against(&self, hold: f64) -> Phase {
        Phase::Slip(self.kinetic(self.dynamics.weight, hold))
    }

    /// The phase that follows an event at state `s` (tip at rest or stuck), without the
    /// vertical model: stick when the weight's static limit holds the tip, else slip
    /// against the holding force.
    pub(super) fn next_phase(&self, s: &State) -> Phase {
        let hold = self.holding_force(s);
        if self.holds(hold, self.dynamics.weight) {
            Phase::Stick
        } else {
            self.slip_against(hold)
        }
    }
}
