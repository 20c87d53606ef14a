//! The state between the slip integrator's nodes: the Hermite interpolant of a step's node
//! states and rates, which locates events inside a step and ends one early.

use nalgebra::DVector;

use super::collocation::{Collocation, Trial};

/// The Hermite interpolant of a step's node states and rates (Newton form on the doubled
/// nodes), degree `2m + 1`.
#[derive(Debug, Clone)]
pub(super) struct Dense {
    z: Vec<f64>,
    /// The divided differences `w[z_0..z_k]`, flat by `k`.
    coefficients: Vec<f64>,
    size: usize,
}

impl Dense {
    /// The interpolant of `trial`, a step of `c`.
    pub fn new(c: &Collocation, trial: &Trial) -> Self {
        let times = c.times();
        let rates = c.rates(trial);
        let z: Vec<f64> = times.iter().flat_map(|&t| [t, t]).collect();
        let (q, size) = (z.len(), trial.size());
        // in place: after order k, entry i holds w[z_{i-k}..z_i]
        let mut d = Vec::with_capacity(q * size);
        for i in 0..q {
            d.extend_from_slice(trial.state(i / 2));
        }
        for order in 1..q {
            for i in (order..q).rev() {
                let (low, high) = d.split_at_mut(i * size);
                let (previous, entry) = (&low[(i - 1) * size..], &mut high[..size]);
                if order == 1 && i % 2 == 1 {
                    entry.copy_from_slice(&rates[(i / 2) * size..(i / 2 + 1) * size]);
                } else {
                    let dz = z[i] - z[i - order];
                    for (e, p) in entry.iter_mut().zip(previous) {
                        *e = (*e - p) / dz;
                    }
                }
            }
        }
        Dense {
            z,
            coefficients: d,
            size,
        }
    }

    /// The state at time `t` into the step.
    pub fn at(&self, t: f64) -> DVector<f64> {
        let size = self.size;
        let q = self.z.len();
        let mut w = self.coefficients[(q - 1) * size..].to_vec();
        for k in (0..q - 1).rev() {
            let (c, dz) = (&self.coefficients[k * size..(k + 1) * size], t - self.z[k]);
            for (x, ck) in w.iter_mut().zip(c) {
                *x = *x * dz + ck;
            }
        }
        DVector::from_vec(w)
    }
}
