//! One start's SQP run, advanced a number of iterations at a time so that the multistart can
//! look at all its runs between rounds. A run resumed where it paused follows the same
//! iterates as a run straight through: the solver keeps its multipliers, penalty, objective
//! scale and last active set between rounds.

use argmin::core::{Executor, State};
use nalgebra::DVector;

use super::active::{self, ActiveSet, Multipliers};
use super::kkt::{self, Certificate};
use super::nlp::Nlp;
use super::polish;
use super::sqp::{Ending, Sqp, SqpSettings};
use super::{OptimizeSettings, StartResult};

/// A start's run in progress.
#[derive(Debug, Clone)]
pub struct Run {
    /// Index of the start.
    pub index: usize,
    /// The current point (log variables).
    pub point: DVector<f64>,
    solver: Sqp,
    iterations: u64,
    /// How the run ended, once it has.
    ending: Option<Ending>,
    /// The earlier start whose basin this one entered, if it was stopped for that.
    pub merged_into: Option<usize>,
}

impl Run {
    /// A run from `x0`, not started.
    pub fn new(nlp: &Nlp, x0: DVector<f64>, index: usize) -> Self {
        Run {
            index,
            point: x0,
            solver: Sqp::new(SqpSettings::default(), nlp.dim(), nlp.constraints.len()),
            iterations: 0,
            ending: None,
            merged_into: None,
        }
    }

    /// Whether the run goes on in the next round.
    pub fn live(&self) -> bool {
        self.ending.is_none() && self.merged_into.is_none()
    }

    /// The active set of its last QP.
    pub fn working(&self) -> Option<&ActiveSet> {
        self.solver.working()
    }

    /// Whether it ended at a point the SQP's own test accepts as converged.
    pub fn converged(&self) -> bool {
        self.ending == Some(Ending::Converged)
    }

    /// Runs up to `iterations` more SQP iterations (never past the settings' limit).
    pub fn advance(&mut self, nlp: &Nlp, iterations: u64, settings: &OptimizeSettings) {
        let budget = iterations.min(settings.max_iterations - self.iterations);
        let x = self.point.clone();
        let outcome = Executor::new(nlp.clone(), self.solver.clone())
            .configure(|s| s.param(x).max_iters(budget))
            .timer(false)
            .run();
        match outcome {
            Ok(r) => {
                self.iterations += r.state().get_iter();
                if let Some(x) = r.state().get_param() {
                    self.point = x.clone();
                }
                self.solver = r.solver;
                self.ending = self.solver.ending().cloned();
                if self.ending.is_none() && self.iterations >= settings.max_iterations {
                    self.ending = Some(Ending::MaxIterations);
                }
            }
            // An error of the executor itself ends the run where it stood.
            Err(e) => self.ending = Some(Ending::QpFailure(e.to_string())),
        }
    }

    /// Polishes and certifies the run's point (a run merged into another is only measured).
    pub fn finish(self, nlp: &Nlp, settings: &OptimizeSettings) -> StartResult {
        let mut x = self.point.clone();
        let mut cert = kkt::certificate(nlp, &x);
        if self.merged_into.is_none()
            && let Some(p) = polish::polish(nlp, &x, &self.active_set(nlp))
        {
            // Keep the polished point when its certificate is better (or it alone is feasible).
            let after = kkt::certificate(nlp, &p);
            let feasible = |c: &Certificate| c.violation <= settings.feasibility_tolerance;
            if after.kkt_residual <= cert.kkt_residual || feasible(&after) && !feasible(&cert) {
                x = p;
                cert = after;
            }
        }
        let values = nlp.values(&x);
        let m = nlp.constraints.len();
        let worst = (0..m)
            .filter(|&i| values.slacks[i] < 0.0)
            .min_by(|&a, &b| values.slacks[a].total_cmp(&values.slacks[b]))
            .map(|i| nlp.constraints[i].kind);
        StartResult {
            index: self.index,
            objective: values.objective,
            violation: cert.violation,
            worst,
            kkt_residual: cert.kkt_residual,
            iterations: self.iterations,
            qps: self.solver.qps(),
            ending: self.ending.unwrap_or(Ending::MaxIterations),
            converged: self.merged_into.is_none()
                && cert.violation <= settings.feasibility_tolerance
                && cert.kkt_residual <= settings.kkt_tolerance,
            merged_into: self.merged_into,
            point: x,
        }
    }

    /// The active set the polish holds: the constraints near zero or with a clear multiplier,
    /// the bounds the point sits on or presses against.
    fn active_set(&self, nlp: &Nlp) -> ActiveSet {
        let x = &self.point;
        let values = nlp.values(x);
        let (lambda, (low, high)) = self.solver.multipliers();
        let m = Multipliers {
            constraints: lambda,
            lower: low,
            upper: high,
        };
        let bounds = (&nlp.lower, &nlp.upper);
        ActiveSet::by_rule(&active::POLISH, x, bounds, &values.slacks, &m)
    }
}
