//! Sequential quadratic programming as an argmin [`Solver`]: exact Hessians of the
//! Lagrangian from second-order dual numbers, made positive definite without spoiling the
//! Newton step on the active constraints, QP sub-steps ([`qp`](super::qp)), and a line
//! search on the l1 merit function.
//!
//! # Reference
//! J. Nocedal, S. J. Wright, *Numerical Optimization*, 2nd ed., Springer 2006: ch. 18
//! (line-search SQP, l1 merit function, elastic mode 18.3).

use argmin::core::{CostFunction, Error, IterState, KV, Problem, Solver, State, TerminationReason};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::Serialize;

use super::active::{self, ActiveSet, Multipliers};
use super::nlp::{Nlp, SecondOrder};
use super::qp::{QpError, QpSolution, QpStep};
use crate::problem::limits::{self, SettingsError};

/// The argmin state of the SQP: parameters and gradients are vectors in log variables.
pub type SqpState = IterState<DVector<f64>, DVector<f64>, (), DMatrix<f64>, (), f64>;

impl CostFunction for Nlp<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    /// The cost argmin tracks: minus the objective.
    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(-self.values(x).objective)
    }
}

/// Settings of one SQP run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqpSettings {
    /// Largest step per iteration in each log variable (a box trust region).
    pub step_limit: f64,
    /// The run has converged when the step and the violation are both below this.
    pub step_tolerance: f64,
}

impl SqpSettings {
    /// Checks both settings: positive and finite.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::positive("step_limit", self.step_limit)?;
        limits::positive("step_tolerance", self.step_tolerance)
    }
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            step_limit: 1.0,
            step_tolerance: 1e-9,
        }
    }
}

/// The SQP solver.
#[derive(Debug, Clone)]
pub struct Sqp {
    settings: SqpSettings,
    /// Multipliers of the constraints `g >= 0` for the scaled objective.
    multipliers: DVector<f64>,
    /// Multipliers of the lower and upper variable bounds.
    bound_multipliers: (DVector<f64>, DVector<f64>),
    penalty: f64,
    /// The objective's scale, fixed at the first start of the run (a resumed run keeps it).
    objective_scale: Option<f64>,
    /// QPs solved.
    qps: usize,
    /// The last QP's active set: the next QP is first solved on it.
    working: Option<ActiveSet>,
    /// How the run ended, once it has.
    ending: Option<Ending>,
}

impl Sqp {
    /// A solver for a program with `m` constraints and `n` variables.
    pub fn new(settings: SqpSettings, n: usize, m: usize) -> Self {
        Sqp {
            settings,
            multipliers: DVector::zeros(m),
            bound_multipliers: (DVector::zeros(n), DVector::zeros(n)),
            penalty: 1.0,
            objective_scale: None,
            qps: 0,
            working: None,
            ending: None,
        }
    }

    /// The objective's scale (1 before the run starts).
    fn scale(&self) -> f64 {
        self.objective_scale.unwrap_or(1.0)
    }

    /// How the run ended (`None` while it is only paused).
    pub fn ending(&self) -> Option<&Ending> {
        self.ending.as_ref()
    }

    /// Ends the run: records why, and terminates the state with that reason.
    fn end(&mut self, state: SqpState, ending: Ending) -> (SqpState, Option<KV>) {
        let reason = ending.reason();
        self.ending = Some(ending);
        (state.terminate_with(reason), None)
    }

    /// QPs solved so far.
    pub fn qps(&self) -> usize {
        self.qps
    }

    /// The multipliers of the constraints and of the lower and upper bounds.
    pub fn multipliers(&self) -> (&DVector<f64>, &(DVector<f64>, DVector<f64>)) {
        (&self.multipliers, &self.bound_multipliers)
    }

    /// The active set of the last QP (none before the first, or after an elastic step).
    pub fn working(&self) -> Option<&ActiveSet> {
        self.working.as_ref()
    }

    /// The l1 merit function of the scaled problem.
    fn merit(&self, nlp: &Nlp, x: &DVector<f64>) -> f64 {
        let v = nlp.values(x);
        -v.objective / self.scale()
            + self.penalty * v.slacks.iter().map(|s| (-s).max(0.0)).sum::<f64>()
    }

