//! The simulator of one design: the problem both models step (the equations, the drive,
//! Coulomb's law, the exact steps' lengths) beside the two steppers, the horizontal model's
//! (`HorizontalStepper`) and the vertical model's (`VerticalStepper`), each owning its
//! caches. The states they advance (`State`, `VerticalState`) are kept apart from both.

use nalgebra::{DVector, DVectorView};

use super::contact::{Mode, Tally, VerticalState};
use super::coulomb::Coulomb;
use super::drive::{self, Drive};
use super::dynamics::{LegDynamics, Phase};
use super::gait::{self, GaitError, Orbit};
use super::horizontal::HorizontalStepper;
use super::periods::{Stepper, periods};
use super::shooting::{self, PeriodMap};
use super::vertical::VerticalDynamics;
use super::vertical_run::VerticalStepper;
use super::{PeriodRecord, Sample, SimulationError, SimulationSettings, State};
use super::{extrapolate, slip, stiff};
use crate::model::{Design, LegModel};

/// The longest augmented state packed on the stack: that of the most modes a problem asks.
const ON_STACK: usize = 2 * crate::problem::limits::MAX_MODES + 4;

/// A simulator of one design.
#[derive(Debug, Clone)]
pub struct Simulator {
    /// The equations.
    pub dynamics: LegDynamics,
    settings: SimulationSettings,
    /// The drive's half-periods and sawtooth.
    pub(super) drive: Drive,
    /// Coulomb's law at the floor.
    pub(super) floor: Coulomb,
    /// The exact step in stick, s.
    pub(super) step_stick: f64,
    /// The exact step in slip, s.
    pub(super) step_slip: f64,
    /// The holding-force rows of the two half-periods.
    pub(super) hold_rows: [DVector<f64>; 2],
    /// The vertical equations, when simulated.
    pub(super) vertical: Option<VerticalDynamics>,
    /// The scale of each component of the augmented state in the slip step's error.
    pub(super) slip_scale: DVector<f64>,
    /// The most stick-slip events in one half-period before the motion counts as chatter.
    pub(super) events_per_half: usize,
    horizontal: HorizontalStepper,
    vertical_stepper: VerticalStepper,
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
        let per_cycle = settings.samples_per_cycle.max(2.0);
        let step_for = |phase: Phase, name: &'static str| {
            let w = dynamics.highest_frequency(phase);
            stiff::exact_step(half, w, per_cycle, settings.steps_per_half).map_err(|steps| {
                stiff::TooStiff {
                    phase: name,
                    steps,
                    frequency: design.frequency,
                    natural_frequency: model.evaluate(design, 1.0).natural_frequency,
                    leg: (design.piezo_thickness, design.leg_length),
                    modes,
                }
            })
        };
        let step_stick = step_for(Phase::Stick, "stick")?;
        let step_slip = step_for(Phase::Slip(1.0), "slip")?;
        let hold_rows = [
            dynamics.holding_row(drive::offset(0)),
            dynamics.holding_row(drive::offset(1)),
        ];
        let vertical = settings
            .vertical
            .then(|| VerticalDynamics::new(model, design, &dynamics));
        let slip_scale = slip::state_scale(&dynamics, dynamics.highest_frequency(Phase::Slip(1.0)));
        Ok(Simulator {
            drive: Drive {
                period: dynamics.period,
            },
            floor: Coulomb {
                static_friction: settings.static_friction,
                kinetic_friction: settings.kinetic_friction,
                weight: dynamics.weight,
            },
            dynamics,
            settings: *settings,
            step_stick,
            step_slip,
            hold_rows,
            vertical,
            slip_scale,
            events_per_half: drive::MAX_EVENTS_PER_HALF,
            horizontal: HorizontalStepper::default(),
            vertical_stepper: VerticalStepper::default(),
        })
    }

    /// This simulator with at most `most` stick-slip events in a half-period before the
    /// motion counts as chatter ([`SimulationError::Chatter`]; 100,000 unless set).
    pub fn with_event_cap(mut self, most: usize) -> Self {
        self.events_per_half = most;
        self
    }

    /// The most stick-slip events in a half-period it simulates.
    pub fn event_cap(&self) -> usize {
        self.events_per_half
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

    /// The settings it simulates with.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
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

    /// The vertical model's state at rest at time 0.
    pub fn vertical_rest(&self) -> VerticalState {
        VerticalState {
            state: self.rest(),
            flight: None,
        }
    }

    /// The augmented state `(psi, psi_dot, p, p_dot, 1, tau)` of `s` at the time `tau`
    /// into its half-period.
    pub(super) fn pack(&self, s: &State, tau: f64) -> DVector<f64> {
        let mut w = DVector::zeros(self.dynamics.size());
        self.pack_into(s, tau, w.as_mut_slice());
        w
    }

    /// [`pack`](Self::pack) into `w`, of the augmented state's length.
    pub(super) fn pack_into(&self, s: &State, tau: f64, w: &mut [f64]) {
        let n = self.dynamics.modes;
        w[..n].copy_from_slice(s.psi.as_slice());
        w[n..2 * n].copy_from_slice(s.psi_dot.as_slice());
        w[2 * n] = s.p;
        w[2 * n + 1] = s.p_dot;
        w[2 * n + 2] = 1.0;
        w[2 * n + 3] = tau;
    }

    /// The state of the augmented state `w` at `time` in `phase` (a stuck tip at rest).
    pub(super) fn unpack(&self, w: &DVector<f64>, time: f64, phase: Phase) -> State {
        let mut s = self.rest();
        self.unpack_into(w, time, phase, &mut s);
        s
    }

    /// [`unpack`](Self::unpack) into `s`, whose modal vectors keep their storage.
    pub(super) fn unpack_into(&self, w: &DVector<f64>, time: f64, phase: Phase, s: &mut State) {
        let n = self.dynamics.modes;
        s.psi.copy_from(&w.rows(0, n));
        s.psi_dot.copy_from(&w.rows(n, n));
        s.p = w[2 * n];
        s.p_dot = if phase == Phase::Stick {
            0.0
        } else {
            w[2 * n + 1]
        };
        s.time = time;
        s.phase = phase;
    }

    /// The augmented state of `s` and the half-period it is in.
    pub(super) fn packed(&self, s: &State) -> (usize, DVector<f64>) {
        let (half, tau) = self.drive.clock(s.time);
        (half, self.pack(s, tau))
    }

    /// The force holding the tip in stick at a state, N.
    pub fn holding_force(&self, s: &State) -> f64 {
        let (half, tau) = self.drive.clock(s.time);
        let size = self.dynamics.size();
        let row = &self.hold_rows[half % 2];
        if size > ON_STACK {
            return row.dot(&self.pack(s, tau));
        }
        // packed on the stack: it is asked after every step
        let mut w = [0.0; ON_STACK];
        self.pack_into(s, tau, &mut w[..size]);
        row.dot(&DVectorView::from_slice(&w[..size], size))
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

    /// Body position, m.
    pub fn body(&self, s: &State) -> f64 {
        s.p - self.dynamics.tip.dot(&s.psi)
    }

    /// The drive voltage of eq. 1 at time `t` for amplitude `v0`.
    pub fn voltage(&self, t: f64, v0: f64) -> f64 {
        -v0 * self.drive.sawtooth(t)
    }

    /// The generalised piezo force on each mode at time `t`, N.
    pub fn modal_forcing(&self, t: f64) -> DVector<f64> {
        &self.dynamics.forcing * self.drive.sawtooth(t)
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

    /// The normal force at a state, N: `m g` without the vertical model, 0 in flight.
    pub fn normal_force(&self, vs: &VerticalState) -> f64 {
        let Some(v) = &self.vertical else {
            return self.dynamics.weight;
        };
        let (half, w) = self.packed(&vs.state);
        match Mode::of(vs, self.dynamics.weight) {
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
        match Mode::of(vs, self.dynamics.weight) {
            Mode::Flight(_) => 0.0,
            Mode::Stick => self.holding_force(&vs.state),
            Mode::Slip(fhat) => fhat * self.normal_force(vs),
        }
    }

    /// A sample of a vertical state.
    pub fn vertical_sample(&self, vs: &VerticalState, v0: f64) -> Sample {
        Sample {
            friction: self.vertical_friction(vs),
            slipping: matches!(Mode::of(vs, self.dynamics.weight), Mode::Slip(_)),
            flying: vs.flight.is_some(),
            normal_force: self.normal_force(vs).max(0.0),
            tip_height: self.tip_height(vs),
            ..self.sample(&vs.state, v0)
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
        self.with_horizontal(|stepper, sim| stepper.advance(sim, state, until, observe, None))
    }

    /// Advances `vs` to `until` under the vertical model, calling `observe` after each
    /// step and event.
    pub fn advance_vertical(
        &mut self,
        vs: &mut VerticalState,
        until: f64,
        observe: &mut dyn FnMut(&Simulator, &VerticalState),
    ) -> Result<Tally, SimulationError> {
        self.with_vertical(|stepper, sim| stepper.advance(sim, vs, until, observe))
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
        samples: Option<&mut Vec<Sample>>,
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
        self.with_horizontal(|stepper, sim| periods(sim, stepper, start, cycles, v0, samples, done))
    }

    /// [`Simulator::run_until`] of the vertical model, from a vertical state.
    pub fn run_vertical(
        &mut self,
        start: VerticalState,
        cycles: usize,
        v0: f64,
        samples: Option<&mut Vec<Sample>>,
        done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
    ) -> Result<(VerticalState, Vec<PeriodRecord>), SimulationError> {
        self.with_vertical(|stepper, sim| periods(sim, stepper, start, cycles, v0, samples, done))
    }

    /// The period map from `start` (a period's start: its time is taken as 0), with the
    /// monodromy matrix if `jacobian`.
    pub fn period_map(
        &mut self,
        start: &State,
        jacobian: bool,
    ) -> Result<PeriodMap, SimulationError> {
        self.with_horizontal(|stepper, sim| shooting::period_map(sim, stepper, start, jacobian))
    }

    /// `start` with its continuous part moved to `x`, in `start`'s phase (a stuck tip keeps
    /// its velocity 0).
    pub fn state_at(&self, start: &State, x: &DVector<f64>) -> State {
        extrapolate::with_continuous(start, x)
    }

    /// The continuous part `(psi, psi_dot, p_dot)` of a state.
    pub fn continuous_part(s: &State) -> DVector<f64> {
        extrapolate::continuous(s)
    }

    /// The steady gait nearest `start` (a period's start): the first stable orbit of period
    /// 1 to 4 that Newton reaches from it; an unstable one where no stable one is found.
    /// Returns the orbit, or why there is none, and the periods simulated.
    pub fn steady_gait(&mut self, start: &State) -> (Result<Orbit, GaitError>, usize) {
        self.steady_gait_within(start, gait::BUDGET)
    }

    /// [`steady_gait`](Self::steady_gait) within `limit` periods.
    pub fn steady_gait_within(
        &mut self,
        start: &State,
        limit: usize,
    ) -> (Result<Orbit, GaitError>, usize) {
        gait::steady_gait_within(self, start, limit)
    }

    /// `f` of the horizontal stepper and this simulator: the stepper is taken out for the
    /// run, which changes its caches while it reads the problem (and its observers see the
    /// simulator), and put back after.
    fn with_horizontal<T>(&mut self, f: impl FnOnce(&mut HorizontalStepper, &Simulator) -> T) -> T {
        let mut stepper = std::mem::take(&mut self.horizontal);
        let out = f(&mut stepper, self);
        self.horizontal = stepper;
        out
    }

    /// `with_horizontal` of the vertical stepper.
    fn with_vertical<T>(&mut self, f: impl FnOnce(&mut VerticalStepper, &Simulator) -> T) -> T {
        let mut stepper = std::mem::take(&mut self.vertical_stepper);
        let out = f(&mut stepper, self);
        self.vertical_stepper = stepper;
        out
    }
}
