//! The SQP sub-step: a convex QP solved by Clarabel, with an elastic fallback when the
//! linearised constraints are inconsistent.
//!
//! The step `d` solves
//! `min 1/2 d'Bd + c'd  s.t.  g + J d >= 0,  lo <= d <= hi`
//! and the elastic form adds slacks `t >= 0` to the linearised constraints with the penalty
//! `rho * sum t`, which is always feasible.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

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
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QpError {
    /// Clarabel refused the data (dimensions, settings).
    #[error("QP set-up failed: {0}")]
    Setup(String),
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

enum Outcome {
    Solved(Vec<f64>, Vec<f64>),
    Infeasible,
}

/// Solves `min 1/2 z'Pz + q'z s.t. Az <= b` and maps Clarabel's status: first to tight
/// tolerances (the SQP's last steps need them), then, if Clarabel stalls there, to its
/// default ones.
fn solve(p: &DMatrix<f64>, q: &[f64], a: &DMatrix<f64>, b: &[f64]) -> Result<Outcome, QpError> {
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
    let settings = DefaultSettingsBuilder::default()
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
        .map_err(|e| QpError::Setup(e.to_string()))?;
    let cones = [SupportedConeT::NonnegativeConeT(b.len())];
    let mut solver = DefaultSolver::new(&csc(p, true), q, &csc(a, false), b, &cones, settings)
        .map_err(|e| QpError::Setup(e.to_string()))?;
    solver.solve();
    let s = &solver.solution;
    match s.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Ok(Outcome::Solved(s.x.clone(), s.z.clone()))
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(Outcome::Infeasible)
        }
        other => Err(QpError::Failed(other)),
    }
}

impl QpStep<'_> {
    /// Solves the sub-problem; falls back to the elastic form with penalty `elastic_penalty`
    /// when the linearisation is inconsistent within the step limits.
    pub fn solve(&self, elastic_penalty: f64) -> Result<QpSolution, QpError> {
        let n = self.gradient.len();
        let m = self.slacks.len();
        // rows: -J d <= g (m), d <= hi (n), -d <= -lo (n)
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
        if let Outcome::Solved(x, z) = solve(self.hessian, self.gradient.as_slice(), &a, &b)? {
            return Ok(self.unpack(&x, &z, false, 1));
        }
        // Elastic: variables (d, t); -J d - t <= g, -t <= 0, the step limits.
        let mut p = DMatrix::zeros(n + m, n + m);
        p.view_mut((0, 0), (n, n)).copy_from(self.hessian);
        let mut q = vec![elastic_penalty; n + m];
        q[..n].copy_from_slice(self.gradient.as_slice());
        let mut ae = DMatrix::zeros(2 * m + 2 * n, n + m);
        let mut be = vec![0.0; 2 * m + 2 * n];
        ae.view_mut((0, 0), (m + 2 * n, n)).copy_from(&a);
        be[..m + 2 * n].copy_from_slice(&b);
        for i in 0..m {
            ae[(i, n + i)] = -1.0;
            ae[(m + 2 * n + i, n + i)] = -1.0;
        }
        match solve(&p, &q, &ae, &be)? {
            Outcome::Solved(x, z) => Ok(self.unpack(&x[..n], &z, true, 2)),
            // The elastic form is feasible by construction; only empty step limits fail.
            Outcome::Infeasible => Err(QpError::Failed(SolverStatus::PrimalInfeasible)),
        }
    }

    fn unpack(&self, x: &[f64], z: &[f64], elastic: bool, qps: usize) -> QpSolution {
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
