//! The time-domain stick-slip simulation: `N` modes, Coulomb friction with static and
//! kinetic coefficients, stick and slip as separate phases solved exactly between events,
//! events located by root finding on the exact solution.
//!
//! Where each part lives: the state and the simulator of a design here; the equations in
//! `dynamics.rs` (and the vertical ones in `vertical.rs`, the normal force's form in
//! `normal.rs`); the drive's half-periods in `drive.rs`; Coulomb's law in `coulomb.rs`;
//! the horizontal run in `horizontal.rs` over the exact phases of `events.rs`; the vertical
//! run in `vertical_run.rs`, its contact events in `contact.rs`, the phases' conditions in
//! `conditions.rs` and its slip phase in `slip.rs` (over `collocation.rs` and
//! `hermite.rs`); the records of each period in `periods.rs`; a simulation from rest in
//! `run.rs`, its report in `report.rs`, the steady state in `steady.rs`, and a run's jumps
//! toward its orbit in `extrapolate.rs`; the period map and its monodromy matrix in
//! `shooting.rs`, the steady gait solved for on it in `gait.rs`, and the gait a design
//! reaches from rest, by continuation in damping, in `damping_path.rs`; the exact steps'
//! length, and the designs that need too many, in `stiff.rs`.

mod collocation;
mod conditions;
pub mod contact;
mod coulomb;
pub mod damping_path;
mod drive;
pub mod dynamics;
mod events;
mod extrapolate;
pub mod gait;
mod hermite;
mod horizontal;
mod normal;
mod periods;
pub mod report;
mod run;
pub mod shooting;
mod slip;
pub mod steady;
pub mod stiff;
pub mod vertical;
mod vertical_run;

use std::cell::Cell;
use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::DVector;
use serde::Serialize;

pub use contact::{Flight, Tally, VerticalState};
pub use dynamics::{LegDynamics, Phase};
use events::PhaseSolution;
pub use run::{Warmup, frequency_scan, frequency_scan_with, simulate, simulate_from};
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
    #[error(transparent)]
    TooStiff(#[from] stiff::TooStiff),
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
    slip_previous: Option<slip::SlipHistory>,
    /// The scale of each component of the augmented state in the slip step's error.
    slip_scale: DVector<f64>,
    /// The most stick-slip events in one half-period before the motion counts as chatter.
    events_per_half: usize,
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
            dynamics.holding_row(Self::offset(0)),
            dynamics.holding_row(Self::offset(1)),
        ];
        let vertical = settings
            .vertical
            .then(|| VerticalDynamics::new(model, design, &dynamics));
        let slip_scale = slip::state_scale(&dynamics, dynamics.highest_frequency(Phase::Slip(1.0)));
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
            events_per_half: drive::MAX_EVENTS_PER_HALF,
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

    pub(super) fn pack(&self, s: &State, tau: f64) -> DVector<f64> {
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

    pub(super) fn unpack(&self, w: &DVector<f64>, time: f64, phase: Phase) -> State {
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

    /// The force holding the tip in stick at a state, N.
    pub fn holding_force(&self, s: &State) -> f64 {
        let (half, w) = self.packed(s);
        self.hold_rows[half % 2].dot(&w)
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
}
