//! The steady gait a design reaches from rest, found quickly: a short run from rest with
//! [`START_FACTOR`] times the damping (whose transient dies out in tens of periods, where
//! the problem's light damping takes thousands), the gait solved for there, then followed
//! by Newton down a path of dampings halved at each step to the problem's own. Each step's
//! orbit starts the next one's Newton, which then converges in a few periods.
//!
//! The path follows one branch of orbits: where the light damping has several attractors,
//! it can reach another than the run from rest does. Its speeds rate designs in a search;
//! every figure reported is a run from rest.

use super::gait::{GaitError, Orbit};
use super::{SimulationError, SimulationSettings, Simulator, State};
use crate::model::{Design, LegModel};

/// The damping the path starts from, as a multiple of the problem's.
pub const START_FACTOR: f64 = 8.0;

/// The largest damping ratio the path starts from.
const START_CAP: f64 = 0.2;

/// Periods run from rest before the first solve.
pub const START_PERIODS: usize = 32;

/// The gait reached along the path, and the periods simulated (runs and solves).
pub fn gait_from_rest(
    model: &LegModel,
    design: &Design<f64>,
    settings: &SimulationSettings,
    xi: f64,
) -> (Result<Orbit, GaitError>, usize) {
    let mut periods = 0;
    let mut start: Option<State> = None;
    for z in dampings(xi) {
        let (orbit, used) = solve_at(model, design, settings, z, start.take());
        periods += used;
        match orbit {
            Ok(o) if o.stable() => start = Some(o.start),
            other => return (other, periods),
        }
    }
    let (orbit, used) = solve_at(model, design, settings, xi, start);
    (orbit, periods + used)
}

/// The gait at damping `z` from `start`, or from a short run from rest; the periods run.
fn solve_at(
    model: &LegModel,
    design: &Design<f64>,
    settings: &SimulationSettings,
    z: f64,
    start: Option<State>,
) -> (Result<Orbit, GaitError>, usize) {
    let mut sim = match Simulator::new(model, design, settings, z) {
        Ok(sim) => sim,
        Err(e) => return (Err(e.into()), 0),
    };
    let (from, warm) = match start {
        Some(s) => (s, 0),
        None => match warmed(&mut sim) {
            Ok(s) => (s, START_PERIODS),
            Err(e) => return (Err(e.into()), 0),
        },
    };
    let (orbit, used) = sim.steady_gait(&from);
    (orbit, warm + used)
}

/// The state after [`START_PERIODS`] periods from rest.
fn warmed(sim: &mut Simulator) -> Result<State, SimulationError> {
    let (end, _) = sim.run(sim.rest(), START_PERIODS, 0.0, None)?;
    Ok(State {
        time: 0.0,
        p: 0.0,
        ..end
    })
}

/// The dampings before the problem's own `xi`: from [`START_FACTOR`] `xi` (at most
/// [`START_CAP`]), halved while above `xi`; none where `xi` is not a modal ratio (Rayleigh
/// damping: the path starts at the problem's own damping).
fn dampings(xi: f64) -> Vec<f64> {
    if !xi.is_finite() || xi <= 0.0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut z = (START_FACTOR * xi).min(START_CAP);
    while z > xi * (1.0 + 1e-12) {
        out.push(z);
        z *= 0.5;
    }
    out
}
