//! The fastest leg that walks: the optimum of the simulated speed under every constraint.
//!
//! 1. **Starts**: the formula's optima under a ladder of caps `f <= r f0` and designs spread
//!    over the feasible set ([`starts`]), each simulated with the search settings (a looser
//!    settling tolerance and fewer periods than a report).
//! 2. **Local searches**: a compass search ([`search`]) from the best few distinct starts, in
//!    parallel, deterministic for any thread count.
//! 3. **Confirmation**: the candidates re-simulated with the problem's own settings, the best
//!    kept, then polled at [`WalkSettings::poll_step`] with those settings until no move
//!    along one variable gains more than [`WalkSettings::gain_tolerance`]: then `optimal`.
//!
//! Every figure reported is that of a run from rest identical to `simulate` of the design.

pub mod objective;
pub mod search;
pub mod starts;

use std::time::Instant;

use argmin::core::{Executor, State};
use nalgebra::DVector;
use rayon::prelude::*;
use serde::Serialize;

use crate::constraints::{ConstraintKind, ConstraintValue};
use crate::evaluate::Evaluation;
use crate::model::{Design, Variable};
use crate::optimize::kkt::End;
use crate::optimize::{OptimizeSettings, Status};
use crate::problem::limits::{self, MAX_STARTS, SettingsError};
use crate::problem::{Problem, ProblemError};
use crate::simulate::SimulationSettings;
use crate::simulate::report::SimulationReport;
use crate::verdict::Validation;
use objective::Objective;
use search::{CompassSearch, poll};
use starts::Start;

/// Settings of the simulation model's optimiser.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkSettings {
    /// Designs spread over the feasible set, besides the ladder.
    pub starts: usize,
    /// Seed of the spread starts.
    pub seed: u64,
    /// Compass searches from the best distinct starts.
    pub local_searches: usize,
    /// First step of each compass search, in log variables.
    pub initial_step: f64,
    /// The final poll's step, in log variables (0.01: about 1% of each variable).
    pub poll_step: f64,
    /// A poll gain above this fraction of the speed is an improvement.
    pub gain_tolerance: f64,
    /// Most poll rounds of each compass search.
    pub max_iterations: u64,
    /// Most confirmation rounds with the problem's own settings.
    pub max_confirmations: usize,
    /// Designs tried around the best candidate before the final refinement (basin hopping,
    /// within [`HOP_RADIUS`] in every log variable); 0 for none.
    pub hops: usize,
    /// The formula optimiser's settings for the ladder.
    pub formula: OptimizeSettings,
}

impl Default for WalkSettings {
    fn default() -> Self {
        WalkSettings {
            starts: 32,
            seed: 0,
            local_searches: 4,
            initial_step: 0.2,
            poll_step: 0.01,
            gain_tolerance: 1e-3,
            max_iterations: 60,
            max_confirmations: 8,
            hops: 128,
            formula: OptimizeSettings {
                starts: 8,
                ..OptimizeSettings::default()
            },
        }
    }
}

/// How far the basin-hopping designs lie from the best candidate, in every log variable
/// (0.15: about 16%). The simulated speed is rugged on that scale: resonances of the free
/// vibration make neighbouring basins that a compass search from one side does not cross.
pub const HOP_RADIUS: f64 = 0.15;

impl WalkSettings {
    /// Checks every setting against its range (no spread starts is allowed: the ladder and
    /// the designs near are then the only starts), and the ladder's formula settings.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::whole("starts", self.starts, 0, MAX_STARTS)?;
        limits::whole("local_searches", self.local_searches, 1, MAX_STARTS)?;
        limits::whole("hops", self.hops, 0, MAX_STARTS)?;
        limits::positive("initial_step", self.initial_step)?;
        limits::positive("poll_step", self.poll_step)?;
        limits::positive("gain_tolerance", self.gain_tolerance)?;
        if self.max_iterations == 0 {
            return Err(SettingsError::new("max_iterations", 0, "at least 1"));
        }
        self.formula.validate()
    }
}

/// The search's settings: settled to `1e-3` (or the problem's, if looser) within at most 64
/// periods, unless the problem fixes the count.
pub fn search_settings(s: &SimulationSettings) -> SimulationSettings {
    let mut out = *s;
    out.settle = s.settle.max(1e-3);
    out.max_cycles = s.max_cycles.min(64);
    out
}

/// What the optimiser did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkReport {
    /// Starting points screened (ladder and spread).
    pub starts: usize,
    /// Of which formula optima of the ladder.
    pub ladder_starts: usize,
    /// Compass searches run.
    pub local_searches: usize,
    /// Where the reported design's search started.
    pub best_origin: String,
    /// Simulations run in all (search and confirmation).
    pub simulations: usize,
    /// The final poll's step, in log variables.
    pub poll_step: f64,
    /// The largest relative gain any feasible move of the final poll found.
    pub poll_gain: f64,
    /// The gain below which the poll counts as converged.
    pub gain_tolerance: f64,
    /// Wall time, s.
    pub wall_time: f64,
}

