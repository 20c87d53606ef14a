//! The KKT certificate of a design, recomputed from the model at that design: the active
//! constraints and bounds, their multipliers by non-negative least squares on the exact
//! gradients, and the residual.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::nlp::{FirstOrder, Nlp};
use crate::constraints::ConstraintKind;
use crate::model::Variable;

pub use super::active::CERTIFICATE_SLACK as ACTIVE_SLACK;

/// One constraint in the certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintCertificate {
    /// Which constraint.
    pub kind: ConstraintKind,
    /// Value, SI.
    pub value: f64,
    /// Limit, SI.
    pub limit: f64,
    /// Scaled slack.
    pub slack: f64,
    /// Slack below [`ACTIVE_SLACK`].
    pub active: bool,
    /// Multiplier in speed units (m/s per unit of scaled slack).
    pub multiplier: f64,
    /// Speed gained per unit the limit is relaxed (raised for an upper limit, lowered for a
    /// lower one), m/s per unit of the limit.
    pub shadow_price: f64,
}

/// Which end of a variable's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum End {
    /// The lower end.
    Lower,
    /// The upper end.
    Upper,
}

/// One free variable's bounds in the certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundCertificate {
    /// The variable.
    pub variable: Variable,
    /// Lower end, SI.
    pub low: f64,
    /// Upper end, SI.
    pub high: f64,
    /// The value, SI.
    pub value: f64,
    /// The end it sits on, if any.
    pub active: Option<End>,
    /// Multiplier in speed units.
    pub multiplier: f64,
    /// Speed gained per unit the active end is relaxed, m/s per SI unit of the variable.
    pub shadow_price: f64,
}

/// The certificate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Certificate {
    /// The objective at the design: the formula's speed, m/s (or `mu_max` under
    /// [`Objective::MuMax`](super::nlp::Objective::MuMax)).
    pub objective: f64,
    /// Every constraint.
    pub constraints: Vec<ConstraintCertificate>,
    /// Every free variable.
    pub bounds: Vec<BoundCertificate>,
    /// `|grad v + sum lambda grad g|_inf / v` in log variables.
    pub stationarity: f64,
    /// Largest scaled violation of a constraint or bound.
    pub violation: f64,
    /// Largest `lambda/v * slack`.
    pub complementarity: f64,
    /// The largest of the three.
    pub kkt_residual: f64,
}

impl Certificate {
    /// The names of the active constraints, then of the variables on a bound.
    pub fn active_names(&self) -> Vec<String> {
        let constraints = self
            .constraints
            .iter()
            .filter(|c| c.active)
            .map(|c| c.kind.name().to_string());
        let bounds = self
            .bounds
            .iter()
            .filter(|b| b.active.is_some())
            .map(|b| b.variable.key().to_string());
        constraints.chain(bounds).collect()
    }
}

/// Lawson-Hanson non-negative least squares: `min |A y - b|` with `y >= 0`.
pub fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let p = a.ncols();
    let mut y = DVector::zeros(p);
    let mut passive = vec![false; p];
    for _outer in 0..(3 * p + 3) {
        let w = a.transpose() * (b - a * &y);
        let candidate = (0..p)
            .filter(|&j| !passive[j] && w[j] > 1e-14 * (1.0 + w.amax()))
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = candidate else { break };
        passive[j] = true;
        for _inner in 0..(3 * p + 3) {
            let cols: Vec<usize> = (0..p).filter(|&j| passive[j]).collect();
            let sub = DMatrix::from_fn(a.nrows(), cols.len(), |r, c| a[(r, cols[c])]);
            let z = match sub.clone().svd(true, true).solve(b, 1e-14) {
                Ok(z) => z,
                Err(_) => return y,
            };
            if z.iter().all(|&v| v > 0.0) {
                for (c, &j) in cols.iter().enumerate() {
                    y[j] = z[c];
                }
                break;
            }
            let mut alpha = 1.0f64;
            for (c, &j) in cols.iter().enumerate() {
                if z[c] <= 0.0 {
                    alpha = alpha.min(y[j] / (y[j] - z[c]));
                }
            }
            for (c, &j) in cols.iter().enumerate() {
                y[j] += alpha * (z[c] - y[j]);
                if y[j] <= 1e-300 {
                    y[j] = 0.0;
                    passive[j] = false;
                }
            }
        }
    }
    y
}

