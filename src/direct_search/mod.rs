//! The fastest leg that walks: the optimum of the simulated speed under every constraint.
//!
//! 1. **Starts**: the formula's optima under a ladder of caps `f <= r f0` and designs spread
//!    over the feasible set ([`starts`]), each simulated with the search settings (a looser
//!    settling tolerance and fewer periods than a report); in a study, a neighbouring
//!    optimum that those settings reject is judged by its run with the problem's own
//!    ([`starts::screen`]).
//! 2. **Local searches**: compass searches ([`search`]) from the best few distinct starts,
//!    raced by successive halving (the better half of them polls on at each rung, one is
//!    left to finish), in parallel, deterministic for any thread count, each down to a step
//!    of 0.04. A study's neighbouring optimum is not searched here: it is a local optimum of
//!    a problem close by, and the refinement below moves it.
//! 3. **Confirmation**: the candidates re-simulated with the problem's own settings, the best
//!    kept, refined by a compass search with those settings (in a study, each run started
//!    from the state the best candidate's run ends in and extrapolated toward its orbit,
//!    [`Warmup`](crate::simulate::Warmup): it settles in far fewer periods), then
//!    polled at [`SearchSettings::poll_step`] with those settings, from rest, until no move
//!    along one variable gains more than [`SearchSettings::gain_tolerance`]: then `optimal`
//!    ([`Searched::certify`], apart so that a study can run it beside its next search).
//!
//! Every figure reported is that of a run from rest identical to `simulate` of the design.

mod certify;
pub mod infeasible;
pub mod objective;
mod optimum;
mod race;
pub mod search;
mod settings;
pub mod starts;

pub use certify::Searched;
pub use infeasible::NoDesign;
pub use optimum::{SearchError, SearchOptimum, SearchReport, end_name};
pub use settings::{HOP_RADIUS, SearchSettings, search_settings};

use std::time::Instant;

use nalgebra::DVector;
use rayon::prelude::*;

use crate::model::Design;
use crate::problem::{Bounds, Problem};
use crate::simulate::{SimulationSettings, State as SimState};
use objective::{Objective, SharedRuns};

use starts::Start;

/// The start indices of the best `count` distinct finite values (ties to the lower index).
fn best_distinct(starts: &[Start], values: &[f64], count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..starts.len())
        .filter(|&i| values[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
    let mut picked: Vec<usize> = Vec::new();
    for i in order {
        let far = picked
            .iter()
            .all(|&j| (&starts[i].point - &starts[j].point).amax() > 0.05);
        if far && picked.len() < count {
            picked.push(i);
        }
    }
    picked
}

/// The smallest step of the local searches from the starts: the refinement of the best
/// candidate, with the problem's own settings, takes its steps on from twice the poll step.
const LOCAL_MIN_STEP: f64 = 0.04;

/// A point and the states of its rating ([`Objective::rate`]).
type Rated = (DVector<f64>, Vec<SimState>);

/// A compass search from `x0` (rated from `near`) with steps from `first` down to `last`:
/// its end and the states of its rating.
fn local_search(
    objective: &Objective,
    (x0, near): (&DVector<f64>, &[SimState]),
    w: &SearchSettings,
    (first, last): (f64, f64),
) -> Rated {
    let leg = race::Leg::new(x0, near, w, (first, last));
    let leg = leg.advance(objective, w.max_iterations);
    (leg.x, leg.solver.centre)
}

/// Basin hopping from the best candidate `x`: [`SearchSettings::hops`] designs around it,
/// screened with the search settings; from the best of them, if it beats `x` there, a
/// compass search; its end replaces `x` if it is faster with the problem's own settings.
fn hop(
    (search, exact): (&Objective, &Objective),
    (x, states): Rated,
    origin: String,
    w: &SearchSettings,
) -> (Rated, String) {
    if w.hops == 0 {
        return ((x, states), origin);
    }
    let around = starts::around(search, &x, w.hops, HOP_RADIUS, w.seed);
    let values: Vec<f64> = around
        .par_iter()
        .map(|s| search.rate(&s.point, &states).0)
        .collect();
    let here = search.rate(&x, &states).0;
    let Some(i) = (0..around.len())
        .filter(|&i| values[i] > here)
        .max_by(|&a, &b| values[a].total_cmp(&values[b]).then(b.cmp(&a)))
    else {
        return ((x, states), origin);
    };
    let (y, y_states) = local_search(
        search,
        (&around[i].point, &states),
        w,
        (w.initial_step / 4.0, w.poll_step),
    );
    if exact.rate(&y, &y_states).0 > exact.rate(&x, &states).0 {
        (
            (y, y_states),
            format!("{origin}, then {}", around[i].origin),
        )
    } else {
        ((x, states), origin)
    }
}

/// What a study gives the search of one of its points: designs and runs it has already,
/// and which of the search's own starts it has screened at this problem already. A search
/// on its own ([`Neighbourhood::default`]) has no designs near, shares no runs, starts from
/// the ladder and restores every spread start, and refines from rest.
#[derive(Debug, Clone, Copy)]
pub struct Neighbourhood<'a> {
    /// Designs close by (its neighbours' optima, a prediction), as further starts.
    pub near: &'a [Design<f64>],
    /// The runs from rest the study's problems share, where they simulate alike.
    pub runs: Option<&'a SharedRuns>,
    /// Whether the formula's optima under the ladder of frequency caps are starts (a
    /// continuation's backward pass searches without them: its forward pass screened them at
    /// the same problem already).
    pub ladder: bool,
    /// Whether a spread start that misses the constraints is restored onto them (else
    /// dropped: a front's points after the first keep only the spread's designs that meet
    /// their target as they are, which every point shares and simulates once).
    pub restore_spread: bool,
    /// Whether the refinement's runs start warm and are extrapolated toward their orbits (a
    /// study's point, whose neighbour's optimum is a candidate): fewer periods a run; every
    /// figure reported stays a run from rest.
    pub warm_refinement: bool,
}