/// The optimum of the simulated speed.
#[derive(Debug, Clone)]
pub struct WalkOptimum {
    /// `optimal` when the final poll found no gain above tolerance.
    pub status: Status,
    /// The formula's figures and the constraints at the design.
    pub evaluation: Evaluation,
    /// The run from rest of the design.
    pub simulation: SimulationReport,
    /// The verdict on the formula's speed of the same design.
    pub validation: Validation,
    /// The solver's evidence.
    pub solver: WalkReport,
    /// The free variables with their bounds.
    pub bounds: Vec<(Variable, f64, f64)>,
    /// The constraints this model applies ([`objective::program`]).
    pub kinds: Vec<ConstraintKind>,
}

impl WalkOptimum {
    /// The constraints the model applies, each with whether it is active: within one poll
    /// step of its limit (the poll cannot resolve it more finely).
    pub fn constraints(&self) -> Vec<(&ConstraintValue, bool)> {
        self.evaluation
            .constraints
            .iter()
            .filter(|c| self.kinds.contains(&c.kind))
            .map(|c| (c, c.slack <= self.solver.poll_step))
            .collect()
    }

    /// Each free variable with its bounds and the end it sits on, if any (the search stops
    /// exactly on a bound).
    pub fn bounds(&self) -> Vec<(Variable, f64, f64, Option<End>)> {
        self.bounds
            .iter()
            .map(|&(v, low, high)| {
                let x = self.evaluation.design.get(v);
                let end = if x <= low {
                    Some(End::Lower)
                } else if x >= high {
                    Some(End::Upper)
                } else {
                    None
                };
                (v, low, high, end)
            })
            .collect()
    }

    /// The active constraints and bounds by name: `max_field`, `leg_length:upper`.
    pub fn active_names(&self) -> Vec<String> {
        let constraints = self
            .constraints()
            .into_iter()
            .filter(|(_, active)| *active)
            .map(|(c, _)| c.kind.name().to_string());
        let bounds = self
            .bounds()
            .into_iter()
            .filter_map(|(v, _, _, end)| end.map(|e| format!("{}:{}", v.key(), end_name(e))));
        constraints.chain(bounds).collect()
    }
}

/// `lower` or `upper`.
pub fn end_name(e: End) -> &'static str {
    match e {
        End::Lower => "lower",
        End::Upper => "upper",
    }
}

/// Why the simulation model has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WalkError {
    /// The problem file lacks what optimising needs.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// No start met the constraints.
    #[error("no feasible design found: {0}")]
    Infeasible(String),
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

