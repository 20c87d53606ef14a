//! A run period by period, for the horizontal model and the vertical one alike: each
//! period's step, slip and flight time, peak friction and least normal force, over the
//! stepper of either model.

use super::contact::Tally;
use super::{PeriodRecord, Sample, SimulationError, Simulator, State};

/// What is called after each step and event of an advance.
pub(super) type Observer<'a, S> = &'a mut dyn FnMut(&Simulator, &S);

/// What an advance adds up.
pub(super) type Advanced = Result<Tally, SimulationError>;

/// The method that advances one model's motion on a simulator's problem: the horizontal
/// model's stepper or the vertical model's, each with its own caches, over its own state.
pub(super) trait Stepper {
    /// The state it advances.
    type State;
    /// The horizontal part of a state.
    fn state(s: &Self::State) -> &State;
    /// The friction force on the tip at a state, N.
    fn friction(sim: &Simulator, s: &Self::State) -> f64;
    /// A sample of a state.
    fn sample(sim: &Simulator, s: &Self::State, v0: f64) -> Sample;
    /// Advances `s` to `until`, calling `observe` after each step and event.
    fn advance(
        &mut self,
        sim: &Simulator,
        s: &mut Self::State,
        until: f64,
        observe: Observer<Self::State>,
    ) -> Advanced;
}

/// Runs at most `cycles` periods from `start` with `stepper` on `sim`, recording each
/// period and, if asked, samples, and stopping after the first period at whose end
/// `done(records)` is true.
pub(super) fn periods<M: Stepper>(
    sim: &Simulator,
    stepper: &mut M,
    start: M::State,
    cycles: usize,
    v0: f64,
    mut samples: Option<&mut Vec<Sample>>,
    done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
) -> Result<(M::State, Vec<PeriodRecord>), SimulationError> {
    let mut motion = start;
    let mut records = Vec::with_capacity(cycles.min(4096));
    let t0 = M::state(&motion).time;
    for k in 0..cycles {
        crate::cancel::checkpoint();
        let body0 = sim.body(M::state(&motion));
        let mut peak = M::friction(sim, &motion).abs();
        let end = t0 + (k + 1) as f64 * sim.dynamics.period;
        let mut observe = |sim: &Simulator, s: &M::State| {
            peak = peak.max(M::friction(sim, s).abs());
            if let Some(out) = samples.as_deref_mut() {
                out.push(M::sample(sim, s, v0));
            }
        };
        let tally = stepper.advance(sim, &mut motion, end, &mut observe)?;
        records.push(PeriodRecord {
            step: sim.body(M::state(&motion)) - body0,
            slip_time: tally.slip_time,
            peak_friction: peak,
            flight_time: tally.flight_time,
            lift_offs: tally.lift_offs,
            min_normal_force: tally.min_normal,
        });
        if done(&records) {
            break;
        }
    }
    Ok((motion, records))
}
