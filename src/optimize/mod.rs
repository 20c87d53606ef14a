//! The optimiser: the fastest leg under every constraint of a problem, with its proof.
//!
//! [`optimize`] runs [`sqp::Sqp`] (an argmin solver whose sub-steps are Clarabel QPs) from
//! many starts in parallel, polishes the best with Newton's method on its active set, and
//! certifies it with multipliers recomputed from the model ([`kkt`]).

pub mod kkt;
pub mod multistart;
pub mod nlp;
pub mod polish;
pub mod qp;
pub mod sqp;

use std::time::Instant;

use argmin::core::{Executor, State};
use nalgebra::DVector;
use rayon::prelude::*;
use serde::Serialize;

use crate::constraints::ConstraintKind;
use crate::evaluate::Evaluation;
use crate::problem::{Problem, ProblemError};
pub use kkt::Certificate;
use nlp::Nlp;
use polish::ActiveSet;
use sqp::{Sqp, SqpSettings};

/// Settings of an optimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizeSettings {
    /// Number of starting points.
    pub starts: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Most SQP iterations per start.
    pub max_iterations: u64,
    /// KKT residual below which a result is optimal.
    pub kkt_tolerance: f64,
    /// Scaled violation below which a point counts as feasible.
    pub feasibility_tolerance: f64,
}

impl Default for OptimizeSettings {
    fn default() -> Self {
        OptimizeSettings {
            starts: 32,
            seed: 0,
            max_iterations: 200,
            kkt_tolerance: 1e-8,
            feasibility_tolerance: 1e-9,
        }
    }
}

impl OptimizeSettings {
    /// With `starts` starting points (at least 1).
    pub fn with_starts(mut self, starts: usize) -> Self {
        self.starts = starts.max(1);
        self
    }
    /// With the seed of the starting design.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

/// How an optimisation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A feasible design with a KKT residual below tolerance.
    Optimal,
    /// No start found a feasible design.
    Infeasible,
    /// The best feasible design's KKT residual is above tolerance.
    NotConverged,
}

/// The result of one start.
#[derive(Debug, Clone)]
pub struct StartResult {
    /// Index of the start.
    pub index: usize,
    /// The final point (log variables).
    pub point: DVector<f64>,
    /// The formula's speed there.
    pub speed: f64,
    /// Largest scaled violation.
    pub violation: f64,
    /// The constraint violated most, if any.
    pub worst: Option<ConstraintKind>,
    /// Its KKT residual, recomputed at the point.
    pub kkt_residual: f64,
    /// SQP iterations.
    pub iterations: u64,
    /// QPs solved.
    pub qps: usize,
    /// Whether it met the KKT tolerance while feasible.
    pub converged: bool,
}

/// What the solver did, for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    /// Starts run.
    pub starts: usize,
    /// Starts that converged to a feasible KKT point.
    pub converged_starts: usize,
    /// The start whose result is reported.
    pub best_start: Option<usize>,
    /// SQP iterations over all starts.
    pub iterations: u64,
    /// QPs over all starts.
    pub qps: usize,
    /// Iterations of the best start.
    pub best_iterations: u64,
    /// QPs of the best start.
    pub best_qps: usize,
    /// KKT residual at the reported design, recomputed from the model.
    pub kkt_residual: f64,
    /// Wall time, seconds.
    pub wall_time: f64,
}

/// The optimum of a problem.
#[derive(Debug, Clone)]
pub struct Optimum {
    /// How it ended.
    pub status: Status,
    /// The best design (the best feasible, or for an infeasible problem the least violating).
    pub evaluation: Evaluation,
    /// Its certificate.
    pub certificate: Certificate,
    /// The solver's evidence.
    pub solver: SolverReport,
    /// For an infeasible problem: the constraint no start could satisfy and its smallest
    /// scaled violation.
    pub infeasibility: Option<(String, f64)>,
    /// Every start's result, by index.
    pub starts: Vec<StartResult>,
}

