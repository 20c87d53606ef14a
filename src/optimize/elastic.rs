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
use super::qp::{QpError, QpSolution, QpStep};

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
    /// Solves the elastic form with the penalty `penalty`; `a`, `b` are the QP's own rows
    /// (of [`rows`](QpStep::rows)), which Clarabel's fallback extends.
    pub(super) fn solve_elastic(
        &self,
        a: &DMatrix<f64>,
        b: &[f64],
        penalty: f64,
    ) -> Result<QpSolution, QpError> {
        match self.solve_elastic_by_dual(penalty) {
            Some(s) => Ok(s),
            None => self.solve_elastic_by_clarabel(a, b, penalty),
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
        let n = self.gradient.len();
        let (ml, mu) = &s.bound_multipliers;
        Some(QpSolution {
            step: s.step.rows(0, n).into_owned(),
            multipliers: s.multipliers,
            bound_multipliers: (ml.rows(0, n).into_owned(), mu.rows(0, n).into_owned()),
            elastic: true,
            qps: 2,
        })
    }
}
