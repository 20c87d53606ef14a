//! The time-domain stick-slip simulation: `N` modes, Coulomb friction with static and
//! kinetic coefficients, stick and slip as separate phases solved exactly between events,
//! events located by root finding on the exact solution.

mod collocation;
pub mod contact;
pub mod dynamics;
mod events;
mod normal;
pub mod report;
pub mod steady;
pub mod vertical;

use std::cell::Cell;
use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::DVector;
use serde::Serialize;

pub use contact::{Flight, Tally, VerticalState};
pub use dynamics::{LegDynamics, Phase};
use events::PhaseSolution;
pub use vertical::VerticalDynamics;

use crate::model::{Design, LegModel};

pub use crate::problem::{Damping, SimulationSettings};

/// The state of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Modal coordinates `psi_n`, m.
    pub psi: DVector<f64>,
    /// Their rates, m/s.
    pub psi_dot: DVector<f64>,
    /// Tip position `p`, m.
    pub p: f64,
    /// Tip velocity, m/s.
    pub p_dot: f64,
    /// Time, s.
    pub time: f64,
    /// Stick or slip.
    pub phase: Phase,
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Drive voltage of eq. 1, V.
    pub voltage: f64,
    /// Tip position, m.
    pub tip: f64,
    /// Body position `p - sum phi_n(L) psi_n`, m.
    pub body: f64,
    /// Centre of mass `p - sum D_n psi_n / m`, m.
    pub centre_of_mass: f64,
    /// Friction force on the tip, N.
    pub friction: f64,
    /// Whether the tip slips.
    pub slipping: bool,
    /// Whether the tip flies (vertical model).
    pub flying: bool,
    /// Normal force on the tip, N (`m g` without the vertical model; 0 in flight).
    pub normal_force: f64,
    /// Tip height above the floor, m (0 in contact).
    pub tip_height: f64,
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The slip-phase mass matrix is not positive definite (a leg of no mass).
    #[error("the slip-phase mass matrix is singular (zeta = {0}): the tip has no inertia")]
    SingularSlip(f64),
    /// The fastest mode needs more exact steps than can be taken in reasonable time.
    #[error(
        "the {phase} phase's fastest mode needs {steps:.0} steps per half-period (at most {max:.0}): use fewer modes"
    )]
    TooStiff {
        /// stick or slip
        phase: &'static str,
        /// the steps it would take
        steps: f64,
        /// the most allowed
        max: f64,
    },
    /// The damping setting gave no ratio to simulate.
    #[error("no damping ratio to simulate")]
    NoCases,
    /// The slip phase's friction and normal force cannot be solved for (Painleve paradox).
    #[error(
        "at t = {0} s the slip phase's normal force cannot be solved for (the friction's pull on the light tip exceeds the weight: a Painleve paradox)"
    )]
    Painleve(f64),
    /// Events came too fast to follow (stick-slip chatter).
    #[error("more than {0} stick-slip events in one half-period: the motion chatters")]
    Chatter(usize),
}

/// What happened in one period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeriodRecord {
    /// Body displacement over the period, m.
    pub step: f64,
    /// Time slipping, s.
    pub slip_time: f64,
    /// Largest |friction force|, N.
    pub peak_friction: f64,
    /// Time in flight, s (vertical model).
    pub flight_time: f64,
    /// Lift-offs (vertical model).
    pub lift_offs: usize,
    /// The least normal force at the steps and events, N (`m g` without the vertical
    /// model; 0 while flying).
    pub min_normal_force: f64,
}

/// A simulator of one design.
#[derive(Debug, Clone)]
pub struct Simulator {
    /// The equations.
    pub dynamics: LegDynamics,
    settings: SimulationSettings,
    step_stick: f64,
    step_slip: f64,
    cache: HashMap<(u8, i8), Arc<PhaseSolution>>,
    /// The holding-force rows of the two half-periods.
    hold_rows: [DVector<f64>; 2],
    /// The vertical equations, when simulated.
    vertical: Option<VerticalDynamics>,
    /// Stick and flight of the vertical model, exact, by half-period and flying.
    vertical_cache: HashMap<(u8, bool), Arc<PhaseSolution>>,
    /// The slip integrator's steps, by half-period and halving of the longest step.
    collocation_cache: HashMap<(u8, u32), Arc<collocation::Collocation>>,
    /// The halvings of the longest slip step to try next (vertical model).
    slip_level: Cell<u32>,
    /// The last slip step (vertical model), whose friction starts the next one's.
    slip_previous: Option<contact::SlipHistory>,
    /// The scale of each component of the augmented state in the slip step's error.
    slip_scale: DVector<f64>,
}

