//! The tip's contact with the floor in the vertical model (docs/src/model.md, "Vertical
//! motion"): the states of contact and flight, the mode of a state, and what happens at
//! each event: a tip at rest sticks or slips, a pulled tip lifts off, a landing tip takes
//! the inelastic impact and its Coulomb impulse.

use nalgebra::DVector;

use super::{Phase, SimulationError, Simulator, State};
use crate::model::GRAVITY;

/// The centre of mass in flight, ballistic from the lift-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Time of the lift-off, s.
    pub since: f64,
    /// Height of the centre of mass above its height with the leg straight and the tip on
    /// the floor, at the lift-off, m.
    pub height: f64,
    /// Its rate at the lift-off, m/s.
    pub rate: f64,
}

impl Flight {
    /// The centre of mass's height at `t`, m.
    pub fn height_at(&self, t: f64) -> f64 {
        let s = t - self.since;
        self.height + self.rate * s - 0.5 * GRAVITY * s * s
    }

    /// Its rate at `t`, m/s.
    pub fn rate_at(&self, t: f64) -> f64 {
        self.rate - GRAVITY * (t - self.since)
    }
}

/// A state of the vertical model: the horizontal state (in flight its phase is `Slip(0)`,
/// no friction) and, while the tip flies, the flight.
#[derive(Debug, Clone, PartialEq)]
pub struct VerticalState {
    /// Modes, tip and phase.
    pub state: State,
    /// The flight, while the tip is off the floor.
    pub flight: Option<Flight>,
}

/// What one advance of the vertical model adds up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tally {
    /// Time slipping, s.
    pub slip_time: f64,
    /// Time in flight, s.
    pub flight_time: f64,
    /// Lift-offs.
    pub lift_offs: usize,
    /// The least normal force at the steps and events, N (0 while flying).
    pub min_normal: f64,
}

/// The mode of a vertical state.
#[derive(Debug, Clone, Copy)]
pub(super) enum Mode {
    Stick,
    /// Slipping with `F = fhat N`.
    Slip(f64),
    Flight(Flight),
}

impl Mode {
    /// The mode of a vertical state under the weight `weight`, N.
    pub fn of(vs: &VerticalState, weight: f64) -> Mode {
        match (vs.flight, vs.state.phase) {
            (Some(f), _) => Mode::Flight(f),
            (None, Phase::Stick) => Mode::Stick,
            (None, Phase::Slip(f)) => Mode::Slip(f / weight),
        }
    }
}

/// A tip at rest on the floor: it sticks if the floor can hold it, else slips in the
/// holding force's direction (and flies if the floor would have to pull).
fn at_rest(sim: &Simulator, mut state: State) -> Result<VerticalState, SimulationError> {
    let v = sim.vertical.as_ref().expect("vertical model");
    state.p_dot = 0.0;
    state.phase = Phase::Stick;
    let (half, w) = sim.packed(&state);
    let hold = sim.hold_rows[half % 2].dot(&w);
    if sim.floor.holds(hold, v.stick_normal(&w, half)) {
        return Ok(VerticalState {
            state,
            flight: None,
        });
    }
    state.phase = sim.floor.slip_against(hold);
    lift_if_pulled(sim, state)
}

/// A slipping tip leaves the floor where the normal force would be negative.
fn lift_if_pulled(sim: &Simulator, state: State) -> Result<VerticalState, SimulationError> {
    let v = sim.vertical.as_ref().expect("vertical model");
    let (half, w) = sim.packed(&state);
    let Phase::Slip(f) = state.phase else {
        return Ok(VerticalState {
            state,
            flight: None,
        });
    };
    let normal = v
        .slip_normal(&w, half, f / sim.dynamics.weight)
        .ok_or(SimulationError::Painleve(state.time))?;
    if normal >= 0.0 {
        return Ok(VerticalState {
            state,
            flight: None,
        });
    }
    Ok(lift_off(sim, state))
}

/// The tip leaves the floor with the centre of mass at its contact height and rate.
fn lift_off(sim: &Simulator, mut state: State) -> VerticalState {
    let v = sim.vertical.as_ref().expect("vertical model");
    let (low, low_rate) = v.lowering(&sim.pack(&state, 0.0));
    state.phase = Phase::Slip(0.0);
    VerticalState {
        flight: Some(Flight {
            since: state.time,
            height: -low,
            rate: -low_rate,
        }),
        state,
    }
}

/// Touchdown: a perfectly inelastic vertical impact `P_N = m |z_t'|` and a tangential
/// impulse that stops the tip if `mu_s P_N` can, otherwise `mu_k P_N` against its slip.
fn touch_down(sim: &Simulator, vs: &VerticalState) -> Result<VerticalState, SimulationError> {
    let v = sim.vertical.as_ref().expect("vertical model");
    let (Some(f), mut state) = (vs.flight, vs.state.clone()) else {
        return Ok(vs.clone());
    };
    let (_, low_rate) = v.lowering(&sim.pack(&state, 0.0));
    let impact = sim.dynamics.mass * (f.rate_at(state.time) + low_rate).abs();
    let response = v.tip_response();
    let stop = -state.p_dot / response[0];
    let (impulse, stops) = if sim.floor.holds(stop, impact) {
        (stop, true)
    } else {
        (sim.floor.kinetic(impact, -state.p_dot), false)
    };
    state.p_dot += response[0] * impulse;
    for i in 0..sim.dynamics.modes {
        state.psi_dot[i] += response[i + 1] * impulse;
    }
    if stops || state.p_dot == 0.0 {
        return at_rest(sim, state);
    }
    state.phase = sim.floor.slip_against(-state.p_dot);
    lift_if_pulled(sim, state)
}

/// The state after the failure of condition `which` of `mode` at `w`, time `t`.
pub(super) fn after_vertical_event(
    sim: &Simulator,
    mode: Mode,
    which: usize,
    w: &DVector<f64>,
    t: f64,
) -> Result<VerticalState, SimulationError> {
    match mode {
        Mode::Stick => {
            let mut state = sim.unpack(w, t, Phase::Stick);
            state.phase = sim.floor.slip_against(sim.holding_force(&state));
            lift_if_pulled(sim, state)
        }
        Mode::Slip(fhat) if which == 0 => {
            let f = fhat * sim.dynamics.weight;
            at_rest(sim, sim.unpack(w, t, Phase::Slip(f)))
        }
        Mode::Slip(_) => Ok(lift_off(sim, sim.unpack(w, t, Phase::Slip(0.0)))),
        Mode::Flight(f) => touch_down(
            sim,
            &VerticalState {
                state: sim.unpack(w, t, Phase::Slip(0.0)),
                flight: Some(f),
            },
        ),
    }
}

/// At a half-period's start the drive jumps: a stuck tip may break loose, a slipping
/// one may be pulled off the floor.
pub(super) fn recheck_contact(
    sim: &Simulator,
    vs: &VerticalState,
) -> Result<VerticalState, SimulationError> {
    match Mode::of(vs, sim.dynamics.weight) {
        Mode::Flight(_) => Ok(vs.clone()),
        Mode::Stick => at_rest(sim, vs.state.clone()),
        Mode::Slip(_) => lift_if_pulled(sim, vs.state.clone()),
    }
}
