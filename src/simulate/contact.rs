//! The event-driven run of the vertical model (docs/MODEL.md, "Vertical motion"): stick and
//! flight are linear and advanced exactly (`PhaseSolution`); slip, whose friction
//! `mu_k N(t)` depends on the state, by extrapolation steps (`extrapolation.rs`). In every
//! phase the conditions for it to go on are functions `g >= 0` of the augmented state with
//! known rates: stick `mu_s N -+ F_hold`, slip `-sign(F) p'` and `N`, flight the tip height.
//! Each step tests them at its end and at every interior minimum its end rates bracket
//! (placed by the cubic through the end values and rates), and the first failure is
//! located on the phase's own solution.

use std::sync::Arc;

use nalgebra::DVector;

use super::collocation::{Collocation, DEGREE, Dense, Trial};
use super::events::PhaseSolution;
use super::{Phase, Sample, SimulationError, Simulator, State};

/// A step's end: the time reached, the state, the condition that failed (if one did), and
/// the least normal force seen inside the step (infinite where only the ends were looked
/// at), N.
type StepOutcome = (f64, DVector<f64>, Option<usize>, f64);

/// The two conditions of a mode, `g >= 0` while it goes on, and their rates.
type Conditions = ([f64; 2], [f64; 2]);
use crate::model::GRAVITY;

/// The last slip step taken: where it ended and the friction at its nodes, the first
/// guess of a step of the same length that starts there.
#[derive(Debug, Clone)]
pub(super) struct SlipHistory {
    level: u32,
    half: usize,
    fhat: f64,
    end: Vec<f64>,
    friction: [f64; DEGREE + 1],
}

impl SlipHistory {
    /// Whether a step of `level` in `half` with `fhat` from `w0` follows this one.
    fn follows(&self, level: u32, half: usize, fhat: f64, w0: &DVector<f64>) -> bool {
        // the drive's time is recomputed from the absolute time: the rest of the state
        // passes through unchanged
        let k = w0.len() - 2;
        (self.level, self.half, self.fhat) == (level, half, fhat)
            && self.end[..k] == w0.as_slice()[..k]
    }
}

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
enum Mode {
    Stick,
    /// Slipping with `F = fhat N`.
    Slip(f64),
    Flight(Flight),
}

/// The longest slip step, in exact steps of the horizontal slip phase (which sample its
/// fastest mode 12 times a cycle); the conditions are tested at each of its nodes.
const SLIP_STEP_CAP: f64 = 4.0;

/// The most halvings of the longest slip step.
const MAX_SLIP_HALVINGS: u32 = 40;

/// Relative precision to which an event in slip is located.
const SLIP_EVENT_PRECISION: f64 = 1e-13;

impl Simulator {
    fn mode(&self, vs: &VerticalState) -> Mode {
        match (vs.flight, vs.state.phase) {
            (Some(f), _) => Mode::Flight(f),
            (None, Phase::Stick) => Mode::Stick,
            (None, Phase::Slip(f)) => Mode::Slip(f / self.dynamics.weight),
        }
    }

    fn half_start(&self, half: usize) -> f64 {
        half as f64 * self.dynamics.period / 2.0
    }

    /// The exact solution of stick or flight in a half-period, without events of its own.
    fn vertical_solution(&mut self, flying: bool, half: usize) -> Arc<PhaseSolution> {
        let key = ((half % 2) as u8, flying);
        if let Some(s) = self.vertical_cache.get(&key) {
            return s.clone();
        }
        let v = self.vertical.as_ref().expect("vertical model");
        let (a, step) = if flying {
            (v.free_system(half).clone(), self.step_slip)
        } else {
            (v.stick_system(half).clone(), self.step_stick)
        };
        let solution = Arc::new(PhaseSolution::new(&a, step, Vec::new()));
        self.vertical_cache.insert(key, solution.clone());
        solution
    }

