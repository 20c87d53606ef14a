//! A run period by period, for the horizontal model and the vertical one alike: each
//! period's step, slip and flight time, peak friction and least normal force.

use super::contact::{Tally, VerticalState};
use super::{PeriodRecord, Sample, SimulationError, Simulator, State};

/// What is called after each step and event of an advance.
type Observer<'a, S> = &'a mut dyn FnMut(&Simulator, &S);

/// What an advance adds up.
type Advanced = Result<Tally, SimulationError>;

/// A state a run advances: the horizontal model's or the vertical model's.
trait Motion {
    fn state(&self) -> &State;
    fn friction(&self, sim: &Simulator) -> f64;
    fn sample(&self, sim: &Simulator, v0: f64) -> Sample;
    fn advance(&mut self, sim: &mut Simulator, until: f64, observe: Observer<Self>) -> Advanced;
}

impl Motion for State {
    fn state(&self) -> &State {
        self
    }

    fn friction(&self, sim: &Simulator) -> f64 {
        sim.friction(self)
    }

    fn sample(&self, sim: &Simulator, v0: f64) -> Sample {
        sim.sample(self, v0)
    }

    fn advance(&mut self, sim: &mut Simulator, until: f64, observe: Observer<Self>) -> Advanced {
        Ok(Tally {
            slip_time: sim.advance(self, until, observe)?,
            flight_time: 0.0,
            lift_offs: 0,
            min_normal: sim.dynamics.weight,
        })
    }
}

impl Motion for VerticalState {
    fn state(&self) -> &State {
        &self.state
    }

    fn friction(&self, sim: &Simulator) -> f64 {
        sim.vertical_friction(self)
    }

    fn sample(&self, sim: &Simulator, v0: f64) -> Sample {
        sim.vertical_sample(self, v0)
    }

    fn advance(&mut self, sim: &mut Simulator, until: f64, observe: Observer<Self>) -> Advanced {
        sim.advance_vertical(self, until, observe)
    }
}

impl Simulator {
    /// Runs `cycles` periods from `start`, recording each period and, if asked, samples.
    pub fn run(
        &mut self,
        start: State,
        cycles: usize,
        v0: f64,
        samples: Option<&mut Vec<Sample>>,
    ) -> Result<(State, Vec<PeriodRecord>), SimulationError> {
        self.run_until(start, cycles, v0, samples, &mut |_| false)
    }

    /// Runs at most `cycles` periods from `start`, stopping after the first period at whose
    /// end `done(records)` is true.
    pub fn run_until(
        &mut self,
        start: State,
        cycles: usize,
        v0: f64,
        samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(State, Vec<PeriodRecord>), SimulationError> {
        if self.vertical.is_some() {
            let start = VerticalState {
                state: start,
                flight: None,
            };
            let (end, records) = self.periods(start, cycles, v0, samples, done)?;
            return Ok((end.state, records));
        }
        self.periods(start, cycles, v0, samples, done)
    }

    /// [`Simulator::run_until`] of the vertical model, from a vertical state.
    pub fn run_vertical(
        &mut self,
        start: VerticalState,
        cycles: usize,
        v0: f64,
        samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(VerticalState, Vec<PeriodRecord>), SimulationError> {
        self.periods(start, cycles, v0, samples, done)
    }

    /// The run of [`Simulator::run_until`] from either model's state.
    fn periods<S: Motion>(
        &mut self,
        start: S,
        cycles: usize,
        v0: f64,
        mut samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(S, Vec<PeriodRecord>), SimulationError> {
        let mut motion = start;
        let mut records = Vec::with_capacity(cycles.min(4096));
        let t0 = motion.state().time;
        for k in 0..cycles {
            crate::cancel::checkpoint();
            let body0 = self.body(motion.state());
            let mut peak = motion.friction(self).abs();
            let end = t0 + (k + 1) as f64 * self.dynamics.period;
            let mut observe = |sim: &Simulator, s: &S| {
                peak = peak.max(s.friction(sim).abs());
                if let Some(out) = samples.as_deref_mut() {
                    out.push(s.sample(sim, v0));
                }
            };
            let tally = motion.advance(self, end, &mut observe)?;
            records.push(PeriodRecord {
                step: self.body(motion.state()) - body0,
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
}