impl Default for Neighbourhood<'_> {
    fn default() -> Self {
        Neighbourhood {
            near: &[],
            runs: None,
            ladder: true,
            restore_spread: true,
            warm_refinement: false,
        }
    }
}

impl<'a> Neighbourhood<'a> {
    /// The designs `near` as a study's point offers them: no shared runs, and the refinement
    /// started warm.
    pub fn of(near: &'a [Design<f64>]) -> Self {
        Neighbourhood {
            near,
            warm_refinement: true,
            ..Neighbourhood::default()
        }
    }
}

/// Optimises the simulated speed of `problem` under `settings` (the report's simulation).
pub fn optimize(
    problem: &Problem,
    settings: &SimulationSettings,
    w: &SearchSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<SearchOptimum, SearchError> {
    optimize_near(problem, settings, w, Neighbourhood::default(), progress)
}

/// [`optimize`] as a point of a study: with the designs near as further starts, and the
/// study's shared runs.
pub fn optimize_near(
    problem: &Problem,
    settings: &SimulationSettings,
    w: &SearchSettings,
    hood: Neighbourhood,
    progress: &(dyn Fn() + Sync),
) -> Result<SearchOptimum, SearchError> {
    search_near(problem, settings, w, hood, progress)?.certify()
}

/// [`optimize_near`] up to its certificate: steps 1 to 3 of the module's method, up to the
/// polls from rest ([`Searched::certify`] runs those).
pub fn search_near<'a>(
    problem: &'a Problem,
    settings: &SimulationSettings,
    w: &SearchSettings,
    hood: Neighbourhood,
    progress: &(dyn Fn() + Sync),
) -> Result<Searched<'a>, SearchError> {
    let clock = Instant::now();
    w.validate()?;
    settings.validate()?;
    let bounds = problem.require_bounds()?;
    let search = Objective::new(problem, bounds, search_settings(settings))
        .rated_by_gait()
        .sharing(hood.runs);
    let exact = Objective::new(problem, bounds, *settings)
        .rated_by_gait()
        .sharing(hood.runs);
    let mut all = if hood.ladder {
        starts::ladder(&search, &w.formula)
    } else {
        Vec::new()
    };
    let ladder_starts = all.len();
    let near_starts = starts::near(&search, hood.near);
    let near_count = near_starts.len();
    all.extend(near_starts);
    let restore = hood.restore_spread;
    let spread_from = all.len();
    all.extend(starts::spread(&search, w.starts, w.seed, restore));
    if all.is_empty() {
        return Err(SearchError::Infeasible(NoDesign::no_start(
            &search.nlp,
            &w.formula,
        )));
    }
    let near_range = ladder_starts..ladder_starts + near_count;
    let ranges = (near_range.clone(), spread_from..all.len());
    let values =
        starts::screen_quick_first(&search, &exact, &all, ranges, w.local_searches, progress);
    // a design near is a candidate as it is, and takes no local search's place
    let spread_values: Vec<f64> = (0..all.len())
        .map(|i| match near_range.contains(&i) {
            true => f64::NEG_INFINITY,
            false => values[i],
        })
        .collect();
    let picks = best_distinct(&all, &spread_values, w.local_searches);
    let legs: Vec<race::Leg> = picks
        .iter()
        .map(|&i| race::Leg::new(&all[i].point, &[], w, (w.initial_step, LOCAL_MIN_STEP)))
        .collect();
    let ends = race::race(&search, legs, w.max_iterations);
    // confirm with the problem's own settings: the searches' ends, the best ladder start and
    // every neighbouring optimum (a local optimum of a problem close to this one, which the
    // refinement takes the rest of the way: a study never falls below its neighbour's design)
    let mut candidates: Vec<(Rated, String)> = ends
        .into_iter()
        .zip(&picks)
        .map(|(leg, &i)| ((leg.x, leg.solver.centre), all[i].origin.clone()))
        .collect();
    if let Some(i) =
        (0..ladder_starts).max_by(|&a, &b| values[a].total_cmp(&values[b]).then(b.cmp(&a)))
    {
        candidates.push(((all[i].point.clone(), Vec::new()), all[i].origin.clone()));
    }
    for s in &all[near_range.clone()] {
        candidates.push(((s.point.clone(), Vec::new()), s.origin.clone()));
    }
    let exact_values: Vec<f64> = candidates
        .par_iter()
        .map(|((x, states), _)| exact.rate(x, states).0)
        .collect();
    let best = (0..candidates.len())
        .filter(|&i| exact_values[i].is_finite())
        .max_by(|&a, &b| exact_values[a].total_cmp(&exact_values[b]).then(b.cmp(&a)))
        .ok_or_else(|| {
            SearchError::Infeasible(NoDesign::because(
                "no candidate design could be simulated (or settled)",
            ))
        })?;
    let (x, origin) = candidates.swap_remove(best);
    let (x, origin) = hop((&search, &exact), x, origin, w);
    let warm = hood.warm_refinement;
    let ((x, states), fx, (warm_simulations, warm_periods)) = refine(&exact, bounds, x, w, warm);
    Ok(Searched {
        search,
        exact,
        x,
        states,
        fx,
        starts: all.len(),
        ladder_starts,
        local_searches: picks.len(),
        origin,
        warm_simulations,
        warm_periods,
        w: *w,
        clock,
    })
}

