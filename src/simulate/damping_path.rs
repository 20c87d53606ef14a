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
use super::{SimulationError, Simulator, State};
use crate::model::{Design, LegModel};

/// The damping the path starts from, as a multiple of the problem's.
pub const START_FACTOR: f64 = 8.0;

/// The largest damping ratio the path starts from.
const START_CAP: f64 = 0.2;

/// The periods Newton from a neighbouring design's orbit may take before the path from
/// rest is taken instead (it converges in 4 to 8 where the orbits are close).
pub const NEAR_BUDGET: usize = 48;

/// Periods run from rest before the first solve.
pub const START_PERIODS: usize = 32;

/// The gait reached along the path, ending on `sim` (the design's simulator at the
/// problem's own damping `xi`), and the periods simulated (runs and solves).
pub fn gait_from_rest(
    sim: &mut Simulator,
    model: &LegModel,
    design: &Design<f64>,
    xi: f64,
) -> (Result<Orbit, GaitError>, usize) {
    let settings = *sim.settings();
    let mut periods = 0;
    let mut start: Option<State> = None;
    for z in dampings(xi) {
        let mut on_path = match Simulator::new(model, design, &settings, z) {
            Ok(s) => s,
            Err(e) => return (Err(e.into()), periods),
        };
        let (orbit, used) = solve_at(&mut on_path, start.take());
        periods += used;
        match orbit {
            Ok(o) if o.stable() => start = Some(o.start),
            other => return (other, periods),
        }
    }
    let (orbit, used) = solve_at(sim, start);
    (orbit, periods + used)
}

/// The gait on `sim` from `start`, or from a short run from rest; the periods run.
fn solve_at(sim: &mut Simulator, start: Option<State>) -> (Result<Orbit, GaitError>, usize) {
    let (from, warm) = match start {
        Some(s) => (s, 0),
        None => match warmed(sim) {
            Ok(s) => (s, START_PERIODS),
            Err(e) => return (Err(e.into()), 0),
        },
    };
    let (orbit, used) = sim.steady_gait(&from);
    (orbit, warm + used)
}

/// The gait on `sim` (at the problem's own damping `xi`) by Newton from `near` (a
/// neighbouring design's orbit: a few periods where the orbits are close), or along the
/// path from rest where that finds no stable gait; the periods simulated.
pub fn gait_near(
    sim: &mut Simulator,
    model: &LegModel,
    design: &Design<f64>,
    xi: f64,
    near: Option<&State>,
) -> (Result<Orbit, GaitError>, usize) {
    let Some(start) = near else {
        return gait_from_rest(sim, model, design, xi);
    };
    let (orbit, used) = sim.steady_gait_within(start, NEAR_BUDGET);
    match orbit {
        Ok(o) if o.stable() => (Ok(o), used),
        _ => {
            let (orbit, more) = gait_from_rest(sim, model, design, xi);
            (orbit, used + more)
        }
    }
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
