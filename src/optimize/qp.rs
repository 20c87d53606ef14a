//! The SQP sub-step: a strictly convex QP solved by the dual active-set method ([`dual`]),
//! with an elastic form ([`elastic`](super::elastic)) when the linearised constraints are
//! inconsistent, and Clarabel where either fails (and as the tests' reference).
//!
//! The step `d` solves
//! `min 1/2 d'Bd + c'd  s.t.  g + J d >= 0,  lo <= d <= hi`
//! and the elastic form adds slacks `t >= 0` to the linearised constraints with the penalty
//! `rho * sum t`, which is always feasible.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSettingsBuilderError, DefaultSolver, IPSolver,
    SolverError, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

use super::active::ActiveSet;
use super::dual::{self, DualEnd};

/// One QP sub-problem.
#[derive(Debug, Clone)]
pub struct QpStep<'a> {
    /// Positive semidefinite model of the Lagrangian's Hessian.
    pub hessian: &'a DMatrix<f64>,
    /// Objective gradient.
    pub gradient: &'a DVector<f64>,
    /// Constraint values `g` (want `g + J d >= 0`).
    pub slacks: &'a DVector<f64>,
    /// Constraint Jacobian `J`.
    pub jacobian: &'a DMatrix<f64>,
    /// Lower limit of each step component.
    pub step_lower: DVector<f64>,
    /// Upper limit of each step component.
    pub step_upper: DVector<f64>,
}

/// A solved sub-problem.
#[derive(Debug, Clone)]
pub struct QpSolution {
    /// The step.
    pub step: DVector<f64>,
    /// Multipliers of the linearised constraints (>= 0).
    pub multipliers: DVector<f64>,
    /// Multipliers of the step's lower and upper limits.
    pub bound_multipliers: (DVector<f64>, DVector<f64>),
    /// Whether the elastic form was needed.
    pub elastic: bool,
    /// QPs solved for this step (1, or 2 with the elastic fallback).
    pub qps: usize,
}

/// What went wrong in a sub-step: every Clarabel status maps to an outcome here or to a
/// solution above.
#[derive(Debug, thiserror::Error)]
pub enum QpError {
    /// Clarabel refused the settings.
    #[error("QP set-up failed: {0}")]
    Settings(#[source] DefaultSettingsBuilderError),
    /// Clarabel refused the data (dimensions).
    #[error("QP set-up failed: {0}")]
    Setup(#[source] SolverError),
    /// Clarabel stopped without a solution.
    #[error("QP sub-step failed: {0:?}")]
    Failed(SolverStatus),
    /// The model gave a non-finite value or derivative at the point.
    #[error("the model is not finite at this point")]
    NonFinite,
}

fn csc(m: &DMatrix<f64>, upper_only: bool) -> CscMatrix<f64> {
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if v != 0.0 && (!upper_only || i <= j) {
                rows.push(i);
                cols.push(j);
                vals.push(v);
            }
        }
    }
    CscMatrix::new_from_triplets(m.nrows(), m.ncols(), rows, cols, vals)
}

/// What a QP's solve gave: the primal and dual solutions, or a proof of infeasibility.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Outcome {
    Solved(Vec<f64>, Vec<f64>),
    Infeasible,
}

/// Solves `min 1/2 z'Pz + q'z s.t. Az <= b` and maps Clarabel's status: first to tight
/// tolerances (the SQP's last steps need them), then, if Clarabel stalls there, to its
/// default ones.
pub(super) fn solve(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
) -> Result<Outcome, QpError> {
    match solve_to(p, q, a, b, 1e-11) {
        Err(QpError::Failed(_)) => solve_to(p, q, a, b, 1e-8),
        other => other,
    }
}

fn solve_to(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
    tol: f64,
) -> Result<Outcome, QpError> {
    solve_with(p, q, a, b, settings(tol)?)
}

/// Clarabel's settings at tolerance `tol`.
fn settings(tol: f64) -> Result<DefaultSettings<f64>, QpError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .equilibrate_enable(true)
        // Iterative refinement costs a fifth of each QP; the steps near a solution, where
        // the accuracy matters, are solved on their active set instead (`qp_active`).
        .iterative_refinement_enable(false)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .max_iter(100)
        .build()
        .map_err(QpError::Settings)
}

