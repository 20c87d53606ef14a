//! The optimiser: the fastest leg under every constraint of a problem, with its proof.
//!
//! [`optimize`] runs [`sqp::Sqp`] (an argmin solver whose sub-steps are QPs: [`qp`]) from
//! many starts in parallel, polishes the best with Newton's method on its active set, and
//! certifies it with multipliers recomputed from the model ([`kkt`]).

pub mod active;
pub mod dual;
pub mod elastic;
pub mod kkt;
pub mod multistart;
pub mod nlp;
pub mod polish;
pub mod qp;
pub mod qp_active;
pub mod run;
pub mod sqp;

use std::time::Instant;

use nalgebra::DVector;
use serde::Serialize;

use crate::constraints::ConstraintKind;
use crate::evaluate::Evaluation;
use crate::problem::limits::{self, MAX_STARTS, SettingsError};
use crate::problem::{Problem, ProblemError};
pub use kkt::Certificate;
use nlp::Nlp;
use run::Run;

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
    /// Checks every setting against its range: 1 to [`MAX_STARTS`] starts, at least one
    /// iteration, positive finite tolerances.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::whole("starts", self.starts, 1, MAX_STARTS)?;
        if self.max_iterations == 0 {
            let rule = "at least 1";
            return Err(SettingsError::new("max_iterations", 0, rule));
        }
        limits::positive("kkt_tolerance", self.kkt_tolerance)?;
        limits::positive("feasibility_tolerance", self.feasibility_tolerance)
    }

    /// With `starts` starting points, 1 to [`MAX_STARTS`].
    pub fn with_starts(mut self, starts: usize) -> Result<Self, SettingsError> {
        self.starts = starts;
        self.validate().map(|()| self)
    }

    /// With the seed of the starting design.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

/// How an optimisation ended; written in JSON and tables by its [`Status::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A feasible design with a KKT residual below tolerance.
    Optimal,
    /// No start found a feasible design.
    Infeasible,
    /// The best feasible design's KKT residual is above tolerance.
    NotConverged,
}

impl Status {
    /// The status as JSON and tables write it: `optimal`, `infeasible`, `not_converged`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Infeasible => "infeasible",
            Status::NotConverged => "not_converged",
        }
    }
}

impl Serialize for Status {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// What the least violating point of an infeasible problem violates most.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Violated {
    /// A constraint.
    Constraint(ConstraintKind),
    /// The variables' bounds (no constraint is violated).
    Bounds,
}

impl Violated {
    /// The name in reports: the constraint's, or `variable bounds`.
    pub fn name(self) -> &'static str {
        match self {
            Violated::Constraint(kind) => kind.name(),
            Violated::Bounds => "variable bounds",
        }
    }
}

/// Why a problem is infeasible: what no start could satisfy, and the smallest scaled
/// violation any start reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Infeasibility {
    /// What the least violating point violates most.
    pub violated: Violated,
    /// Its largest scaled violation (of a constraint or bound).
    pub smallest_violation: f64,
}

/// The result of one start.
#[derive(Debug, Clone)]
pub struct StartResult {
    /// Index of the start.
    pub index: usize,
    /// The final point (log variables).
    pub point: DVector<f64>,
    /// The objective there (the formula's speed, or `mu_max` under
    /// [`Objective::MuMax`](nlp::Objective::MuMax)).
    pub objective: f64,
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
    /// The earlier start whose basin it entered, where it was stopped for that.
    pub merged_into: Option<usize>,
    /// How its SQP run ended (a merged run: where it stood when stopped).
    pub ending: sqp::Ending,
}

/// What the solver did, for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    /// Starts run.
    pub starts: usize,
    /// Starts that converged to a feasible KKT point.
    pub converged_starts: usize,
    /// Starts stopped on entering the basin of an earlier start.
    pub merged_starts: usize,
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
    /// How the best start's SQP run ended: `converged`, `max_iterations`, `no_progress`
    /// (the polish and the certificate then decide), `non_finite_model`, `qp_failure: ...`.
    pub best_ending: String,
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
    /// For an infeasible problem: what no start could satisfy, and by how little.
    pub infeasibility: Option<Infeasibility>,
    /// Every start's result, by index.
    pub starts: Vec<StartResult>,
}

/// Runs SQP from one point straight through, then polishes and certifies the result.
pub fn run_start(
    nlp: &Nlp,
    x0: DVector<f64>,
    index: usize,
    settings: &OptimizeSettings,
) -> StartResult {
    let mut run = Run::new(nlp, x0, index);
    run.advance(nlp, settings.max_iterations, settings);
    run.finish(nlp, settings)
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
    // No starts: the centre of the box (in log variables) is the one start.
    let starts = if starts.is_empty() {
        vec![(&nlp.lower + &nlp.upper) * 0.5]
    } else {
        starts
    };
    let results = multistart::run_all(nlp, starts, settings, progress);
    summarise(nlp, results, settings, clock.elapsed().as_secs_f64())
}

/// Picks the best result and reports it.
fn summarise(
    nlp: &Nlp,
    results: Vec<StartResult>,
    settings: &OptimizeSettings,
    wall_time: f64,
) -> Optimum {
    let feasible = |r: &StartResult| r.violation <= settings.feasibility_tolerance;
    let mut best: Option<&StartResult> = None;
    for r in results
        .iter()
        .filter(|r| feasible(r) && r.merged_into.is_none())
    {
        best = match best {
            Some(b) if r.objective <= b.objective * (1.0 + 1e-9) + 1e-300 => Some(b),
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
                .expect("optimize_from runs at least one start");
            let infeasibility = Infeasibility {
                violated: least.worst.map_or(Violated::Bounds, Violated::Constraint),
                smallest_violation: least.violation,
            };
            (Status::Infeasible, least, Some(infeasibility))
        }
    };
    let design = nlp.design(&chosen.point);
    let evaluation = Evaluation::new(nlp.problem, &design);
    let certificate = kkt::certificate(nlp, &chosen.point);
    let solver = SolverReport {
        starts: results.len(),
        converged_starts: results.iter().filter(|r| r.converged).count(),
        merged_starts: results.iter().filter(|r| r.merged_into.is_some()).count(),
        best_start: Some(chosen.index),
        iterations: results.iter().map(|r| r.iterations).sum(),
        qps: results.iter().map(|r| r.qps).sum(),
        best_iterations: chosen.iterations,
        best_qps: chosen.qps,
        best_ending: chosen.ending.name(),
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