/// Runs SQP from one point, then polishes and certifies the result.
pub fn run_start(
    nlp: &Nlp,
    x0: DVector<f64>,
    index: usize,
    settings: &OptimizeSettings,
) -> StartResult {
    let m = nlp.kinds.len();
    let solver = Sqp::new(SqpSettings::default(), nlp.dim(), m);
    let outcome = Executor::new(nlp.clone(), solver)
        .configure(|s| s.param(x0.clone()).max_iters(settings.max_iterations))
        .timer(false)
        .run();
    let (mut x, iterations, qps, multipliers, bound_multipliers) = match outcome {
        Ok(r) => {
            let it = r.state().get_iter();
            let x = r.state().get_param().cloned().unwrap_or_else(|| x0.clone());
            (
                x,
                it,
                r.solver.qps,
                r.solver.multipliers.clone(),
                r.solver.bound_multipliers.clone(),
            )
        }
        Err(_) => (
            x0.clone(),
            0,
            0,
            DVector::zeros(m),
            (DVector::zeros(nlp.dim()), DVector::zeros(nlp.dim())),
        ),
    };
    // Polish on the active set the SQP ended with.
    let values = nlp.values(&x);
    let big = 1e-7
        * (1.0
            + multipliers
                .amax()
                .max(bound_multipliers.0.amax())
                .max(bound_multipliers.1.amax()));
    let active = ActiveSet {
        constraints: (0..m)
            .filter(|&i| values.slacks[i].abs() < 1e-6 || multipliers[i] > big)
            .collect(),
        at_lower: (0..nlp.dim())
            .filter(|&j| x[j] - nlp.lower[j] < 1e-7 || bound_multipliers.0[j] > big)
            .collect(),
        at_upper: (0..nlp.dim())
            .filter(|&j| nlp.upper[j] - x[j] < 1e-7 || bound_multipliers.1[j] > big)
            .collect(),
    };
    // Keep the polished point when its certificate is better (or it alone is feasible).
    let mut cert = kkt::certificate(nlp, &x);
    if let Some(p) = polish::polish(nlp, &x, &active) {
        let after = kkt::certificate(nlp, &p);
        let feasible = |c: &Certificate| c.violation <= settings.feasibility_tolerance;
        if after.kkt_residual <= cert.kkt_residual || feasible(&after) && !feasible(&cert) {
            x = p;
            cert = after;
        }
    }
    let values = nlp.values(&x);
    let worst = (0..m)
        .filter(|&i| values.slacks[i] < 0.0)
        .min_by(|&a, &b| values.slacks[a].total_cmp(&values.slacks[b]))
        .map(|i| nlp.kinds[i]);
    StartResult {
        index,
        speed: values.speed,
        violation: cert.violation,
        worst,
        kkt_residual: cert.kkt_residual,
        iterations,
        qps,
        converged: cert.violation <= settings.feasibility_tolerance
            && cert.kkt_residual <= settings.kkt_tolerance,
        point: x,
    }
}

/// Optimises a problem from the Latin-hypercube starts of `settings`.
pub fn optimize(
    problem: &Problem,
    settings: &OptimizeSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<Optimum, ProblemError> {
    let bounds = problem.require_bounds()?;
    let nlp = Nlp::new(problem, bounds);
    let starts = multistart::latin_hypercube(&nlp, settings.starts.max(1), settings.seed);
    Ok(optimize_from(&nlp, starts, settings, progress))
}

/// Optimises from the given starting points (in the program's log variables).
pub fn optimize_from(
    nlp: &Nlp,
    starts: Vec<DVector<f64>>,
    settings: &OptimizeSettings,
    progress: &(dyn Fn() + Sync),
) -> Optimum {
    let clock = Instant::now();
    let results: Vec<StartResult> = starts
        .into_par_iter()
        .enumerate()
        .map(|(i, x0)| {
            crate::cancel::checkpoint();
            let r = run_start(nlp, x0, i, settings);
            progress();
            r
        })
        .collect();
    summarise(nlp, results, settings, clock.elapsed().as_secs_f64())
}

/// Picks the best result and reports it.
pub fn summarise(
    nlp: &Nlp,
    results: Vec<StartResult>,
    settings: &OptimizeSettings,
    wall_time: f64,
) -> Optimum {
    let feasible = |r: &StartResult| r.violation <= settings.feasibility_tolerance;
    let mut best: Option<&StartResult> = None;
    for r in results.iter().filter(|r| feasible(r)) {
        best = match best {
            Some(b) if r.speed <= b.speed * (1.0 + 1e-9) + 1e-300 => Some(b),
            _ => Some(r),
        };
    }
    let (status, chosen, infeasibility) = match best {
        Some(b) => {
            let status = if b.kkt_residual <= settings.kkt_tolerance {
                Status::Optimal
            } else {
                Status::NotConverged
            };
            (status, b, None)
        }
        None => {
            let least = results
                .iter()
                .min_by(|a, b| a.violation.total_cmp(&b.violation))
                .unwrap_or(&results[0]);
            let name = least
                .worst
                .map_or_else(|| "variable bounds".to_string(), |k| k.name().to_string());
            (Status::Infeasible, least, Some((name, least.violation)))
        }
    };
    let design = nlp.design(&chosen.point);
    let evaluation = Evaluation::new(nlp.problem, &design);
    let certificate = kkt::certificate(nlp, &chosen.point);
    let solver = SolverReport {
        starts: results.len(),
        converged_starts: results.iter().filter(|r| r.converged).count(),
        best_start: Some(chosen.index),
        iterations: results.iter().map(|r| r.iterations).sum(),
        qps: results.iter().map(|r| r.qps).sum(),
        best_iterations: chosen.iterations,
        best_qps: chosen.qps,
        kkt_residual: certificate.kkt_residual,
        wall_time,
    };
    Optimum {
        status,
        evaluation,
        certificate,
        solver,
        infeasibility,
        starts: results,
    }
}
