//! The steady gait a design reaches from rest, found quickly: a short run from rest with
//! [`START_FACTOR`] times the damping (whose transient dies out in tens of periods, where
//! the problem's light damping takes thousands), the gait solved for there, then followed
//! by Newton down a path of dampings halved at each step to the problem's own. Each step's
//! orbit starts the next one's Newton, which then converges in a few periods.
//!
//! The path follows one branch of orbits: where the light damping has several attractors,
//! it can reach another than the run from rest does, and where its branch folds it finds
//! none. There the run from rest itself is followed, in blocks of doubling length up to
//! [`LONG_RUN`] periods, Newton tried at each block's end (its basin is small while the
//! transient is large: a gait that takes a thousand periods to build up is out of its reach
//! after a hundred). Its speeds rate designs in a search; every figure reported is a run
//! from rest.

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

/// The longest run from rest followed where the path finds no gait.
pub const LONG_RUN: usize = 2048;

/// The gait a design reaches from rest: along the path (`on_path`), or where that finds no
/// stable gait, along the run from rest itself (`along_run`); the periods simulated.
pub fn gait_from_rest(
    sim: &mut Simulator,
    model: &LegModel,
    design: &Design<f64>,
    xi: f64,
) -> (Result<Orbit, GaitError>, usize) {
    match on_path(sim, model, design, xi) {
        (Ok(o), used) if o.stable() => (Ok(o), used),
        (_, used) => along_run(sim, used),
    }
}

/// The gait reached along the path, ending on `sim` (the design's simulator at the
/// problem's own damping `xi`), and the periods simulated (runs and solves).
fn on_path(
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
            Ok(s) => s.with_event_cap(sim.event_cap()),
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

/// The gait the run from rest on `sim` reaches: Newton within [`NEAR_BUDGET`] at the end of
/// each block of the run, the blocks doubling from [`START_PERIODS`] to [`LONG_RUN`]
/// periods in all; `spent` periods already simulated. The last failure where none
/// converges.
fn along_run(sim: &mut Simulator, spent: usize) -> (Result<Orbit, GaitError>, usize) {
    let mut periods = spent;
    let mut state = sim.rest();
    let (mut ran, mut block) = (0, START_PERIODS);
    let mut last = Err(GaitError::NotConverged {
        residual: f64::INFINITY,
        periods,
    });
    while ran + block <= LONG_RUN {
        let end = match sim.run(state, block, 0.0, None) {
            Ok((end, _)) => end,
            Err(e) => return (Err(e.into()), periods),
        };
        (ran, periods) = (ran + block, periods + block);
        state = State {
            time: 0.0,
            p: 0.0,
            ..end
        };
        let (orbit, used) = sim.steady_gait_within(&state, NEAR_BUDGET);
        periods += used;
        match orbit {
            Ok(o) if o.stable() => return (Ok(o), periods),
            other => last = other,
        }
        block = ran;
    }
    (last, periods)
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
/// neighbouring design's orbit: a few periods where the orbits are close) within
/// [`NEAR_BUDGET`] periods, and the periods simulated; from rest where there is no `near`
/// ([`gait_from_rest`]). Where Newton finds no stable gait near the neighbour's, the design
/// lies across a bifurcation from it and the failure is returned as it is: the search that
/// polls it then rates it by a short run, and does not step across (following it from rest
/// costs hundreds of periods a poll, and a search's polls are most of its periods).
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
    sim.steady_gait_within(start, NEAR_BUDGET)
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
