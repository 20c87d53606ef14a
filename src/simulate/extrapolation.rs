//! The integrator of the vertical model's slip phase, the one phase whose equations are not
//! linear: Gragg-Bulirsch-Stoer extrapolation (Hairer, Norsett & Wanner, *Solving Ordinary
//! Differential Equations I*, section II.9). Each step runs the explicit midpoint rule with
//! `2, 4, 6, 8` sub-steps, whose error expands in even powers of the sub-step, and
//! extrapolates the four results to sub-step zero (Aitken-Neville): order 8 from 17
//! evaluations of the right-hand side. The difference from the order-6 value estimates the
//! error, which sets the next step. A step of any length from the same start is as good as
//! the step it shortens, so events are located on the steps themselves.

use nalgebra::DVector;

/// Sub-steps of the midpoint rule in each column of the extrapolation.
const SEQUENCE: [usize; 4] = [2, 4, 6, 8];

/// One extrapolated step of `w' = f(w)` from `w0` over `h`: the order-8 value and its
/// error against the order-6 one.
pub fn step(
    f: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    f0: &DVector<f64>,
    w0: &DVector<f64>,
    h: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut row: Vec<DVector<f64>> = Vec::with_capacity(SEQUENCE.len());
    for (j, &n) in SEQUENCE.iter().enumerate() {
        let sub = h / n as f64;
        let mut previous = w0.clone();
        let mut current = w0 + f0 * sub;
        for _ in 1..n {
            // previous <- previous + 2 sub f(current), then swap: the midpoint recursion
            previous.axpy(2.0 * sub, &f(&current), 1.0);
            std::mem::swap(&mut previous, &mut current);
        }
        // Aitken-Neville: T_jk = T_j,k-1 + (T_j,k-1 - T_j-1,k-1)/((n_j/n_j-k)^2 - 1)
        let mut next_row = Vec::with_capacity(j + 1);
        next_row.push(current);
        for k in 1..=j {
            let ratio = (n as f64 / SEQUENCE[j - k] as f64).powi(2);
            let t = &next_row[k - 1] + (&next_row[k - 1] - &row[k - 1]) / (ratio - 1.0);
            next_row.push(t);
        }
        row = next_row;
    }
    let best = row[SEQUENCE.len() - 1].clone();
    let error = &best - &row[SEQUENCE.len() - 2];
    (best, error)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On `w' = i omega w` (a rotation) one step of `h` has error `O(h^9)`: halving `h`
    /// divides it by about `2^9 = 512`, and the estimate bounds it.
    #[test]
    fn order_eight_on_a_rotation() {
        let omega = 3.0;
        let f = |w: &DVector<f64>| DVector::from_vec(vec![-omega * w[1], omega * w[0]]);
        let w0 = DVector::from_vec(vec![1.0, 0.0]);
        let error = |h: f64| {
            let (w, estimate) = step(&f, &f(&w0), &w0, h);
            let exact = DVector::from_vec(vec![(omega * h).cos(), (omega * h).sin()]);
            ((w - exact).norm(), estimate.norm())
        };
        let (e1, est1) = error(0.2);
        let (e2, _) = error(0.1);
        let order = (e1 / e2).log2();
        assert!((order - 9.0).abs() < 0.5, "local order {order}: {e1} {e2}");
        assert!(est1 >= e1, "estimate {est1} below the error {e1}");
    }
}