/// The physical ends of the free variables, and a point's scaled distance from each.
struct Ends {
    low: DVector<f64>,
    high: DVector<f64>,
}

impl Ends {
    fn of(nlp: &Nlp) -> Self {
        Ends {
            low: nlp.lower.map(f64::exp),
            high: nlp.upper.map(f64::exp),
        }
    }

    /// `x/lower - 1` of variable `j` at point `x` (log variables).
    fn lower_slack(&self, x: &DVector<f64>, j: usize) -> f64 {
        x[j].exp() / self.low[j] - 1.0
    }

    /// `1 - x/upper` of variable `j`.
    fn upper_slack(&self, x: &DVector<f64>, j: usize) -> f64 {
        1.0 - x[j].exp() / self.high[j]
    }

    /// The slack of variable `j` from the end it is active at (0 where it is at neither).
    fn slack(&self, x: &DVector<f64>, j: usize, end: Option<End>) -> f64 {
        match end {
            Some(End::Lower) => self.lower_slack(x, j),
            Some(End::Upper) => self.upper_slack(x, j),
            None => 0.0,
        }
    }
}

/// The active constraints and bounds at a point, as columns of the stationarity system:
/// each active constraint's gradient, then `+e_j` for a variable at its lower end and
/// `-e_j` at its upper end.
struct ActiveColumns {
    /// The active constraints' indices.
    constraints: Vec<usize>,
    /// The variables on a bound, with the end.
    bounds: Vec<(usize, End)>,
    /// The columns, constraints first.
    columns: Vec<DVector<f64>>,
}

impl ActiveColumns {
    /// Everything whose slack is below [`ACTIVE_SLACK`] at `x`.
    fn at(f: &FirstOrder, x: &DVector<f64>, ends: &Ends) -> Self {
        let n = x.len();
        let slacks = &f.values.slacks;
        let constraints: Vec<usize> = (0..slacks.len())
            .filter(|&i| slacks[i] < ACTIVE_SLACK)
            .collect();
        let mut columns: Vec<DVector<f64>> = constraints
            .iter()
            .map(|&i| f.jacobian.row(i).transpose())
            .collect();
        let mut bounds = Vec::new();
        for j in 0..n {
            let end = if ends.lower_slack(x, j) < ACTIVE_SLACK {
                (End::Lower, 1.0)
            } else if ends.upper_slack(x, j) < ACTIVE_SLACK {
                (End::Upper, -1.0)
            } else {
                continue;
            };
            let mut e = DVector::zeros(n);
            e[j] = end.1;
            columns.push(e);
            bounds.push((j, end.0));
        }
        ActiveColumns {
            constraints,
            bounds,
            columns,
        }
    }

    /// The multipliers (for the objective divided by `scale`) by non-negative least
    /// squares, one per column.
    fn multipliers(&self, gradient: &DVector<f64>, scale: f64) -> DVector<f64> {
        if self.columns.is_empty() {
            return DVector::zeros(0);
        }
        let target = -gradient / scale;
        nnls(&DMatrix::from_columns(&self.columns), &target)
    }

    /// `|grad v / scale + sum lambda a|_inf`.
    fn stationarity(&self, gradient: &DVector<f64>, scale: f64, multipliers: &DVector<f64>) -> f64 {
        let mut residual = gradient / scale;
        for (c, col) in self.columns.iter().enumerate() {
            residual += col * multipliers[c];
        }
        if residual.is_empty() {
            0.0
        } else {
            residual.amax()
        }
    }
}

/// The certificate at point `x` of `nlp`.
pub fn certificate(nlp: &Nlp, x: &DVector<f64>) -> Certificate {
    let f = nlp.first_order(x);
    let objective = f.values.objective;
    let ends = Ends::of(nlp);
    let active = ActiveColumns::at(&f, x, &ends);
    let scale = objective.abs().max(1e-300);
    let multipliers = active.multipliers(&f.objective_gradient, scale);
    let stationarity = active.stationarity(&f.objective_gradient, scale, &multipliers);
    let mut violation = f.values.slacks.iter().fold(0.0f64, |m, &s| m.max(-s));
    for j in 0..x.len() {
        violation = violation
            .max(-ends.lower_slack(x, j))
            .max(-ends.upper_slack(x, j));
    }
    let (constraints, c_complementarity) =
        constraint_certificates(nlp, x, &f, &active, &multipliers);
    let (bounds, b_complementarity) =
        bound_certificates(nlp, (x, objective), &ends, &active, &multipliers);
    let complementarity = c_complementarity.max(b_complementarity);
    let kkt_residual = stationarity.max(violation).max(complementarity);
    Certificate {
        objective,
        constraints,
        bounds,
        stationarity,
        violation,
        complementarity,
        kkt_residual,
    }
}

