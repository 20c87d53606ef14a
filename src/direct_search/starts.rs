//! Starting points of the simulation model's search: the formula's optima under a ladder of
//! frequency caps (cheap, certified, and where the formula is most nearly right), and designs
//! spread over the whole feasible set (the simulated speed has basins far from any formula
//! optimum).

use std::ops::Range;

use nalgebra::DVector;
use rayon::prelude::*;

use super::objective::Objective;
use crate::model::Design;
use crate::optimize::{self, OptimizeSettings, Status, multistart};

/// The frequency-ratio caps `f <= r f0` of the ladder.
pub const LADDER: [f64; 13] = [
    2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 20.0, 24.0,
];

/// A starting point and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The point, in the program's log variables.
    pub point: DVector<f64>,
    /// `"formula optimum, f <= 4 f0"`, `"formula optimum"` or `"spread start 7"`.
    pub origin: String,
}

/// The formula's optimum of the problem under each cap of the ladder below its own cap (and
/// uncapped), where it is feasible in the simulation model.
pub fn ladder(objective: &Objective, formula: &OptimizeSettings) -> Vec<Start> {
    let problem = objective.nlp.problem;
    let own = problem.constraints.max_frequency_ratio;
    let floor = problem.constraints.min_frequency_ratio;
    let mut caps: Vec<Option<f64>> = LADDER
        .iter()
        .filter(|&&r| own.is_none_or(|c| r < c) && r > floor)
        .map(|&r| Some(r))
        .collect();
    caps.push(None);
    caps.par_iter()
        .filter_map(|cap| {
            let mut p = problem.clone();
            if cap.is_some() {
                p.constraints.max_frequency_ratio = *cap;
            }
            let o = optimize::optimize(&p, formula, &|| {}).ok()?;
            let point = objective.nlp.point(&o.evaluation.design.to_design());
            let usable = o.status != Status::Infeasible && objective.feasible(&point);
            usable.then(|| Start {
                point,
                origin: match cap {
                    Some(r) => format!("formula optimum, f <= {r} f0"),
                    None => "formula optimum".to_string(),
                },
            })
        })
        .collect()
}

/// The given designs as starts, each clipped to the box and restored onto the feasible set
/// where it misses it.
pub fn near(objective: &Objective, designs: &[Design<f64>]) -> Vec<Start> {
    let nlp = &objective.nlp;
    designs
        .iter()
        .enumerate()
        .filter_map(|(i, d)| {
            let mut x = nlp.point(d);
            for j in 0..x.len() {
                x[j] = x[j].clamp(nlp.lower[j], nlp.upper[j]);
            }
            let x = if objective.feasible(&x) {
                Some(x)
            } else {
                objective.restore(&x)
            };
            x.map(|point| Start {
                point,
                origin: format!("design near {i}"),
            })
        })
        .collect()
}

/// Hypercubes drawn for the spread before any point is restored: the feasible set can be a
/// small corner of the box, and points restored onto it crowd onto a few of its vertices.
pub const SPREAD_ROUNDS: u64 = 64;

/// Up to `count` feasible points spread over the box, in order: the feasible points of
/// seeded Latin hypercubes (up to [`SPREAD_ROUNDS`] of them); where these are fewer than
/// `count` and `restore` is on, the first hypercube's infeasible points restored onto the
/// feasible set make up the rest. Without `restore`, a subset of the same designs under the
/// same names: those that needed no restoring.
pub fn spread(objective: &Objective, count: usize, seed: u64, restore: bool) -> Vec<Start> {
    let cube = |round: u64| {
        multistart::latin_hypercube(&objective.nlp, count.max(1), seed.wrapping_add(round))
    };
    let mut out: Vec<Start> = Vec::new();
    let name = |k: usize| format!("spread start {k}");
    for round in 0..SPREAD_ROUNDS {
        for x in cube(round).into_iter().filter(|x| objective.feasible(x)) {
            if out.len() < count {
                out.push(Start {
                    point: x,
                    origin: name(out.len()),
                });
            }
        }
        if out.len() >= count {
            return out;
        }
    }
    if restore {
        let restored: Vec<DVector<f64>> = cube(0)
            .into_iter()
            .filter(|x| !objective.feasible(x))
            .filter_map(|x| objective.restore(&x))
            .collect();
        for x in restored {
            if out.len() < count {
                out.push(Start {
                    point: x,
                    origin: name(out.len()),
                });
            }
        }
    }
    out
}