    /// The second-order correction of a trial point: `-J_A'(J_A J_A')^-1 g_A(trial)` over
    /// the constraints the QP made active, on the variables not held at a bound.
    fn second_order_correction(
        &self,
        nlp: &Nlp,
        x: &DVector<f64>,
        trial: &DVector<f64>,
        multipliers: &DVector<f64>,
        jacobian: &DMatrix<f64>,
    ) -> Option<DVector<f64>> {
        let level = active::clear_level(active::QP_MULTIPLIER, &[multipliers]);
        let active = active::above(multipliers, level);
        if active.is_empty() {
            return None;
        }
        let moving: Vec<usize> = (0..x.len())
            .filter(|&j| trial[j] > nlp.lower[j] + 1e-12 && trial[j] < nlp.upper[j] - 1e-12)
            .collect();
        let g = nlp.values(trial).slacks;
        let ja = DMatrix::from_fn(active.len(), moving.len(), |r, c| {
            jacobian[(active[r], moving[c])]
        });
        let ga = DVector::from_fn(active.len(), |r, _| g[active[r]]);
        let y = (&ja * ja.transpose()).lu().solve(&ga)?;
        let c = -(ja.transpose() * y);
        let mut out = trial.clone();
        for (k, &j) in moving.iter().enumerate() {
            out[j] = (out[j] + c[k]).clamp(nlp.lower[j], nlp.upper[j]);
        }
        out.iter().all(|v| v.is_finite()).then_some(out)
    }

    /// The QP's Hessian: the Lagrangian's exact Hessian plus `sigma*a*a'` for the
    /// constraints and bounds that look active (which leaves the step on their linearisation
    /// unchanged), with any eigenvalue still below `delta` lifted to it.
    fn model_hessian(&self, nlp: &Nlp, x: &DVector<f64>, so: &SecondOrder) -> DMatrix<f64> {
        let n = x.len();
        let mut h = -&so.objective_hessian / self.scale();
        for (i, hg) in so.slack_hessians.iter().enumerate() {
            h -= hg * self.multipliers[i];
        }
        let scale = h.amax().max(1.0);
        let g = &so.first.values.slacks;
        let m = Multipliers {
            constraints: &self.multipliers,
            lower: &self.bound_multipliers.0,
            upper: &self.bound_multipliers.1,
        };
        let held = ActiveSet::by_rule(&active::HESSIAN, x, (&nlp.lower, &nlp.upper), g, &m);
        // sum a*a'/|a|^2 over the constraints and bounds that look active.
        let mut normals = DMatrix::zeros(n, n);
        for &i in &held.constraints {
            let a = so.first.jacobian.row(i).transpose();
            let norm2 = a.norm_squared().max(1e-300);
            normals += (&a * a.transpose()) / norm2;
        }
        for j in 0..n {
            if held.at_lower.contains(&j) || held.at_upper.contains(&j) {
                normals[(j, j)] += 1.0;
            }
        }
        // Where the reduced Hessian is positive definite, a large enough sigma makes the
        // whole matrix so (Finsler's lemma) and the Newton step is kept exactly. A Cholesky
        // factor of `B - delta I` proves every eigenvalue of `B` above `delta`.
        let delta = 1e-6 * scale;
        let shifted = DMatrix::identity(n, n) * delta;
        let mut sigma = scale;
        let mut b = &h + &normals * sigma;
        for _ in 0..3 {
            b = (&b + b.transpose()) * 0.5;
            if (&b - &shifted).cholesky().is_some() {
                return b;
            }
            sigma *= 10.0;
            b = &h + &normals * sigma;
        }
        // Still not: lift the eigenvalues below delta of the last tried.
        let b = &h + &normals * (sigma / 10.0);
        let eig = SymmetricEigen::new((&b + b.transpose()) * 0.5);
        let lifted = eig.eigenvalues.map(|l| l.max(delta));
        &eig.eigenvectors * DMatrix::from_diagonal(&lifted) * eig.eigenvectors.transpose()
    }
}

