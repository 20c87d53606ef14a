//! The simulation model's optimum of a robust goal: the nominal optimum
//! ([`crate::direct_search::optimize`]), a compass search from it on the goal over the common samples
//! ([`super::search`]), and both designs' figures from rest on the same samples. The answer
//! is the searched design unless its goal from rest falls below the nominal optimum's, which
//! is then the answer.

use std::time::Instant;

use super::goal::Goal;
use super::robustness::{RobustError, Robustness, robustness};
use super::search::{Compass, RobustObjective, compass};
use super::tolerances::Tolerances;
use crate::direct_search::objective::Objective;
use crate::direct_search::{self, SearchError, SearchOptimum, SearchSettings, search_settings};
use crate::evaluate::Evaluation;
use crate::optimize::Status;
use crate::problem::{Problem, SimulationSettings};
use crate::simulate::SimulationError;

/// The compass search's first and last steps in the log variables, and its most polls.
pub const STEPS: (f64, f64, usize) = (0.08, 0.01, 24);

/// The robust optimum beside the nominal one.
#[derive(Debug, Clone)]
pub struct RobustOptimum {
    /// The goal.
    pub goal: Goal,
    /// The answer, its figures runs from rest; `not_converged` where the search ran out of
    /// polls.
    pub optimum: SearchOptimum,
    /// The answer's robustness, from rest.
    pub robustness: Robustness,
    /// The nominal optimum.
    pub nominal: SearchOptimum,
    /// The nominal optimum's robustness on the same samples, from rest.
    pub nominal_robustness: Robustness,
    /// What the compass search did.
    pub search: Compass,
    /// Whether the searched design was kept (else the nominal optimum is the answer).
    pub searched: bool,
}

/// Why a robust optimum is missing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobustOptimizeError {
    /// The nominal search found none.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// A sample is not a leg.
    #[error(transparent)]
    Robust(#[from] RobustError),
    /// The answer cannot be simulated.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
}

/// The goal's value of figures from rest.
fn value_of(goal: Goal, r: &Robustness) -> f64 {
    let mean = r.cases.iter().map(|c| c.speed).sum::<f64>() / r.cases.len().max(1) as f64;
    goal.value(r.speed.p10, r.yield_fraction, mean)
        .unwrap_or(f64::NEG_INFINITY)
}

/// Maximises `goal` over `tol` under `problem`'s constraints at the nominal design.
pub fn optimize_robust(
    problem: &Problem,
    settings: &SimulationSettings,
    (w, tol, goal): (&SearchSettings, &Tolerances, Goal),
    progress: &(dyn Fn() + Sync),
) -> Result<RobustOptimum, RobustOptimizeError> {
    let clock = Instant::now();
    let nominal = direct_search::optimize(problem, settings, w, progress)?;
    let start = nominal.evaluation.design.to_design();
    let bounds = problem.require_bounds().map_err(SearchError::from)?;
    let search = search_settings(settings);
    let objective = Objective::new(problem, bounds, search);
    let r = RobustObjective::new(&objective, search, tol, goal);
    let (first, last, polls) = STEPS;
    let (x, _, c) = compass(&r, objective.nlp.point(&start), (first, last), polls);
    let design = objective.nlp.design(&x);
    let nominal_robustness = robustness(problem, &start, settings, tol)?;
    let found = robustness(problem, &design, settings, tol)?;
    let searched = value_of(goal, &found) >= value_of(goal, &nominal_robustness);
    let (design, robust) = if searched {
        (design, found)
    } else {
        (start, nominal_robustness.clone())
    };
    let (validation, simulation) = crate::verdict::judge(problem, &design, settings)?;
    let mut optimum = nominal.clone();
    optimum.evaluation = Evaluation::new(problem, &design);
    optimum.validation = validation;
    optimum.simulation = simulation;
    optimum.status = if c.converged {
        nominal.status
    } else {
        Status::NotConverged
    };
    optimum.solver.wall_time = clock.elapsed().as_secs_f64();
    Ok(RobustOptimum {
        goal,
        optimum,
        robustness: robust,
        nominal,
        nominal_robustness,
        search: c,
        searched,
    })
}