/// Solves `min 1/2 z'Pz + q'z s.t. Az <= b` with Clarabel under `settings`.
fn solve_with(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
    settings: DefaultSettings<f64>,
) -> Result<Outcome, QpError> {
    let cones = [SupportedConeT::NonnegativeConeT(b.len())];
    let mut solver = DefaultSolver::new(&csc(p, true), q, &csc(a, false), b, &cones, settings)
        .map_err(QpError::Setup)?;
    solver.solve();
    let s = &solver.solution;
    outcome(s.status, &s.x, &s.z)
}

/// What Clarabel's `status` means for the sub-step, with its solution `x`, `z`: a solution
/// (also an almost-solved one), infeasibility (which the caller answers with the elastic
/// form), or a failure for every other status.
fn outcome(status: SolverStatus, x: &[f64], z: &[f64]) -> Result<Outcome, QpError> {
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Ok(Outcome::Solved(x.to_vec(), z.to_vec()))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Outcome::Infeasible)
        }
        other => Err(QpError::Failed(other)),
    }
}

impl QpStep<'_> {
    /// Solves the sub-problem; falls back to the elastic form with penalty `elastic_penalty`
    /// when the linearisation is inconsistent within the step limits. The dual active-set
    /// method ([`dual`]) solves it first, the elastic form too
    /// ([`elastic`](super::elastic)); Clarabel solves either where that method fails.
    pub fn solve(&self, elastic_penalty: f64) -> Result<QpSolution, QpError> {
        let (a, b) = self.rows();
        match dual::solve(self.hessian, self.gradient, &a, &b) {
            DualEnd::Solved(held) => {
                if let Some(s) = self.solve_near(&self.held_set(&held)) {
                    return Ok(s);
                }
            }
            DualEnd::Infeasible => return self.solve_elastic(elastic_penalty),
            DualEnd::Failed => {}
        }
        if let Outcome::Solved(x, z) = solve(self.hessian, self.gradient.as_slice(), &a, &b)? {
            return Ok(self.unpack(&x, &z, false, 1));
        }
        self.solve_elastic(elastic_penalty)
    }

    /// The sub-problem by Clarabel alone, the elastic form too: what [`solve`](Self::solve)
    /// falls back on, and the tests' independent reference for it.
    pub fn solve_by_clarabel(&self, elastic_penalty: f64) -> Result<QpSolution, QpError> {
        let (a, b) = self.rows();
        if let Outcome::Solved(x, z) = solve(self.hessian, self.gradient.as_slice(), &a, &b)? {
            return Ok(self.unpack(&x, &z, false, 1));
        }
        self.solve_elastic_by_clarabel(elastic_penalty)
    }

    /// The QP's rows `a z <= b`: `-J d <= g` (m), `d <= hi` (n), `-d <= -lo` (n).
    pub(super) fn rows(&self) -> (DMatrix<f64>, Vec<f64>) {
        let n = self.gradient.len();
        let m = self.slacks.len();
        let mut a = DMatrix::zeros(m + 2 * n, n);
        let mut b = vec![0.0; m + 2 * n];
        for i in 0..m {
            for j in 0..n {
                a[(i, j)] = -self.jacobian[(i, j)];
            }
            b[i] = self.slacks[i];
        }
        for j in 0..n {
            a[(m + j, j)] = 1.0;
            b[m + j] = self.step_upper[j];
            a[(m + n + j, j)] = -1.0;
            b[m + n + j] = -self.step_lower[j];
        }
        (a, b)
    }

    /// The active set of the rows (of [`rows`](Self::rows)) in `held`.
    pub(super) fn held_set(&self, held: &[usize]) -> ActiveSet {
        let n = self.gradient.len();
        let m = self.slacks.len();
        let pick = |from: usize, to: usize| -> Vec<usize> {
            let mut v: Vec<usize> = held
                .iter()
                .filter(|&&i| (from..to).contains(&i))
                .map(|&i| i - from)
                .collect();
            v.sort_unstable();
            v
        };
        ActiveSet {
            constraints: pick(0, m),
            at_lower: pick(m + n, m + 2 * n),
            at_upper: pick(m, m + n),
        }
    }

    pub(super) fn unpack(&self, x: &[f64], z: &[f64], elastic: bool, qps: usize) -> QpSolution {
        let n = self.gradient.len();
        let m = self.slacks.len();
        QpSolution {
            step: DVector::from_column_slice(&x[..n]),
            multipliers: DVector::from_column_slice(&z[..m]),
            bound_multipliers: (
                DVector::from_column_slice(&z[m + n..m + 2 * n]),
                DVector::from_column_slice(&z[m..m + n]),
            ),
            elastic,
            qps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Clarabel stops at a duality gap of 1e-11 on order-one data; its iterates are then
    /// within about the square root of that of the exact solution.
    const TOL: f64 = 1e-6;

    /// `min d1^2 + d2^2 - 2 d1 - 4 d2` (`B = 2I`, `c = (-2, -4)`, unconstrained minimum
    /// `(1, 2)`) subject to `1 - d1 - d2 >= 0`, within `step_lower <= d <= step_upper`.
    fn example() -> (DMatrix<f64>, DVector<f64>, DVector<f64>, DMatrix<f64>) {
        (
            DMatrix::identity(2, 2) * 2.0,
            DVector::from_vec(vec![-2.0, -4.0]),
            DVector::from_vec(vec![1.0]),
            DMatrix::from_row_slice(1, 2, &[-1.0, -1.0]),
        )
    }

    fn step<'a>(
        (b, c, g, j): &'a (DMatrix<f64>, DVector<f64>, DVector<f64>, DMatrix<f64>),
        lower: [f64; 2],
        upper: [f64; 2],
    ) -> QpStep<'a> {
        QpStep {
            hessian: b,
            gradient: c,
            slacks: g,
            jacobian: j,
            step_lower: DVector::from_row_slice(&lower),
            step_upper: DVector::from_row_slice(&upper),
        }
    }

    fn close(a: &DVector<f64>, b: &[f64]) -> bool {
        (a - DVector::from_row_slice(b)).amax() < TOL
    }

    #[test]
    fn a_strictly_convex_qp_reaches_its_hand_solved_kkt_point() {
        // KKT of the example: B d + c - J' lambda = 0 gives d = (1 - lambda/2, 2 - lambda/2);
        // the constraint active, d1 + d2 = 1, gives lambda = 2 > 0 and d = (0, 1).
        let data = example();
        let s = step(&data, [-10.0; 2], [10.0; 2])
            .solve(1e6)
            .expect("solved");
        assert!(!s.elastic);
        assert_eq!(s.qps, 1);
        assert!(close(&s.step, &[0.0, 1.0]), "{}", s.step);
        assert!(close(&s.multipliers, &[2.0]), "{}", s.multipliers);
        assert!(close(&s.bound_multipliers.0, &[0.0, 0.0]));
        assert!(close(&s.bound_multipliers.1, &[0.0, 0.0]));
    }

    #[test]
    fn a_step_limit_takes_its_multiplier() {
        // With d2 <= 0.5 as well: d2 = 0.5 and the constraint make d1 = 0.5; stationarity in
        // d1, 2 d1 - 2 + lambda = 0, gives lambda = 1, and in d2, 2 d2 - 4 + lambda + mu = 0,
        // the upper limit's mu = 2.
        let data = example();
        let s = step(&data, [-10.0; 2], [10.0, 0.5])
            .solve(1e6)
            .expect("solved");
        assert!(!s.elastic);
        assert!(close(&s.step, &[0.5, 0.5]), "{}", s.step);
        assert!(close(&s.multipliers, &[1.0]), "{}", s.multipliers);
        assert!(close(&s.bound_multipliers.0, &[0.0, 0.0]));
        assert!(
            close(&s.bound_multipliers.1, &[0.0, 2.0]),
            "{:?}",
            s.bound_multipliers
        );
    }

    #[test]
    fn an_inconsistent_linearisation_is_solved_in_elastic_form() {
        // d1 >= 1 and d1 <= -1 cannot both hold: the QP is infeasible (the dual method proves
        // it) and the elastic form `+ rho (t1 + t2)` is solved instead. For |d1| < 1 both slacks
        // t1 = 1 - d1, t2 = 1 + d1 are positive, so both rows carry lambda = rho and
        // stationarity in d1, 2 d1 + 0.5 - lambda1 + lambda2 = 0, gives d1 = -0.25.
        let data = (
            DMatrix::identity(2, 2) * 2.0,
            DVector::from_vec(vec![0.5, 0.0]),
            DVector::from_vec(vec![-1.0, -1.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 0.0]),
        );
        let s = step(&data, [-10.0; 2], [10.0; 2])
            .solve(10.0)
            .expect("elastic");
        assert!(s.elastic);
        assert_eq!(s.qps, 2);
        assert!(close(&s.step, &[-0.25, 0.0]), "{}", s.step);
        assert!(close(&s.multipliers, &[10.0, 10.0]), "{}", s.multipliers);
    }

    #[test]
    fn empty_step_limits_fail_as_primal_infeasible() {
        // lower > upper in d1: neither form has a feasible point.
        let data = example();
        let e = step(&data, [1.0, -10.0], [-1.0, 10.0])
            .solve(1e6)
            .expect_err("no point");
        assert!(
            matches!(e, QpError::Failed(SolverStatus::PrimalInfeasible)),
            "{e}"
        );
    }

    #[test]
    fn an_unbounded_qp_fails_as_dual_infeasible() {
        // min -z s.t. -z <= 0: z grows without end, which Clarabel certifies.
        let (p, a) = (DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, -1.0));
        let e = solve(&p, &[-1.0], &a, &[0.0]).expect_err("unbounded");
        assert!(
            matches!(
                e,
                QpError::Failed(SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible)
            ),
            "{e}"
        );
    }

    #[test]
    fn the_iteration_limit_fails_as_max_iterations() {
        // The example needs several interior-point iterations; one is not enough.
        let (b, c, _, _) = example();
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let mut one = settings(1e-11).expect("settings");
        one.max_iter = 1;
        let e = solve_with(&b, c.as_slice(), &a, &[1.0], one).expect_err("stopped");
        assert!(
            matches!(e, QpError::Failed(SolverStatus::MaxIterations)),
            "{e}"
        );
    }

    #[test]
    fn every_clarabel_status_has_its_outcome() {
        let (x, z) = ([1.0], [2.0]);
        let solved = Outcome::Solved(vec![1.0], vec![2.0]);
        for status in [SolverStatus::Solved, SolverStatus::AlmostSolved] {
            assert_eq!(outcome(status, &x, &z).expect("solution"), solved);
        }
        for status in [
            SolverStatus::PrimalInfeasible,
            SolverStatus::AlmostPrimalInfeasible,
        ] {
            assert_eq!(
                outcome(status, &x, &z).expect("infeasible"),
                Outcome::Infeasible
            );
        }
        for status in [
            SolverStatus::Unsolved,
            SolverStatus::DualInfeasible,
            SolverStatus::AlmostDualInfeasible,
            SolverStatus::MaxIterations,
            SolverStatus::MaxTime,
            SolverStatus::NumericalError,
            SolverStatus::InsufficientProgress,
            SolverStatus::CallbackTerminated,
        ] {
            let e = outcome(status, &x, &z).expect_err("a failure");
            assert!(matches!(e, QpError::Failed(s) if s == status), "{e}");
        }
    }

    #[test]
    fn a_set_up_error_keeps_clarabels_error_as_its_source() {
        // q has two entries for a 1x1 P: Clarabel refuses the dimensions.
        let (p, a) = (DMatrix::identity(1, 1), DMatrix::from_element(1, 1, 1.0));
        let e = solve(&p, &[1.0, 2.0], &a, &[1.0]).expect_err("bad dimensions");
        assert!(
            matches!(e, QpError::Setup(SolverError::BadInputData(_))),
            "{e}"
        );
        let source = std::error::Error::source(&e).expect("a source");
        assert!(e.to_string().ends_with(&source.to_string()), "{e}");
    }
}
