//! The design problem as a smooth nonlinear program in the logarithms of the free design
//! variables: maximise the speed subject to scaled constraints `g_i(x) >= 0` and a box.

use nalgebra::{DMatrix, DVector};
use num_dual::{Derivative, Dual2SVec64, DualNum, DualSVec64};

use crate::constraints::{self, Constraint};
use crate::model::{Design, Variable};
use crate::problem::{Bounds, Problem};

/// What the program maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// The average speed `v` (the formula's, negative without net motion).
    Speed,
    /// The roughness tolerance `mu_max` (for the Pareto front's most tolerant anchor).
    MuMax,
}

/// The problem in log variables.
#[derive(Debug, Clone)]
pub struct Nlp<'a> {
    /// What is maximised (the `objective` of [`Values`] and its derivatives).
    pub objective: Objective,
    /// The problem (its constraints may carry an extra roughness tolerance).
    pub problem: &'a Problem,
    /// The variables that move, in [`Variable::ALL`] order.
    pub free: Vec<Variable>,
    /// `ln` of every variable; fixed ones stay at their value.
    pub base: [f64; 7],
    /// Lower ends of the free variables, `ln`.
    pub lower: DVector<f64>,
    /// Upper ends of the free variables, `ln`.
    pub upper: DVector<f64>,
    /// The constraints, in order.
    pub constraints: Vec<Constraint>,
    /// Each variable's range as the file gives it, so that a fixed value or a bound comes
    /// back exactly (`exp(ln x)` need not be `x`).
    ranges: [Option<(f64, f64)>; 7],
}

/// Values at a point: the objective and the constraint slacks.
#[derive(Debug, Clone)]
pub struct Values {
    /// What the program maximises ([`Nlp::objective`]): the formula's `v` (negative
    /// without net motion), m/s, or `mu_max`.
    pub objective: f64,
    /// Scaled slacks `g_i`.
    pub slacks: DVector<f64>,
}

/// First derivatives at a point, in the free log variables.
#[derive(Debug, Clone)]
pub struct FirstOrder {
    /// Values.
    pub values: Values,
    /// The objective's gradient.
    pub objective_gradient: DVector<f64>,
    /// `d g_i / d x`, one row per constraint.
    pub jacobian: DMatrix<f64>,
}

/// Second derivatives at a point.
#[derive(Debug, Clone)]
pub struct SecondOrder {
    /// Values and first derivatives.
    pub first: FirstOrder,
    /// The objective's Hessian.
    pub objective_hessian: DMatrix<f64>,
    /// Hessian of each `g_i`.
    pub slack_hessians: Vec<DMatrix<f64>>,
}

impl<'a> Nlp<'a> {
    /// The program of a problem with bounds.
    pub fn new(problem: &'a Problem, bounds: &Bounds) -> Self {
        let mut base = [0.0; 7];
        let mut ranges = [None; 7];
        let mut free = Vec::new();
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for v in Variable::ALL {
            if let Some(r) = bounds.get(v) {
                base[v.index()] = r.low.ln();
                ranges[v.index()] = Some((r.low, r.high));
                if !r.is_fixed() {
                    free.push(v);
                    lo.push(r.low.ln());
                    hi.push(r.high.ln());
                }
            }
        }
        Nlp {
            objective: Objective::Speed,
            problem,
            free,
            base,
            lower: DVector::from_vec(lo),
            upper: DVector::from_vec(hi),
            constraints: constraints::imposed(problem),
            ranges,
        }
    }

    /// Number of free variables.
    pub fn dim(&self) -> usize {
        self.free.len()
    }

    /// The physical design at a point.
    pub fn design(&self, x: &DVector<f64>) -> Design<f64> {
        let mut a = self.base;
        for (i, v) in self.free.iter().enumerate() {
            a[v.index()] = x[i];
        }
        let mut d = a.map(f64::exp);
        // a fixed variable, or a free one on a bound, is exactly the file's value
        for (k, range) in self.ranges.iter().enumerate() {
            match (range, self.free.iter().position(|v| v.index() == k)) {
                (Some((low, _)), None) => d[k] = *low,
                (Some((low, _)), Some(i)) if x[i] <= self.lower[i] => d[k] = *low,
                (Some((_, high)), Some(i)) if x[i] >= self.upper[i] => d[k] = *high,
                _ => {}
            }
        }
        Design::from_array(d)
    }