    /// The normal force at a state, N: `m g` without the vertical model, 0 in flight.
    pub fn normal_force(&self, vs: &VerticalState) -> f64 {
        let Some(v) = &self.vertical else {
            return self.dynamics.weight;
        };
        let half = self.half_of(vs.state.time);
        let w = self.pack(&vs.state, vs.state.time - self.half_start(half));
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

    /// The conditions of a mode at `w` in `half`, and their rates.
    fn conditions(&self, mode: Mode, w: &DVector<f64>, half: usize) -> Conditions {
        let v = self.vertical.as_ref().expect("vertical model");
        let n = self.dynamics.modes;
        match mode {
            Mode::Stick => {
                let mu = self.settings.static_friction;
                if !mu.is_finite() {
                    return ([f64::INFINITY; 2], [0.0; 2]);
                }
                let w_dot = v.stick_system(half) * w;
                let row = &self.hold_rows[half % 2];
                let (hold, hold_rate) = (row.dot(w), row.dot(&w_dot));
                let normal = mu * v.stick_normal(w, half);
                let rate = mu * v.stick_normal_rate(w, &w_dot, half);
                (
                    [normal - hold, normal + hold],
                    [rate - hold_rate, rate + hold_rate],
                )
            }
            Mode::Slip(fhat) => {
                let (w_dot, normal, rate) = v.slip_normal_rate(w, half, fhat);
                let s = -fhat.signum();
                ([s * w[2 * n + 1], normal], [s * w_dot[2 * n + 1], rate])
            }
            Mode::Flight(f) => {
                let t = self.half_start(half) + w[2 * n + 3];
                let (low, low_rate) = v.lowering(w);
                let height = f.height_at(t) + low;
                ([height, f64::INFINITY], [f.rate_at(t) + low_rate, 0.0])
            }
        }
    }

    /// Where an interior minimum of a condition between two ends of a step may lie, from
    /// the cubic through the end values' rates: the root of its quadratic rate in (0, h).
    fn interior_minimum(r0: f64, r1: f64, g0: f64, g1: f64, h: f64) -> Option<f64> {
        if !(g0 > 0.0 && r0 < 0.0 && r1 > 0.0) {
            return None;
        }
        // Hermite cubic g(s) on s in [0, 1]: g' = a s^2 + b s + c (times 1/h)
        let (d0, d1, dg) = (r0 * h, r1 * h, g1 - g0);
        let a = 3.0 * (d0 + d1 - 2.0 * dg);
        let b = 2.0 * (3.0 * dg - 2.0 * d0 - d1);
        let c = d0;
        let s = if a.abs() < 1e-12 * (b.abs() + c.abs()) {
            -c / b
        } else {
            let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
            // the root where g' turns from negative to positive
            let (s1, s2) = ((-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a));
            if a > 0.0 { s2 } else { s1 }
        };
        (s > 0.0 && s < 1.0).then_some(s * h)
    }

    /// The earliest time in `(t0, t1]` at which a condition is found violated, from the
    /// conditions and rates at the interval's ends: the end, or a bracketed interior
    /// minimum (tested on `at`).
    fn violation(
        &self,
        (mode, half): (Mode, usize),
        (t0, start): (f64, Conditions),
        (t1, end): (f64, Conditions),
        at: &dyn Fn(f64) -> DVector<f64>,
    ) -> Option<f64> {
        let ((g0, r0), (g1, r1)) = (start, end);
        let mut bound = (g1[0] < 0.0 || g1[1] < 0.0).then_some(t1);
        for j in 0..2 {
            let Some(s) = Self::interior_minimum(r0[j], r1[j], g0[j], g1[j], t1 - t0) else {
                continue;
            };
            let s = t0 + s;
            if bound.is_none_or(|b| s < b) && self.condition_values(mode, &at(s), half)[j] < 0.0 {
                bound = Some(s);
            }
        }
        bound
    }

    /// The conditions of a mode at `w` in `half`, without their rates.
    fn condition_values(&self, mode: Mode, w: &DVector<f64>, half: usize) -> [f64; 2] {
        let v = self.vertical.as_ref().expect("vertical model");
        let n = self.dynamics.modes;
        match mode {
            Mode::Stick => {
                let mu = self.settings.static_friction;
                if !mu.is_finite() {
                    return [f64::INFINITY; 2];
                }
                let hold = self.hold_rows[half % 2].dot(w);
                let normal = mu * v.stick_normal(w, half);
                [normal - hold, normal + hold]
            }
            Mode::Slip(fhat) => {
                let (x, tau) = (&w.as_slice()[..2 * n], w[2 * n + 3]);
                let normal = v.slip_normal_reduced(x, tau, half, fhat);
                [-fhat.signum() * w[2 * n + 1], normal]
            }
            Mode::Flight(f) => {
                let t = self.half_start(half) + w[2 * n + 3];
                [f.height_at(t) + v.lowering_only(w), f64::INFINITY]
            }
        }
    }

    fn margin(&self, mode: Mode, w: &DVector<f64>, half: usize) -> f64 {
        let g = self.condition_values(mode, w, half);
        g[0].min(g[1])
    }

    /// The failing condition just after the event at `w`.
    fn failing(&self, mode: Mode, w_after: &DVector<f64>, half: usize) -> usize {
        let g = self.condition_values(mode, w_after, half);
        if g[1] < g[0] { 1 } else { 0 }
    }

    /// The last time in `[from, bound]` at which every condition holds along `at`, by the
    /// Illinois variant of regula falsi, its state, and the state just after.
    fn last_holding_along(
        &self,
        mode: Mode,
        half: usize,
        (from, bound): (f64, f64),
        at: &dyn Fn(f64) -> DVector<f64>,
    ) -> (f64, DVector<f64>, DVector<f64>) {
        let (mut lo, mut hi) = (from, bound);
        let (mut w_lo, mut w_hi) = (at(from), at(bound));
        let (mut g_lo, mut g_hi) = (
            self.margin(mode, &w_lo, half).max(0.0),
            self.margin(mode, &w_hi, half),
        );
        let mut side = 0i8;
        for _ in 0..200 {
            if hi - lo <= SLIP_EVENT_PRECISION * bound {
                break;
            }
            let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
            let mid = if secant > lo && secant < hi {
                secant
            } else {
                0.5 * (lo + hi)
            };
            let w = at(mid);
            let g = self.margin(mode, &w, half);
            if g >= 0.0 {
                (lo, w_lo, g_lo) = (mid, w, g);
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            } else {
                (hi, w_hi, g_hi) = (mid, w, g);
                if side == -1 {
                    g_lo *= 0.5;
                }
                side = -1;
            }
        }
        (lo, w_lo, w_hi)
    }

    /// One step of a mode from `w0` of at most `h`: the time reached, the state, and, if a
    /// condition failed, the condition.
    fn vertical_step(
        &mut self,
        mode: Mode,
        half: usize,
        w0: &DVector<f64>,
        h: f64,
    ) -> Result<StepOutcome, SimulationError> {
        if let Mode::Slip(fhat) = mode {
            return self.slip_step(fhat, half, w0, h);
        }
        let solution = self.vertical_solution(matches!(mode, Mode::Flight(_)), half);
        let step = solution.step.min(h);
        let w1 = solution.propagate(w0, step);
        let at = |s: f64| solution.propagate(w0, s);
        let ends = (
            (0.0, self.conditions(mode, w0, half)),
            (step, self.conditions(mode, &w1, half)),
        );
        let Some(bound) = self.violation((mode, half), ends.0, ends.1, &at) else {
            return Ok((step, w1, None, f64::INFINITY));
        };
        let (dt, w) = solution.last_holding(w0, bound, |w| self.margin(mode, w, half) >= 0.0);
        let tiny = solution.step / 2f64.powi(52);
        let after = solution.propagate(&w, tiny);
        Ok((dt, w, Some(self.failing(mode, &after, half)), f64::INFINITY))
    }

    /// The slip integrator's step of `halvings` halvings of the longest (built once).
    fn collocation(&mut self, half: usize, halvings: u32) -> Arc<Collocation> {
        let key = ((half % 2) as u8, halvings);
        if let Some(c) = self.collocation_cache.get(&key) {
            return c.clone();
        }
        let v = self.vertical.as_ref().expect("vertical model");
        let h = self.step_slip * SLIP_STEP_CAP / 2f64.powi(halvings as i32);
        let reduced = 2 * self.dynamics.modes;
        let c = Arc::new(Collocation::new(
            v.free_system(half),
            v.friction_column(),
            h,
            reduced,
        ));
        self.collocation_cache.insert(key, c.clone());
        c
    }

    /// One converged collocation step in slip from `w0`, its length set by the error
    /// estimate against the tolerance.
    fn slip_trial(
        &mut self,
        fhat: f64,
        half: usize,
        w0: &DVector<f64>,
    ) -> Result<(Arc<Collocation>, Trial), SimulationError> {
        let tol = self.settings.vertical_tolerance;
        let u_scale = (fhat.abs() * self.dynamics.weight).max(f64::MIN_POSITIVE);
        // each component's scale, or its size at the start if larger (a motion far from
        // the drive's, as without drive)
        let scale = self.slip_scale.zip_map(w0, |s, w| s.max(w.abs()));
        let mut level = self.slip_level.get();
        let previous = self.slip_previous.take();
        loop {
            let c = self.collocation(half, level);
            let v = self.vertical.as_ref().expect("vertical model");
            let normal = |x: &[f64], tau: f64| v.slip_normal_reduced(x, tau, half, fhat);
            let guess = previous
                .as_ref()
                .filter(|p| p.follows(level, half, fhat, w0))
                .map(|p| &p.friction);
            // the fixed point settles far below what the test for a longer step resolves
            let settle = 0.1 * tol / 2f64.powi(DEGREE as i32 + 2);
            let trial = c.step(w0, (fhat, guess), &normal, (&scale, u_scale, settle));
            match trial {
                Some(t) if t.error <= tol || level >= MAX_SLIP_HALVINGS => {
                    // the error goes as h^(m+2): a doubled step would still be within
                    let grow = t.error * 2f64.powi(DEGREE as i32 + 2) <= 0.5 * tol;
                    self.slip_level
                        .set(if grow { level.saturating_sub(1) } else { level });
                    self.slip_previous = Some(SlipHistory {
                        level,
                        half,
                        fhat,
                        end: t.state(DEGREE).to_vec(),
                        friction: t.friction,
                    });
                    return Ok((c, t));
                }
                None if level >= MAX_SLIP_HALVINGS => {
                    return Err(SimulationError::Painleve(
                        self.half_start(half) + w0[w0.len() - 1],
                    ));
                }
                _ => level += 1,
            }
        }
    }

    /// The conditions of slip at node `i` of a trial, and their rates.
    fn node_conditions(&self, fhat: f64, c: &Collocation, t: &Trial, i: usize) -> Conditions {
        let k = 2 * self.dynamics.modes + 1;
        let s = -fhat.signum();
        (
            [s * t.state(i)[k], t.normals[i]],
            [s * c.node_rate(t, i, k), c.rate_at_node(&t.normals, i)],
        )
    }

    /// One step in slip of at most `h_max`: the time reached, the state, the condition
    /// that failed, and the least normal force at the nodes passed.
    fn slip_step(
        &mut self,
        fhat: f64,
        half: usize,
        w0: &DVector<f64>,
        h_max: f64,
    ) -> Result<StepOutcome, SimulationError> {
        let (c, trial) = self.slip_trial(fhat, half, w0)?;
        let mode = Mode::Slip(fhat);
        let end = c.h.min(h_max);
        let times = c.times();
        let dense = std::cell::OnceCell::new();
        let at = |s: f64| dense.get_or_init(|| Dense::new(&c, &trial)).at(s);
        let mut least = f64::INFINITY;
        let mut start = self.node_conditions(fhat, &c, &trial, 0);
        for i in 1..times.len() {
            let (t0, t1) = (times[i - 1], times[i].min(end));
            if t1 <= t0 {
                break;
            }
            least = least.min(start.0[1]);
            let finish = if times[i] <= end {
                self.node_conditions(fhat, &c, &trial, i)
            } else {
                self.conditions(mode, &at(end), half)
            };
            let (g1, _) = finish;
            let bound = self.violation((mode, half), (t0, start), (t1, finish), &at);
            start = finish;
            if let Some(bound) = bound {
                let (dt, w, after) = self.last_holding_along(mode, half, (t0, bound), &at);
                let which = self.failing(mode, &after, half);
                return Ok((dt, w, Some(which), least));
            }
            if times[i] <= end {
                least = least.min(g1[1]);
            }
        }
        let w = if end == c.h {
            DVector::from_column_slice(trial.state(times.len() - 1))
        } else {
            at(end)
        };
        Ok((end, w, None, least))
    }
}

impl Simulator {
    /// A tip at rest on the floor: it sticks if the floor can hold it, else slips in the
    /// holding force's direction (and flies if the floor would have to pull).
    fn at_rest(&self, mut state: State) -> Result<VerticalState, SimulationError> {
        let v = self.vertical.as_ref().expect("vertical model");
        state.p_dot = 0.0;
        state.phase = Phase::Stick;
        let half = self.half_of(state.time);
        let w = self.pack(&state, state.time - self.half_start(half));
        let hold = self.hold_rows[half % 2].dot(&w);
        let normal = v.stick_normal(&w, half);
        if normal >= 0.0 && hold.abs() <= self.settings.static_friction * normal {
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
        let half = self.half_of(state.time);
        let w = self.pack(&state, state.time - self.half_start(half));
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
        let (impulse, stops) = if stop.abs() <= self.settings.static_friction * impact {
            (stop, true)
        } else {
            let sliding = self.settings.kinetic_friction * impact;
            (-sliding * state.p_dot.signum(), false)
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
    fn after_vertical_event(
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
    fn recheck_contact(&self, vs: &VerticalState) -> Result<VerticalState, SimulationError> {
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

    /// Advances `vs` to `until` under the vertical model, calling `observe` after each
    /// step and event.
    pub fn advance_vertical(
        &mut self,
        vs: &mut VerticalState,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &VerticalState),
    ) -> Result<Tally, SimulationError> {
        let half_len = self.dynamics.period / 2.0;
        let mut tally = Tally {
            slip_time: 0.0,
            flight_time: 0.0,
            lift_offs: 0,
            min_normal: self.normal_force(vs).max(0.0),
        };
        let mut events = 0usize;
        let mut current_half = usize::MAX;
        while vs.state.time < until * (1.0 - 1e-15) - 1e-300 {
            let half = self.half_of(vs.state.time);
            if half != current_half {
                current_half = half;
                events = 0;
                let before = vs.flight.is_some();
                *vs = self.recheck_contact(vs)?;
                tally.lift_offs += usize::from(!before && vs.flight.is_some());
            }
            let half_end = (half + 1) as f64 * half_len;
            let seg_end = half_end.min(until);
            let mode = self.mode(vs);
            let w0 = self.pack(&vs.state, vs.state.time - half as f64 * half_len);
            let (dt, w, event, least) =
                self.vertical_step(mode, half, &w0, seg_end - vs.state.time)?;
            tally.min_normal = tally.min_normal.min(least.max(0.0));
            match mode {
                Mode::Slip(_) => tally.slip_time += dt,
                Mode::Flight(_) => tally.flight_time += dt,
                Mode::Stick => {}
            }
            let t1 = if dt == seg_end - vs.state.time {
                seg_end
            } else {
                vs.state.time + dt
            };
            let phase = vs.state.phase;
            *vs = match event {
                None => VerticalState {
                    state: self.unpack(&w, t1.min(half_end), phase),
                    flight: vs.flight,
                },
                Some(which) => {
                    events += 1;
                    if events > super::MAX_EVENTS_PER_HALF {
                        return Err(SimulationError::Chatter(super::MAX_EVENTS_PER_HALF));
                    }
                    let next = self.after_vertical_event(mode, which, &w, t1)?;
                    // a new flight, also one that starts at once after a touchdown
                    tally.lift_offs +=
                        usize::from(next.flight.is_some() && next.flight != vs.flight);
                    next
                }
            };
            tally.min_normal = tally.min_normal.min(self.normal_force(vs).max(0.0));
            observe(self, vs);
        }
        Ok(tally)
    }
}
