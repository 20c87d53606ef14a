//! The sequence driver of every study: the optima of a sequence of neighbouring problems
//! (the targets of a front, the steps of a sweep, the metals of a piezo's ranking) at a
//! fraction of one full search each, by the [`Plan`] that pays in each model.
//!
//! - **Branches** (the formula model): the two ends get the full multistart. From each end,
//!   every distinct local optimum found there is carried along the sequence as a start of the
//!   next problem (a branch); the forward pass adds [`GUARD_STARTS`] Latin-hypercube starts
//!   per point, and a full multistart wherever the best point's active set differs from its
//!   predecessor's (a constraint switched on or off, where a branch may stop being global).
//!   Each point keeps the better of its forward and backward answers. Every answer is a
//!   certified optimum of its own problem, started from points that depend on nothing but
//!   the sequence, so the result is the same for any thread count.
//! - **PointByPoint** (the simulation model): each point searched in order with the full search of
//!   `optimize` (every start, every local search, the basin hopping), with the designs the
//!   study offers as further candidates: the point's own hint, its neighbour's optimum and,
//!   where the study has a parameter, the [`secant`] prediction from the last two points. Its
//!   problems can share their runs from rest, and each point's certificate (its polls from
//!   rest) can run beside the next point's search, which then starts from the design before
//!   those polls. Then, where it pays, back: each point searched again from its right
//!   neighbour's design where that is faster under its own problem (a forward pass can lose
//!   a basin that a later point finds).
//!
//! Both plans reach the optimiser of a point only through [`Optimise`]: its search, the
//! design and local optima that search found, and its certificate.

use crate::direct_search::objective::{Objective, SharedRuns};
use crate::direct_search::{Neighbourhood, SearchSettings, starts};
use crate::model::Design;
use crate::optimize::{OptimizeSettings, Optimum, Status};
use crate::problem::Problem;

use super::{Optimise, Point, Seeds, StudyError, secant};

/// Latin-hypercube starts added to the carried branches at each point of the formula
/// model's forward pass.
pub const GUARD_STARTS: usize = 2;

/// How a study continues along its problems.
#[derive(Debug, Clone)]
pub enum Plan {
    /// The formula model's continuation over branches, from both ends.
    Branches {
        /// The multistart of every point.
        settings: OptimizeSettings,
        /// The full multistart optima of the first and last problems, where the study has
        /// them already.
        ends: Box<(Option<Optimum>, Option<Optimum>)>,
    },
    /// The simulation model's search point after point.
    PointByPoint(PointByPoint),
}

/// The simulation model's plan: what each point's search is offered, and what runs beside
/// it or after it.
#[derive(Debug, Clone)]
pub struct PointByPoint {
    /// The search of every point.
    pub settings: SearchSettings,
    /// Answers that stand, one entry a problem (empty: none do); such a point is not
    /// searched, in either pass.
    pub given: Vec<Option<Point>>,
    /// A design each problem starts from besides its neighbour's, one a problem (empty:
    /// none).
    pub hints: Vec<Design<f64>>,
    /// The study parameter of each problem, which the secant prediction steps along (empty:
    /// no prediction). A prediction bridges a point without an answer: the next point starts
    /// from the last points found; without one, only a solved neighbour is a start.
    pub parameters: Vec<f64>,
    /// Whether the problems share their runs from rest (they differ only in a constraint):
    /// then the spread starts are restored onto the constraints only until a point is found
    /// (the spread's designs that need no restoring are the same at every point, simulated
    /// once for the whole study; the user guide's design decisions, docs/src/decisions.md,
    /// give what restoring them onto every target cost and found).
    pub shared_runs: bool,
    /// Whether each point's certificate runs beside the next point's search (the two fill
    /// each other's idle thread, and the answer depends on no timing).
    pub pipelined: bool,
    /// Whether the backward pass runs.
    pub backward: bool,
}

