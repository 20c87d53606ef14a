//! The integrator of the vertical model's slip phase, the one phase whose equations are not
//! linear: `w' = A w + b u(w)` with `A` the frictionless (linear, exactly propagated) system
//! and `u = fhat N(w)` the scalar friction force. Exponential collocation: over a step `h`
//! the friction is the polynomial of degree `m` through its values `u_j` at the
//! Chebyshev-Lobatto nodes `s_j h`, and the state is the exact variation-of-constants
//! solution for that forcing, `w(s_i h) = e^{A s_i h} w0 + sum_j W_ij u_j` with
//! `W_ij = Int_0^{s_i h} e^{A(s_i h - t)} b l_j(t/h) dt` (`l_j` the Lagrange basis), all
//! computed once per step length from the exponential of `A` augmented by the generator of
//! the monomials. The `u_j` solve `u_j = fhat N(w(s_j h))` by fixed-point iteration (the
//! friction's pull on the modes is a few per cent of the elastic forces, so it contracts
//! fast) to a tolerance on what the `u_j` move: the node states and the error estimate.
//! The fast leg modes are in `e^{A t}` exactly; only the friction's time history is
//! approximated. The error estimate is the defect `fhat N - u` at an extra node `s*`
//! times the endpoint's response to the interpolation error `omega(s)/omega(s*)`,
//! `omega = prod (s - s_j)`. Between the nodes the state is the Hermite interpolant of the
//! node values and rates (`hermite.rs`), which locates events and ends a step early.

use nalgebra::{DMatrix, DVector};

use crate::problem::limits::MAX_MODES;

/// The augmented state's size at most (`LegDynamics::size` of the most modes).
const MAX_SIZE: usize = 2 * MAX_MODES + 4;

/// Degree `m` of the friction's polynomial on a step (`m + 1` nodes).
pub const DEGREE: usize = 8;
const NODES: usize = DEGREE + 1;

/// The extra node at which the error is estimated, in units of the step.
const CHECK: f64 = 0.5 * (1.0 - 0.951_056_516_295_153_6); // between the first two nodes

/// Fixed-point iterations at most.
const MAX_ITERATIONS: usize = 60;

/// A first sweep that changes the friction by less than this fraction of the tolerance
/// ends the iteration (no contraction to judge by yet).
const FIRST_SWEEP_SETTLED: f64 = 0.01;

/// The Chebyshev-Lobatto nodes on `[0, 1]`.
fn nodes() -> [f64; NODES] {
    std::array::from_fn(|j| 0.5 * (1.0 - (std::f64::consts::PI * j as f64 / DEGREE as f64).cos()))
}

/// The Lagrange basis polynomials' values at `s` (barycentric form would do the same).
fn lagrange(nodes: &[f64; NODES], s: f64) -> [f64; NODES] {
    std::array::from_fn(|j| {
        (0..NODES)
            .filter(|&k| k != j)
            .map(|k| (s - nodes[k]) / (nodes[j] - nodes[k]))
            .product()
    })
}

/// The normal force at a reduced state and the drive's time (NaN where it cannot be
/// solved for), N.
pub(super) type NormalForce<'a> = &'a dyn Fn(&[f64], f64) -> f64;

/// The endpoint's response `z` to the forcing `omega(s)/omega(s*)`, `omega = prod (s -
/// s_j)`, from `p`, the endpoint's responses to the monomials `s^q`.
fn error_response(s: &[f64; NODES], p: &DMatrix<f64>) -> DVector<f64> {
    // omega's monomial coefficients
    let mut omega = vec![1.0];
    for &r in s {
        let mut next = vec![0.0; omega.len() + 1];
        for (q, &c) in omega.iter().enumerate() {
            next[q + 1] += c;
            next[q] -= r * c;
        }
        omega = next;
    }
    let at_check: f64 = s.iter().map(|r| CHECK - r).product();
    let mut z = DVector::zeros(p.nrows());
    for (q, &c) in omega.iter().enumerate() {
        z.axpy(c / at_check, &p.column(q), 1.0);
    }
    z
}

