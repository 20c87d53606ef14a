//! The fragility of a simulated answer: its speed from rest with the damping ratio halved
//! and doubled (the low end of a range halved, its high end doubled) and with one mode
//! fewer and one more (within 1 to [`MAX_MODES`]), each a run as `simulate` runs it.

use rayon::prelude::*;
use serde::Serialize;

use crate::model::Design;
use crate::problem::simulation::MAX_MODES;
use crate::problem::{Damping, DampingModel, Problem, SimulationSettings};
use crate::simulate::SimulationError;
use crate::simulate::simulate;

/// A variation losing more than this share of the nominal speed makes the answer fragile.
pub const FRAGILE_LOSS: f64 = 0.25;

/// One changed setting and the speed of the design under it.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Variation {
    /// `damping_ratio` or `modes`.
    pub setting: &'static str,
    /// How it changed: `half`, `twice`, `one fewer`, `one more`.
    pub change: &'static str,
    /// The damping ratio of the run.
    pub damping_ratio: Damping,
    /// The modes of the run.
    pub modes: usize,
    /// The simulated speed (the worst damping case), m/s.
    pub speed: f64,
    /// Whether the run settled.
    pub settled: bool,
    /// The slip fraction of the run.
    pub slip_fraction: f64,
    /// `1 - speed / nominal speed` (0 where the nominal speed is not positive).
    pub loss: f64,
}

/// The design's nominal speed and its speed under each variation.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Sensitivity {
    /// The speed under the settings themselves, m/s.
    pub speed: f64,
    /// The variations, damping first.
    pub variations: Vec<Variation>,
    /// Whether any variation loses more than [`FRAGILE_LOSS`].
    pub fragile: bool,
}

/// The settings of each variation of `settings`, with its setting's name and change.
fn variations(
    settings: &SimulationSettings,
) -> Vec<(&'static str, &'static str, SimulationSettings)> {
    let mut out = Vec::new();
    let with_damping = |d: f64| SimulationSettings {
        damping_ratio: Damping::Ratio(d),
        ..*settings
    };
    if settings.damping_model == DampingModel::Modal {
        let (low, high) = match settings.damping_ratio {
            Damping::Ratio(x) => (x, x),
            Damping::Range([a, b]) => (a, b),
        };
        if low > 0.0 {
            out.push(("damping_ratio", "half", with_damping(low / 2.0)));
        }
        if 2.0 * high < 1.0 && high > 0.0 {
            out.push(("damping_ratio", "twice", with_damping(2.0 * high)));
        }
    }
    let with_modes = |modes: usize| SimulationSettings { modes, ..*settings };
    if settings.modes > 1 {
        out.push(("modes", "one fewer", with_modes(settings.modes - 1)));
    }
    if settings.modes < MAX_MODES {
        out.push(("modes", "one more", with_modes(settings.modes + 1)));
    }
    out
}

/// The speed of `design` from rest under each variation of `settings`, against `speed`,
/// its speed under `settings` themselves. The runs are independent and run in parallel.
pub fn sensitivity(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    speed: f64,
) -> Result<Sensitivity, SimulationError> {
    let runs = variations(settings);
    let variations: Vec<Variation> = runs
        .par_iter()
        .map(|(setting, change, s)| {
            let r = simulate(problem, design, s, None)?;
            let v = r.simulated.speed;
            Ok(Variation {
                setting,
                change,
                damping_ratio: s.damping_ratio,
                modes: s.modes,
                speed: v,
                settled: r.settled,
                slip_fraction: r.simulated.slip_fraction,
                loss: if speed > 0.0 { 1.0 - v / speed } else { 0.0 },
            })
        })
        .collect::<Result<_, SimulationError>>()?;
    let fragile = variations.iter().any(|v| v.loss > FRAGILE_LOSS);
    Ok(Sensitivity {
        speed,
        variations,
        fragile,
    })
}
