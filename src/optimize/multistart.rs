//! Multistart: Latin-hypercube starting points over the log bounds, every start run in
//! parallel with rayon, the best feasible result kept (ties to the lowest start index, so
//! the answer does not depend on the thread count).

use nalgebra::DVector;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::nlp::Nlp;

/// `count` points of a Latin hypercube over the program's box, from `seed`.
pub fn latin_hypercube(nlp: &Nlp, count: usize, seed: u64) -> Vec<DVector<f64>> {
    let n = nlp.dim();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n);
    for j in 0..n {
        let mut cells: Vec<usize> = (0..count).collect();
        cells.shuffle(&mut rng);
        let (lo, hi) = (nlp.lower[j], nlp.upper[j]);
        columns.push(
            cells
                .into_iter()
                .map(|c| lo + (hi - lo) * (c as f64 + rng.random::<f64>()) / count as f64)
                .collect(),
        );
    }
    (0..count)
        .map(|i| DVector::from_iterator(n, columns.iter().map(|col| col[i])))
        .collect()
}
