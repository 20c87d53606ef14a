//! One phase solved exactly over sub-steps, and its events.
//!
//! In a phase `w' = A w`, and each condition for the phase to go on is a linear functional
//! `l . w >= 0` of the augmented state (the holding force within the static limit, on either
//! side; the slip velocity against the friction force). Sampling `l . w` at the exact steps
//! can step over a short excursion below zero, so each sample interval also brackets every
//! interior minimum of each event function (where its rate `l A w`, a row on `w` too, turns
//! from negative to positive) and tests the function there.

use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector, Dim, Matrix, Storage};

/// Halvings of the exact step used to locate an event: to `h/2^52`, rounding level.
const BISECTIONS: usize = 52;

/// `y = a x` for a square `a`, by columns as nalgebra's product sums them (`y = a_0 x_0`,
/// then `y += a_j x_j` in order, rounding alike), over contiguous slices that vectorise; of
/// a fixed length for the augmented states of 1 to 10 modes.
fn product_into(a: &DMatrix<f64>, x: &DVector<f64>, y: &mut DVector<f64>) {
    let (a, x, y) = (a.as_slice(), x.as_slice(), y.as_mut_slice());
    match x.len() {
        6 => product_fixed::<6>(a, x, y),
        8 => product_fixed::<8>(a, x, y),
        10 => product_fixed::<10>(a, x, y),
        12 => product_fixed::<12>(a, x, y),
        14 => product_fixed::<14>(a, x, y),
        16 => product_fixed::<16>(a, x, y),
        18 => product_fixed::<18>(a, x, y),
        20 => product_fixed::<20>(a, x, y),
        22 => product_fixed::<22>(a, x, y),
        24 => product_fixed::<24>(a, x, y),
        n => product_columns(n, a, x, y),
    }
}

/// [`product_into`] of any length `n`.
fn product_columns(n: usize, a: &[f64], x: &[f64], y: &mut [f64]) {
    for (yi, ai) in y.iter_mut().zip(&a[..n]) {
        *yi = ai * x[0];
    }
    for (j, xj) in x.iter().enumerate().skip(1) {
        for (yi, ai) in y.iter_mut().zip(&a[j * n..(j + 1) * n]) {
            *yi += ai * xj;
        }
    }
}

/// [`product_into`] of length `N`, its sums kept in registers.
fn product_fixed<const N: usize>(a: &[f64], x: &[f64], y: &mut [f64]) {
    let x: [f64; N] = std::array::from_fn(|i| x[i]);
    let mut columns = a
        .chunks_exact(N)
        .filter_map(|c| <&[f64; N]>::try_from(c).ok());
    let mut acc = [0.0; N];
    if let Some(first) = columns.next() {
        for i in 0..N {
            acc[i] = first[i] * x[0];
        }
    }
    for (col, xj) in columns.zip(&x[1..]) {
        for i in 0..N {
            acc[i] += col[i] * xj;
        }
    }
    y[..N].copy_from_slice(&acc);
}

/// The exact solution of one phase in one half-period.
#[derive(Debug, Clone)]
pub(super) struct PhaseSolution {
    /// The full exact step `h`, s.
    pub step: f64,
    /// The phase's `A`.
    pub a: DMatrix<f64>,
    /// `exp(A h/2^k)` for `k = 0..=52`: any sub-step is a product of these (the binary
    /// digits of `dt/h`), and bisection for an event is one product a halving.
    e: Vec<DMatrix<f64>>,
    /// The event functionals `l_j`: the phase holds while every `l_j . w >= 0`.
    events: Vec<DVector<f64>>,
    /// Their rates `l_j A`.
    rates: Vec<DVector<f64>>,
    /// `exp(A h)^(2^k)` for `k = 0..`[`POWERS`], built when a sensitivity first needs them.
    powers: OnceLock<Vec<DMatrix<f64>>>,
}

/// The powers of the full step's exponential kept: up to `2^18` steps, more than a
/// half-period ever takes (a larger count is applied in chunks of the largest).
const POWERS: usize = 19;

impl PhaseSolution {
    /// The solution of `w' = a w` with exact step `step` and the given event functionals.
    pub fn new(a: &DMatrix<f64>, step: f64, events: Vec<DVector<f64>>) -> Self {
        // each from its own exponential: squaring up would compound the rounding
        let e = (0..=BISECTIONS)
            .map(|k| (a * (step / 2f64.powi(k as i32))).exp())
            .collect();
        let rates = events.iter().map(|l| a.tr_mul(l)).collect();
        PhaseSolution {
            step,
            a: a.clone(),
            e,
            events,
            rates,
            powers: OnceLock::new(),
        }
    }

    /// `w` advanced by `dt <= h`.
    pub fn propagate(&self, w: &DVector<f64>, dt: f64) -> DVector<f64> {
        self.propagate_columns(w, dt)
    }

