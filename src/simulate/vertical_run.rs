//! The event-driven run of the vertical model (docs/src/model.md, "Vertical motion"): stick and
//! flight are linear and advanced exactly ([`PhaseSolution`]); slip, whose friction
//! `mu_k N(t)` depends on the state, by collocation steps (`slip.rs`). Each step ends at
//! the first failure of its phase's conditions (`conditions.rs`), where the contact's
//! events (`contact.rs`) decide what follows.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::DVector;

use super::conditions::{conditions, failing, margin, violation};
use super::contact::{Mode, Tally, VerticalState, after_vertical_event, recheck_contact};
use super::drive::{self, HalfPeriods};
use super::events::PhaseSolution;
use super::periods::{Advanced, Observer, Stepper};
use super::slip::SlipSteps;
use super::{Sample, SimulationError, Simulator, State};

/// A step's end: the time reached, the state, the condition that failed (if one did), and
/// the least normal force seen inside the step (infinite where only the ends were looked
/// at), N.
pub(super) type StepOutcome = (f64, DVector<f64>, Option<usize>, f64);

/// The vertical model's stepper: the exact solutions of stick and flight, by half-period
/// and flying, built once each, and the slip integrator.
#[derive(Debug, Clone, Default)]
pub(super) struct VerticalStepper {
    cache: HashMap<(u8, bool), Arc<PhaseSolution>>,
    slip: SlipSteps,
}

impl VerticalStepper {
    /// The exact solution of stick or flight in a half-period, without events of its own.
    fn solution(&mut self, sim: &Simulator, flying: bool, half: usize) -> Arc<PhaseSolution> {
        let key = ((half % 2) as u8, flying);
        if let Some(s) = self.cache.get(&key) {
            return s.clone();
        }
        let v = sim.vertical.as_ref().expect("vertical model");
        let (a, step) = if flying {
            (v.free_system(half).clone(), sim.step_slip)
        } else {
            (v.stick_system(half).clone(), sim.step_stick)
        };
        let solution = Arc::new(PhaseSolution::new(&a, step, Vec::new()));
        self.cache.insert(key, solution.clone());
        solution
    }

    /// One step of a mode from `w0` of at most `h`: the time reached, the state, and, if a
    /// condition failed, the condition.
    fn step(
        &mut self,
        sim: &Simulator,
        mode: Mode,
        half: usize,
        w0: &DVector<f64>,
        h: f64,
    ) -> Result<StepOutcome, SimulationError> {
        if let Mode::Slip(fhat) = mode {
            return self.slip.step(sim, fhat, half, w0, h);
        }
        let solution = self.solution(sim, matches!(mode, Mode::Flight(_)), half);
        let step = solution.step.min(h);
        let w1 = solution.propagate(w0, step);
        let at = |s: f64| solution.propagate(w0, s);
        let ends = (
            (0.0, conditions(sim, mode, w0, half)),
            (step, conditions(sim, mode, &w1, half)),
        );
        let Some(bound) = violation(sim, (mode, half), ends.0, ends.1, &at) else {
            return Ok((step, w1, None, f64::INFINITY));
        };
        let (dt, w) = solution.last_holding(w0, bound, |w| margin(sim, mode, w, half) >= 0.0);
        let tiny = solution.step / 2f64.powi(52);
        let after = solution.propagate(&w, tiny);
        Ok((dt, w, Some(failing(sim, mode, &after, half)), f64::INFINITY))
    }
}

impl Stepper for VerticalStepper {
    type State = VerticalState;

    fn state(s: &VerticalState) -> &State {
        &s.state
    }

    fn friction(sim: &Simulator, s: &VerticalState) -> f64 {
        sim.vertical_friction(s)
    }

    fn sample(sim: &Simulator, s: &VerticalState, v0: f64) -> Sample {
        sim.vertical_sample(s, v0)
    }

    /// Advances `vs` to `until` under the vertical model, calling `observe` after each
    /// step and event.
    fn advance(
        &mut self,
        sim: &Simulator,
        vs: &mut VerticalState,
        until: f64,
        observe: Observer<VerticalState>,
    ) -> Advanced {
        let mut tally = Tally {
            slip_time: 0.0,
            flight_time: 0.0,
            lift_offs: 0,
            min_normal: sim.normal_force(vs).max(0.0),
        };
        let mut halves = HalfPeriods::new(sim.events_per_half);
        while drive::before(vs.state.time, until) {
            let (half, tau) = sim.drive.clock(vs.state.time);
            if halves.enters(half) {
                let before = vs.flight.is_some();
                *vs = recheck_contact(sim, vs)?;
                tally.lift_offs += usize::from(!before && vs.flight.is_some());
            }
            let half_end = sim.drive.half_start(half + 1);
            let seg_end = half_end.min(until);
            let mode = Mode::of(vs, sim.dynamics.weight);
            let w0 = sim.pack(&vs.state, tau);
            let (dt, w, event, least) = self.step(sim, mode, half, &w0, seg_end - vs.state.time)?;
            tally.min_normal = tally.min_normal.min(least.max(0.0));
            match mode {
                Mode::Slip(_) => tally.slip_time += dt,
                Mode::Flight(_) => tally.flight_time += dt,
                Mode::Stick => {}
            }
            let t1 = drive::step_end(vs.state.time, dt, seg_end);
            *vs = match event {
                None => VerticalState {
                    state: sim.unpack(&w, t1.min(half_end), vs.state.phase),
                    flight: vs.flight,
                },
                Some(which) => {
                    halves.event()?;
                    let next = after_vertical_event(sim, mode, which, &w, t1)?;
                    // a new flight, also one that starts at once after a touchdown
                    tally.lift_offs +=
                        usize::from(next.flight.is_some() && next.flight != vs.flight);
                    next
                }
            };
            tally.min_normal = tally.min_normal.min(sim.normal_force(vs).max(0.0));
            observe(sim, vs);
        }
        Ok(tally)
    }
}
