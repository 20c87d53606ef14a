//! The once-per-period map of the horizontal model and its Jacobian, the monodromy matrix.
//!
//! The map takes the continuous part of the state at the start of a period, `x = (psi,
//! psi_dot, p_dot)` (`d = 2N + 1` numbers), to the same at the period's end. Between events
//! each phase is linear, `w' = A w`, so the sensitivity `Phi = dw/dx` of the augmented state
//! is carried by the same exponentials that carry `w`. At an event where the functional `l`
//! crosses zero (the holding force reaching the static limit, the slip velocity reaching 0)
//! the sensitivity jumps by the saltation matrix
//!
//! `S = G + (f+ - G f-) l' / (l' f-)`,
//!
//! `f-` and `f+` the vector fields before and after, `G` the reset (the tip's velocity set
//! to 0, which also projects it out when the tip sticks: a zero multiplier). The sawtooth's
//! jump at each half-period is a time event: its saltation is the identity.
//!
//! # References
//! - R. I. Leine, D. H. Van Campen, B. L. Van de Vrande, "Bifurcations in nonlinear
//!   discontinuous systems", Nonlinear Dynamics 23 (2000) 105-164.
//! - R. I. Leine, H. Nijmeijer, "Dynamics and Bifurcations of Non-Smooth Mechanical
//!   Systems", Springer (2004), chapter 3.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};

use super::dynamics::Phase;
use super::events::PhaseSolution;
use super::horizontal::HorizontalStepper;
use super::{SimulationError, Simulator, State};

/// The most events a tracked run passes: a gait has a few a period, and a Newton trial
/// whose state chatters is a failed trial, not a run to follow to the end.
pub const MAX_EVENTS: usize = 24;

/// The sensitivity of the augmented state to the continuous part of the state a period
/// began in, carried through a run: full steps are gathered and applied by powers.
#[derive(Debug, Clone)]
pub(super) struct Sensitivity {
    phi: DMatrix<f64>,
    pending: Option<(Arc<PhaseSolution>, usize)>,
    /// Events passed.
    pub events: usize,
}

impl Sensitivity {
    /// The identity on the continuous part of `start` (its tip velocity held at 0 when it
    /// sticks).
    pub fn at(sim: &Simulator, start: &State) -> Self {
        let n = sim.dynamics.modes;
        let mut phi = DMatrix::zeros(sim.dynamics.size(), 2 * n + 1);
        for i in 0..2 * n {
            phi[(i, i)] = 1.0;
        }
        if start.phase != Phase::Stick {
            phi[(2 * n + 1, 2 * n)] = 1.0;
        }
        Sensitivity {
            phi,
            pending: None,
            events: 0,
        }
    }

    /// A step of `dt` in the phase of `solution`.
    pub fn step(&mut self, solution: &Arc<PhaseSolution>, dt: f64) {
        if dt == solution.step {
            match &mut self.pending {
                Some((s, count)) if Arc::ptr_eq(s, solution) => *count += 1,
                _ => {
                    self.flush();
                    self.pending = Some((Arc::clone(solution), 1));
                }
            }
            return;
        }
        self.flush();
        self.phi = solution.propagate_columns(&self.phi, dt);
    }

    fn flush(&mut self) {
        if let Some((s, count)) = self.pending.take() {
            self.phi = s.full_steps(&self.phi, count);
        }
    }

    /// The saltation of an event of `before`'s phase at the augmented state `w`, into
    /// `after`'s phase at `w_after` (the tip's velocity set to 0).
    pub fn event(
        &mut self,
        before: &PhaseSolution,
        w: &DVector<f64>,
        after: &PhaseSolution,
        w_after: &DVector<f64>,
    ) -> Result<(), SimulationError> {
        self.flush();
        self.events += 1;
        if self.events > MAX_EVENTS {
            return Err(SimulationError::Chatter(MAX_EVENTS));
        }
        let Some(l) = before.crossed(w) else {
            return Ok(());
        };
        let pdot = w.len() - 3;
        let f_minus = &before.a * w;
        let mut g_f_minus = f_minus.clone();
        g_f_minus[pdot] = 0.0;
        let f_plus = &after.a * w_after;
        let rate = l.dot(&f_minus);
        let l_phi = l.transpose() * &self.phi;
        self.phi.row_mut(pdot).fill(0.0);
        self.phi += (f_plus - g_f_minus) * (l_phi / rate);
        Ok(())
    }

    /// The sensitivity of the continuous part (rows `psi`, `psi_dot`, `p_dot`).
    pub fn monodromy(mut self) -> DMatrix<f64> {
        self.flush();
        let d = self.phi.ncols();
        let n = (d - 1) / 2;
        DMatrix::from_fn(d, d, |r, c| {
            let row = if r < 2 * n { r } else { 2 * n + 1 };
            self.phi[(row, c)]
        })
    }
}

/// One period of the map from a state at a period's start.
#[derive(Debug, Clone)]
pub struct PeriodMap {
    /// The state at the period's end, its time reset to 0 and its tip to the origin.
    pub end: State,
    /// The body's displacement over the period, m.
    pub step: f64,
    /// Time slipping, s.
    pub slip_time: f64,
    /// The monodromy matrix `dx_end/dx_start`, when asked for.
    pub monodromy: Option<DMatrix<f64>>,
}

/// The period map from `start` (a period's start: its time is taken as 0), with the
/// monodromy matrix if `jacobian`, stepped by `stepper` on `sim`'s problem.
pub(super) fn period_map(
    sim: &Simulator,
    stepper: &mut HorizontalStepper,
    start: &State,
    jacobian: bool,
) -> Result<PeriodMap, SimulationError> {
    let mut s = State {
        time: 0.0,
        p: 0.0,
        ..start.clone()
    };
    if s.phase == Phase::Stick {
        s.p_dot = 0.0;
    }
    let body0 = sim.body(&s);
    let mut sensitivity = jacobian.then(|| Sensitivity::at(sim, &s));
    let period = sim.dynamics.period;
    let slip_time = stepper.advance(sim, &mut s, period, &mut |_, _| {}, sensitivity.as_mut())?;
    let step = sim.body(&s) - body0;
    let end = State {
        time: 0.0,
        p: 0.0,
        ..s
    };
    Ok(PeriodMap {
        end,
        step,
        slip_time,
        monodromy: sensitivity.map(Sensitivity::monodromy),
    })
}