impl Solver<Nlp<'_>, SqpState> for Sqp {
    fn name(&self) -> &str {
        "SQP (exact Hessian, dual active-set QP sub-steps)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<Nlp<'_>>,
        state: SqpState,
    ) -> Result<(SqpState, Option<KV>), Error> {
        self.settings.validate()?;
        let nlp = problem
            .problem
            .as_ref()
            .ok_or_else(|| Error::msg("SQP needs its program"))?;
        let x = state
            .get_param()
            .ok_or_else(|| Error::msg("SQP needs a starting point"))?
            .clone();
        let first = nlp.first_order(&x);
        // The objective is v/v_s with v_s = max(|v|, |grad v|) at the start: positive even
        // where the objective is not, and fixed for the run.
        let scale = first
            .values
            .objective
            .abs()
            .max(first.objective_gradient.amax())
            .max(1e-12);
        self.objective_scale.get_or_insert(scale);
        let cost = -first.values.objective;
        Ok((state.param(x).cost(cost), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<Nlp<'_>>,
        state: SqpState,
    ) -> Result<(SqpState, Option<KV>), Error> {
        let nlp = problem
            .problem
            .as_ref()
            .ok_or_else(|| Error::msg("SQP needs its program"))?;
        let mut state = state;
        let x = state
            .take_param()
            .ok_or_else(|| Error::msg("SQP lost its point"))?;
        if x.is_empty() {
            return Ok(self.end(state.param(x), Ending::Converged));
        }
        let Some(so) = derivatives(nlp, &x) else {
            return Ok(self.end(state.param(x), Ending::NonFinite));
        };
        let gradient = -&so.first.objective_gradient / self.scale();
        let qp = match self.subproblem(nlp, &x, &so, &gradient) {
            Ok(qp) => qp,
            Err(e) => return Ok(self.end(state.param(x), Ending::QpFailure(e.to_string()))),
        };
        if self.kkt_met(nlp, &x, &so, &gradient, &qp) {
            self.multipliers = qp.multipliers;
            self.bound_multipliers = qp.bound_multipliers;
            return Ok(self.end(state.param(x), Ending::Converged));
        }
        let Some((next, alpha)) = self.line_search(nlp, &x, &so, &gradient, &qp) else {
            return Ok(self.end(state.param(x), Ending::NoProgress));
        };
        self.multipliers += (&qp.multipliers - &self.multipliers) * alpha;
        self.bound_multipliers.0 += (&qp.bound_multipliers.0 - &self.bound_multipliers.0) * alpha;
        self.bound_multipliers.1 += (&qp.bound_multipliers.1 - &self.bound_multipliers.1) * alpha;
        let cost = -nlp.values(&next).objective;
        Ok((state.param(next).cost(cost), None))
    }
}

/// Why a run ended before its iteration limit. The solver keeps it, and ends argmin's state
/// with the matching reason ([`TerminationReason::SolverConverged`], or a
/// [`TerminationReason::SolverExit`] naming it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ending {
    /// The KKT test of the SQP held.
    Converged,
    /// The iteration limit came first.
    MaxIterations,
    /// A QP sub-step failed even with the identity Hessian.
    QpFailure(String),
    /// The model gave a non-finite value or derivative.
    NonFinite,
    /// No step lowered the merit function (or the bounds cancelled it).
    NoProgress,
}

impl Ending {
    /// The argmin reason that ends a run this way.
    fn reason(&self) -> TerminationReason {
        match self {
            Ending::Converged => TerminationReason::SolverConverged,
            other => TerminationReason::SolverExit(other.name()),
        }
    }

    /// The name in reports: `max_iterations`, `qp_failure: ...`.
    pub fn name(&self) -> String {
        match self {
            Ending::Converged => "converged".into(),
            Ending::MaxIterations => "max_iterations".into(),
            Ending::QpFailure(why) => format!("qp_failure: {why}"),
            Ending::NonFinite => "non_finite_model".into(),
            Ending::NoProgress => "no_progress".into(),
        }
    }
}

/// The model's derivatives at `x`, if every one is finite.
fn derivatives(nlp: &Nlp, x: &DVector<f64>) -> Option<SecondOrder> {
    let so = nlp.second_order(x);
    let finite = so.first.values.objective.is_finite()
        && so.first.values.slacks.iter().all(|v| v.is_finite())
        && so.first.objective_gradient.iter().all(|v| v.is_finite())
        && so.first.jacobian.iter().all(|v| v.is_finite())
        && so.objective_hessian.iter().all(|v| v.is_finite())
        && so
            .slack_hessians
            .iter()
            .all(|h| h.iter().all(|v| v.is_finite()));
    finite.then_some(so)
}