/// The best candidate `x` refined with the problem's own settings (`exact`'s), to half the
/// poll step. With `warm` (a study's point), where the objective is not gait-rated, each of
/// the refinement's runs starts warm, from the state the run from rest of `x` ends in, and is extrapolated toward
/// its orbit. Returns the end with its rating's states, its speed, and the warm runs'
/// count and periods.
fn refine(
    exact: &Objective,
    bounds: &Bounds,
    (x, states): Rated,
    w: &SearchSettings,
    warm: bool,
) -> (Rated, f64, (usize, usize)) {
    let warm = (warm && !exact.gait_rated())
        .then(|| exact.end_states(&x))
        .flatten()
        .map(|states| {
            Objective::new(exact.nlp.problem, bounds, exact.settings)
                .warm_started(states)
                .extrapolated()
        });
    let refining = warm.as_ref().unwrap_or(exact);
    let (refined, refined_states) = local_search(
        refining,
        (&x, &states),
        w,
        (2.0 * w.poll_step, 0.5 * w.poll_step),
    );
    // a warm-started search rates designs by other runs than from rest: keep its end only
    // where the objective agrees that it is faster
    let fr = exact.rate(&refined, &refined_states);
    let f0 = exact.rate(&x, &states);
    let (end, fx) = if fr.0 >= f0.0 || warm.is_none() {
        ((refined, fr.1), fr.0)
    } else {
        ((x, f0.1), f0.0)
    };
    let cost = warm
        .as_ref()
        .map_or((0, 0), |o| (o.simulations(), o.periods()));
    (end, fx, cost)
}