/// By component, the most a node state (`w`, by node and component) moves when every
/// friction value moves by one, `sum_j |W_ij|`, or the error estimate's numerator does:
/// the defect `fhat N - sum_j l_j(s*) u_j` moves by at most `1 + sum_j |l_j(s*)|` (the
/// first term by less than one, the iteration contracting), times `|z|`.
fn sensitivity(w: &[[f64; NODES]], z: &DVector<f64>, check_basis: &[f64; NODES]) -> Vec<f64> {
    let n = z.len();
    let lebesgue = 1.0 + check_basis.iter().map(|l| l.abs()).sum::<f64>();
    let mut out: Vec<f64> = z.iter().map(|z| lebesgue * z.abs()).collect();
    for (k, row) in w.iter().enumerate() {
        let moved: f64 = row.iter().map(|x| x.abs()).sum();
        out[k % n] = out[k % n].max(moved);
    }
    out
}

/// The precomputed maps of one step length.
#[derive(Debug, Clone)]
pub(super) struct Collocation {
    /// The step, s.
    pub h: f64,
    s: [f64; NODES],
    /// `e^{A s_i h}` for the nodes `1..=m`, then the check node.
    e: Vec<DMatrix<f64>>,
    /// `W_ij` for the nodes `1..=m` and the check node, by node and component of the
    /// state, each over the basis polynomials `j = 0..=m`.
    w: Vec<[f64; NODES]>,
    /// The same for the first `reduced` components, by node, basis polynomial and
    /// component (a reduced node state is a sum of columns).
    w_reduced: Vec<f64>,
    /// The state's size and how many of its first components the friction depends on.
    size: usize,
    reduced: usize,
    /// `l_j(s*)`.
    check_basis: [f64; NODES],
    /// The endpoint's response to the forcing `omega(s)/omega(s*)`.
    z: DVector<f64>,
    /// By component of the state, the most that the node states or the error estimate's
    /// numerator `defect z` move when each friction value moves by one.
    sensitivity: Vec<f64>,
    /// `l_j'(s_i)`, per unit of `s`.
    derivative: [[f64; NODES]; NODES],
    /// `l_j(1 + s_i)`: the previous step's friction polynomial at this step's nodes.
    extrapolation: [[f64; NODES]; NODES],
    /// `A` by rows, its non-zero entries and their columns, and `b`: the rates at the
    /// nodes.
    a: Vec<Vec<(usize, f64)>>,
    b: Vec<f64>,
}

/// A converged step: the node states, and the friction there.
#[derive(Debug, Clone)]
pub(super) struct Trial {
    /// The states at the nodes `0..=m` (times `s_j h`), flat by node.
    states: Vec<f64>,
    /// The normal force at the nodes, N.
    pub normals: [f64; NODES],
    /// The friction at the nodes, N.
    pub friction: [f64; NODES],
    /// The error estimate, in units of `scale`, at the step's end.
    pub error: f64,
}

impl Trial {
    /// The state's size.
    pub fn size(&self) -> usize {
        self.states.len() / NODES
    }

    /// The state at node `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        let n = self.size();
        &self.states[i * n..(i + 1) * n]
    }
}