    /// The point of a design (its free variables' logarithms).
    pub fn point(&self, design: &Design<f64>) -> DVector<f64> {
        DVector::from_iterator(self.dim(), self.free.iter().map(|v| design.get(*v).ln()))
    }

    /// The objective and the slacks with any number type, from the full vector of `ln`
    /// values.
    fn functions<T: DualNum<Primitive = f64> + Copy>(&self, logs: [T; 7]) -> (T, Vec<T>) {
        let design = Design::from_array(logs.map(|l| l.exp()));
        let perf = self.problem.model.evaluate(&design, self.problem.friction);
        let slacks = self
            .constraints
            .iter()
            .map(|c| c.slack_at(self.problem, &design, &perf))
            .collect();
        let objective = match self.objective {
            Objective::Speed => perf.speed_formula,
            Objective::MuMax => perf.mu_max,
        };
        (objective, slacks)
    }

    /// Values only.
    pub fn values(&self, x: &DVector<f64>) -> Values {
        let mut logs = self.base;
        for (i, v) in self.free.iter().enumerate() {
            logs[v.index()] = x[i];
        }
        let (objective, slacks) = self.functions(logs);
        Values {
            objective,
            slacks: DVector::from_vec(slacks),
        }
    }

    /// Values and exact gradients (forward-mode dual numbers).
    pub fn first_order(&self, x: &DVector<f64>) -> FirstOrder {
        let mut logs: [DualSVec64<7>; 7] = self.base.map(DualSVec64::from_re);
        for (i, v) in self.free.iter().enumerate() {
            let mut d = DualSVec64::from_re(x[i]);
            d.eps = Derivative::derivative_generic(
                nalgebra::Const::<7>,
                nalgebra::Const::<1>,
                v.index(),
            );
            logs[v.index()] = d;
        }
        let (objective, slacks) = self.functions(logs);
        let grad = |d: &DualSVec64<7>| {
            let full = d
                .eps
                .unwrap_generic(nalgebra::Const::<7>, nalgebra::Const::<1>);
            DVector::from_iterator(self.dim(), self.free.iter().map(|v| full[v.index()]))
        };
        let mut jacobian = DMatrix::zeros(slacks.len(), self.dim());
        for (r, s) in slacks.iter().enumerate() {
            jacobian.set_row(r, &grad(s).transpose());
        }
        FirstOrder {
            values: Values {
                objective: objective.re,
                slacks: DVector::from_iterator(slacks.len(), slacks.iter().map(|s| s.re)),
            },
            objective_gradient: grad(&objective),
            jacobian,
        }
    }

    /// Values, gradients and Hessians (second-order dual numbers).
    pub fn second_order(&self, x: &DVector<f64>) -> SecondOrder {
        let mut logs: [Dual2SVec64<7>; 7] = self.base.map(Dual2SVec64::from_re);
        for (i, v) in self.free.iter().enumerate() {
            let mut d = Dual2SVec64::from_re(x[i]);
            d.v1 = Derivative::derivative_generic(
                nalgebra::Const::<1>,
                nalgebra::Const::<7>,
                v.index(),
            );
            logs[v.index()] = d;
        }
        let (objective, slacks) = self.functions(logs);
        let n = self.dim();
        let grad = |d: &Dual2SVec64<7>| {
            let full =
                d.v1.unwrap_generic(nalgebra::Const::<1>, nalgebra::Const::<7>);
            DVector::from_iterator(n, self.free.iter().map(|v| full[v.index()]))
        };
        let hess = |d: &Dual2SVec64<7>| {
            let full =
                d.v2.unwrap_generic(nalgebra::Const::<7>, nalgebra::Const::<7>);
            DMatrix::from_fn(n, n, |i, j| {
                full[(self.free[i].index(), self.free[j].index())]
            })
        };
        let mut jacobian = DMatrix::zeros(slacks.len(), n);
        for (r, s) in slacks.iter().enumerate() {
            jacobian.set_row(r, &grad(s).transpose());
        }
        SecondOrder {
            first: FirstOrder {
                values: Values {
                    objective: objective.re,
                    slacks: DVector::from_iterator(slacks.len(), slacks.iter().map(|s| s.re)),
                },
                objective_gradient: grad(&objective),
                jacobian,
            },
            objective_hessian: hess(&objective),
            slack_hessians: slacks.iter().map(hess).collect(),
        }
    }

    /// The largest constraint violation at a point.
    pub fn worst_violation(values: &Values) -> f64 {
        values.slacks.iter().fold(0.0f64, |m, &s| m.max(-s))
    }
}
