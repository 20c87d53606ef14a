//! The local phase after SQP: Newton's method on the KKT equations of the active set the SQP
//! found, which converges quadratically to the vertex or face where the optimum sits, so the
//! constraints hold to rounding and the KKT residual is at machine level.

use nalgebra::{DMatrix, DVector};

use super::active::ActiveSet;
use super::nlp::Nlp;

/// Newton on `grad v + J_A' lambda = 0` over the variables off their bounds, `g_A = 0`.
/// Returns the new point when it converges with the inactive constraints still met and
/// every multiplier non-negative; `None` otherwise (the caller keeps the SQP point).
pub fn polish(nlp: &Nlp, x0: &DVector<f64>, active: &ActiveSet) -> Option<DVector<f64>> {
    let n = x0.len();
    let mut x = x0.clone();
    for &j in &active.at_lower {
        x[j] = nlp.lower[j];
    }
    for &j in &active.at_upper {
        x[j] = nlp.upper[j];
    }
    let moving: Vec<usize> = (0..n)
        .filter(|j| !active.at_lower.contains(j) && !active.at_upper.contains(j))
        .collect();
    let a = &active.constraints;
    let (k, m) = (moving.len(), a.len());
    if k + m == 0 {
        return Some(x);
    }
    if m > k {
        return None;
    }
    // lambda for the scaled objective v/scale, so the system is order one.
    let scale = nlp.first_order(&x).objective_gradient.amax().max(1e-300);
    let mut lambda: DVector<f64> = DVector::zeros(m);
    for iteration in 0..30 {
        let so = nlp.second_order(&x);
        let f = &so.first;
        let mut hl = &so.objective_hessian / scale;
        let mut r: DVector<f64> = DVector::zeros(k + m);
        for (ii, &j) in moving.iter().enumerate() {
            r[ii] = f.objective_gradient[j] / scale;
        }
        for (ai, &c) in a.iter().enumerate() {
            hl += &so.slack_hessians[c] * lambda[ai];
            for (ii, &j) in moving.iter().enumerate() {
                r[ii] += lambda[ai] * f.jacobian[(c, j)];
            }
            r[k + ai] = f.values.slacks[c];
        }
        if r.amax() < 1e-15 || (iteration > 0 && r.amax() < 1e-13 && iteration > 8) {
            break;
        }
        let mut kkt: DMatrix<f64> = DMatrix::zeros(k + m, k + m);
        for (ii, &i) in moving.iter().enumerate() {
            for (jj, &j) in moving.iter().enumerate() {
                kkt[(ii, jj)] = hl[(i, j)];
            }
            for (ai, &c) in a.iter().enumerate() {
                kkt[(ii, k + ai)] = f.jacobian[(c, i)];
                kkt[(k + ai, ii)] = f.jacobian[(c, i)];
            }
        }
        let step = kkt.lu().solve(&(-r))?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        for (ii, &j) in moving.iter().enumerate() {
            x[j] += step[ii].clamp(-0.5, 0.5);
        }
        for ai in 0..m {
            lambda[ai] += step[k + ai];
        }
        if iteration == 29 {
            return None;
        }
    }
    // Accept only a true KKT point of this active set.
    let f = nlp.first_order(&x);
    let inside = (0..n).all(|j| x[j] >= nlp.lower[j] - 1e-14 && x[j] <= nlp.upper[j] + 1e-14);
    let feasible = f.values.slacks.iter().all(|&s| s >= -1e-13);
    let signs = lambda.iter().all(|&l| l >= -1e-10);
    let moved = (&x - x0).amax() < 0.1;
    (inside && feasible && signs && moved)
        .then_some(x.map(|v| v))
        .map(|mut x| {
            for j in 0..n {
                x[j] = x[j].clamp(nlp.lower[j], nlp.upper[j]);
            }
            x
        })
}