impl Collocation {
    /// The maps of `w' = a w + b u(t)` for steps `h`; the friction depends on the first
    /// `reduced` components of the state and on the last (the time).
    pub fn new(a: &DMatrix<f64>, b: &DVector<f64>, h: f64, reduced: usize) -> Self {
        let n = a.nrows();
        let s = nodes();
        // monomials (t/h)^k, k = 0..=m+1: g_k' = (k+1)/h g_{k+1}, g_0 drives b
        let k = NODES + 1;
        let mut m = DMatrix::zeros(n + k, n + k);
        m.view_mut((0, 0), (n, n)).copy_from(a);
        m.view_mut((0, n), (n, 1)).copy_from(b);
        for j in 0..k - 1 {
            m[(n + j, n + j + 1)] = (j + 1) as f64 / h;
        }
        // Lagrange basis coefficients on the monomials: the inverse Vandermonde
        // the powers taken at run time: `powi` folded at compile time rounds otherwise
        let vandermonde = DMatrix::from_fn(NODES, NODES, |j, p| {
            std::hint::black_box(s[j]).powi(p as i32)
        });
        let coefficients = vandermonde
            .try_inverse()
            .unwrap_or_else(|| DMatrix::from_element(NODES, NODES, f64::NAN));
        let mut times: Vec<f64> = s[1..].to_vec();
        times.push(CHECK);
        let (mut e, mut w) = (Vec::new(), Vec::new());
        let mut z = DVector::zeros(n);
        for (i, &t) in times.iter().enumerate() {
            let x = (&m * (t * h)).exp();
            e.push(x.view((0, 0), (n, n)).into_owned());
            let p = x.view((0, n), (n, k)).into_owned();
            w.push(
                (0..NODES)
                    .map(|j| p.columns(0, NODES) * coefficients.column(j))
                    .collect(),
            );
            if i == DEGREE - 1 {
                // the last node is the step's end
                z = error_response(&s, &p);
            }
        }
        let derivative = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                // l_j'(s_i) from the monomial coefficients
                (1..NODES)
                    .map(|p| p as f64 * coefficients[(p, j)] * s[i].powi(p as i32 - 1))
                    .sum()
            })
        });
        let w: Vec<[f64; NODES]> = w
            .iter()
            .flat_map(|row: &Vec<DVector<f64>>| (0..n).map(|c| std::array::from_fn(|j| row[j][c])))
            .collect();
        let w_reduced = w
            .chunks_exact(n)
            .flat_map(|node| {
                (0..NODES).flat_map(move |j| node[..reduced].iter().map(move |c| c[j]))
            })
            .collect();
        let check_basis = lagrange(&s, CHECK);
        let sensitivity = sensitivity(&w, &z, &check_basis);
        Collocation {
            h,
            s,
            e,
            w,
            w_reduced,
            size: n,
            reduced,
            check_basis,
            extrapolation: s.map(|si| lagrange(&s, 1.0 + si)),
            z,
            sensitivity,
            derivative,
            a: a.row_iter()
                .map(|row| {
                    row.iter()
                        .copied()
                        .enumerate()
                        .filter(|&(_, x)| x != 0.0)
                        .collect()
                })
                .collect(),
            b: b.as_slice().to_vec(),
        }
    }

    /// The node times, s.
    pub fn times(&self) -> [f64; NODES] {
        self.s.map(|s| s * self.h)
    }

    /// The rate at node `i` of the polynomial through the node values `u`, per second.
    pub fn rate_at_node(&self, u: &[f64; NODES], i: usize) -> f64 {
        (0..NODES)
            .map(|j| self.derivative[i][j] * u[j])
            .sum::<f64>()
            / self.h
    }

    /// The first `out.len()` components of node `i`'s state (`1..=m`, then the check
    /// node) for the friction values `u`, into `out`.
    fn node_state(&self, base: &[f64], i: usize, u: &[f64; NODES], out: &mut [f64]) {
        let block = &self.w[i * self.size..i * self.size + out.len()];
        for ((o, b), wc) in out.iter_mut().zip(base).zip(block) {
            let mut sum = *b;
            for j in 0..NODES {
                sum += wc[j] * u[j];
            }
            *o = sum;
        }
    }

    /// The first `reduced` components of node `i`'s state into `out`: as
    /// [`Self::node_state`], each component summed in the same order, by columns of a
    /// length known to the compiler for the common sizes (unrolled and paired).
    fn reduced_state(&self, base: &[f64], i: usize, u: &[f64; NODES], out: &mut [f64]) {
        match self.reduced {
            2 => self.reduced_state_of::<2>(base, i, u, out),
            4 => self.reduced_state_of::<4>(base, i, u, out),
            6 => self.reduced_state_of::<6>(base, i, u, out),
            8 => self.reduced_state_of::<8>(base, i, u, out),
            _ => self.node_state(base, i, u, out),
        }
    }

    fn reduced_state_of<const L: usize>(
        &self,
        base: &[f64],
        i: usize,
        u: &[f64; NODES],
        out: &mut [f64],
    ) {
        let mut sum: [f64; L] = std::array::from_fn(|r| base[r]);
        let block = &self.w_reduced[i * NODES * L..(i + 1) * NODES * L];
        for (column, &uj) in block.chunks_exact(L).zip(u) {
            for r in 0..L {
                sum[r] += column[r] * uj;
            }
        }
        out[..L].copy_from_slice(&sum);
    }

    /// Component `k` of the rate `A w + b u`.
    fn rate_component(&self, w: &[f64], u: f64, k: usize) -> f64 {
        self.a[k].iter().map(|&(j, a)| a * w[j]).sum::<f64>() + self.b[k] * u
    }

    /// Component `k` of the rate at node `i` of a trial (the rates in full are needed only
    /// where the interpolant is).
    pub fn node_rate(&self, t: &Trial, i: usize, k: usize) -> f64 {
        self.rate_component(t.state(i), t.friction[i], k)
    }

    /// The rates `A w + b u` at the nodes of a trial, flat by node.
    pub fn rates(&self, t: &Trial) -> Vec<f64> {
        let mut out = Vec::with_capacity(NODES * self.size);
        for (w, &u) in t.states.chunks_exact(self.size).zip(&t.friction) {
            out.extend((0..self.size).map(|k| self.rate_component(w, u, k)));
        }
        out
    }

    /// The fixed point `u_i = fhat N(w(s_i h))` at the nodes `1..=m` from the first guess
    /// `u` (with the normal force `normals` there), to `u_tol` in each `u_i`, N; `base` the
    /// nodes' states without friction, flat. `None` where the normal force is not defined
    /// or the iteration does not settle.
    fn settle(
        &self,
        base: &[f64],
        (fhat, normal): (f64, NormalForce),
        (u, normals): (&mut [f64; NODES], &mut [f64; NODES]),
        u_tol: f64,
    ) -> Option<()> {
        let size = self.size;
        let base_of = |i: usize| &base[i * size..(i + 1) * size];
        let mut scratch = [0.0; 2 * MAX_MODES];
        let x = &mut scratch[..self.reduced];
        let mut last_change = f64::INFINITY;
        for iteration in 1.. {
            let mut change = 0.0f64;
            // Gauss-Seidel: each node sees the friction already updated at the earlier ones
            for i in 1..NODES {
                self.reduced_state(base_of(i - 1), i - 1, u, x);
                normals[i] = normal(x, base_of(i - 1)[size - 1]);
                change = change.max((fhat * normals[i] - u[i]).abs());
                u[i] = fhat * normals[i];
            }
            if normals.iter().any(|x| x.is_nan()) {
                return None;
            }
            // the distance to the fixed point is at most theta/(1 - theta) times the last
            // change, theta the contraction seen (Hairer and Wanner's test for Newton-like
            // iterations); a first sweep that hardly moves stops at once
            let theta = change / last_change;
            let settled = if iteration > 1 && theta < 1.0 {
                theta / (1.0 - theta) * change <= u_tol
            } else {
                change <= FIRST_SWEEP_SETTLED * u_tol
            };
            if settled {
                return Some(());
            }
            last_change = change;
            if iteration >= MAX_ITERATIONS {
                return None;
            }
        }
        None
    }

    /// One step from `w0` with the friction `u = fhat N`: `normal(x, t)` is `N` at the
    /// reduced state `x` and the last component `t` of the state (NaN where it cannot be
    /// solved for); `scale` the state's scale and `tol` the fixed point's tolerance on the
    /// node states and the error estimate, in units of `scale`; `previous` the friction at
    /// the nodes of the step of this length that ended at `w0`, if one did (its polynomial
    /// extrapolated is the first guess). `None` if the normal force is not defined on the way or the iteration does
    /// not settle.
    pub fn step(
        &self,
        w0: &DVector<f64>,
        (fhat, previous): (f64, Option<&[f64; NODES]>),
        normal: NormalForce,
        (scale, tol): (&DVector<f64>, f64),
    ) -> Option<Trial> {
        let size = w0.len();
        let last = size - 1;
        // e^{A s_i h} w0 for the nodes 1..=m and the check node, flat
        let mut space = [0.0; NODES * MAX_SIZE];
        let base = &mut space[..NODES * size];
        for (e, out) in self.e.iter().zip(base.chunks_exact_mut(size)) {
            e.mul_to(w0, &mut nalgebra::DVectorViewMut::from_slice(out, size));
        }
        let base_of = |i: usize| &base[i * size..(i + 1) * size];
        let mut scratch = [0.0; 2 * MAX_MODES];
        let x = &mut scratch[..self.reduced];
        let n0 = normal(&w0.as_slice()[..self.reduced], w0[last]);
        let mut normals = [n0; NODES];
        let mut u = [fhat * n0; NODES];
        if let Some(previous) = previous {
            for (ui, basis) in u.iter_mut().zip(&self.extrapolation).skip(1) {
                *ui = basis.iter().zip(previous).map(|(l, p)| l * p).sum();
            }
        }
        // the friction's tolerance: what moves no component of a node state or of the
        // error estimate by more than `tol` of its scale
        let moved = self
            .sensitivity
            .iter()
            .zip(scale.iter())
            .map(|(m, s)| m / s)
            .fold(0.0, f64::max);
        let u_tol = tol / moved.max(f64::MIN_POSITIVE);
        self.settle(base, (fhat, normal), (&mut u, &mut normals), u_tol)?;
        let mut states = vec![0.0; NODES * size];
        states[..size].copy_from_slice(w0.as_slice());
        for (i, out) in states.chunks_exact_mut(size).enumerate().skip(1) {
            self.node_state(base_of(i - 1), i - 1, &u, out);
        }
        self.reduced_state(base_of(DEGREE), DEGREE, &u, x);
        let interpolated: f64 = (0..NODES).map(|j| self.check_basis[j] * u[j]).sum();
        let defect = fhat * normal(x, base_of(DEGREE)[last]) - interpolated;
        let error = self
            .z
            .iter()
            .zip(scale.iter())
            .map(|(z, s)| (defect * z / s).abs())
            .fold(0.0, f64::max);
        Some(Trial {
            states,
            normals,
            friction: u,
            error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::hermite::Dense;
    use super::*;

    /// A damped oscillator whose friction is linear in the state, `u = c' w`: the exact
    /// solution is `exp((A + b c') t) w0`. At `h omega = 1.5` the step's end agrees with it
    /// to 1e-12 and the interpolant inside to 1e-10 (the interior nodes carry the
    /// interpolation error of `u`, order `m + 1`, which the end point partly cancels), and
    /// the error estimate falls like `h^(m+2)`.
    #[test]
    fn matches_the_exact_linear_flow() {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -9.0, -0.1, 0.5, 0.0, 0.0, 0.0]);
        let b = DVector::from_vec(vec![0.0, 1.0, 0.0]);
        let c = DVector::from_vec(vec![0.7, 0.2, 0.0]);
        let w0 = DVector::from_vec(vec![1.0, 0.0, 1.0]);
        let full = &a + &b * c.transpose();
        let scale = DVector::from_element(3, 1.0);
        let run = |h: f64| {
            let col = Collocation::new(&a, &b, h, 2);
            let f = |x: &[f64], _: f64| c[0] * x[0] + c[1] * x[1];
            let trial = col
                .step(&w0, (1.0, None), &f, (&scale, 1e-15))
                .expect("step");
            let exact = (&full * h).exp() * &w0;
            let dense = Dense::new(&col, &trial);
            let mid = (&full * (0.3 * h)).exp() * &w0;
            (
                (DVector::from_column_slice(trial.state(DEGREE)) - exact).amax(),
                (dense.at(0.3 * h) - mid).amax(),
                trial.error,
            )
        };
        let (e1, d1, est1) = run(0.5);
        assert!(e1 < 1e-12 && d1 < 1e-10, "{e1} {d1}");
        assert!(est1 < 1e-11, "{est1}");
        // at h omega = 3, above rounding, the estimate is within a factor 3 of the error
        // (measured 1.84e-9 against 1.88e-9; at h omega = 6 it falls 40 times short, so
        // the simulator's longest step keeps h omega near 2)
        let (e2, _, est2) = run(1.0);
        assert!(e2 < 3.0 * est2 && e2 > est2 / 3.0, "{e2} vs {est2}");
    }
}
