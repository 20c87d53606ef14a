//! The tip's contact with the floor in the vertical model (docs/src/model.md, "Vertical
//! motion"): the states of contact and flight, the normal force and friction of a state,
//! and what happens at each event: a tip at rest sticks or slips, a pulled tip lifts off,
//! a landing tip takes the inelastic impact and its Coulomb impulse.

use nalgebra::DVector;

use super::{Phase, Sample, SimulationError, Simulator, State};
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

impl Simulator {
    pub(super) fn mode(&self, vs: &VerticalState) -> Mode {
        match (vs.flight, vs.state.phase) {
            (Some(f), _) => Mode::Flight(f),
            (None, Phase::Stick) => Mode::Stick,
            (None, Phase::Slip(f)) => Mode::Slip(f / self.dynamics.weight),
        }
    }

    /// The normal force at a state, N: `m g` without the vertical model, 0 in flight.
    pub fn normal_force(&self, vs: &VerticalState) -> f64 {
        let Some(v) = &self.vertical else {
            return self.dynamics.weight;
        };
        let (half, w) = self.packed(&vs.state);
        match self.mode(vs) {
            Mode::Flight(_) => 0.0,
            Mode::Stick => v.stick_normal(&w, half),
            Mode::Slip(fhat) => v.slip_normal(&w, half, fhat).unwrap_or(f64::NAN),
        }
    }

    /// The tip's height above the floor, m (0 in contact).
    pub fn tip_height(&self, vs: &VerticalState) -> f64 {
        match (&self.vertical, vs.flight) {
            (Some(v), Some(f)) => {
                let w = self.pack(&vs.state, 0.0);
                f.height_at(vs.state.time) + v.lowering(&w).0
            }
            _ => 0.0,
        }
    }

    /// The friction force at a state, N.
    pub fn vertical_friction(&self, vs: &VerticalState) -> f64 {
        match self.mode(vs) {
            Mode::Flight(_) => 0.0,
            Mode::Stick => self.holding_force(&vs.state),
            Mode::Slip(fhat) => fhat * self.normal_force(vs),
        }
    }

    /// A sample of a vertical state.
    pub fn vertical_sample(&self, vs: &VerticalState, v0: f64) -> Sample {
        Sample {
            friction: self.vertical_friction(vs),
            slipping: matches!(self.mode(vs), Mode::Slip(_)),
            flying: vs.flight.is_some(),
            normal_force: self.normal_force(vs).max(0.0),
            tip_height: self.tip_height(vs),
            ..self.sample(&vs.state, v0)
        }
    }

    /// A tip at rest on the floor: it sticks if the floor can hold it, else slips in the
    /// holding force's direction (and flies if the floor would have to pull).
    pub(super) fn at_rest(&self, mut state: State) -> Result<VerticalState, SimulationError> {
        let v = self.vertical.as_ref().expect("vertical model");
        state.p_dot = 0.0;
        state.phase = Phase::Stick;
        let (half, w) = self.packed(&state);
        let hold = self.hold_rows[half % 2].dot(&w);
        if self.holds(hold, v.stick_normal(&w, half)) {
            return Ok(VerticalState {
                state,
                flight: None,
            });
        }
        state.phase = self.slip_against(hold);
        self.lift_if_pulled(state)
    }

    /// A slipping tip leaves the floor where the normal force would be negative.
    fn lift_if_pulled(&self, state: State) -> Result<VerticalState, SimulationError> {
        let v = self.vertical.as_ref().expect("vertical model");
        let (half, w) = self.packed(&state);
        let Phase::Slip(f) = state.phase else {
            return Ok(VerticalState {
                state,
                flight: None,
            });
        };
        let normal = v
            .slip_normal(&w, half, f / self.dynamics.weight)
            .ok_or(SimulationError::Painleve(state.time))?;
        if normal >= 0.0 {
            return Ok(VerticalState {
                state,
                flight: None,
            });
        }
        Ok(self.lift_off(state))
    }

    /// The tip leaves the floor with the centre of mass at its contact height and rate.
    fn lift_off(&self, mut state: State) -> VerticalState {
        let v = self.vertical.as_ref().expect("vertical model");
        let (low, low_rate) = v.lowering(&self.pack(&state, 0.0));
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
    fn touch_down(&self, vs: &VerticalState) -> Result<VerticalState, SimulationError> {
        let v = self.vertical.as_ref().expect("vertical model");
        let (Some(f), mut state) = (vs.flight, vs.state.clone()) else {
            return Ok(vs.clone());
        };
        let (_, low_rate) = v.lowering(&self.pack(&state, 0.0));
        let impact = self.dynamics.mass * (f.rate_at(state.time) + low_rate).abs();
        let response = v.tip_response();
        let stop = -state.p_dot / response[0];
        let (impulse, stops) = if self.holds(stop, impact) {
            (stop, true)
        } else {
            (self.kinetic(impact, -state.p_dot), false)
        };
        state.p_dot += response[0] * impulse;
        for i in 0..self.dynamics.modes {
            state.psi_dot[i] += response[i + 1] * impulse;
        }
        if stops || state.p_dot == 0.0 {
            return self.at_rest(state);
        }
        state.phase = self.slip_against(-state.p_dot);
        self.lift_if_pulled(state)
    }

    /// The state after the failure of condition `which` of `mode` at `w`, time `t`.
    pub(super) fn after_vertical_event(
        &self,
        mode: Mode,
        which: usize,
        w: &DVector<f64>,
        t: f64,
    ) -> Result<VerticalState, SimulationError> {
        match mode {
            Mode::Stick => {
                let mut state = self.unpack(w, t, Phase::Stick);
                state.phase = self.slip_against(self.holding_force(&state));
                self.lift_if_pulled(state)
            }
            Mode::Slip(fhat) if which == 0 => {
                let f = fhat * self.dynamics.weight;
                self.at_rest(self.unpack(w, t, Phase::Slip(f)))
            }
            Mode::Slip(_) => Ok(self.lift_off(self.unpack(w, t, Phase::Slip(0.0)))),
            Mode::Flight(f) => self.touch_down(&VerticalState {
                state: self.unpack(w, t, Phase::Slip(0.0)),
                flight: Some(f),
            }),
        }
    }

    /// At a half-period's start the drive jumps: a stuck tip may break loose, a slipping
    /// one may be pulled off the floor.
    pub(super) fn recheck_contact(
        &self,
        vs: &VerticalState,
    ) -> Result<VerticalState, SimulationError> {
        match self.mode(vs) {
            Mode::Flight(_) => Ok(vs.clone()),
            Mode::Stick => self.at_rest(vs.state.clone()),
            Mode::Slip(_) => self.lift_if_pulled(vs.state.clone()),
        }
    }

    /// The vertical model's state at rest at time 0.
    pub fn vertical_rest(&self) -> VerticalState {
        VerticalState {
            state: self.rest(),
            flight: None,
        }
    }
}
