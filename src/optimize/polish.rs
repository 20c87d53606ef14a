//! The local phase after SQP: Newton's method on the KKT equations of the active set the SQP
//! found, which converges quadratically to the vertex or face where the optimum sits, so the
//! constraints hold to rounding and the KKT residual is at machine level.

use nalgebra::{DMatrix, DVector};

use super::active::ActiveSet;
use super::nlp::{FirstOrder, Nlp, SecondOrder};

/// Newton on `grad v + J_A' lambda = 0` over the variables off their bounds, `g_A = 0`.
/// Returns the new point when it converges with the inactive constraints still met and
/// every multiplier non-negative; `None` otherwise (the caller keeps the SQP point).
pub fn polish(nlp: &Nlp, x0: &DVector<f64>, active: &ActiveSet) -> Option<DVector<f64>> {
    let mut x = x0.clone();
    for &j in &active.at_lower {
        x[j] = nlp.lower[j];
    }
    for &j in &active.at_upper {
        x[j] = nlp.upper[j];
    }
    let moving: Vec<usize> = (0..x0.len())
        .filter(|j| !active.at_lower.contains(j) && !active.at_upper.contains(j))
        .collect();
    let (k, m) = (moving.len(), active.constraints.len());
    if k + m == 0 {
        return Some(x);
    }
    if m > k {
        return None;
    }
    let newton = Newton {
        moving,
        held: &active.constraints,
        // lambda for the scaled objective v/scale, so the system is order one.
        scale: nlp.first_order(&x).objective_gradient.amax().max(1e-300),
    };
    let mut lambda: DVector<f64> = DVector::zeros(m);
    for iteration in 0..30 {
        let so = nlp.second_order(&x);
        let (hl, r) = newton.residual(&so, &lambda);
        if r.amax() < 1e-15 || (iteration > 0 && r.amax() < 1e-13 && iteration > 8) {
            break;
        }
        let step = newton.matrix(&hl, &so.first).lu().solve(&(-r))?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        for (ii, &j) in newton.moving.iter().enumerate() {
            x[j] += step[ii].clamp(-0.5, 0.5);
        }
        for ai in 0..m {
            lambda[ai] += step[k + ai];
        }
        if iteration == 29 {
            return None;
        }
    }
    accepted(nlp, x0, x, &lambda)
}

/// The Newton system of one active set: the variables that move, the constraints held.
struct Newton<'a> {
    moving: Vec<usize>,
    held: &'a [usize],
    scale: f64,
}

impl Newton<'_> {
    /// The Lagrangian's Hessian `H v/scale + sum lambda H g` and the residual
    /// `(grad v/scale + J_A' lambda on the moving variables, g_A)`.
    fn residual(&self, so: &SecondOrder, lambda: &DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
        let f = &so.first;
        let (k, m) = (self.moving.len(), self.held.len());
        let mut hl = &so.objective_hessian / self.scale;
        let mut r: DVector<f64> = DVector::zeros(k + m);
        for (ii, &j) in self.moving.iter().enumerate() {
            r[ii] = f.objective_gradient[j] / self.scale;
        }
        for (ai, &c) in self.held.iter().enumerate() {
            hl += &so.slack_hessians[c] * lambda[ai];
            for (ii, &j) in self.moving.iter().enumerate() {
                r[ii] += lambda[ai] * f.jacobian[(c, j)];
            }
            r[k + ai] = f.values.slacks[c];
        }
        (hl, r)
    }

    /// The KKT matrix `[H_L J_A'; J_A 0]` on the moving variables.
    fn matrix(&self, hl: &DMatrix<f64>, f: &FirstOrder) -> DMatrix<f64> {
        let (k, m) = (self.moving.len(), self.held.len());
        let mut kkt: DMatrix<f64> = DMatrix::zeros(k + m, k + m);
        for (ii, &i) in self.moving.iter().enumerate() {
            for (jj, &j) in self.moving.iter().enumerate() {
                kkt[(ii, jj)] = hl[(i, j)];
            }
            for (ai, &c) in self.held.iter().enumerate() {
                kkt[(ii, k + ai)] = f.jacobian[(c, i)];
                kkt[(k + ai, ii)] = f.jacobian[(c, i)];
            }
        }
        kkt
    }
}

/// The Newton point `x` if it is a true KKT point of its active set (inside the box, every
/// constraint met, every multiplier non-negative, near the SQP's point `x0`), clamped into
/// the box.
fn accepted(
    nlp: &Nlp,
    x0: &DVector<f64>,
    x: DVector<f64>,
    lambda: &DVector<f64>,
) -> Option<DVector<f64>> {
    let n = x0.len();
    let f = nlp.first_order(&x);
    let inside = (0..n).all(|j| x[j] >= nlp.lower[j] - 1e-14 && x[j] <= nlp.upper[j] + 1e-14);
    let feasible = f.values.slacks.iter().all(|&s| s >= -1e-13);
    let signs = lambda.iter().all(|&l| l >= -1e-10);
    let moved = (&x - x0).amax() < 0.1;
    (inside && feasible && signs && moved).then(|| {
        let mut x = x;
        for j in 0..n {
            x[j] = x[j].clamp(nlp.lower[j], nlp.upper[j]);
        }
        x
    })
}
