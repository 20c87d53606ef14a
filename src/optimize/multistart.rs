//! Multistart: Latin-hypercube starting points over the log bounds, every start run in
//! parallel with rayon, the best feasible result kept (ties to the lowest start index, so
//! the answer does not depend on the thread count).
//!
//! The runs advance in fixed rounds of iterations. Between rounds, a run that has entered
//! the basin of an earlier start (its point within [`BASIN`] of that start's in every log
//! variable, with the same QP active set) stops: from there both reach the same KKT point,
//! and the earlier start reports it. The rounds are fixed and every decision is made on the
//! state between them, so the thread count changes no result.

use nalgebra::DVector;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::nlp::Nlp;
use super::run::Run;
use super::{OptimizeSettings, Optimum, StartResult};
use crate::model::Design;
use crate::problem::{Problem, ProblemError};

/// Distance in every log variable (0.1%) within which two runs with one active set are in
/// one basin.
pub const BASIN: f64 = 1e-2;

/// Iterations in each round; the last one repeats until every run has ended.
const ROUNDS: [u64; 5] = [3, 3, 6, 12, 24];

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

/// Runs every start in rounds, stopping those that join an earlier start's basin, and
/// returns each start's result by index. `progress` is called once per start as it ends.
pub fn run_all(
    nlp: &Nlp,
    starts: Vec<DVector<f64>>,
    settings: &OptimizeSettings,
    progress: &(dyn Fn() + Sync),
) -> Vec<StartResult> {
    let mut runs: Vec<Run> = starts
        .into_iter()
        .enumerate()
        .map(|(i, x0)| Run::new(nlp, x0, i))
        .collect();
    for round in 0.. {
        let length = ROUNDS[round.min(ROUNDS.len() - 1)];
        runs.par_iter_mut().filter(|r| r.live()).for_each(|r| {
            crate::cancel::checkpoint();
            r.advance(nlp, length, settings)
        });
        merge(&mut runs);
        if !runs.iter().any(Run::live) {
            break;
        }
    }
    runs.into_par_iter()
        .map(|r| {
            let result = r.finish(nlp, settings);
            progress();
            result
        })
        .collect()
}

/// Stops each live run that is in the basin of a lower-indexed run that is live or has
/// converged (and not itself merged).
fn merge(runs: &mut [Run]) {
    for j in 0..runs.len() {
        if !runs[j].live() {
            continue;
        }
        let leader = (0..j).find(|&i| {
            let (a, b) = (&runs[i], &runs[j]);
            (a.live() || a.converged())
                && a.merged_into.is_none()
                && a.working().is_some()
                && a.working() == b.working()
                && (&a.point - &b.point).amax() < BASIN
        });
        if let Some(i) = leader {
            runs[j].merged_into = Some(i);
        }
    }
}

/// Two local optima closer than this in every log variable are one.
const SAME_POINT: f64 = 1e-6;

/// The optimum of `problem` as a point of a study: started from the designs `near` (moved
/// into the box) and `guards` Latin-hypercube starts seeded by the point's `index`; a full
/// multistart ([`optimize`](super::optimize)) where that leaves no start.
pub fn optimize_near(
    problem: &Problem,
    settings: &OptimizeSettings,
    near: &[Design<f64>],
    (guards, index): (usize, usize),
) -> Result<Optimum, ProblemError> {
    let nlp = Nlp::new(problem, problem.require_bounds()?);
    let mut starts: Vec<DVector<f64>> = near.iter().map(|d| inside(&nlp, d)).collect();
    let seed = settings.seed.wrapping_add(1 + index as u64);
    starts.extend(latin_hypercube(&nlp, guards, seed));
    if starts.is_empty() {
        return super::optimize(problem, settings, &|| {});
    }
    Ok(super::optimize_from(&nlp, starts, settings, &|| {}))
}

/// The point of a design in a program, moved into its box.
fn inside(nlp: &Nlp, design: &Design<f64>) -> DVector<f64> {
    let mut x = nlp.point(design);
    for j in 0..x.len() {
        x[j] = x[j].clamp(nlp.lower[j], nlp.upper[j]);
    }
    x
}

/// The distinct converged local optima of a multistart `o` of `problem`, as designs, best
/// first: the branches a study carries to its next point.
pub fn distinct(problem: &Problem, o: &Optimum) -> Result<Vec<Design<f64>>, ProblemError> {
    let nlp = Nlp::new(problem, problem.require_bounds()?);
    let mut found: Vec<&StartResult> = o.starts.iter().filter(|r| r.converged).collect();
    found.sort_by(|a, b| {
        b.objective
            .total_cmp(&a.objective)
            .then(a.index.cmp(&b.index))
    });
    let mut kept: Vec<&StartResult> = Vec::new();
    for r in found {
        if kept
            .iter()
            .all(|k| (&k.point - &r.point).amax() >= SAME_POINT)
        {
            kept.push(r);
        }
    }
    Ok(kept.into_iter().map(|r| nlp.design(&r.point)).collect())
}
