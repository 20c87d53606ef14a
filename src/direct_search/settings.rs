//! The simulation model's optimiser settings, each limit checked once by
//! [`SearchSettings::validate`], and the looser simulation settings its search screens with.

use crate::optimize::OptimizeSettings;
use crate::problem::limits::{self, MAX_STARTS, SettingsError};
use crate::simulate::SimulationSettings;

/// Settings of the simulation model's optimiser.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// Designs spread over the feasible set, besides the ladder.
    pub starts: usize,
    /// Seed of the spread starts.
    pub seed: u64,
    /// Compass searches from the best distinct starts.
    pub local_searches: usize,
    /// First step of each compass search, in log variables.
    pub initial_step: f64,
    /// The final poll's step, in log variables (0.01: about 1% of each variable).
    pub poll_step: f64,
    /// A poll gain above this fraction of the speed is an improvement.
    pub gain_tolerance: f64,
    /// Most poll rounds of each compass search.
    pub max_iterations: u64,
    /// Most confirmation rounds with the problem's own settings.
    pub max_confirmations: usize,
    /// Designs tried around the best candidate before the final refinement (basin hopping,
    /// within [`HOP_RADIUS`] in every log variable); 0 for none.
    pub hops: usize,
    /// The formula optimiser's settings for the ladder.
    pub formula: OptimizeSettings,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            starts: 32,
            seed: 0,
            local_searches: 4,
            initial_step: 0.2,
            poll_step: 0.01,
            gain_tolerance: 1e-3,
            max_iterations: 60,
            max_confirmations: 8,
            hops: 128,
            formula: OptimizeSettings {
                starts: 8,
                ..OptimizeSettings::default()
            },
        }
    }
}

/// How far the basin-hopping designs lie from the best candidate, in every log variable
/// (0.15: about 16%). The simulated speed is rugged on that scale: resonances of the free
/// vibration make neighbouring basins that a compass search from one side does not cross.
pub const HOP_RADIUS: f64 = 0.15;

impl SearchSettings {
    /// Checks every setting against its range (no spread starts is allowed: the ladder, where
    /// a study searches it, and the designs near are then the only starts), and the ladder's
    /// formula settings.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::whole("starts", self.starts, 0, MAX_STARTS)?;
        limits::whole("local_searches", self.local_searches, 1, MAX_STARTS)?;
        limits::whole("hops", self.hops, 0, MAX_STARTS)?;
        limits::positive("initial_step", self.initial_step)?;
        limits::positive("poll_step", self.poll_step)?;
        limits::positive("gain_tolerance", self.gain_tolerance)?;
        if self.max_iterations == 0 {
            return Err(SettingsError::new("max_iterations", 0, "at least 1"));
        }
        self.formula.validate()
    }
}

/// The search's settings: settled to `1e-3` (or the problem's, if looser) within at most 64
/// periods, unless the problem fixes the count.
pub fn search_settings(s: &SimulationSettings) -> SimulationSettings {
    let mut out = *s;
    out.settle = s.settle.max(1e-3);
    out.max_cycles = s.max_cycles.min(64);
    out
}
