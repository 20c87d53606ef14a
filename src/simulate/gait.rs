//! The steady gait: a periodic orbit of the period map (`shooting.rs`), solved for by
//! Newton's method on `P^k(x) - x = 0` with the exact monodromy matrix, for `k = 1` to
//! [`MAX_ORBIT`] periods, and its Floquet multipliers (the
//! monodromy's eigenvalues at the orbit: all inside the unit circle, a stable gait).
//!
//! Globalisation: each Newton step is damped (halved until the residual falls); where no
//! damped step helps (the map is not differentiable at a grazing event, where the holding
//! force touches the static limit or the tip's velocity touches 0, exactly where optima
//! sit), [`RELAX`] plain periods are run from the last end and Newton starts again there.
//! A solve that does not reach [`TOLERANCE`] within its budget of periods is an honest
//! failure ([`GaitError::NotConverged`]).

use nalgebra::{DMatrix, DVector, Schur};

use super::shooting::PeriodMap;
use super::steady::MAX_ORBIT;
use super::{SimulationError, Simulator, State};

/// The largest residual of a solved orbit, each component relative to its scale (the
/// static modal amplitude, over the fastest mode's period for the rates).
pub const TOLERANCE: f64 = 1e-11;

/// The residual accepted where Newton stalls on rounding.
const FLOOR: f64 = 1e-9;

/// Newton iterations of one solve.
const MAX_NEWTON: usize = 24;

/// Halvings of a Newton step before it counts as failed.
const MAX_HALVINGS: usize = 5;

/// Plain periods run from the last end where no damped Newton step helps.
pub const RELAX: usize = 16;

/// The most periods a gait solve simulates, over every orbit period it tries.
pub const BUDGET: usize = 400;

/// A periodic orbit of the period map.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// The state at the orbit's start (time 0, tip at the origin).
    pub start: State,
    /// Periods of the orbit (1 for a period-1 gait).
    pub period: usize,
    /// The body's step in each of its periods, m.
    pub steps: Vec<f64>,
    /// Time slipping over its periods, s.
    pub slip_time: f64,
    /// Moduli of the Floquet multipliers (of the `period`-fold map), largest first.
    pub multipliers: Vec<f64>,
    /// The last residual (see [`TOLERANCE`]).
    pub residual: f64,
}

impl Orbit {
    /// Mean step per period, m.
    pub fn mean_step(&self) -> f64 {
        self.steps.iter().sum::<f64>() / self.steps.len() as f64
    }

    /// The largest multiplier's modulus (0 for none).
    pub fn largest_multiplier(&self) -> f64 {
        self.multipliers.first().copied().unwrap_or(0.0)
    }

    /// Whether every multiplier lies inside the unit circle.
    pub fn stable(&self) -> bool {
        self.largest_multiplier() < 1.0
    }

    /// The periods a disturbance of the orbit takes to shrink to 1% by the largest
    /// multiplier alone (`k ln 0.01 / ln |lambda|`); `None` for an unstable orbit.
    pub fn startup_estimate(&self) -> Option<f64> {
        let m = self.largest_multiplier();
        match m {
            m if m >= 1.0 => None,
            m if m <= 0.0 => Some(self.period as f64),
            m => Some(self.period as f64 * (0.01f64).ln() / m.ln()),
        }
    }
}

/// Why no gait was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// A period could not be simulated.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// Newton did not reach the tolerance within the budget.
    #[error("the steady gait was not found: residual {residual:.1e} after {periods} periods")]
    NotConverged {
        /// The smallest residual reached.
        residual: f64,
        /// Periods simulated.
        periods: usize,
    },
}

/// `k` periods of the map from a state: the end, each period's step, the slip time and the
/// monodromy matrix of the whole.
struct Periods {
    end: State,
    steps: Vec<f64>,
    slip_time: f64,
    monodromy: DMatrix<f64>,
}

/// A solve's count of periods simulated against its budget.
struct Budget {
    used: usize,
    limit: usize,
    best: f64,
}

/// [`Simulator::steady_gait`] within `limit` periods.
pub(super) fn steady_gait_within(
    sim: &mut Simulator,
    start: &State,
    limit: usize,
) -> (Result<Orbit, GaitError>, usize) {
    let mut budget = Budget {
        used: 0,
        limit,
        best: f64::INFINITY,
    };
    let mut unstable = None;
    for k in 1..=MAX_ORBIT {
        match newton(sim, start, k, &mut budget) {
            Ok(orbit) if orbit.stable() => return (Ok(orbit), budget.used),
            Ok(orbit) => {
                unstable.get_or_insert(orbit);
            }
            // a motion that chatters is no gait of this period; another may be
            Err(GaitError::Simulation(SimulationError::Chatter(_))) => {}
            Err(GaitError::Simulation(e)) => return (Err(e.into()), budget.used),
            Err(_) => {}
        }
        if budget.used >= budget.limit {
            break;
        }
    }
    let failure = GaitError::NotConverged {
        residual: budget.best,
        periods: budget.used,
    };
    (unstable.ok_or(failure), budget.used)
}

