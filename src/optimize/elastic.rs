//! The elastic form of a sub-step whose linearised constraints cannot all hold within the
//! step limits (elastic mode, as in SNOPT): slacks `t >= 0` relax the linearised
//! constraints, `g + J d + t >= 0`, at the cost `penalty * sum t`, which is always feasible
//! and, with a penalty above the multipliers, gives the QP's own step when that exists.
//!
//! The form has no curvature along `t`, which the dual method ([`dual`]) needs, so the
//! dual method finds the active set of the form with the small curvature `1e-6 * penalty`
//! on each `t` (`REGULARISATION`), and the exact form is then solved on that set (corrected
//! where it differs) as one linear KKT solve. Clarabel solves the exact form where that
//! fails.

use nalgebra::{DMatrix, DVector};

use super::dual::{self, DualEnd};
use clarabel::solver::SolverStatus;

use super::qp::{self, Outcome, QpError, QpSolution, QpStep};

/// The curvature on each elastic variable, relative to the penalty, in the form whose
/// active set the dual method finds: its unconstrained minimum, where the method starts,
/// is then `t = -1e6` whatever the penalty.
const REGULARISATION: f64 = 1e-6;

/// The elastic form's data in the variables `(d, t)`.
struct ElasticForm {
    hessian: DMatrix<f64>,
    regularised: DMatrix<f64>,
    gradient: DVector<f64>,
    jacobian: DMatrix<f64>,
    step_lower: DVector<f64>,
    step_upper: DVector<f64>,
}

impl ElasticForm {
    fn new(step: &QpStep, penalty: f64) -> Self {
        let n = step.gradient.len();
        let m = step.slacks.len();
        let mut hessian = DMatrix::zeros(n + m, n + m);
        hessian.view_mut((0, 0), (n, n)).copy_from(step.hessian);
        let mut regularised = DMatrix::identity(n + m, n + m) * (REGULARISATION * penalty);
        regularised.view_mut((0, 0), (n, n)).copy_from(step.hessian);
        let mut jacobian = DMatrix::zeros(m, n + m);
        jacobian.view_mut((0, 0), (m, n)).copy_from(step.jacobian);
        jacobian.view_mut((0, n), (m, m)).fill_with_identity();
        let extend =
            |v: &DVector<f64>, t: f64| DVector::from_fn(n + m, |i, _| v.get(i).map_or(t, |x| *x));
        ElasticForm {
            hessian,
            regularised,
            gradient: extend(step.gradient, penalty),
            jacobian,
            step_lower: extend(&step.step_lower, 0.0),
            step_upper: extend(&step.step_upper, f64::INFINITY),
        }
    }

    /// The form as a QP sub-step with the Hessian `hessian` (exact or regularised).
    fn step<'a>(&'a self, hessian: &'a DMatrix<f64>, slacks: &'a DVector<f64>) -> QpStep<'a> {
        QpStep {
            hessian,
            gradient: &self.gradient,
            slacks,
            jacobian: &self.jacobian,
            step_lower: self.step_lower.clone(),
            step_upper: self.step_upper.clone(),
        }
    }
}

impl QpStep<'_> {
    /// Solves the elastic form with the penalty `penalty`.
    pub(super) fn solve_elastic(&self, penalty: f64) -> Result<QpSolution, QpError> {
        match self.solve_elastic_by_dual(penalty) {
            Some(s) => Ok(s),
            None => self.solve_elastic_by_clarabel(penalty),
        }
    }

    /// The exact elastic form by Clarabel: its rows, but for the slacks' upper limits, which
    /// do not exist.
    pub(super) fn solve_elastic_by_clarabel(&self, penalty: f64) -> Result<QpSolution, QpError> {
        let form = ElasticForm::new(self, penalty);
        let exact = form.step(&form.hessian, self.slacks);
        let (a, b) = exact.rows();
        let kept: Vec<usize> = (0..b.len()).filter(|&i| b[i].is_finite()).collect();
        let a_kept = DMatrix::from_fn(kept.len(), a.ncols(), |r, c| a[(kept[r], c)]);
        let b_kept: Vec<f64> = kept.iter().map(|&i| b[i]).collect();
        match qp::solve(&form.hessian, form.gradient.as_slice(), &a_kept, &b_kept)? {
            Outcome::Solved(x, z_kept) => {
                let mut z = vec![0.0; b.len()];
                kept.iter().zip(z_kept).for_each(|(&i, zi)| z[i] = zi);
                Ok(self.of_elastic(exact.unpack(&x, &z, true, 2)))
            }
            // The elastic form is feasible by construction; only empty step limits fail.
            Outcome::Infeasible => Err(QpError::Failed(SolverStatus::PrimalInfeasible)),
        }
    }

    /// The elastic form's solution `s` as this step's: the step and its limits' multipliers
    /// without the slacks.
    fn of_elastic(&self, s: QpSolution) -> QpSolution {
        let n = self.gradient.len();
        let (ml, mu) = &s.bound_multipliers;
        QpSolution {
            step: s.step.rows(0, n).into_owned(),
            bound_multipliers: (ml.rows(0, n).into_owned(), mu.rows(0, n).into_owned()),
            multipliers: s.multipliers,
            elastic: true,
            qps: 2,
        }
    }

    /// The elastic form by the dual method on the regularised form, then on its active set;
    /// `None` where either step fails.
    pub(super) fn solve_elastic_by_dual(&self, penalty: f64) -> Option<QpSolution> {
        let form = ElasticForm::new(self, penalty);
        let exact = form.step(&form.hessian, self.slacks);
        let (ae, be) = exact.rows();
        let DualEnd::Solved(held) = dual::solve(&form.regularised, &form.gradient, &ae, &be) else {
            return None;
        };
        let s = exact.solve_near(&exact.held_set(&held))?;
        Some(self.of_elastic(s))
    }
}
