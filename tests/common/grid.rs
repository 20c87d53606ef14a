//! The independent check of an optimum: the best feasible point of a regular grid.

use nalgebra::DVector;
use stickslip::optimize::nlp::Nlp;

/// The largest objective of `nlp` over the feasible points of a grid of `steps` points per
/// variable spanning `lo..hi` (log variables), and the point where it is.
pub fn best_on_grid(
    nlp: &Nlp,
    steps: usize,
    lo: &DVector<f64>,
    hi: &DVector<f64>,
) -> (f64, DVector<f64>) {
    let n = nlp.dim();
    let mut top = f64::NEG_INFINITY;
    let mut arg = lo.clone();
    for i in 0..steps.pow(n as u32) {
        let mut k = i;
        let x = DVector::from_fn(n, |j, _| {
            let t = (k % steps) as f64 / (steps - 1) as f64;
            k /= steps;
            lo[j] + t * (hi[j] - lo[j])
        });
        let v = nlp.values(&x);
        if v.slacks.iter().all(|&s| s >= 0.0) && v.objective > top {
            top = v.objective;
            arg = x;
        }
    }
    (top, arg)
}
