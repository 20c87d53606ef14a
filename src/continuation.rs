//! Continuation: the optima of a sequence of neighbouring problems (the targets of a front,
//! the steps of a sweep) at a fraction of one multistart each.
//!
//! The two ends get the full multistart ([`optimize::optimize`]). From each end, every
//! distinct local optimum found there is carried along the sequence as a start of the next
//! problem (a branch); the forward pass adds [`GUARD_STARTS`] Latin-hypercube starts per
//! point, and a full multistart wherever the best point's active set differs from its
//! predecessor's (a constraint switched on or off, where a branch may stop being global).
//! Each point keeps the better of its forward and backward answers. Every answer is a
//! certified optimum of its own problem, started from points that depend on nothing but the
//! sequence, so the result is the same for any thread count.

use nalgebra::DVector;

use crate::model::Design;
use crate::optimize::nlp::Nlp;
use crate::optimize::{self, OptimizeSettings, Optimum, Status, multistart};
use crate::problem::{Problem, ProblemError};

/// Latin-hypercube starts added to the carried branches at each point of the forward pass.
pub const GUARD_STARTS: usize = 2;

/// Two local optima closer than this in every log variable are one.
const SAME_POINT: f64 = 1e-6;

/// The optimum of each problem of a sequence; `ends` are the full multistart optima of its
/// first and last problems where the caller has them already.
pub fn solve_sequence(
    problems: &[Problem],
    settings: &OptimizeSettings,
    ends: (Option<Optimum>, Option<Optimum>),
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Optimum>, ProblemError> {
    let n = problems.len();
    let full = |k: usize| optimize::optimize(&problems[k], settings, &|| {});
    if n <= 1 {
        let only = problems.first().map(|_| ends.0.map_or_else(|| full(0), Ok));
        progress();
        return only.into_iter().collect();
    }
    let (first, last) = rayon::join(
        || ends.0.map_or_else(|| full(0), Ok),
        || ends.1.map_or_else(|| full(n - 1), Ok),
    );
    let (first, last) = (first?, last?);
    progress();
    let (forward, backward) = rayon::join(
        || pass(problems, settings, first, true, progress),
        || pass(problems, settings, last, false, &|| {}),
    );
    let (forward, backward) = (forward?, backward?);
    Ok(forward
        .into_iter()
        .zip(backward)
        .filter_map(|pair| match pair {
            (Some(f), Some(b)) => Some(if better(&b, &f) { b } else { f }),
            (f, b) => f.or(b),
        })
        .collect())
}

/// One pass along the sequence (forward from the first problem, or backward from the
/// last), each point started from the branches of the one before it.
fn pass(
    problems: &[Problem],
    settings: &OptimizeSettings,
    anchor: Optimum,
    forward: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Option<Optimum>>, ProblemError> {
    let n = problems.len();
    let order: Vec<usize> = if forward {
        (0..n).collect()
    } else {
        (0..n).rev().collect()
    };
    let mut out: Vec<Option<Optimum>> = vec![None; n];
    let mut branches = distinct(&problems[order[0]], &anchor)?;
    let mut previous = anchor.certificate.active_names();
    out[order[0]] = Some(anchor);
    progress();
    // The far end is the other pass's anchor.
    for &k in &order[1..n - 1] {
        let guards = if forward { GUARD_STARTS } else { 0 };
        let mut o = from_branches(&problems[k], settings, &branches, guards, k)?;
        let active = o.certificate.active_names();
        if forward && (active != previous || o.status != Status::Optimal) {
            let again = optimize::optimize(&problems[k], settings, &|| {})?;
            if better(&again, &o) {
                o = again;
            } else {
                branches.extend(distinct(&problems[k], &again)?);
            }
        }
        previous = o.certificate.active_names();
        branches = distinct(&problems[k], &o)?;
        out[k] = Some(o);
        progress();
    }
    Ok(out)
}

/// The optimum of `problem` started from the distinct local optima `of` found for `near`,
/// a problem with the same bounds whose global optimum is known to be `problem`'s too.
pub fn warm(
    problem: &Problem,
    settings: &OptimizeSettings,
    near: &Problem,
    of: &Optimum,
) -> Result<Optimum, ProblemError> {
    from_branches(problem, settings, &distinct(near, of)?, 0, 0)
}

/// Optimises `problem` from the carried branch designs and `guards` Latin-hypercube starts
/// (seeded by the point's index).
fn from_branches(
    problem: &Problem,
    settings: &OptimizeSettings,
    branches: &[Design<f64>],
    guards: usize,
    index: usize,
) -> Result<Optimum, ProblemError> {
    let nlp = Nlp::new(problem, problem.require_bounds()?);
    let mut starts: Vec<DVector<f64>> = branches.iter().map(|d| inside(&nlp, d)).collect();
    let seed = settings.seed.wrapping_add(1 + index as u64);
    starts.extend(multistart::latin_hypercube(&nlp, guards, seed));
    if starts.is_empty() {
        return optimize::optimize(problem, settings, &|| {});
    }
    Ok(optimize::optimize_from(&nlp, starts, settings, &|| {}))
}

/// The point of a design in a program, moved into its box.
fn inside(nlp: &Nlp, design: &Design<f64>) -> DVector<f64> {
    let mut x = nlp.point(design);
    for j in 0..x.len() {
        x[j] = x[j].clamp(nlp.lower[j], nlp.upper[j]);
    }
    x
}

/// The distinct converged local optima of a multistart of `problem`, as designs, best
/// first.
fn distinct(problem: &Problem, o: &Optimum) -> Result<Vec<Design<f64>>, ProblemError> {
    let nlp = Nlp::new(problem, problem.require_bounds()?);
    let mut found: Vec<&optimize::StartResult> = o.starts.iter().filter(|r| r.converged).collect();
    found.sort_by(|a, b| {
        b.objective
            .total_cmp(&a.objective)
            .then(a.index.cmp(&b.index))
    });
    let mut kept: Vec<&optimize::StartResult> = Vec::new();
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

/// Whether `a` is a better answer than `b`: feasible where `b` is not, or faster by more
/// than rounding.
fn better(a: &Optimum, b: &Optimum) -> bool {
    let solved = |o: &Optimum| o.status != Status::Infeasible;
    match (solved(a), solved(b)) {
        (true, false) => true,
        (false, _) => false,
        (true, true) => {
            a.evaluation.performance.speed > b.evaluation.performance.speed * (1.0 + 1e-9)
        }
    }
}
