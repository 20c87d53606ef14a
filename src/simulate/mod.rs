//! The time-domain stick-slip simulation: `N` modes, Coulomb friction with static and
//! kinetic coefficients, stick and slip as separate phases solved exactly between events,
//! events located by root finding on the exact solution.
//!
//! The problem, the method and the state are kept apart: a [`Simulator`] holds the problem
//! of one design (its equations, drive and friction) beside two steppers, one for each
//! model, each owning its caches, and the states ([`State`], [`VerticalState`]) are
//! values the steppers advance.
//!
//! Where each part lives: the states here; the simulator of a design in `simulator.rs`; the
//! equations in `dynamics.rs` (and the vertical ones in `vertical.rs`, the normal force's
//! form in `normal.rs`); the drive's half-periods in `drive.rs`; Coulomb's law in
//! `coulomb.rs`; the horizontal stepper in `horizontal.rs` over the exact phases of
//! `events.rs`; the vertical stepper in `vertical_run.rs`, its contact events in
//! `contact.rs`, the phases' conditions in `conditions.rs` and its slip phase in `slip.rs`
//! (over `collocation.rs` and `hermite.rs`); the steppers' trait and the records of each
//! period in `periods.rs`; a simulation from rest in `run.rs`, its report in `report.rs`,
//! the steady state in `steady.rs`, and a run's jumps toward its orbit in `extrapolate.rs`;
//! the period map and its monodromy matrix in `shooting.rs`, the steady gait solved for on
//! it in `gait.rs`, and the gait a design reaches from rest, by continuation in damping, in
//! `damping_path.rs`; the exact steps' length, and the designs that need too many, in
//! `stiff.rs`.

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
mod simulator;
mod slip;
pub mod steady;
pub mod stiff;
pub mod vertical;
mod vertical_run;

use nalgebra::DVector;
use serde::Serialize;

pub use contact::{Flight, Tally, VerticalState};
pub use dynamics::{LegDynamics, Phase};
pub use run::{Warmup, frequency_scan, frequency_scan_with, simulate, simulate_from};
pub use simulator::Simulator;
pub use vertical::VerticalDynamics;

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
