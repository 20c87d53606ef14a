//! The event-driven run of the vertical model (docs/src/model.md, "Vertical motion"): stick and
//! flight are linear and advanced exactly ([`PhaseSolution`]); slip, whose friction
//! `mu_k N(t)` depends on the state, by collocation steps (`slip.rs`). Each step ends at
//! the first failure of its phase's conditions (`conditions.rs`), where the contact's
//! events (`contact.rs`) decide what follows.

use std::sync::Arc;

use nalgebra::DVector;

use super::contact::{Mode, Tally, VerticalState};
use super::drive::HalfPeriods;
use super::events::PhaseSolution;
use super::{SimulationError, Simulator};

/// A step's end: the time reached, the state, the condition that failed (if one did), and
/// the least normal force seen inside the step (infinite where only the ends were looked
/// at), N.
pub(super) type StepOutcome = (f64, DVector<f64>, Option<usize>, f64);

impl Simulator {
    /// The exact solution of stick or flight in a half-period, without events of its own.
    fn vertical_solution(&mut self, flying: bool, half: usize) -> Arc<PhaseSolution> {
        let key = ((half % 2) as u8, flying);
        if let Some(s) = self.vertical_cache.get(&key) {
            return s.clone();
        }
        let v = self.vertical.as_ref().expect("vertical model");
        let (a, step) = if flying {
            (v.free_system(half).clone(), self.step_slip)
        } else {
            (v.stick_system(half).clone(), self.step_stick)
        };
        let solution = Arc::new(PhaseSolution::new(&a, step, Vec::new()));
        self.vertical_cache.insert(key, solution.clone());
        solution
    }

    /// One step of a mode from `w0` of at most `h`: the time reached, the state, and, if a
    /// condition failed, the condition.
    fn vertical_step(
        &mut self,
        mode: Mode,
        half: usize,
        w0: &DVector<f64>,
        h: f64,
    ) -> Result<StepOutcome, SimulationError> {
        if let Mode::Slip(fhat) = mode {
            return self.slip_step(fhat, half, w0, h);
        }
        let solution = self.vertical_solution(matches!(mode, Mode::Flight(_)), half);
        let step = solution.step.min(h);
        let w1 = solution.propagate(w0, step);
        let at = |s: f64| solution.propagate(w0, s);
        let ends = (
            (0.0, self.conditions(mode, w0, half)),
            (step, self.conditions(mode, &w1, half)),
        );
        let Some(bound) = self.violation((mode, half), ends.0, ends.1, &at) else {
            return Ok((step, w1, None, f64::INFINITY));
        };
        let (dt, w) = solution.last_holding(w0, bound, |w| self.margin(mode, w, half) >= 0.0);
        let tiny = solution.step / 2f64.powi(52);
        let after = solution.propagate(&w, tiny);
        Ok((dt, w, Some(self.failing(mode, &after, half)), f64::INFINITY))
    }

    /// Advances `vs` to `until` under the vertical model, calling `observe` after each
    /// step and event.
    pub fn advance_vertical(
        &mut self,
        vs: &mut VerticalState,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &VerticalState),
    ) -> Result<Tally, SimulationError> {
        let mut tally = Tally {
            slip_time: 0.0,
            flight_time: 0.0,
            lift_offs: 0,
            min_normal: self.normal_force(vs).max(0.0),
        };
        let mut halves = HalfPeriods::new(self.events_per_half);
        while Self::before(vs.state.time, until) {
            let (half, tau) = self.clock(vs.state.time);
            if halves.enters(half) {
                let before = vs.flight.is_some();
                *vs = self.recheck_contact(vs)?;
                tally.lift_offs += usize::from(!before && vs.flight.is_some());
            }
            let half_end = self.half_start(half + 1);
            let seg_end = half_end.min(until);
            let mode = self.mode(vs);
            let w0 = self.pack(&vs.state, tau);
            let (dt, w, event, least) =
                self.vertical_step(mode, half, &w0, seg_end - vs.state.time)?;
            tally.min_normal = tally.min_normal.min(least.max(0.0));
            match mode {
                Mode::Slip(_) => tally.slip_time += dt,
                Mode::Flight(_) => tally.flight_time += dt,
                Mode::Stick => {}
            }
            let t1 = Self::step_end(vs.state.time, dt, seg_end);
            *vs = match event {
                None => VerticalState {
                    state: self.unpack(&w, t1.min(half_end), vs.state.phase),
                    flight: vs.flight,
                },
                Some(which) => {
                    halves.event()?;
                    let next = self.after_vertical_event(mode, which, &w, t1)?;
                    // a new flight, also one that starts at once after a touchdown
                    tally.lift_offs +=
                        usize::from(next.flight.is_some() && next.flight != vs.flight);
                    next
                }
            };
            tally.min_normal = tally.min_normal.min(self.normal_force(vs).max(0.0));
            observe(self, vs);
        }
        Ok(tally)
    }
}