    /// Each column of `w` advanced by `dt <= h`: a state, or the sensitivities of one.
    pub fn propagate_columns<C: Dim, S: Storage<f64, nalgebra::Dyn, C>>(
        &self,
        w: &Matrix<f64, nalgebra::Dyn, C, S>,
        dt: f64,
    ) -> Matrix<f64, nalgebra::Dyn, C, nalgebra::Owned<f64, nalgebra::Dyn, C>>
    where
        nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<nalgebra::Dyn, C>,
    {
        let mut out = w.clone_owned();
        for ek in self.factors(dt) {
            out = ek * out;
        }
        out
    }

    /// The exponentials whose product advances a state by `dt <= h`, in the order they
    /// apply: `exp(A h/2^k)` for each binary digit `k` of `dt/h` that is set.
    fn factors(&self, dt: f64) -> impl Iterator<Item = &DMatrix<f64>> {
        let (mut remaining, mut piece) = (dt, self.step);
        self.e.iter().filter(move |_| {
            let set = remaining >= piece;
            if set {
                remaining -= piece;
            }
            piece *= 0.5;
            set
        })
    }

    /// [`propagate`](Self::propagate) into `out` without allocating, by the same products:
    /// `out` and `scratch` have `w`'s length.
    pub fn propagate_into(
        &self,
        w: &DVector<f64>,
        dt: f64,
        out: &mut DVector<f64>,
        scratch: &mut DVector<f64>,
    ) {
        out.copy_from(w);
        for ek in self.factors(dt) {
            product_into(ek, out, scratch);
            std::mem::swap(out, scratch);
        }
    }

    /// `m` advanced by `count` full steps, `exp(A h)^count m`, by the binary digits of
    /// `count` over the powers built once (a sensitivity's many steps in a few products).
    pub fn full_steps(&self, m: &DMatrix<f64>, count: usize) -> DMatrix<f64> {
        let powers = self.powers.get_or_init(|| {
            let mut p = vec![self.e[0].clone()];
            for k in 1..POWERS {
                let last = &p[k - 1];
                p.push(last * last);
            }
            p
        });
        let mut out = m.clone();
        let top = 1usize << (POWERS - 1);
        let mut rest = count;
        while rest >= 2 * top {
            out = &powers[POWERS - 1] * out;
            rest -= top;
        }
        for (k, power) in powers.iter().enumerate() {
            if rest >> k & 1 == 1 {
                out = power * out;
            }
        }
        out
    }

    /// The event functional that is nearest zero at `w`: the one an event there crossed.
    pub fn crossed(&self, w: &DVector<f64>) -> Option<&DVector<f64>> {
        self.events
            .iter()
            .min_by(|a, b| a.dot(w).abs().total_cmp(&b.dot(w).abs()))
    }

    /// The smallest event function at `w` (infinite when the phase has no events).
    fn margin(&self, w: &DVector<f64>) -> f64 {
        self.events
            .iter()
            .map(|l| l.dot(w))
            .fold(f64::INFINITY, f64::min)
    }

    /// The last sub-step `dt <= bound` (a sum of `h/2^k`, `k >= 1`) from `w0` at which
    /// `holds` is still true, by bisection on the exact solution, and the state there.
    pub fn last_holding(
        &self,
        w0: &DVector<f64>,
        bound: f64,
        holds: impl Fn(&DVector<f64>) -> bool,
    ) -> (f64, DVector<f64>) {
        let (mut lo, mut w_lo) = (0.0, w0.clone());
        let mut w_mid = w0.clone();
        let mut piece = self.step;
        for ek in &self.e[1..] {
            piece *= 0.5;
            if lo + piece > bound {
                continue;
            }
            product_into(ek, &w_lo, &mut w_mid);
            if holds(&w_mid) {
                lo += piece;
                std::mem::swap(&mut w_lo, &mut w_mid);
            }
        }
        (lo, w_lo)
    }

    /// The first event in the sub-step of length `dt` from `w0` to `w1`: the last time and
    /// state at which the phase still holds, or `None` when it holds throughout.
    pub fn first_event(
        &self,
        w0: &DVector<f64>,
        w1: &DVector<f64>,
        dt: f64,
    ) -> Option<(f64, DVector<f64>)> {
        let mut bound = (self.margin(w1) < 0.0).then_some(dt);
        for (l, r) in self.events.iter().zip(&self.rates) {
            // an interior minimum: the rate turns from negative to positive (a state on the
            // boundary, as just after an event, is left to the end-point test)
            if l.dot(w0) <= 0.0 || r.dot(w0) >= 0.0 || r.dot(w1) <= 0.0 {
                continue;
            }
            let (t_min, w_min) = self.last_holding(w0, dt, |w| r.dot(w) < 0.0);
            // the minimum lies within h/2^52 after t_min
            let t_after = (t_min + self.step / 2f64.powi(BISECTIONS as i32)).min(dt);
            if l.dot(&w_min) < 0.0 && bound.is_none_or(|b| t_after < b) {
                bound = Some(t_after);
            }
        }
        let bound = bound?;
        Some(self.last_holding(w0, bound, |w| self.margin(w) >= 0.0))
    }
}
