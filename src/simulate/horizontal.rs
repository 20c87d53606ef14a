//! The event-driven run of the horizontal model: stick and slip are linear, each advanced
//! exactly over sub-steps of a half-period ([`PhaseSolution`]), and the first event of a
//! sub-step (the holding force reaching the static limit, the slip velocity reaching 0)
//! ends it.

use std::sync::Arc;

use nalgebra::DVector;

use super::drive::HalfPeriods;
use super::events::PhaseSolution;
use super::shooting::Sensitivity;
use super::{Phase, SimulationError, Simulator, State};

/// The cache key of a phase's solution: the half-period's parity and the friction's sign.
fn key(phase: Phase, half: usize) -> (u8, i8) {
    let h = (half % 2) as u8;
    match phase {
        Phase::Stick => (h, 0),
        Phase::Slip(f) => (h, if f > 0.0 { 1 } else { -1 }),
    }
}

impl Simulator {
    /// The exact solution of a phase in a half-period, with its event functionals (built
    /// once per phase and half, then cached).
    fn solution(&mut self, phase: Phase, half: usize) -> Arc<PhaseSolution> {
        if let Some(s) = self.cache.get(&key(phase, half)) {
            return s.clone();
        }
        let n = self.dynamics.modes;
        let size = self.dynamics.size();
        let limit = self.static_limit(self.dynamics.weight);
        let (step, events) = match phase {
            Phase::Stick if limit.is_finite() => {
                let hold = &self.hold_rows[half % 2];
                let mut within = DVector::zeros(size);
                within[2 * n + 2] = limit; // the constant entry of w is 1
                (self.step_stick, vec![&within - hold, &within + hold])
            }
            Phase::Stick => (self.step_stick, vec![]),
            Phase::Slip(f) => {
                // slipping against friction f: p_dot has the sign of -f
                let mut against = DVector::zeros(size);
                against[2 * n + 1] = -f.signum();
                (self.step_slip, vec![against])
            }
        };
        let a = self.dynamics.system(phase, Self::offset(half));
        let solution = Arc::new(PhaseSolution::new(&a, step, events));
        self.cache.insert(key(phase, half), solution.clone());
        solution
    }

    /// A stuck tip whose holding force exceeds the static limit breaks loose (at the
    /// sawtooth's jump, or where an event landed on a half-period's end).
    fn recheck_stick(&self, state: &mut State) {
        if state.phase == Phase::Stick {
            state.phase = self.next_phase(state);
        }
    }

    /// Advances `state` to time `until` exactly, calling `observe(state)` after each step
    /// and event. Returns the time spent slipping.
    pub fn advance(
        &mut self,
        state: &mut State,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &State),
    ) -> Result<f64, SimulationError> {
        self.advance_tracked(state, until, observe, None)
    }

    /// [`advance`](Self::advance), carrying the sensitivity of the state to where it began
    /// through each step and event, when one is given.
    pub(super) fn advance_tracked(
        &mut self,
        state: &mut State,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &State),
        mut sensitivity: Option<&mut Sensitivity>,
    ) -> Result<f64, SimulationError> {
        let mut slip_time = 0.0;
        let mut halves = HalfPeriods::new(self.events_per_half);
        while Self::before(state.time, until) {
            let (half, tau) = self.clock(state.time);
            if halves.enters(half) {
                // The sawtooth jumps at each half-period: a stuck tip may break loose.
                self.recheck_stick(state);
            }
            let half_end = self.half_start(half + 1);
            let seg_end = half_end.min(until);
            let phase = state.phase;
            let solution = self.solution(phase, half);
            let step = solution.step.min(seg_end - state.time);
            let w0 = self.pack(state, tau);
            let w1 = solution.propagate(&w0, step);
            let (dt, next) = match solution.first_event(&w0, &w1, step) {
                None => {
                    if let Some(s) = sensitivity.as_deref_mut() {
                        s.step(&solution, step);
                    }
                    let t1 = Self::step_end(state.time, step, seg_end);
                    (step, self.unpack(&w1, t1.min(half_end), phase))
                }
                Some((dt, w)) => {
                    halves.event()?;
                    let next = self.after_event(phase, &w, state.time + dt);
                    if let Some(s) = sensitivity.as_deref_mut() {
                        s.step(&solution, dt);
                        let after = self.solution(next.phase, half);
                        let w_after = self.pack(&next, tau + dt);
                        s.event(&solution, &w, &after, &w_after)?;
                    }
                    (dt, next)
                }
            };
            if matches!(phase, Phase::Slip(_)) {
                slip_time += dt;
            }
            *state = next;
            self.recheck_stick(state);
            observe(self, state);
        }
        Ok(slip_time)
    }

    /// The state just after an event of `phase` at the augmented state `w`, time `t`: a
    /// slipping tip comes to rest, then sticks or slips on; a stick that reached the limit
    /// slips in the holding force's direction.
    fn after_event(&self, phase: Phase, w: &DVector<f64>, t: f64) -> State {
        let mut s = self.unpack(w, t, phase);
        s.p_dot = 0.0;
        s.phase = if phase == Phase::Stick {
            // the limit was reached (the holding force may sit on it): slip its way
            self.slip_against(self.holding_force(&s))
        } else {
            self.next_phase(&s)
        };
        s
    }
}