/// Every constraint's certificate, and the largest `lambda/v * |slack|` among them.
fn constraint_certificates(
    nlp: &Nlp,
    x: &DVector<f64>,
    f: &FirstOrder,
    active: &ActiveColumns,
    multipliers: &DVector<f64>,
) -> (Vec<ConstraintCertificate>, f64) {
    let design = nlp.design(x);
    let perf = nlp.problem.model.evaluate(&design, nlp.problem.friction);
    let slacks = &f.values.slacks;
    let mut complementarity = 0.0f64;
    let mut out = Vec::new();
    for (i, c) in nlp.constraints.iter().enumerate() {
        let (value, limit) = c.value_and_limit(nlp.problem, &design, &perf);
        let m_scaled = active
            .constraints
            .iter()
            .position(|&a| a == i)
            .map_or(0.0, |a| multipliers[a]);
        complementarity = complementarity.max(m_scaled * slacks[i].abs());
        let multiplier = m_scaled * f.values.objective;
        out.push(ConstraintCertificate {
            kind: c.kind,
            value,
            limit,
            slack: slacks[i],
            active: slacks[i] < ACTIVE_SLACK,
            multiplier,
            shadow_price: multiplier / limit,
        });
    }
    (out, complementarity)
}

/// Every free variable's certificate at `x` (whose objective is `objective`), and the largest `lambda/v * |slack|` among them.
fn bound_certificates(
    nlp: &Nlp,
    (x, objective): (&DVector<f64>, f64),
    ends: &Ends,
    active: &ActiveColumns,
    multipliers: &DVector<f64>,
) -> (Vec<BoundCertificate>, f64) {
    let mut complementarity = 0.0f64;
    let mut out = Vec::new();
    for (j, &v) in nlp.free.iter().enumerate() {
        let pos = active.bounds.iter().position(|&(b, _)| b == j);
        let (end, m_scaled) = match pos {
            Some(p) => (
                Some(active.bounds[p].1),
                multipliers[active.constraints.len() + p],
            ),
            None => (None, 0.0),
        };
        let multiplier = m_scaled * objective;
        let at = match end {
            Some(End::Lower) => ends.low[j],
            Some(End::Upper) => ends.high[j],
            None => x[j].exp(),
        };
        complementarity = complementarity.max(m_scaled * ends.slack(x, j, end).abs());
        out.push(BoundCertificate {
            variable: v,
            low: ends.low[j],
            high: ends.high[j],
            value: x[j].exp(),
            active: end,
            multiplier,
            shadow_price: multiplier / at,
        });
    }
    (out, complementarity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nnls_sets_a_component_to_zero_where_least_squares_would_make_it_negative() {
        // A = [1 0; 1 1; 0 1], b = (2, 1, -1). Unconstrained least squares: A'A = [2 1; 1 2],
        // A'b = (3, 0), y = (2, -1). With y >= 0: y2 = 0 and y1 = a1'b/|a1|^2 = 3/2; its KKT
        // holds, w = A'(b - A y) = (0, -3/2) <= 0.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 0.0, 1.0]);
        let b = DVector::from_vec(vec![2.0, 1.0, -1.0]);
        let y = nnls(&a, &b);
        assert!((y[0] - 1.5).abs() < 1e-14, "{y}");
        assert_eq!(y[1], 0.0);
    }

    #[test]
    fn nnls_is_least_squares_when_that_is_non_negative() {
        // The same A with b = A (1, 2) = (1, 3, 2): the exact solution, residual zero.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 0.0, 1.0]);
        let b = DVector::from_vec(vec![1.0, 3.0, 2.0]);
        let y = nnls(&a, &b);
        assert!(
            (&y - DVector::from_vec(vec![1.0, 2.0])).amax() < 1e-14,
            "{y}"
        );
    }

    #[test]
    fn nnls_of_a_target_no_column_helps_is_zero() {
        // Every column makes a negative product with b = (-1, -1, -1): y = 0 is optimal.
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 1.0, 0.0, 1.0]);
        let y = nnls(&a, &DVector::from_element(3, -1.0));
        assert_eq!(y, DVector::zeros(2));
    }
}
