//! The vertical model's slip phase, whose friction `mu_k N(t)` depends on the state: steps
//! of the exponential collocation ([`Collocation`]) whose length the error estimate sets,
//! each started from the previous step's friction, and the phase's conditions tested at
//! the nodes and between them on the Hermite interpolant ([`Dense`]).

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::DVector;

use super::collocation::{Collocation, DEGREE, Trial};
use super::conditions::{Conditions, conditions, failing, last_holding_along, violation};
use super::contact::Mode;
use super::dynamics::LegDynamics;
use super::hermite::Dense;
use super::vertical_run::StepOutcome;
use super::{SimulationError, Simulator};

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

/// The longest slip step, in exact steps of the horizontal slip phase (which sample its
/// fastest mode 12 times a cycle); the conditions are tested at each of its nodes.
const SLIP_STEP_CAP: f64 = 4.0;

/// The most halvings of the longest slip step.
const MAX_SLIP_HALVINGS: u32 = 40;

/// The scale of each component of the augmented state `(psi, psi', p, p', 1, tau)`: the
/// static modal amplitude, it over the fastest mode's period, one, and the period.
pub(super) fn state_scale(d: &LegDynamics, fastest: f64) -> DVector<f64> {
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

/// The slip integrator's state: its steps, by half-period and halving of the longest
/// step, built once each; the halvings to try next; and the last step, whose friction
/// starts the next one's.
#[derive(Debug, Clone, Default)]
pub(super) struct SlipSteps {
    cache: HashMap<(u8, u32), Arc<Collocation>>,
    level: u32,
    previous: Option<SlipHistory>,
}

impl SlipSteps {
    /// The slip integrator's step of `halvings` halvings of the longest (built once).
    fn collocation(&mut self, sim: &Simulator, half: usize, halvings: u32) -> Arc<Collocation> {
        let key = ((half % 2) as u8, halvings);
        if let Some(c) = self.cache.get(&key) {
            return c.clone();
        }
        let v = sim.vertical.as_ref().expect("vertical model");
        let h = sim.step_slip * SLIP_STEP_CAP / 2f64.powi(halvings as i32);
        let reduced = 2 * sim.dynamics.modes;
        let c = Arc::new(Collocation::new(
            v.free_system(half),
            v.friction_column(),
            h,
            reduced,
        ));
        self.cache.insert(key, c.clone());
        c
    }

    /// One converged collocation step in slip from `w0`, its length set by the error
    /// estimate against the tolerance.
    fn slip_trial(
        &mut self,
        sim: &Simulator,
        fhat: f64,
        half: usize,
        w0: &DVector<f64>,
    ) -> Result<(Arc<Collocation>, Trial), SimulationError> {
        let tol = sim.settings().vertical_tolerance;
        // each component's scale, or its size at the start if larger (a motion far from
        // the drive's, as without drive)
        let scale = sim.slip_scale.zip_map(w0, |s, w| s.max(w.abs()));
        let mut level = self.level;
        let previous = self.previous.take();
        loop {
            let c = self.collocation(sim, half, level);
            let v = sim.vertical.as_ref().expect("vertical model");
            let normal = |x: &[f64], tau: f64| v.slip_normal_reduced(x, tau, half, fhat);
            let guess = previous
                .as_ref()
                .filter(|p| p.follows(level, half, fhat, w0))
                .map(|p| &p.friction);
            // the fixed point moves the state far below what the test for a longer step
            // resolves
            let settle = 0.1 * tol / 2f64.powi(DEGREE as i32 + 2);
            let trial = c.step(w0, (fhat, guess), &normal, (&scale, settle));
            match trial {
                Some(t) if t.error <= tol || level >= MAX_SLIP_HALVINGS => {
                    // the error goes as h^(m+2): a doubled step would still be within
                    let grow = t.error * 2f64.powi(DEGREE as i32 + 2) <= 0.5 * tol;
                    self.level = if grow { level.saturating_sub(1) } else { level };
                    self.previous = Some(SlipHistory {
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
                        sim.drive.half_start(half) + w0[w0.len() - 1],
                    ));
                }
                _ => level += 1,
            }
        }
    }

    /// One step in slip of at most `h_max`: the time reached, the state, the condition
    /// that failed, and the least normal force at the nodes passed.
    pub fn step(
        &mut self,
        sim: &Simulator,
        fhat: f64,
        half: usize,
        w0: &DVector<f64>,
        h_max: f64,
    ) -> Result<StepOutcome, SimulationError> {
        let (c, trial) = self.slip_trial(sim, fhat, half, w0)?;
        let mode = Mode::Slip(fhat);
        let end = c.h.min(h_max);
        let times = c.times();
        let dense = std::cell::OnceCell::new();
        let at = |s: f64| dense.get_or_init(|| Dense::new(&c, &trial)).at(s);
        let mut least = f64::INFINITY;
        let mut start = node_conditions(sim, fhat, &c, &trial, 0);
        for i in 1..times.len() {
            let (t0, t1) = (times[i - 1], times[i].min(end));
            if t1 <= t0 {
                break;
            }
            least = least.min(start.0[1]);
            let finish = if times[i] <= end {
                node_conditions(sim, fhat, &c, &trial, i)
            } else {
                conditions(sim, mode, &at(end), half)
            };
            let (g1, _) = finish;
            let bound = violation(sim, (mode, half), (t0, start), (t1, finish), &at);
            start = finish;
            if let Some(bound) = bound {
                let (dt, w, after) = last_holding_along(sim, mode, half, (t0, bound), &at);
                let which = failing(sim, mode, &after, half);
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

/// The conditions of slip at node `i` of a trial, and their rates.
fn node_conditions(sim: &Simulator, fhat: f64, c: &Collocation, t: &Trial, i: usize) -> Conditions {
    let k = 2 * sim.dynamics.modes + 1;
    let s = -fhat.signum();
    (
        [s * t.state(i)[k], t.normals[i]],
        [s * c.node_rate(t, i, k), c.rate_at_node(&t.normals, i)],
    )
}