/// Up to `count` feasible points around `centre`: each log variable moved uniformly within
/// `radius` (a Latin hypercube on that cube, seeded), kept in the box and restored onto the
/// feasible set where it misses it.
pub fn around(
    objective: &Objective,
    centre: &DVector<f64>,
    count: usize,
    radius: f64,
    seed: u64,
) -> Vec<Start> {
    let nlp = &objective.nlp;
    let mut local = nlp.clone();
    for j in 0..centre.len() {
        local.lower[j] = (centre[j] - radius).max(nlp.lower[j]);
        local.upper[j] = (centre[j] + radius).min(nlp.upper[j]);
    }
    multistart::latin_hypercube(&local, count, seed)
        .into_iter()
        .filter_map(|x| {
            if objective.feasible(&x) {
                Some(x)
            } else {
                objective.restore(&x)
            }
        })
        .enumerate()
        .map(|(k, point)| Start {
            point,
            origin: format!("hop {k}"),
        })
        .collect()
}

/// The screening values of the starts `all`: each start's simulated speed with the search
/// settings (`search`), except that a design near (the starts at `near`, a study's
/// neighbouring optima) that those settings reject (its motion does not settle, or its tip
/// does not stick, within their periods) is judged by its run with the problem's own
/// settings (`exact`), which the confirmation runs anyway: a neighbour's optimum can take a
/// thousand periods to settle, and the screening would otherwise pass it over for a slower
/// basin. `progress` is called as each start is screened.
pub fn screen(
    search: &Objective,
    exact: &Objective,
    all: &[Start],
    near: Range<usize>,
    progress: &(dyn Fn() + Sync),
) -> Vec<f64> {
    (0..all.len())
        .into_par_iter()
        .map(|i| {
            let v = match search.value(&all[i].point) {
                v if v == f64::NEG_INFINITY && near.contains(&i) => exact.value(&all[i].point),
                v => v,
            };
            progress();
            v
        })
        .collect()
}

/// The drive frequency, as a fraction of the leg's natural frequency, below which a spread
/// start is screened last ([`screen_quick_first`]): a leg driven that slowly moves
/// quasi-statically, its fastest mode ringing through hundreds of exact steps a
/// half-period, so that its run costs tens of times another's.
pub const QUASI_STATIC: f64 = 0.5;

/// Whether the design at `x` is driven below [`QUASI_STATIC`] of its natural frequency.
pub fn quasi_static(objective: &Objective, x: &DVector<f64>) -> bool {
    let p = objective.nlp.problem;
    let d = objective.nlp.design(x);
    d.frequency < QUASI_STATIC * p.model.evaluate(&d, p.friction).natural_frequency
}

/// The screening values of `all` as [`screen`] gives them, except that the quasi-static
/// starts among the spread ones (`spread`, after the designs near) are screened only where
/// fewer than `wanted` other starts (not near) have a finite value: minus infinity
/// otherwise, as they would not be among the `wanted` best (a quasi-static leg walks by the
/// stroke of its static deflection a period, slower than a leg driven near resonance).
pub fn screen_quick_first(
    search: &Objective,
    exact: &Objective,
    all: &[Start],
    (near, spread): (Range<usize>, Range<usize>),
    wanted: usize,
    progress: &(dyn Fn() + Sync),
) -> Vec<f64> {
    let slow: Vec<bool> = (0..all.len())
        .map(|i| spread.contains(&i) && quasi_static(search, &all[i].point))
        .collect();
    let pick = |want: bool| -> Vec<Start> {
        (0..all.len())
            .filter(|&i| slow[i] == want)
            .map(|i| all[i].clone())
            .collect()
    };
    // the slow starts are spread ones, after every design near: `near` stays in place
    let quick = screen(search, exact, &pick(false), near.clone(), progress);
    let walking = (0..quick.len())
        .filter(|&i| !near.contains(&i) && quick[i].is_finite())
        .count();
    let slow_starts = pick(true);
    let slow_values = if walking < wanted {
        screen(search, exact, &slow_starts, 0..0, progress)
    } else {
        slow_starts.iter().for_each(|_| progress());
        vec![f64::NEG_INFINITY; slow_starts.len()]
    };
    let (mut q, mut s) = (quick.into_iter(), slow_values.into_iter());
    slow.iter()
        .map(|&is_slow| {
            let next = if is_slow { s.next() } else { q.next() };
            next.unwrap_or(f64::NEG_INFINITY)
        })
        .collect()
}
