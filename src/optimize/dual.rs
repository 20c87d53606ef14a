//! A dense dual active-set method for the SQP's strictly convex QPs (Goldfarb and Idnani,
//! "A numerically stable dual method for solving strictly convex quadratic programs",
//! Math. Programming 27, 1983): `min 1/2 x'Gx + c'x  s.t.  Ax <= b`, `G` positive definite.
//!
//! It starts at the unconstrained minimum `-G^-1 c` and adds the most violated row, moving
//! the point and the multipliers together so that every point it visits is the minimum
//! over the rows it holds, with non-negative multipliers; a held row whose multiplier would
//! turn negative on the way leaves. It ends at the QP's solution when no row is violated,
//! or with a proof of infeasibility when a violated row cannot be reached. Each iteration
//! is a few solves with the Cholesky factor of `G` and of the held rows' `q x q` matrix
//! `N G^-1 N'`, formed afresh: on the SQP's QPs (at most 6 variables, about 20 rows) that
//! costs a few thousand flops, against an interior-point solver's set-up.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

/// Relative size of a row's component outside the span of the held rows (in the metric of
/// `G^-1`) below which it counts as dependent on them.
const DEPENDENT: f64 = 1e-10;

/// Relative violation above which a row counts as violated.
const VIOLATED: f64 = 1e-12;

/// How the method ended.
#[derive(Debug, Clone, PartialEq)]
pub enum DualEnd {
    /// The QP's solution: the rows held at the end (their multipliers positive).
    Solved(Vec<usize>),
    /// A violated row that no point meeting the held rows can satisfy: the QP is
    /// infeasible.
    Infeasible,
    /// `G` is not positive definite to working precision, or the iterations ran out.
    Failed,
}

/// Solves `min 1/2 x'Gx + c'x  s.t.  Ax <= b` and returns the rows active at the solution.
pub fn solve(g: &DMatrix<f64>, c: &DVector<f64>, a: &DMatrix<f64>, b: &[f64]) -> DualEnd {
    let Some(factor) = g.clone().cholesky() else {
        return DualEnd::Failed;
    };
    let x = -factor.solve(c);
    let mut state = State {
        factor,
        a,
        b,
        x,
        held: Vec::new(),
        u: Vec::new(),
    };
    let limit = 10 * (a.nrows() + a.ncols()) + 10;
    for _ in 0..limit {
        let Some(p) = state.most_violated() else {
            return DualEnd::Solved(state.held);
        };
        match state.reach(p, limit) {
            Reach::Held => {}
            Reach::Unreachable => return DualEnd::Infeasible,
            Reach::Failed => return DualEnd::Failed,
        }
    }
    DualEnd::Failed
}

/// The iterate: the point `x`, the held rows and their multipliers `u`.
struct State<'a> {
    factor: Cholesky<f64, Dyn>,
    a: &'a DMatrix<f64>,
    b: &'a [f64],
    x: DVector<f64>,
    held: Vec<usize>,
    u: Vec<f64>,
}

/// What adding a violated row came to.
enum Reach {
    Held,
    Unreachable,
    Failed,
}

