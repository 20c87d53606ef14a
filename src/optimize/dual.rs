//! A dense dual active-set method for the SQP's strictly convex QPs (Goldfarb and Idnani,
//! "A numerically stable dual method for solving strictly convex quadratic programs",
//! Math. Programming 27, 1983): `min 1/2 x'Gx + c'x  s.t.  Ax <= b`, `G` positive definite.
//!
//! It starts at the unconstrained minimum `-G^-1 c` and adds the most violated row, moving
//! the point and the multipliers together so that every point it visits is the minimum
//! over the rows it holds, with non-negative multipliers; a held row whose multiplier would
//! turn negative on the way leaves. It ends at the QP's solution when no row is violated,
//! or with a proof of infeasibility when a violated row cannot be reached.
//!
//! In Goldfarb and Idnani's form the rows are `n_i'x >= -b_i` with `n_i = -a_i`. Each step
//! needs `G^-1 n_i` for the rows involved and the held rows' matrix `N G^-1 N'`, whose
//! entries `n_j' G^-1 n_k` are computed once per pair and kept; the `q x q` matrix is then
//! factored afresh (`q` at most the number of variables). On the SQP's QPs (6 variables,
//! about 20 rows; twice as many in the elastic form) a solve costs a few thousand flops,
//! against an interior-point solver's set-up.

use nalgebra::{DMatrix, DVector};

/// A row counts as dependent on the held rows when the squared `G^-1`-norm of its part
/// outside their span (`z'n_p`) is below this fraction of its own (`n_p' G^-1 n_p`), a
/// relative size below 1e-5. A violated row that is dependent, with no multiplier to trade,
/// proves the rows inconsistent; in a barely independent case the primal step would be huge
/// and leave the step limits. On the random QPs of `the_dual_method_rarely_falls_back`, the
/// rows declared inconsistent with a remainder between rounding and this bound are
/// infeasible for Clarabel as well (measured once; the test checks only how rarely it falls back).
const DEPENDENT: f64 = 1e-10;

/// Relative violation above which a row counts as violated.
const VIOLATED: f64 = 1e-12;

/// How the method ended.
#[derive(Debug, Clone, PartialEq)]
pub enum DualEnd {
    /// The QP's solution: the rows held at the end (their multipliers non-negative; zero
    /// only where a row was added at a tie with the dual step).
    Solved(Vec<usize>),
    /// A violated row that no point meeting the held rows can satisfy: the QP is
    /// infeasible.
    Infeasible,
    /// `G` is not positive definite to working precision, or the iterations ran out.
    Failed,
}

/// Solves `min 1/2 x'Gx + c'x  s.t.  Ax <= b` and returns the rows active at the solution.
pub fn solve(g: &DMatrix<f64>, c: &DVector<f64>, a: &DMatrix<f64>, b: &[f64]) -> DualEnd {
    // a row without a limit (`+inf`) is skipped; any other non-finite limit is not a QP
    // this method reasons about
    if b.iter().any(|v| v.is_nan() || *v == f64::NEG_INFINITY) {
        return DualEnd::Failed;
    }
    let Some(inverse) = g.clone().cholesky().map(|f| f.inverse()) else {
        return DualEnd::Failed;
    };
    let mut state = State::new(inverse, c, a, b);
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

/// The iterate (the point `x`, the held rows and their multipliers `u`) and what is kept
/// of the rows: `G^-1 n_i` and the products `n_j' G^-1 n_k`, each computed when first
/// needed.
struct State<'a> {
    inverse: DMatrix<f64>,
    /// `A'`: row `i` of `A` as a contiguous column.
    at: DMatrix<f64>,
    b: &'a [f64],
    norms: Vec<f64>,
    x: DVector<f64>,
    held: Vec<usize>,
    u: Vec<f64>,
    /// `G^-1 n_i` as column `i`, valid where `known[i]`.
    w: DMatrix<f64>,
    known: Vec<bool>,
    /// `n_j' G^-1 n_k` at `j * rows + k`, `NaN` until computed.
    products: Vec<f64>,
}

/// What adding a violated row came to.
enum Reach {
    Held,
    Unreachable,
    Failed,
}

/// The primal direction `z = H n_p`, the dual one `r = N* n_p` (over the held rows) and
/// `n_p' G^-1 n_p`, of Goldfarb and Idnani.
struct Directions {
    z: DVector<f64>,
    r: DVector<f64>,
    w_norm: f64,
}