/// The start indices of the best `count` distinct finite values (ties to the lower index).
fn best_distinct(starts: &[Start], values: &[f64], count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..starts.len())
        .filter(|&i| values[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
    let mut picked: Vec<usize> = Vec::new();
    for i in order {
        let far = picked
            .iter()
            .all(|&j| (&starts[i].point - &starts[j].point).amax() > 0.05);
        if far && picked.len() < count {
            picked.push(i);
        }
    }
    picked
}

/// A compass search from `x0` with steps from `first` down to `last`.
fn local_search(
    objective: &Objective,
    x0: &DVector<f64>,
    w: &WalkSettings,
    (first, last): (f64, f64),
) -> DVector<f64> {
    let solver = CompassSearch {
        step: first,
        min_step: last,
        max_step: 1.0,
        gain_tolerance: w.gain_tolerance * 0.1,
    };
    let run = Executor::new(objective, solver)
        .configure(|s| s.param(x0.clone()).max_iters(w.max_iterations))
        .timer(false)
        .run();
    match run {
        Ok(r) => r
            .state()
            .get_best_param()
            .cloned()
            .unwrap_or_else(|| x0.clone()),
        Err(_) => x0.clone(),
    }
}

/// Basin hopping from the best candidate `x`: [`WalkSettings::hops`] designs around it,
/// screened with the search settings; from the best of them, if it beats `x` there, a
/// compass search; its end replaces `x` if it is faster with the problem's own settings.
fn hop(
    search: &Objective,
    exact: &Objective,
    x: DVector<f64>,
    origin: String,
    w: &WalkSettings,
) -> (DVector<f64>, String) {
    let around = starts::around(search, &x, w.hops, HOP_RADIUS, w.seed);
    let values: Vec<f64> = around.par_iter().map(|s| search.value(&s.point)).collect();
    let here = search.value(&x);
    let Some(i) = (0..around.len())
        .filter(|&i| values[i] > here)
        .max_by(|&a, &b| values[a].total_cmp(&values[b]).then(b.cmp(&a)))
    else {
        return (x, origin);
    };
    let y = local_search(
        search,
        &around[i].point,
        w,
        (w.initial_step / 4.0, w.poll_step),
    );
    if exact.value(&y) > exact.value(&x) {
        (y, format!("{origin}, then {}", around[i].origin))
    } else {
        (x, origin)
    }
}

/// Optimises the simulated speed of `problem` under `settings` (the report's simulation).
pub fn optimize(
    problem: &Problem,
    settings: &SimulationSettings,
    w: &WalkSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<WalkOptimum, WalkError> {
    optimize_near(problem, settings, w, &[], progress)
}

/// [`optimize`] with the designs `near` (a study's neighbouring optima) as further starts.
pub fn optimize_near(
    problem: &Problem,
    settings: &SimulationSettings,
    w: &WalkSettings,
    near: &[Design<f64>],
    progress: &(dyn Fn() + Sync),
) -> Result<WalkOptimum, WalkError> {
    let clock = Instant::now();
    w.validate()?;
    settings.validate()?;
    let bounds = problem.require_bounds()?;
    let search = Objective::new(problem, bounds, search_settings(settings));
    let exact = Objective::new(problem, bounds, *settings);
    let mut all = starts::ladder(&search, &w.formula);
    let ladder_starts = all.len();
    let near_starts = starts::near(&search, near);
    let near_count = near_starts.len();
    all.extend(near_starts);
    all.extend(starts::spread(&search, w.starts, w.seed));
    if all.is_empty() {
        return Err(WalkError::Infeasible(
            "no formula optimum and no spread start meets the constraints".into(),
        ));
    }
    let values: Vec<f64> = all
        .par_iter()
        .map(|s| {
            let v = search.value(&s.point);
            progress();
            v
        })
        .collect();
    let picks = best_distinct(&all, &values, w.local_searches);
    let found: Vec<DVector<f64>> = picks
        .par_iter()
        .map(|&i| local_search(&search, &all[i].point, w, (w.initial_step, w.poll_step)))
        .collect();
    // confirm with the problem's own settings: the searches' ends, the best ladder start and
    // every neighbouring optimum (so that a study never falls below its neighbour's design)
    let mut candidates: Vec<(DVector<f64>, String)> = found
        .into_iter()
        .zip(&picks)
        .map(|(x, &i)| (x, all[i].origin.clone()))
        .collect();
    if let Some(i) =
        (0..ladder_starts).max_by(|&a, &b| values[a].total_cmp(&values[b]).then(b.cmp(&a)))
    {
        candidates.push((all[i].point.clone(), all[i].origin.clone()));
    }
    for s in &all[ladder_starts..ladder_starts + near_count] {
        candidates.push((s.point.clone(), s.origin.clone()));
    }
    let exact_values: Vec<f64> = candidates.par_iter().map(|(x, _)| exact.value(x)).collect();
    let best = (0..candidates.len())
        .filter(|&i| exact_values[i].is_finite())
        .max_by(|&a, &b| exact_values[a].total_cmp(&exact_values[b]).then(b.cmp(&a)))
        .ok_or_else(|| {
            WalkError::Infeasible("no candidate design could be simulated (or settled)".into())
        })?;
    let (x, origin) = candidates.swap_remove(best);
    let (x, origin) = hop(&search, &exact, x, origin, w);
    // refine with the problem's own settings, to half the poll step
    let mut x = local_search(&exact, &x, w, (2.0 * w.poll_step, 0.5 * w.poll_step));
    let mut fx = exact.value(&x);
    let mut last = poll(&exact, &x, fx, w.poll_step);
    for _ in 0..w.max_confirmations {
        match &last.best {
            Some((y, fy)) if last.gain > w.gain_tolerance => {
                (x, fx) = (y.clone(), *fy);
                last = poll(&exact, &x, fx, w.poll_step);
            }
            _ => break,
        }
    }
    let status = if last.gain > w.gain_tolerance {
        Status::NotConverged
    } else {
        Status::Optimal
    };
    let design = exact.nlp.design(&x);
    let simulation = exact
        .report(&x)
        .ok_or_else(|| WalkError::Infeasible("the optimum could not be simulated".into()))?;
    Ok(WalkOptimum {
        status,
        evaluation: Evaluation::new(problem, &design),
        validation: Validation::of_report(&simulation),
        simulation,
        bounds: free_bounds(problem),
        kinds: exact.nlp.kinds.clone(),
        solver: WalkReport {
            starts: all.len(),
            ladder_starts,
            local_searches: picks.len(),
            best_origin: origin,
            simulations: search.simulations() + exact.simulations(),
            poll_step: w.poll_step,
            poll_gain: last.gain,
            gain_tolerance: w.gain_tolerance,
            wall_time: clock.elapsed().as_secs_f64(),
        },
    })
}

/// The free variables and their bounds, for reports.
fn free_bounds(problem: &Problem) -> Vec<(Variable, f64, f64)> {
    let Some(b) = &problem.bounds else {
        return Vec::new();
    };
    b.free_variables()
        .into_iter()
        .filter_map(|v| b.get(v).map(|r| (v, r.low, r.high)))
        .collect()
}
