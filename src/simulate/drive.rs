//! The drive's half-periods: the sawtooth of eq. 1 rises over each half-period and jumps
//! at its start, so a phase's equations depend on the half a time falls in and on the time
//! `tau` into it. That arithmetic, the end of a step within a half-period and the count of
//! events in one are written here once, for both models' runs.

use super::SimulationError;

/// The most events in one half-period before the motion counts as chattering.
pub const MAX_EVENTS_PER_HALF: usize = 100_000;

/// The half-period a run is in and the events counted in it.
#[derive(Debug, Clone, Copy)]
pub(super) struct HalfPeriods {
    current: usize,
    events: usize,
    most: usize,
}

impl HalfPeriods {
    /// Before the first half-period, with at most `most` events in each.
    pub fn new(most: usize) -> Self {
        HalfPeriods {
            current: usize::MAX,
            events: 0,
            most,
        }
    }

    /// Whether `half` is a new half-period (its count of events starts at 0).
    pub fn enters(&mut self, half: usize) -> bool {
        let new = half != self.current;
        if new {
            self.current = half;
            self.events = 0;
        }
        new
    }

    /// One more event: more than the most in a half-period is chatter.
    pub fn event(&mut self) -> Result<(), SimulationError> {
        self.events += 1;
        if self.events > self.most {
            return Err(SimulationError::Chatter(self.most));
        }
        Ok(())
    }
}

/// The drive's clock: the half-period a time falls in, and the sawtooth of eq. 1.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drive {
    /// The drive's period, s.
    pub period: f64,
}

impl Drive {
    /// The half-period `t` falls in; a time within rounding of a boundary belongs to the
    /// half that starts there.
    pub fn half_of(&self, t: f64) -> usize {
        let x = (t / (self.period / 2.0)).max(0.0);
        let r = x.round();
        if (x - r).abs() <= 1e-13 * r.max(1.0) {
            r as usize
        } else {
            x.floor() as usize
        }
    }

    /// The time half-period `half` starts at, s.
    pub fn half_start(&self, half: usize) -> f64 {
        half as f64 * self.period / 2.0
    }

    /// The half-period `t` falls in and the time `tau` into it, s.
    pub fn clock(&self, t: f64) -> (usize, f64) {
        let half = self.half_of(t);
        (half, t - self.half_start(half))
    }

    /// The normalised sawtooth `s0 + 2 tau/T` at time `t`.
    pub fn sawtooth(&self, t: f64) -> f64 {
        let (half, tau) = self.clock(t);
        offset(half) + 2.0 * tau / self.period
    }
}

/// Whether a run at `time` has yet to reach `until` (to rounding).
pub(super) fn before(time: f64, until: f64) -> bool {
    time < until * (1.0 - 1e-15) - 1e-300
}

/// The time a step of `dt` from `time` reaches: `segment_end` exactly when the step was
/// cut to it.
pub(super) fn step_end(time: f64, dt: f64, segment_end: f64) -> f64 {
    if dt == segment_end - time {
        segment_end
    } else {
        time + dt
    }
}

/// The normalised sawtooth's offset in a half-period: the drive is `s0 + 2 tau/T`.
pub(super) fn offset(half: usize) -> f64 {
    if half.is_multiple_of(2) { 0.0 } else { -1.0 }
}
