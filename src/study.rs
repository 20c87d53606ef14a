//! What the studies (ranking, sweeps, fronts) share: one optimiser in either model, and one
//! answer shape that carries the formula's figures, the run from rest of its design, and so
//! the simulation's verdict.

use rayon::prelude::*;

use crate::evaluate::Evaluation;
use crate::model::Design;
use crate::optimize::{self, OptimizeSettings, Optimum, Status};
use crate::problem::{Problem, ProblemError, SettingsError, SpeedModel};
use crate::simulate::report::SimulationReport;
use crate::simulate::simulate;
use crate::verdict::Validation;
use crate::walk::objective::{Objective, SharedRuns};
use crate::walk::{self, Neighbourhood, WalkError, WalkOptimum, WalkSettings, starts};

/// How a study optimises each of its problems.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optimiser {
    /// The formula's speed, by the certified SQP multistart.
    Formula(OptimizeSettings),
    /// The simulated speed, by [`walk::optimize`].
    Simulation(WalkSettings),
}

impl Optimiser {
    /// The model it maximises.
    pub fn model(&self) -> SpeedModel {
        match self {
            Optimiser::Formula(_) => SpeedModel::Formula,
            Optimiser::Simulation(_) => SpeedModel::Simulation,
        }
    }
}

/// The simulation model's settings for a point of a study that continues from its
/// neighbour: the full search of `optimize` (every start, every local search, the basin
/// hopping), with the neighbour's optimum as one more candidate, so that no point of a study
/// falls below its own `optimize` for the start the neighbour adds; the refinement's runs
/// start warm where the search is not rated by gaits ([`WalkSettings::warm_refinement`]).
pub fn continuation(w: &WalkSettings) -> WalkSettings {
    WalkSettings {
        warm_refinement: true,
        ..*w
    }
}

/// The simulation model's settings for a point of a study whose points share their runs
/// ([`SharedRuns`]: a front, whose targets differ only in a constraint): [`continuation`]'s,
/// but with every spread start (the spread's points that need no restoring are the same
/// design at every point, simulated once for the whole study; the spread is what finds the
/// basins a neighbour's optimum misses).
pub fn shared_continuation(w: &WalkSettings) -> WalkSettings {
    WalkSettings {
        starts: w.starts,
        ..continuation(w)
    }
}

/// The design a continuation predicts for its next point from its last two optima `a` and
/// `b`, `ratio` times their step on (the next step of the study parameter over theirs): each
/// variable moved geometrically, as the optimiser's log variables move linearly (a secant
/// predictor; a variable that cannot be, such as a zero, stays at `b`'s value).
pub fn secant(a: &Design<f64>, b: &Design<f64>, ratio: f64) -> Design<f64> {
    let (a, b) = (a.to_array(), b.to_array());
    Design::from_array(std::array::from_fn(|i| {
        let x = b[i] * (b[i] / a[i]).powf(ratio);
        if x.is_finite() && x > 0.0 { x } else { b[i] }
    }))
}

/// One answer of a study.
#[derive(Debug, Clone)]
pub struct Answer {
    /// The model that chose the design (the formula for a fixed design).
    pub model: SpeedModel,
    /// The design, its formula figures and constraints.
    pub evaluation: Evaluation,
    /// How the optimisation ended (`None` for a fixed design).
    pub status: Option<Status>,
    /// The active constraints and bounds by name.
    pub active: Vec<String>,
    /// The run from rest of the design, where simulated.
    pub simulation: Option<SimulationReport>,
}

impl Answer {
    /// The formula model's optimum (not simulated yet).
    pub fn of_optimum(o: Optimum) -> Self {
        Answer {
            model: SpeedModel::Formula,
            active: o.certificate.active_names(),
            evaluation: o.evaluation,
            status: Some(o.status),
            simulation: None,
        }
    }

    /// The simulation model's optimum.
    pub fn of_walk(o: WalkOptimum) -> Self {
        Answer {
            model: SpeedModel::Simulation,
            active: o.active_names(),
            status: Some(o.status),
            simulation: Some(o.simulation),
            evaluation: o.evaluation,
        }
    }

    /// A fixed design.
    pub fn of_design(problem: &Problem, design: &Design<f64>) -> Self {
        Answer {
            model: SpeedModel::Formula,
            evaluation: Evaluation::new(problem, design),
            status: None,
            active: Vec::new(),
            simulation: None,
        }
    }

    /// The speed the model maximised: simulated or the formula's, m/s.
    pub fn speed(&self) -> f64 {
        match (self.model, &self.simulation) {
            (SpeedModel::Simulation, Some(r)) => r.simulated.speed,
            _ => self.evaluation.performance.speed,
        }
    }

    /// The simulation's verdict on the formula's speed of the design, where simulated.
    pub fn validation(&self) -> Option<Validation> {
        self.simulation.as_ref().map(Validation::of_report)
    }

