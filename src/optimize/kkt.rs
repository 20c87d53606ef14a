//! The KKT certificate of a design, recomputed from the model at that design: the active
//! constraints and bounds, their multipliers by non-negative least squares on the exact
//! gradients, and the residual.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::nlp::Nlp;
use crate::constraints::{self, ConstraintKind};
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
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
    /// The formula's speed at the design, m/s.
    pub speed: f64,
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

/// The certificate at point `x` of `nlp`.
pub fn certificate(nlp: &Nlp, x: &DVector<f64>) -> Certificate {
    let f = nlp.first_order(x);
    let n = x.len();
    let design = nlp.design(x);
    let perf = nlp.problem.model.evaluate(&design, nlp.problem.friction);
    let speed = f.values.speed;
    let slacks = &f.values.slacks;
    let active_c: Vec<usize> = (0..slacks.len())
        .filter(|&i| slacks[i] < ACTIVE_SLACK)
        .collect();
    let phys = |j: usize| x[j].exp();
    let (lo, hi) = (nlp.lower.map(f64::exp), nlp.upper.map(f64::exp));
    let lower_slack = |j: usize| phys(j) / lo[j] - 1.0;
    let upper_slack = |j: usize| 1.0 - phys(j) / hi[j];
    let mut columns: Vec<DVector<f64>> = active_c
        .iter()
        .map(|&i| f.jacobian.row(i).transpose())
        .collect();
    let mut bound_cols = Vec::new();
    for j in 0..n {
        if lower_slack(j) < ACTIVE_SLACK {
            let mut e = DVector::zeros(n);
            e[j] = 1.0;
            columns.push(e);
            bound_cols.push((j, End::Lower));
        } else if upper_slack(j) < ACTIVE_SLACK {
            let mut e = DVector::zeros(n);
            e[j] = -1.0;
            columns.push(e);
            bound_cols.push((j, End::Upper));
        }
    }
    let scale = speed.abs().max(1e-300);
    let target = -&f.speed_gradient / scale;
    let multipliers = if columns.is_empty() {
        DVector::zeros(0)
    } else {
        let a = DMatrix::from_columns(&columns);
        nnls(&a, &target)
    };
    let mut residual = &f.speed_gradient / scale;
    for (c, col) in columns.iter().enumerate() {
        residual += col * multipliers[c];
    }
    let stationarity = if residual.is_empty() {
        0.0
    } else {
        residual.amax()
    };
    let mut violation = slacks.iter().fold(0.0f64, |m, &s| m.max(-s));
    for j in 0..n {
        violation = violation.max(-lower_slack(j)).max(-upper_slack(j));
    }
    let mut complementarity = 0.0f64;
    let mut constraints_out = Vec::new();
    for (i, &kind) in nlp.kinds.iter().enumerate() {
        let (value, limit) = constraints::value_and_limit(kind, nlp.problem, &design, &perf);
        let m_scaled = active_c
            .iter()
            .position(|&c| c == i)
            .map_or(0.0, |c| multipliers[c]);
        complementarity = complementarity.max(m_scaled * slacks[i].abs());
        let multiplier = m_scaled * speed;
        constraints_out.push(ConstraintCertificate {
            kind,
            value,
            limit,
            slack: slacks[i],
            active: slacks[i] < ACTIVE_SLACK,
            multiplier,
            shadow_price: multiplier / limit,
        });
    }
    let mut bounds_out = Vec::new();
    for (j, &v) in nlp.free.iter().enumerate() {
        let pos = bound_cols.iter().position(|&(b, _)| b == j);
        let (active, m_scaled) = match pos {
            Some(p) => (Some(bound_cols[p].1), multipliers[active_c.len() + p]),
            None => (None, 0.0),
        };
        let multiplier = m_scaled * speed;
        let at = match active {
            Some(End::Lower) => lo[j],
            Some(End::Upper) => hi[j],
            None => phys(j),
        };
        let s = match active {
            Some(End::Lower) => lower_slack(j),
            Some(End::Upper) => upper_slack(j),
            None => 0.0,
        };
        complementarity = complementarity.max(m_scaled * s.abs());
        bounds_out.push(BoundCertificate {
            variable: v,
            low: lo[j],
            high: hi[j],
            value: phys(j),
            active,
            multiplier,
            shadow_price: multiplier / at,
        });
    }
    let kkt_residual = stationarity.max(violation).max(complementarity);
    Certificate {
        speed,
        constraints: constraints_out,
        bounds: bounds_out,
        stationarity,
        violation,
        complementarity,
        kkt_residual,
    }
}