const MAX_EVENTS_PER_HALF: usize = 100_000;

fn key(phase: Phase, half: usize) -> (u8, i8) {
    let h = (half % 2) as u8;
    match phase {
        Phase::Stick => (h, 0),
        Phase::Slip(f) => (h, if f > 0.0 { 1 } else { -1 }),
    }
}

/// The scale of each component of the augmented state `(psi, psi', p, p', 1, tau)`: the
/// static modal amplitude, it over the fastest mode's period, one, and the period.
fn state_scale(d: &LegDynamics, fastest: f64) -> DVector<f64> {
    let n = d.modes;
    let amplitude = (0..n)
        .map(|i| (d.forcing[i] / d.stiffness[i]).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut s = DVector::from_element(d.size(), amplitude);
    for i in (n..2 * n).chain([2 * n + 1]) {
        s[i] = amplitude * fastest;
    }
    s[2 * n + 2] = 1.0;
    s[2 * n + 3] = d.period;
    s
}

impl Simulator {
    /// A simulator of `design` under `settings` with the modal damping ratio `xi` (one of
    /// `settings.damping_ratio.cases()`).
    pub fn new(
        model: &LegModel,
        design: &Design<f64>,
        settings: &SimulationSettings,
        xi: f64,
    ) -> Result<Self, SimulationError> {
        let modes = settings.modes.max(1);
        let dynamics = LegDynamics::with_damping(model, design, modes, settings.damping_model, xi);
        let slip_mass = dynamics.effective_mass(Phase::Slip(1.0));
        if slip_mass.clone().cholesky().is_none() {
            let zeta = model.evaluate(design, 1.0).zeta;
            return Err(SimulationError::SingularSlip(zeta));
        }
        let half = dynamics.period / 2.0;
        // Exact steps short enough against the fastest mode that no event is stepped over.
        let per_cycle = settings.samples_per_cycle.max(2.0);
        const MAX_STEPS_PER_HALF: f64 = 2e5;
        let step_for = |w: f64, phase: &'static str| {
            let n = (half * w / (2.0 * std::f64::consts::PI) * per_cycle)
                .ceil()
                .max(settings.steps_per_half as f64);
            if n.is_nan() || n > MAX_STEPS_PER_HALF {
                return Err(SimulationError::TooStiff {
                    phase,
                    steps: n,
                    max: MAX_STEPS_PER_HALF,
                });
            }
            Ok(half / n)
        };
        let step_stick = step_for(dynamics.highest_frequency(Phase::Stick), "stick")?;
        let step_slip = step_for(dynamics.highest_frequency(Phase::Slip(1.0)), "slip")?;
        let hold_rows = [
            dynamics.holding_row(Self::offset(0)),
            dynamics.holding_row(Self::offset(1)),
        ];
        let vertical = settings
            .vertical
            .then(|| VerticalDynamics::new(model, design, &dynamics));
        let slip_scale = state_scale(&dynamics, dynamics.highest_frequency(Phase::Slip(1.0)));
        Ok(Simulator {
            dynamics,
            settings: *settings,
            step_stick,
            step_slip,
            cache: HashMap::new(),
            hold_rows,
            vertical,
            vertical_cache: HashMap::new(),
            collocation_cache: HashMap::new(),
            slip_level: Cell::new(0),
            slip_previous: None,
            slip_scale,
        })
    }

    /// The damping ratio a run reports: `xi` of the modal model, or the Rayleigh ratio at
    /// the stuck leg's fundamental.
    pub fn damping_ratio(&self, xi: f64) -> f64 {
        match self.settings.damping_model.rayleigh_coefficients() {
            Some((alpha, beta)) => {
                let w = 2.0 * std::f64::consts::PI * self.dynamics.stick_fundamental();
                alpha / (2.0 * w) + beta * w / 2.0
            }
            None => xi,
        }
    }

    /// The vertical equations, when the vertical motion is simulated.
    pub fn vertical_dynamics(&self) -> Option<&VerticalDynamics> {
        self.vertical.as_ref()
    }

    /// Exact steps per half-period in stick and in slip.
    pub fn steps_per_half(&self) -> (f64, f64) {
        let half = self.dynamics.period / 2.0;
        (half / self.step_stick, half / self.step_slip)
    }

    /// The robot at rest at time 0, stuck.
    pub fn rest(&self) -> State {
        let n = self.dynamics.modes;
        State {
            psi: DVector::zeros(n),
            psi_dot: DVector::zeros(n),
            p: 0.0,
            p_dot: 0.0,
            time: 0.0,
            phase: Phase::Stick,
        }
    }

    /// The half-period `t` falls in; a time within rounding of a boundary belongs to the
    /// half that starts there.
    fn half_of(&self, t: f64) -> usize {
        let x = (t / (self.dynamics.period / 2.0)).max(0.0);
        let r = x.round();
        if (x - r).abs() <= 1e-13 * r.max(1.0) {
            r as usize
        } else {
            x.floor() as usize
        }
    }

    fn pack(&self, s: &State, tau: f64) -> DVector<f64> {
        let n = self.dynamics.modes;
        let mut w = DVector::zeros(self.dynamics.size());
        w.rows_mut(0, n).copy_from(&s.psi);
        w.rows_mut(n, n).copy_from(&s.psi_dot);
        w[2 * n] = s.p;
        w[2 * n + 1] = s.p_dot;
        w[2 * n + 2] = 1.0;
        w[2 * n + 3] = tau;
        w
    }

    fn unpack(&self, w: &DVector<f64>, time: f64, phase: Phase) -> State {
        let n = self.dynamics.modes;
        State {
            psi: w.rows(0, n).into_owned(),
            psi_dot: w.rows(n, n).into_owned(),
            p: w[2 * n],
            p_dot: if phase == Phase::Stick {
                0.0
            } else {
                w[2 * n + 1]
            },
            time,
            phase,
        }
    }

    /// The normalised sawtooth's offset in a half-period: the drive is `s0 + 2 tau/T`.
    fn offset(half: usize) -> f64 {
        if half.is_multiple_of(2) { 0.0 } else { -1.0 }
    }

    /// The drive voltage of eq. 1 at time `t` for amplitude `v0`.
    pub fn voltage(&self, t: f64, v0: f64) -> f64 {
        let half = self.half_of(t);
        let tau = t - half as f64 * self.dynamics.period / 2.0;
        -v0 * (Self::offset(half) + 2.0 * tau / self.dynamics.period)
    }

    /// The exact solution of a phase in a half-period, with its event functionals (built
    /// once per phase and half, then cached).
    fn solution(&mut self, phase: Phase, half: usize) -> Arc<PhaseSolution> {
        if let Some(s) = self.cache.get(&key(phase, half)) {
            return s.clone();
        }
        let n = self.dynamics.modes;
        let size = self.dynamics.size();
        let limit = self.settings.static_friction * self.dynamics.weight;
        let (step, events) = match phase {
            Phase::Stick if limit.is_finite() => {
                let hold = &self.hold_rows[half % 2];
                let mut within = DVector::zeros(size);
                within[2 * n + 2] = limit; // the constant entry of w is 1
                (self.step_stick, vec![&within - hold, &within + hold])
            }
            Phase::Stick => (self.step_stick, vec![]),
            Phase::Slip(f) => {
                // slipping against friction f: p_dot has the sign of -f
                let mut against = DVector::zeros(size);
                against[2 * n + 1] = -f.signum();
                (self.step_slip, vec![against])
            }
        };
        let a = self.dynamics.system(phase, Self::offset(half));
        let solution = Arc::new(PhaseSolution::new(&a, step, events));
        self.cache.insert(key(phase, half), solution.clone());
        solution
    }

    /// The force holding the tip in stick at a state, N.
    pub fn holding_force(&self, s: &State) -> f64 {
        let half = self.half_of(s.time);
        let tau = s.time - half as f64 * self.dynamics.period / 2.0;
        self.hold_rows[half % 2].dot(&self.pack(s, tau))
    }

    /// The friction force on the tip at a state, N.
    pub fn friction(&self, s: &State) -> f64 {
        match s.phase {
            Phase::Stick => self.holding_force(s),
            Phase::Slip(f) => f,
        }
    }

    /// The leg's mechanical energy in the modal coordinates (tip fixed), J.
    pub fn leg_energy(&self, s: &State) -> f64 {
        let d = &self.dynamics;
        0.5 * (s.psi_dot.transpose() * &d.modal_mass * &s.psi_dot)[0]
            + 0.5 * s.psi.component_mul(&s.psi).dot(&d.stiffness)
    }

    /// The momentum `m p_dot - sum D_n psi_dot_n`, kg m/s.
    pub fn momentum(&self, s: &State) -> f64 {
        self.dynamics.mass * s.p_dot - self.dynamics.coupling.dot(&s.psi_dot)
    }

    /// The generalised piezo force on each mode at time `t`, N.
    pub fn modal_forcing(&self, t: f64) -> DVector<f64> {
        let half = self.half_of(t);
        let tau = t - half as f64 * self.dynamics.period / 2.0;
        &self.dynamics.forcing * (Self::offset(half) + 2.0 * tau / self.dynamics.period)
    }

    /// Body position, m.
    pub fn body(&self, s: &State) -> f64 {
        s.p - self.dynamics.tip.dot(&s.psi)
    }

    /// A sample of a state.
    pub fn sample(&self, s: &State, v0: f64) -> Sample {
        Sample {
            time: s.time,
            voltage: self.voltage(s.time, v0),
            tip: s.p,
            body: self.body(s),
            centre_of_mass: s.p - self.dynamics.coupling.dot(&s.psi) / self.dynamics.mass,
            friction: self.friction(s),
            slipping: matches!(s.phase, Phase::Slip(_)),
            flying: false,
            normal_force: self.dynamics.weight,
            tip_height: 0.0,
        }
    }

    /// The phase that follows an event at state `s` (tip at rest or stuck): stick when the
    /// holding force is within the static limit, otherwise slip against it.
    fn next_phase(&self, s: &State) -> Phase {
        let hold = self.holding_force(s);
        let limit = self.settings.static_friction * self.dynamics.weight;
        if hold.abs() <= limit {
            Phase::Stick
        } else {
            self.slip_against(hold)
        }
    }

    /// Slip with the kinetic friction force in the direction of the holding force `hold`.
    fn slip_against(&self, hold: f64) -> Phase {
        Phase::Slip(self.settings.kinetic_friction * self.dynamics.weight * hold.signum())
    }

    /// A stuck tip whose holding force exceeds the static limit breaks loose (at the
    /// sawtooth's jump, or where an event landed on a half-period's end).
    fn recheck_stick(&self, state: &mut State) {
        if state.phase == Phase::Stick {
            state.phase = self.next_phase(state);
        }
    }

    /// Advances `state` to time `until` exactly, calling `observe(state)` after each step
    /// and event. Returns the time spent slipping.
    pub fn advance(
        &mut self,
        state: &mut State,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &State),
    ) -> Result<f64, SimulationError> {
        let half_len = self.dynamics.period / 2.0;
        let mut slip_time = 0.0;
        let mut events = 0usize;
        let mut current_half = usize::MAX;
        while state.time < until * (1.0 - 1e-15) - 1e-300 {
            let half = self.half_of(state.time);
            if half != current_half {
                current_half = half;
                events = 0;
                // The sawtooth jumps at each half-period: a stuck tip may break loose.
                self.recheck_stick(state);
            }
            let half_end = (half + 1) as f64 * half_len;
            let seg_end = half_end.min(until);
            let phase = state.phase;
            let solution = self.solution(phase, half);
            let step = solution.step.min(seg_end - state.time);
            let w0 = self.pack(state, state.time - half as f64 * half_len);
            let w1 = solution.propagate(&w0, step);
            let (dt, w, event) = match solution.first_event(&w0, &w1, step) {
                None => (step, w1, false),
                Some((dt, w)) => (dt, w, true),
            };
            if matches!(phase, Phase::Slip(_)) {
                slip_time += dt;
            }
            if event {
                *state = self.after_event(phase, &w, state.time + dt);
                events += 1;
                if events > MAX_EVENTS_PER_HALF {
                    return Err(SimulationError::Chatter(MAX_EVENTS_PER_HALF));
                }
            } else {
                let t1 = if step == seg_end - state.time {
                    seg_end
                } else {
                    state.time + step
                };
                *state = self.unpack(&w, t1.min(half_end), phase);
            }
            self.recheck_stick(state);
            observe(self, state);
        }
        Ok(slip_time)
    }

    /// The state just after an event of `phase` at the augmented state `w`, time `t`: a
    /// slipping tip comes to rest, then sticks or slips on; a stick that reached the limit
    /// slips in the holding force's direction.
    fn after_event(&self, phase: Phase, w: &DVector<f64>, t: f64) -> State {
        let mut s = self.unpack(w, t, phase);
        s.p_dot = 0.0;
        s.phase = Phase::Stick;
        s.phase = self.next_phase(&s);
        if let (Phase::Stick, Phase::Stick) = (phase, s.phase) {
            // the limit was reached but the holding force sits on it: slip in its direction
            s.phase = self.slip_against(self.holding_force(&s));
        }
        s
    }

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
        mut samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(State, Vec<PeriodRecord>), SimulationError> {
        if self.vertical.is_some() {
            let start = VerticalState {
                state: start,
                flight: None,
            };
            let (end, records) = self.run_vertical(start, cycles, v0, samples, done)?;
            return Ok((end.state, records));
        }
        let mut state = start;
        let mut records = Vec::with_capacity(cycles.min(4096));
        let t0 = state.time;
        for k in 0..cycles {
            crate::cancel::checkpoint();
            let body0 = self.body(&state);
            let mut peak = self.friction(&state).abs();
            let end = t0 + (k + 1) as f64 * self.dynamics.period;
            let mut observe = |sim: &Simulator, s: &State| {
                peak = peak.max(sim.friction(s).abs());
                if let Some(out) = samples.as_deref_mut() {
                    out.push(sim.sample(s, v0));
                }
            };
            let slip_time = self.advance(&mut state, end, &mut observe)?;
            records.push(PeriodRecord {
                step: self.body(&state) - body0,
                slip_time,
                peak_friction: peak,
                flight_time: 0.0,
                lift_offs: 0,
                min_normal_force: self.dynamics.weight,
            });
            if done(&records) {
                break;
            }
        }
        Ok((state, records))
    }

    /// [`Simulator::run_until`] of the vertical model, from a vertical state.
    pub fn run_vertical(
        &mut self,
        start: VerticalState,
        cycles: usize,
        v0: f64,
        mut samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(VerticalState, Vec<PeriodRecord>), SimulationError> {
        let mut vs = start;
        let mut records = Vec::with_capacity(cycles.min(4096));
        let t0 = vs.state.time;
        for k in 0..cycles {
            let body0 = self.body(&vs.state);
            let mut peak = self.vertical_friction(&vs).abs();
            let end = t0 + (k + 1) as f64 * self.dynamics.period;
            let mut observe = |sim: &Simulator, s: &VerticalState| {
                peak = peak.max(sim.vertical_friction(s).abs());
                if let Some(out) = samples.as_deref_mut() {
                    out.push(sim.vertical_sample(s, v0));
                }
            };
            let tally = self.advance_vertical(&mut vs, end, &mut observe)?;
            records.push(PeriodRecord {
                step: self.body(&vs.state) - body0,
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
        Ok((vs, records))
    }
}
