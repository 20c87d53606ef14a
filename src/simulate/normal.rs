//! The normal force of one contact phase as a quadratic form on the state (docs/src/model.md,
//! "Vertical motion"). In contact (V1) `N = m g - (psi_dot' H psi_dot + psi' H a0)/L`
//! with the accelerations `a0 = R x + r0 + r1 tau` linear in `x = (psi, psi_dot)` and the
//! drive's time `tau`, so `q = psi_dot' H psi_dot + psi' H a0 = x' Q x + (b0 + tau b1)' x`
//! with `Q` symmetric, built once per phase and half-period. In slip the friction
//! `F = fhat N` adds `c F` to the accelerations, and `N` solved together with them is
//! `N = (m g - q/L) / (1 + fhat psi' H c/L)`; in stick `c = 0`.

use nalgebra::DMatrix;

/// `N(x, tau)` of one phase and half-period.
#[derive(Debug, Clone)]
pub struct NormalForm {
    /// Modes `n`; `x` has `2n` components.
    modes: usize,
    /// `Q`, symmetric, `2n x 2n` row-major.
    q: Vec<f64>,
    /// `b0`, the constant part of the linear term.
    b0: Vec<f64>,
    /// `b1`, the part growing with `tau`.
    b1: Vec<f64>,
    /// `H c / L` (zero in stick).
    hc: Vec<f64>,
    /// `m g`, N.
    weight: f64,
    /// `L`, m.
    length: f64,
}

impl NormalForm {
    /// The form of a phase whose accelerations are `rows` (`n` rows on the augmented state
    /// `(psi, psi_dot, p, p_dot, 1, tau)`, no dependence on `p` or `p_dot`) plus `c F`
    /// (`c` the friction's column, `None` in stick), `h` the foreshortening mass `H`.
    pub fn new(
        h: &DMatrix<f64>,
        rows: &DMatrix<f64>,
        c: Option<&[f64]>,
        (length, weight): (f64, f64),
    ) -> Self {
        let n = h.nrows();
        let m = 2 * n;
        debug_assert!((0..n).all(|k| rows[(k, m)] == 0.0 && rows[(k, m + 1)] == 0.0));
        let hr = h * rows;
        // q = x' Q0 x: psi' (H R) x + psi_dot' H psi_dot, then symmetrised
        let mut q0 = DMatrix::zeros(m, m);
        q0.view_mut((0, 0), (n, m)).copy_from(&hr.columns(0, m));
        q0.view_mut((n, n), (n, n)).copy_from(h);
        let q = (&q0 + q0.transpose()) * 0.5;
        let linear = |column: usize| -> Vec<f64> {
            (0..m)
                .map(|i| if i < n { hr[(i, column)] } else { 0.0 })
                .collect()
        };
        let hc = match c {
            Some(c) => (0..n)
                .map(|i| (0..n).map(|k| h[(i, k)] * c[k]).sum::<f64>() / length)
                .collect(),
            None => vec![0.0; n],
        };
        NormalForm {
            modes: n,
            q: q.transpose().as_slice().to_vec(),
            b0: linear(m + 2),
            b1: linear(m + 3),
            hc,
            weight,
            length,
        }
    }

    /// `q = x' Q x + (b0 + tau b1)' x` and `psi' H c/L`.
    fn parts(&self, x: &[f64], tau: f64) -> (f64, f64) {
        // the common sizes with their length known to the compiler (unrolled loops)
        match self.modes {
            1 => self.parts_of::<2>(x, tau),
            2 => self.parts_of::<4>(x, tau),
            3 => self.parts_of::<6>(x, tau),
            4 => self.parts_of::<8>(x, tau),
            _ => self.parts_of_any(2 * self.modes, x, tau),
        }
    }

    fn parts_of<const M: usize>(&self, x: &[f64], tau: f64) -> (f64, f64) {
        let x: &[f64; M] = x[..M].try_into().unwrap_or(&[f64::NAN; M]);
        let (b0, b1) = (&self.b0[..M], &self.b1[..M]);
        // Q symmetric: the diagonal once, the upper triangle twice
        let mut q = 0.0;
        for (i, row) in self.q[..M * M].chunks_exact(M).enumerate() {
            let mut upper = 0.0;
            for k in i + 1..M {
                upper += row[k] * x[k];
            }
            q += x[i] * (b0[i] + tau * b1[i] + row[i] * x[i] + 2.0 * upper);
        }
        let mut psi_hc = 0.0;
        for (a, xk) in self.hc.iter().zip(x) {
            psi_hc += a * xk;
        }
        (q, psi_hc)
    }

    fn parts_of_any(&self, m: usize, x: &[f64], tau: f64) -> (f64, f64) {
        let mut q = 0.0;
        for (i, row) in self.q.chunks_exact(m).enumerate() {
            let qx: f64 = row.iter().zip(x).map(|(a, b)| a * b).sum();
            q += x[i] * (qx + self.b0[i] + tau * self.b1[i]);
        }
        let psi_hc: f64 = self.hc.iter().zip(x).map(|(a, b)| a * b).sum();
        (q, psi_hc)
    }

    /// `N` with the friction `F = fhat N` (NaN where `1 + fhat psi' H c/L` is not positive:
    /// friction and normal force cannot be solved for, a Painleve paradox), N.
    pub fn value(&self, x: &[f64], tau: f64, fhat: f64) -> f64 {
        let (q, psi_hc) = self.parts(x, tau);
        let denominator = 1.0 + fhat * psi_hc;
        if denominator > 0.0 {
            (self.weight - q / self.length) / denominator
        } else {
            f64::NAN
        }
    }

    /// `N'` along the motion `x' = x_dot` (`tau' = 1`): with `a = m g - q/L`, `d = 1 +
    /// fhat psi' H c/L`, `N' = (a' d - a d')/d^2`, `q' = 2 x' Q x_dot + (b0 + tau b1)'
    /// x_dot + b1' x`, `d' = fhat psi_dot' H c/L`, N/s.
    pub fn rate(&self, x: &[f64], x_dot: &[f64], tau: f64, fhat: f64) -> f64 {
        let m = 2 * self.modes;
        let (q, psi_hc) = self.parts(x, tau);
        let mut q_rate = 0.0;
        for (i, row) in self.q.chunks_exact(m).enumerate() {
            let qx: f64 = row.iter().zip(x).map(|(a, b)| a * b).sum();
            q_rate += x_dot[i] * (2.0 * qx + self.b0[i] + tau * self.b1[i]) + self.b1[i] * x[i];
        }
        let d = 1.0 + fhat * psi_hc;
        let d_rate = fhat * self.hc.iter().zip(x_dot).map(|(a, b)| a * b).sum::<f64>();
        let a = self.weight - q / self.length;
        (-q_rate / self.length * d - a * d_rate) / (d * d)
    }
}