impl<'a> State<'a> {
    fn new(inverse: DMatrix<f64>, c: &DVector<f64>, a: &DMatrix<f64>, b: &'a [f64]) -> Self {
        let rows = a.nrows();
        let at = a.transpose();
        State {
            x: -(&inverse * c),
            norms: at.column_iter().map(|r| r.norm().max(1e-300)).collect(),
            w: DMatrix::zeros(a.ncols(), rows),
            at,
            known: vec![false; rows],
            products: vec![f64::NAN; rows * rows],
            held: Vec::new(),
            u: Vec::new(),
            inverse,
            b,
        }
    }

    /// The row (not held) with the largest violation `a_i x - b_i` relative to `|a_i|`,
    /// among those violated beyond [`VIOLATED`].
    fn most_violated(&self) -> Option<usize> {
        let scale = 1.0 + self.x.amax();
        let mut worst = None;
        let mut most = 0.0;
        for i in 0..self.b.len() {
            if self.b[i] == f64::INFINITY || self.held.contains(&i) {
                continue;
            }
            let excess = (self.at.column(i).dot(&self.x) - self.b[i]) / self.norms[i];
            let tolerance = VIOLATED * (scale + self.b[i].abs() / self.norms[i]);
            if excess > tolerance && excess > most {
                most = excess;
                worst = Some(i);
            }
        }
        worst
    }

    /// Makes column `i` of `w`, `G^-1 n_i`, known.
    fn know(&mut self, i: usize) {
        if !self.known[i] {
            self.w
                .column_mut(i)
                .gemv(-1.0, &self.inverse, &self.at.column(i), 0.0);
            self.known[i] = true;
        }
    }

    /// `n_j' G^-1 n_k`, computed on first use.
    fn product(&mut self, j: usize, k: usize) -> f64 {
        let rows = self.b.len();
        if self.products[j * rows + k].is_nan() {
            self.know(k);
            let v = -self.at.column(j).dot(&self.w.column(k));
            self.products[j * rows + k] = v;
            self.products[k * rows + j] = v;
        }
        self.products[j * rows + k]
    }

    /// Moves the point and multipliers until row `p` holds, dropping held rows whose
    /// multipliers reach zero on the way (at most `limit` drops).
    fn reach(&mut self, p: usize, limit: usize) -> Reach {
        let mut up = 0.0;
        for _ in 0..limit {
            let Some(Directions { z, r, w_norm }) = self.directions(p) else {
                return Reach::Failed;
            };
            // `n_p = -a_p`: the row's slack in the form `n_p'x + b_p >= 0`, and `z'n_p`.
            let slack = self.b[p] - self.at.column(p).dot(&self.x);
            let curvature = -self.at.column(p).dot(&z);
            let primal = (curvature > DEPENDENT * w_norm).then(|| -slack / curvature);
            let dual = self.blocking(&r);
            let t = match (primal, dual) {
                (None, None) => return Reach::Unreachable,
                (Some(t2), Some((t1, _))) => t2.min(t1),
                (Some(t2), None) => t2,
                (None, Some((t1, _))) => t1,
            };
            if primal.is_some() {
                self.x.axpy(t, &z, 1.0);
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

    /// The directions for adding row `p`; `None` if the held rows' matrix is not positive
    /// definite to working precision.
    fn directions(&mut self, p: usize) -> Option<Directions> {
        let q = self.held.len();
        let mut m = DMatrix::zeros(q, q);
        let mut rhs = DVector::zeros(q);
        for j in 0..q {
            for k in 0..=j {
                m[(j, k)] = self.product(self.held[j], self.held[k]);
                m[(k, j)] = m[(j, k)];
            }
            rhs[j] = self.product(self.held[j], p);
        }
        let r = if q == 0 {
            rhs
        } else {
            m.cholesky()?.solve(&rhs)
        };
        self.know(p);
        let mut z = self.w.column(p).into_owned();
        for (j, &hj) in self.held.iter().enumerate() {
            z.axpy(-r[j], &self.w.column(hj), 1.0);
        }
        let w_norm = self.product(p, p);
        Some(Directions { z, r, w_norm })
    }

    /// The largest dual step before a held row's multiplier reaches zero, with that row's
    /// place in the held list; `None` if no multiplier decreases.
    fn blocking(&self, r: &DVector<f64>) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for (k, (&uj, &rj)) in self.u.iter().zip(r).enumerate() {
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