impl Plan {
    /// How many times [`continue_along`] calls its `progress` for `points` problems: once as
    /// each point ends (the formula's ends count once, together), and once for each step of
    /// a backward pass that carries designs back.
    pub fn steps(&self, points: usize) -> usize {
        match self {
            Plan::Branches { .. } => points.max(1),
            Plan::PointByPoint(w) => {
                points
                    + if w.backward {
                        points.saturating_sub(1)
                    } else {
                        0
                    }
            }
        }
    }
}

/// The answer at each of `problems` by `plan`, in order; `progress` is called as each point
/// ends ([`Plan::steps`] times). A point the simulation model finds no design for answers
/// with status `infeasible` and the formula's least-violating design.
pub fn continue_along(
    problems: &[Problem],
    plan: Plan,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, StudyError> {
    match plan {
        Plan::Branches { settings, ends } => {
            let (first, last) = *ends;
            branches(problems, &settings, (first.map(Ok), last.map(Ok)), progress)
        }
        Plan::PointByPoint(walk) => {
            let mut out = forward(problems, &walk.settings, &walk, progress)?;
            if walk.backward {
                let kept: Vec<bool> = (0..problems.len())
                    .map(|i| walk.given(i).is_some())
                    .collect();
                backward_pass(problems, &mut out, &kept, &walk.settings, progress);
            }
            Ok(out)
        }
    }
}

/// The plan over branches, each point searched by `optimiser`: both ends (the study's
/// searches, or a full search), then a pass from each.
fn branches<'p, O: Optimise>(
    problems: &'p [Problem],
    optimiser: &O,
    ends: (Option<O::Searched<'p>>, Option<O::Searched<'p>>),
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, StudyError> {
    let n = problems.len();
    let end = |k: usize, given: Option<O::Searched<'p>>| {
        given.unwrap_or_else(|| optimiser.search(&problems[k], &Seeds::default()))
    };
    if n <= 1 {
        let only = problems
            .first()
            .map(|p| optimiser.certify(p, end(0, ends.0)));
        progress();
        return only.into_iter().collect();
    }
    let (first, last) = rayon::join(|| end(0, ends.0), || end(n - 1, ends.1));
    let first = Branch::of(optimiser, &problems[0], first)?;
    let last = Branch::of(optimiser, &problems[n - 1], last)?;
    progress();
    let (forward, backward) = rayon::join(
        || pass(problems, optimiser, first, true, progress),
        || pass(problems, optimiser, last, false, &|| {}),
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

/// A point's answer on a pass of branches, and the distinct local optima its search found
/// (the branches carried to the next point).
struct Branch {
    answer: Point,
    carried: Vec<Design<f64>>,
}

impl Branch {
    /// The branch of `problem` that `searched` found by `optimiser`.
    fn of<'p, O: Optimise>(
        optimiser: &O,
        problem: &'p Problem,
        searched: O::Searched<'p>,
    ) -> Result<Self, StudyError> {
        let carried = optimiser.local_optima(problem, &searched)?;
        let answer = optimiser.certify(problem, searched)?;
        Ok(Branch { answer, carried })
    }
}

/// One pass of branches along the sequence (forward from the first problem, or backward
/// from the last), each point started from the branches of the one before it.
fn pass<O: Optimise>(
    problems: &[Problem],
    optimiser: &O,
    anchor: Branch,
    forward: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Option<Point>>, StudyError> {
    let n = problems.len();
    let order: Vec<usize> = if forward {
        (0..n).collect()
    } else {
        (0..n).rev().collect()
    };
    let mut out: Vec<Option<Point>> = vec![None; n];
    let mut branches = anchor.carried;
    let mut previous = anchor.answer.active.clone();
    out[order[0]] = Some(anchor.answer);
    progress();
    // The far end is the other pass's anchor.
    for &k in &order[1..n - 1] {
        let guards = if forward { GUARD_STARTS } else { 0 };
        let seeds = Seeds {
            hood: Neighbourhood {
                near: &branches,
                ..Neighbourhood::default()
            },
            guards: (guards, k),
        };
        let search = optimiser.search(&problems[k], &seeds);
        let mut here = Branch::of(optimiser, &problems[k], search)?;
        let switched = here.answer.active != previous;
        if forward && (switched || here.answer.status != Some(Status::Optimal)) {
            let full = optimiser.search(&problems[k], &Seeds::default());
            let again = Branch::of(optimiser, &problems[k], full)?;
            if better(&again.answer, &here.answer) {
                here = again;
            }
        }
        previous = here.answer.active.clone();
        branches = here.carried;
        out[k] = Some(here.answer);
        progress();
    }
    Ok(out)
}

/// Whether `a` is a better answer than `b`: feasible where `b` is not, or faster by more
/// than rounding.
fn better(a: &Point, b: &Point) -> bool {
    match (a.solved(), b.solved()) {
        (true, false) => true,
        (false, _) => false,
        (true, true) => a.speed() > b.speed() * (1.0 + 1e-9),
    }
}

/// The forward pass of the point-by-point plan, each point searched by `optimiser`: each
/// point given, or searched from what the study offers it, its certificate run after its
/// search or beside the next one.
fn forward<O: Optimise>(
    problems: &[Problem],
    optimiser: &O,
    walk: &PointByPoint,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, StudyError> {
    let n = problems.len();
    let runs = SharedRuns::default();
    let mut done = Done {
        out: vec![None; n],
        found: Vec::new(),
        progress,
    };
    // the last point's search and its design, whose certificate runs beside the next
    // point's search
    let mut pending: Option<(usize, Design<f64>, O::Searched<'_>)> = None;
    for k in 0..=n {
        let mut before = done.found.clone();
        before.extend(pending.as_ref().map(|(i, d, _)| (*i, *d)));
        let last = pending.take();
        let (certified, searched) = rayon::join(
            || last.map(|(i, _, s)| (i, optimiser.certify(&problems[i], s))),
            || {
                (k < n && walk.given(k).is_none())
                    .then(|| walk.search(optimiser, &problems[k], k, &before, &runs))
            },
        );
        if let Some((i, c)) = certified {
            done.record(i, c?);
        }
        match searched {
            None => {
                if let Some(a) = walk.given(k) {
                    done.record(k, a.clone());
                }
            }
            Some(s) => match optimiser.found(&s).filter(|_| walk.pipelined) {
                Some(d) => pending = Some((k, d, s)),
                None => done.record(k, optimiser.certify(&problems[k], s)?),
            },
        }
    }
    let Done { out, .. } = done;
    Ok(out.into_iter().flatten().collect())
}

/// The forward pass's answers so far.
struct Done<'a> {
    /// Each point's answer, once it ends.
    out: Vec<Option<Point>>,
    /// Each solved point's index and design, in order.
    found: Vec<(usize, Design<f64>)>,
    progress: &'a (dyn Fn() + Sync),
}

impl Done<'_> {
    /// The `i`th point's answer `a`, as it ends.
    fn record(&mut self, i: usize, a: Point) {
        if a.solved() {
            self.found.push((i, a.evaluation.design.to_design()));
        }
        self.out[i] = Some(a);
        (self.progress)();
    }
}

impl PointByPoint {
    /// The study's answer at the `k`th point, where it has one.
    fn given(&self, k: usize) -> Option<&Point> {
        self.given.get(k).and_then(Option::as_ref)
    }

    /// The search by `optimiser` of the `k`th point, `problem`, up to its certificate, from
    /// the designs of the points `before` it (each one's index and design, in order).
    fn search<'p, O: Optimise>(
        &self,
        optimiser: &O,
        problem: &'p Problem,
        k: usize,
        before: &[(usize, Design<f64>)],
        runs: &SharedRuns,
    ) -> O::Searched<'p> {
        let near = self.near(k, before);
        let restore = !self.shared_runs || before.is_empty();
        let search = |restore_spread| {
            let hood = Neighbourhood {
                runs: self.shared_runs.then_some(runs),
                restore_spread,
                ..Neighbourhood::of(&near)
            };
            let seeds = Seeds {
                hood,
                guards: (0, 0),
            };
            optimiser.search(problem, &seeds)
        };
        // where no start walks without restoring the spread, searched again with it
        let searched = search(restore);
        if restore || optimiser.found(&searched).is_some() {
            return searched;
        }
        search(true)
    }

    /// The designs the `k`th point starts from besides the spread: its hint, the last
    /// point's design, and the secant prediction from the last two (`before`: each point's
    /// index and design, in order).
    fn near(&self, k: usize, before: &[(usize, Design<f64>)]) -> Vec<Design<f64>> {
        let mut near: Vec<Design<f64>> = self.hints.get(k).copied().into_iter().collect();
        let predicting = !self.parameters.is_empty();
        let neighbour = before
            .last()
            .filter(|(i, _)| predicting || i + 1 == k)
            .map(|(_, d)| *d);
        near.extend(neighbour);
        if let (true, [.., (ia, a), (ib, b)]) = (predicting, before) {
            let p = &self.parameters;
            near.push(secant(a, b, (p[k] - p[*ib]) / (p[*ib] - p[*ia])));
        }
        near
    }
}