/// Newton on `P^k(x) - x` from `start`.
fn newton(
    sim: &mut Simulator,
    start: &State,
    k: usize,
    budget: &mut Budget,
) -> Result<Orbit, GaitError> {
    let scale = orbit_scale(sim);
    let mut s = start.clone();
    let mut here = periods_map(sim, &s, k, budget)?;
    for _ in 0..MAX_NEWTON {
        let r = Simulator::continuous_part(&here.end) - Simulator::continuous_part(&s);
        let norm = scaled(&r, &scale);
        budget.best = budget.best.min(norm);
        if norm <= TOLERANCE {
            return Ok(orbit(s, here, k, norm));
        }
        if budget.used + k > budget.limit {
            break;
        }
        match damped_step(sim, &s, &here, (&r, norm), k, budget)? {
            Some((next, map)) => (s, here) = (next, map),
            None if norm <= FLOOR => return Ok(orbit(s, here, k, norm)),
            None => {
                // no damped step helps: run on, and start again where the run ends
                if budget.used + RELAX + k > budget.limit {
                    break;
                }
                // (each period's events capped, as a Newton trial's: a chattering
                // motion is no gait to converge to)
                let mut end = here.end.clone();
                for _ in 0..RELAX {
                    end = sim.period_map(&end, true)?.end;
                }
                budget.used += RELAX;
                s = end;
                here = periods_map(sim, &s, k, budget)?;
            }
        }
    }
    Err(GaitError::NotConverged {
        residual: budget.best,
        periods: budget.used,
    })
}

/// The Newton step from `s` (residual `r`, of scaled size `norm`), halved until the
/// residual falls: the new start and its map, or `None`.
fn damped_step(
    sim: &mut Simulator,
    s: &State,
    here: &Periods,
    (r, norm): (&DVector<f64>, f64),
    k: usize,
    budget: &mut Budget,
) -> Result<Option<(State, Periods)>, SimulationError> {
    let d = r.len();
    let jacobian = &here.monodromy - DMatrix::identity(d, d);
    let Some(delta) = jacobian
        .lu()
        .solve(&(-r))
        .filter(|d| d.iter().all(|v| v.is_finite()))
    else {
        return Ok(None);
    };
    let scale = orbit_scale(sim);
    let x = Simulator::continuous_part(s);
    // a trust region: no step moves the state by more than its scale
    let mut lambda = (1.0 / scaled(&delta, &scale)).min(1.0);
    for _ in 0..=MAX_HALVINGS {
        if budget.used + k > budget.limit {
            return Ok(None);
        }
        let trial = sim.state_at(s, &(&x + &delta * lambda));
        // a trial that chatters or fails is a step too long
        let map = match periods_map(sim, &trial, k, budget) {
            Ok(map) => map,
            Err(SimulationError::Chatter(_)) => {
                lambda *= 0.5;
                continue;
            }
            Err(e) => return Err(e),
        };
        let r1 = Simulator::continuous_part(&map.end) - Simulator::continuous_part(&trial);
        if scaled(&r1, &scale) < norm {
            return Ok(Some((trial, map)));
        }
        lambda *= 0.5;
    }
    Ok(None)
}

/// `k` periods of the map from `s`, with their monodromy.
fn periods_map(
    sim: &mut Simulator,
    s: &State,
    k: usize,
    budget: &mut Budget,
) -> Result<Periods, SimulationError> {
    let d = Simulator::continuous_part(s).len();
    let mut out = Periods {
        end: s.clone(),
        steps: Vec::with_capacity(k),
        slip_time: 0.0,
        monodromy: DMatrix::identity(d, d),
    };
    for _ in 0..k {
        let PeriodMap {
            end,
            step,
            slip_time,
            monodromy,
            ..
        } = sim.period_map(&out.end, true)?;
        budget.used += 1;
        out.end = end;
        out.steps.push(step);
        out.slip_time += slip_time;
        if let Some(m) = monodromy {
            out.monodromy = m * &out.monodromy;
        }
    }
    Ok(out)
}

/// The orbit through `s`, whose `k` periods are `map`.
fn orbit(s: State, map: Periods, k: usize, residual: f64) -> Orbit {
    Orbit {
        start: s,
        period: k,
        steps: map.steps,
        slip_time: map.slip_time,
        multipliers: moduli(map.monodromy),
        residual,
    }
}

/// The scale of each component of the continuous state in the residual.
fn orbit_scale(sim: &Simulator) -> DVector<f64> {
    let d = &sim.dynamics;
    let w = super::slip::state_scale(d, d.highest_frequency(super::Phase::Slip(1.0)));
    let n = d.modes;
    DVector::from_fn(
        2 * n + 1,
        |i, _| if i < 2 * n { w[i] } else { w[2 * n + 1] },
    )
}

/// The largest component of `r` relative to its scale; infinite where any component is not
/// finite (a grazing event's saltation can blow up), so that it never passes as small.
fn scaled(r: &DVector<f64>, scale: &DVector<f64>) -> f64 {
    r.iter().zip(scale.iter()).fold(0.0, |m, (a, s)| {
        let x = a.abs() / s;
        if x.is_finite() {
            m.max(x)
        } else {
            f64::INFINITY
        }
    })
}

/// The moduli of a matrix's eigenvalues, largest first (infinite where the Schur
/// decomposition fails to converge, so that such an orbit never counts as stable).
fn moduli(m: DMatrix<f64>) -> Vec<f64> {
    let d = m.nrows();
    let Some(schur) = Schur::try_new(m, 1e-15, 10_000) else {
        return vec![f64::INFINITY; d];
    };
    let mut out: Vec<f64> = schur
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .collect();
    out.sort_by(|a, b| b.total_cmp(a));
    out
}