    /// Whether the answer has a design (an infeasible optimisation has none worth showing).
    pub fn solved(&self) -> bool {
        self.status != Some(Status::Infeasible)
    }
}

/// Why a study point has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The problem file lacks what the study needs.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

impl StudyError {
    /// As a study's own error, which has a variant for each of these.
    pub fn into_error<E: From<ProblemError> + From<SettingsError>>(self) -> E {
        match self {
            StudyError::Problem(e) => e.into(),
            StudyError::Settings(e) => e.into(),
        }
    }
}

/// Optimises `problem` with `optimiser`; the simulation model also starts from the designs
/// of `hood` and shares its runs. A problem the simulation model finds infeasible answers
/// with status `infeasible` and the formula's least-violating design.
pub fn solve(
    problem: &Problem,
    optimiser: &Optimiser,
    hood: Neighbourhood,
) -> Result<Answer, StudyError> {
    match optimiser {
        Optimiser::Formula(s) => Ok(Answer::of_optimum(optimize::optimize(problem, s, &|| {})?)),
        Optimiser::Simulation(w) => {
            match walk::optimize_near(problem, &problem.simulation, w, hood, &|| {}) {
                Ok(o) => Ok(Answer::of_walk(o)),
                Err(WalkError::Problem(e)) => Err(e.into()),
                Err(WalkError::Settings(e)) => Err(e.into()),
                Err(WalkError::Infeasible(_)) => {
                    let o = optimize::optimize(problem, &w.formula, &|| {})?;
                    let mut a = Answer::of_optimum(o);
                    a.model = SpeedModel::Simulation;
                    a.status = Some(Status::Infeasible);
                    Ok(a)
                }
            }
        }
    }
}

/// The simulation model's continuation along `problems` in order: each searched with
/// [`continuation`]'s settings, also from its left neighbour's optimum, unless `given` has its
/// answer (which then stands; one entry a problem); then back, each point searched again from its right
/// neighbour's design where that is faster under its own problem. `progress` is called as
/// each point of either pass ends ([`continuation_steps`] times).
pub fn continue_along(
    problems: &[Problem],
    w: &WalkSettings,
    given: Vec<Option<Answer>>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Answer>, StudyError> {
    let w = continuation(w);
    let o = Optimiser::Simulation(w);
    let kept: Vec<bool> = given.iter().map(Option::is_some).collect();
    let mut out: Vec<Answer> = Vec::with_capacity(problems.len());
    for (p, given) in problems.iter().zip(given) {
        let near: Vec<_> = out
            .last()
            .filter(|a| a.solved())
            .map(|a| a.evaluation.design.to_design())
            .into_iter()
            .collect();
        let answer = match given {
            Some(a) => a,
            None => solve(p, &o, Neighbourhood::of(&near))?,
        };
        out.push(answer);
        progress();
    }
    backward_pass(problems, &mut out, &kept, &w, progress);
    Ok(out)
}

/// How many times [`continue_along`] calls its `progress` for `points` problems: once as
/// each point of the forward pass ends, and once for each step of the backward pass.
pub fn continuation_steps(points: usize) -> usize {
    (2 * points).saturating_sub(1)
}

/// The second pass of a continuation in the simulation model: from the last point back to
/// the first, each point's answer [`carried_back`] from its right neighbour's where that is
/// faster, except at the points `kept`. A forward pass can lose a basin that a later point
/// finds; this carries it back. `progress` is called as each step ends.
fn backward_pass(
    problems: &[Problem],
    answers: &mut [Answer],
    kept: &[bool],
    w: &WalkSettings,
    progress: &(dyn Fn() + Sync),
) {
    let again = Optimiser::Simulation(WalkSettings {
        starts: 0,
        ladder: false,
        ..*w
    });
    for i in (0..answers.len().saturating_sub(1)).rev() {
        if !kept[i]
            && let Some(a) = carried_back(&problems[i], &answers[i], &answers[i + 1], &again)
        {
            answers[i] = a;
        }
        progress();
    }
}

/// `problem`'s answer `here` searched again with `again` (a continuation's search without
/// spread starts or the ladder, which the forward pass screened at this problem already)
/// from the design of `next` alone, where that design, simulated under this problem, is
/// faster than `here`; the new answer where it is faster still.
fn carried_back(
    problem: &Problem,
    here: &Answer,
    next: &Answer,
    again: &Optimiser,
) -> Option<Answer> {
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
        near: &near,
        runs: Some(&runs),
    };
    solve(problem, again, hood)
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

/// Simulates, in parallel, each solved answer that has no run yet, under its own problem's
/// `[simulation]` (a design that cannot be simulated keeps none).
pub fn validate_all(answers: &mut [(&Problem, &mut Answer)]) {
    answers.par_iter_mut().for_each(|(problem, a)| {
        if a.simulation.is_none() && a.solved() {
            let d = a.evaluation.design.to_design();
            a.simulation = simulate(problem, &d, &problem.simulation, None).ok();
        }
    });
}
