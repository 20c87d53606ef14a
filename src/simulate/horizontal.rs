//! The event-driven run of the horizontal model: stick and slip are linear, each advanced
//! exactly over sub-steps of a half-period ([`PhaseSolution`]), and the first event of a
//! sub-step (the holding force reaching the static limit, the slip velocity reaching 0)
//! ends it.

use std::sync::Arc;

use nalgebra::DVector;

use super::contact::Tally;
use super::drive::{self, HalfPeriods};
use super::events::PhaseSolution;
use super::periods::{Advanced, Observer, Stepper};
use super::shooting::Sensitivity;
use super::{Phase, Sample, SimulationError, Simulator, State};

/// The cache slot of a phase's solution: by the half-period's parity, then stick, slip
/// with positive friction, slip with negative friction.
fn slot(phase: Phase, half: usize) -> usize {
    let h = 3 * (half % 2);
    match phase {
        Phase::Stick => h,
        Phase::Slip(f) if f > 0.0 => h + 1,
        Phase::Slip(_) => h + 2,
    }
}

/// The augmented states a step works in, kept between steps.
#[derive(Debug, Clone, Default)]
struct Buffers {
    w0: DVector<f64>,
    w1: DVector<f64>,
    scratch: DVector<f64>,
}

/// The horizontal model's stepper: the exact solutions of its phases, by half-period and
/// friction's sign, built once each.
#[derive(Debug, Clone, Default)]
pub(super) struct HorizontalStepper {
    cache: [Option<Arc<PhaseSolution>>; 6],
    buffers: Buffers,
}

impl HorizontalStepper {
    /// The exact solution of a phase in a half-period, with its event functionals (built
    /// once per phase and half, then cached).
    fn solution(&mut self, sim: &Simulator, phase: Phase, half: usize) -> Arc<PhaseSolution> {
        let slot = &mut self.cache[slot(phase, half)];
        if let Some(s) = slot {
            return s.clone();
        }
        let n = sim.dynamics.modes;
        let size = sim.dynamics.size();
        let limit = sim.floor.static_limit(sim.dynamics.weight);
        let (step, events) = match phase {
            Phase::Stick if limit.is_finite() => {
                let hold = &sim.hold_rows[half % 2];
                let mut within = DVector::zeros(size);
                within[2 * n + 2] = limit; // the constant entry of w is 1
                (sim.step_stick, vec![&within - hold, &within + hold])
            }
            Phase::Stick => (sim.step_stick, vec![]),
            Phase::Slip(f) => {
                // slipping against friction f: p_dot has the sign of -f
                let mut against = DVector::zeros(size);
                against[2 * n + 1] = -f.signum();
                (sim.step_slip, vec![against])
            }
        };
        let a = sim.dynamics.system(phase, drive::offset(half));
        let solution = Arc::new(PhaseSolution::new(&a, step, events));
        *slot = Some(solution.clone());
        solution
    }

    /// Advances `state` to time `until` exactly, calling `observe(state)` after each step
    /// and event, and carrying the sensitivity of the state to where it began through each
    /// step and event, when one is given. Returns the time spent slipping.
    pub(super) fn advance(
        &mut self,
        sim: &Simulator,
        state: &mut State,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &State),
        mut sensitivity: Option<&mut Sensitivity>,
    ) -> Result<f64, SimulationError> {
        let mut slip_time = 0.0;
        let mut halves = HalfPeriods::new(sim.events_per_half);
        let mut b = std::mem::take(&mut self.buffers);
        for w in [&mut b.w0, &mut b.w1, &mut b.scratch] {
            w.resize_vertically_mut(sim.dynamics.size(), 0.0);
        }
        while drive::before(state.time, until) {
            let (half, tau) = sim.drive.clock(state.time);
            if halves.enters(half) {
                // The sawtooth jumps at each half-period: a stuck tip may break loose.
                recheck_stick(sim, state);
            }
            let half_end = sim.drive.half_start(half + 1);
            let seg_end = half_end.min(until);
            let phase = state.phase;
            let solution = self.solution(sim, phase, half);
            let step = solution.step.min(seg_end - state.time);
            sim.pack_into(state, tau, b.w0.as_mut_slice());
            solution.propagate_into(&b.w0, step, &mut b.w1, &mut b.scratch);
            let dt = match solution.first_event(&b.w0, &b.w1, step) {
                None => {
                    if let Some(s) = sensitivity.as_deref_mut() {
                        s.step(&solution, step);
                    }
                    let t1 = drive::step_end(state.time, step, seg_end);
                    sim.unpack_into(&b.w1, t1.min(half_end), phase, state);
                    step
                }
                Some((dt, w)) => {
                    halves.event()?;
                    let next = after_event(sim, phase, &w, state.time + dt);
                    if let Some(s) = sensitivity.as_deref_mut() {
                        s.step(&solution, dt);
                        let after = self.solution(sim, next.phase, half);
                        let w_after = sim.pack(&next, tau + dt);
                        s.event(&solution, &w, &after, &w_after)?;
                    }
                    *state = next;
                    dt
                }
            };
            if matches!(phase, Phase::Slip(_)) {
                slip_time += dt;
            }
            recheck_stick(sim, state);
            observe(sim, state);
        }
        self.buffers = b;
        Ok(slip_time)
    }
}

impl Stepper for HorizontalStepper {
    type State = State;

    fn state(s: &State) -> &State {
        s
    }

    fn friction(sim: &Simulator, s: &State) -> f64 {
        sim.friction(s)
    }

    fn sample(sim: &Simulator, s: &State, v0: f64) -> Sample {
        sim.sample(s, v0)
    }

    fn advance(
        &mut self,
        sim: &Simulator,
        s: &mut State,
        until: f64,
        observe: Observer<State>,
    ) -> Advanced {
        Ok(Tally {
            slip_time: self.advance(sim, s, until, observe, None)?,
            flight_time: 0.0,
            lift_offs: 0,
            min_normal: sim.dynamics.weight,
        })
    }
}

/// A stuck tip whose holding force exceeds the static limit breaks loose (at the
/// sawtooth's jump, or where an event landed on a half-period's end).
fn recheck_stick(sim: &Simulator, state: &mut State) {
    if state.phase == Phase::Stick {
        state.phase = sim.floor.next_phase(sim.holding_force(state));
    }
}

/// The state just after an event of `phase` at the augmented state `w`, time `t`: a
/// slipping tip comes to rest, then sticks or slips on; a stick that reached the limit
/// slips in the holding force's direction.
fn after_event(sim: &Simulator, phase: Phase, w: &DVector<f64>, t: f64) -> State {
    let mut s = sim.unpack(w, t, phase);
    s.p_dot = 0.0;
    s.phase = if phase == Phase::Stick {
        // the limit was reached (the holding force may sit on it): slip its way
        sim.floor.slip_against(sim.holding_force(&s))
    } else {
        sim.floor.next_phase(sim.holding_force(&s))
    };
    s
}