impl Sqp {
    /// The QP sub-step at `x`: first on the last QP's active set (or the empty one), then by
    /// [`QpStep::solve`]; a QP that cannot be finished (an ill-conditioned model Hessian) is
    /// retried with a scaled identity in its place, a projected-gradient step that always
    /// solves.
    fn subproblem(
        &mut self,
        nlp: &Nlp,
        x: &DVector<f64>,
        so: &SecondOrder,
        gradient: &DVector<f64>,
    ) -> Result<QpSolution, QpError> {
        let b = self.model_hessian(nlp, x, so);
        let limit = self.settings.step_limit;
        let step = QpStep {
            hessian: &b,
            gradient,
            slacks: &so.first.values.slacks,
            jacobian: &so.first.jacobian,
            step_lower: DVector::from_fn(x.len(), |j, _| {
                (nlp.lower[j] - x[j]).max(-limit).min(0.0)
            }),
            step_upper: DVector::from_fn(x.len(), |j, _| (nlp.upper[j] - x[j]).min(limit).max(0.0)),
        };
        // Large enough to make the elastic QP exact when the linearisation is consistent,
        // capped so that the QP stays well scaled.
        let elastic_penalty = (100.0 * (1.0 + self.multipliers.amax())).min(1e6);
        let predicted = step.solve_near(self.working.as_ref().unwrap_or(&ActiveSet::EMPTY));
        let qp = match predicted.map_or_else(|| step.solve(elastic_penalty), Ok) {
            Ok(qp) => qp,
            Err(_) => {
                self.qps += 2;
                let identity =
                    DMatrix::identity(x.len(), x.len()) * (b.trace() / x.len() as f64).max(1.0);
                let simple = QpStep {
                    hessian: &identity,
                    ..step.clone()
                };
                simple.solve(elastic_penalty)?
            }
        };
        self.qps += qp.qps;
        self.working = (!qp.elastic).then(|| ActiveSet::of_solution(&qp));
        Ok(qp)
    }

    /// The convergence test: a step or a first-order residual (with the QP's multipliers at
    /// `x`: the step may stay large along directions of almost no curvature while the point
    /// is already KKT) below tolerance, at a feasible point.
    fn kkt_met(
        &self,
        nlp: &Nlp,
        x: &DVector<f64>,
        so: &SecondOrder,
        gradient: &DVector<f64>,
        qp: &QpSolution,
    ) -> bool {
        let (ml, mu) = &qp.bound_multipliers;
        let residual = gradient - so.first.jacobian.transpose() * &qp.multipliers - ml + mu;
        let complementarity = (0..qp.multipliers.len())
            .map(|i| (qp.multipliers[i] * so.first.values.slacks[i]).abs())
            .chain((0..x.len()).map(|j| {
                (ml[j] * (x[j] - nlp.lower[j]))
                    .abs()
                    .max((mu[j] * (nlp.upper[j] - x[j])).abs())
            }))
            .fold(0.0f64, f64::max);
        let tol = self.settings.step_tolerance;
        let kkt_small = residual.amax() < tol * (1.0 + gradient.amax()) && complementarity < tol;
        let violation = Nlp::worst_violation(&so.first.values);
        (qp.step.amax() < tol || kkt_small) && violation < tol
    }

    /// The l1 merit line search (Nocedal & Wright, alg. 18.3) with a second-order correction
    /// first (eq. 18.24: when the full step fails only because the active constraints curve,
    /// the Maratos effect, it is pulled back onto them). Returns the next point, inside the
    /// box, and the step length; `None` where no step lowers the merit function or the box
    /// cancels the step (the next iteration would solve the same QP again).
    fn line_search(
        &mut self,
        nlp: &Nlp,
        x: &DVector<f64>,
        so: &SecondOrder,
        gradient: &DVector<f64>,
        qp: &QpSolution,
    ) -> Option<(DVector<f64>, f64)> {
        let d = &qp.step;
        self.penalty = self.penalty.max(2.0 * qp.multipliers.amax());
        let phi0 = self.merit(nlp, x);
        let l1 = so
            .first
            .values
            .slacks
            .iter()
            .map(|s| (-s).max(0.0))
            .sum::<f64>();
        let slope = gradient.dot(d) - self.penalty * l1;
        let accept = |phi: f64, alpha: f64| slope >= 0.0 || phi <= phi0 + 1e-4 * alpha * slope;
        let full = x + d;
        let mut found = if accept(self.merit(nlp, &full), 1.0) {
            Some((full, 1.0))
        } else {
            self.second_order_correction(nlp, x, &full, &qp.multipliers, &so.first.jacobian)
                .filter(|c| accept(self.merit(nlp, c), 1.0))
                .map(|c| (c, 1.0))
        };
        let mut alpha = 0.5;
        while found.is_none() && alpha > 1e-10 {
            let trial = x + d * alpha;
            if accept(self.merit(nlp, &trial), alpha) {
                found = Some((trial, alpha));
            }
            alpha *= 0.5;
        }
        let (mut next, alpha) = found?;
        for j in 0..next.len() {
            next[j] = next[j].clamp(nlp.lower[j], nlp.upper[j]);
        }
        (next != *x).then_some((next, alpha))
    }
}