impl State<'_> {
    /// The row (not held) with the largest violation `a_i x - b_i` relative to `|a_i|`,
    /// among those violated beyond [`VIOLATED`].
    fn most_violated(&self) -> Option<usize> {
        let scale = 1.0 + self.x.amax();
        let mut worst = None;
        let mut most = 0.0;
        for i in (0..self.a.nrows()).filter(|i| !self.held.contains(i)) {
            let row = self.a.row(i);
            let norm = row.norm();
            let excess = (row.dot(&self.x.transpose()) - self.b[i]) / norm.max(1e-300);
            if excess > VIOLATED * (scale + self.b[i].abs() / norm.max(1e-300)) && excess > most {
                most = excess;
                worst = Some(i);
            }
        }
        worst
    }

    /// Moves the point and multipliers until row `p` holds, dropping held rows whose
    /// multipliers reach zero on the way (at most `limit` drops).
    fn reach(&mut self, p: usize, limit: usize) -> Reach {
        // In Goldfarb and Idnani's form `n'x >= b'`: `n = -a_p`, `b' = -b_p`.
        let normal = -self.a.row(p).transpose();
        let mut up = 0.0;
        for _ in 0..limit {
            let Some((z, r, w_norm)) = self.directions(&normal) else {
                return Reach::Failed;
            };
            let curvature = z.dot(&normal);
            let primal = (curvature > DEPENDENT * w_norm)
                .then(|| -(normal.dot(&self.x) + self.b[p]) / curvature);
            let dual = self.blocking(&r);
            let t = match (primal, dual) {
                (None, None) => return Reach::Unreachable,
                (Some(t2), Some((t1, _))) => t2.min(t1),
                (Some(t2), None) => t2,
                (None, Some((t1, _))) => t1,
            };
            if primal.is_some() {
                self.x += &z * t;
            }
            for (uj, rj) in self.u.iter_mut().zip(r.iter()) {
                *uj -= t * rj;
            }
            up += t;
            if primal == Some(t) {
                self.held.push(p);
                self.u.push(up);
                return Reach::Held;
            }
            let (_, k) = dual.expect("a dual step when the primal one is not taken");
            self.held.remove(k);
            self.u.remove(k);
        }
        Reach::Failed
    }

    /// The primal direction `z = H a_p` and the dual one `r = N* a_p` of Goldfarb and
    /// Idnani, for the normal `a_p` of the row being added, with `a_p' G^-1 a_p`; `None`
    /// if the held rows' matrix is singular.
    fn directions(&self, normal: &DVector<f64>) -> Option<(DVector<f64>, DVector<f64>, f64)> {
        let w = self.factor.solve(normal);
        let w_norm = w.dot(normal);
        let n = DMatrix::from_fn(self.held.len(), self.a.ncols(), |r, c| {
            -self.a[(self.held[r], c)]
        });
        if self.held.is_empty() {
            return Some((w, DVector::zeros(0), w_norm));
        }
        let ginv_nt = self.factor.solve(&n.transpose());
        let m = &n * &ginv_nt;
        let r = m.cholesky()?.solve(&(&n * &w));
        let z = w - ginv_nt * &r;
        Some((z, r, w_norm))
    }

    /// The largest dual step before a held row's multiplier reaches zero, with that row's
    /// place in the held list; `None` if no multiplier decreases.
    fn blocking(&self, r: &DVector<f64>) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for (k, (&uj, &rj)) in self.u.iter().zip(r.iter()).enumerate() {
            if rj > 0.0 {
                let t = uj.max(0.0) / rj;
                if best.is_none_or(|(b, _)| t < b) {
                    best = Some((t, k));
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `min x1^2 + x2^2 - 2 x1 - 4 x2` (unconstrained minimum `(1, 2)`) with
    /// `x1 + x2 <= 1`: the solution `(0, 1)` holds the row, multiplier 2.
    #[test]
    fn a_hand_solved_qp_ends_holding_its_one_active_row() {
        let g = DMatrix::identity(2, 2) * 2.0;
        let c = DVector::from_vec(vec![-2.0, -4.0]);
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, -1.0, 0.0]);
        assert_eq!(solve(&g, &c, &a, &[1.0, 5.0]), DualEnd::Solved(vec![0]));
    }

    /// `x1 <= -1` and `-x1 <= -1` (`x1 >= 1`) cannot both hold.
    #[test]
    fn contradictory_rows_are_infeasible() {
        let g = DMatrix::identity(2, 2);
        let c = DVector::zeros(2);
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 0.0]);
        assert_eq!(solve(&g, &c, &a, &[-1.0, -1.0]), DualEnd::Infeasible);
    }

    /// A Hessian with a negative eigenvalue has no Cholesky factor.
    #[test]
    fn an_indefinite_hessian_fails() {
        let g = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        assert_eq!(solve(&g, &DVector::zeros(2), &a, &[1.0]), DualEnd::Failed);
    }
}