/// The simulation model's backward pass: from the last point back to the first, each
/// point's answer [`carried_back`] from its right neighbour's where that is faster, except at
/// the points `kept`. `progress` is called as each step ends.
fn backward_pass(
    problems: &[Problem],
    answers: &mut [Point],
    kept: &[bool],
    w: &SearchSettings,
    progress: &(dyn Fn() + Sync),
) {
    let again = SearchSettings { starts: 0, ..*w };
    for i in (0..answers.len().saturating_sub(1)).rev() {
        if !kept[i]
            && let Some(a) = carried_back(&problems[i], &answers[i], &answers[i + 1], &again)
        {
            answers[i] = a;
        }
        progress();
    }
}

/// `problem`'s answer `here` searched again with `again` (the forward pass's search without
/// spread starts or the ladder, which the forward pass screened at this problem already)
/// from the design of `next` alone, where that design, simulated under this problem, is
/// faster than `here`; the new answer where it is faster still.
fn carried_back(
    problem: &Problem,
    here: &Point,
    next: &Point,
    again: &SearchSettings,
) -> Option<Point> {
    if !next.solved() || (here.solved() && here.speed() >= next.speed()) {
        return None;
    }
    let near = [next.evaluation.design.to_design()];
    // the carried design's run from rest, which the search confirms it by: a design that
    // does not walk here leaves the search no start
    let runs = SharedRuns::default();
    let carried = carried_speed(problem, &near[0], &runs);
    if carried == f64::NEG_INFINITY || (here.solved() && carried <= here.speed()) {
        return None;
    }
    let hood = Neighbourhood {
        runs: Some(&runs),
        ladder: false,
        ..Neighbourhood::of(&near)
    };
    let seeds = Seeds {
        hood,
        guards: (0, 0),
    };
    again
        .solve(problem, &seeds)
        .ok()
        .filter(|a| a.solved() && (!here.solved() || a.speed() > here.speed()))
}

/// The simulated speed (worst damping case) of `design` under `problem`'s own settings, as
/// the search's start near ([`starts::near`]: moved into its box and onto its constraints),
/// its run kept in `runs`; minus infinity where it cannot be.
fn carried_speed(problem: &Problem, design: &Design<f64>, runs: &SharedRuns) -> f64 {
    let Ok(bounds) = problem.require_bounds() else {
        return f64::NEG_INFINITY;
    };
    let exact = Objective::new(problem, bounds, problem.simulation).sharing(Some(runs));
    starts::near(&exact, std::slice::from_ref(design))
        .first()
        .map_or(f64::NEG_INFINITY, |s| exact.value(&s.point))
}
