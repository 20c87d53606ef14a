//! The front in the simulation model, and the front as a study reports it in either model:
//! the formula's front simulated for its verdicts, or a front of the simulated speed found by
//! continuation from the formula's points.

use rayon::prelude::*;

use super::{
    Front, FrontPoint, ParetoError, ParetoSettings, non_dominated, pareto, with_tolerance,
};
use crate::model::Design;
use crate::problem::{Problem, SpeedModel};
use crate::simulate::simulate;
use crate::study::{self, Answer};
use crate::walk::objective::SharedRuns;
use crate::walk::{self, Neighbourhood, Searched, WalkError, WalkSettings};

/// Simulates every point and both anchors of a front (in parallel) for the simulation's
/// verdict on each.
pub fn validate(problem: &Problem, front: &mut Front) {
    let mut all: Vec<&mut FrontPoint> = front.points.iter_mut().collect();
    all.push(&mut front.fastest);
    all.push(&mut front.most_tolerant);
    all.par_iter_mut().for_each(|p| {
        let d = p.evaluation.design.to_design();
        p.simulation = simulate(problem, &d, &problem.simulation, None).ok();
    });
}

/// One point of the simulated front: the fastest design in simulation with `mu_max >= tau`.
#[derive(Debug, Clone)]
pub struct SimulatedPoint {
    /// The tolerance target.
    pub tau: f64,
    /// The simulation model's optimum under it.
    pub answer: Answer,
}

/// The front of the simulated speed against `mu_max` (the formula's roughness criterion),
/// by the same epsilon-constraint targets as the formula's `front`: each point in order of
/// `tau`, started from the formula's point there, from its neighbour's refined design and
/// from the [`secant`](study::secant) prediction of the last two (continuation), with the
/// ladder and `w`'s spread starts besides. A point's certificate (its polls from rest,
/// [`Searched::certify`]) runs beside the next point's search, which starts from the design
/// before those polls (they rarely move it): the two fill each other's idle thread, and
/// the answer depends on no timing. The targets differ only in a constraint, so every
/// point's objectives share their runs from rest ([`SharedRuns`]). The first point
/// restores every spread start onto its target; the others keep only the spread's designs
/// that meet their target as they are (the same designs at every point, simulated once for
/// the whole front): the user guide's design decisions (docs/src/decisions.md) give what
/// restoring them onto every target cost and found.
/// Returns the non-dominated points that go forward and the number dropped.
pub fn simulated_front(
    problem: &Problem,
    front: &Front,
    w: &WalkSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<(Vec<SimulatedPoint>, usize), ParetoError> {
    let problems: Vec<Problem> = front
        .points
        .iter()
        .map(|fp| with_tolerance(problem, fp.tau))
        .collect();
    // the targets differ only in a constraint: a design runs alike under each
    let runs = SharedRuns::default();
    let mut candidates: Vec<SimulatedPoint> = Vec::new();
    // the last point's search, whose certificate runs beside the next point's search
    let mut pending: Option<(f64, Searched)> = None;
    let points = problems.iter().zip(&front.points).map(Some);
    for next in points.chain(std::iter::once(None)) {
        let mut before: Vec<(f64, Design<f64>)> = candidates
            .iter()
            .map(|c| (c.tau, c.answer.evaluation.design.to_design()))
            .collect();
        before.extend(pending.as_ref().map(|(tau, s)| (*tau, s.design())));
        let next = next.map(|(p, fp)| (p, fp.tau, designs_near(fp, &before)));
        let restore = before.is_empty();
        let last = pending.take();
        let (certified, searched) = rayon::join(
            || last.map(|(tau, s)| (tau, s.certify())),
            || {
                next.map(|(p, tau, near)| {
                    search_point(p, w, restore, &near, &runs).map(|s| (tau, s))
                })
            },
        );
        if let Some((tau, certified)) = certified {
            progress();
            match certified {
                Ok(o) => candidates.push(SimulatedPoint {
                    tau,
                    answer: Answer::of_walk(o),
                }),
                Err(e) => unsolved(e)?,
            }
        }
        pending = match searched.transpose()? {
            Some((tau, Some(s))) => Some((tau, s)),
            Some((_, None)) => {
                progress();
                None
            }
            None => None,
        };
    }
    // a target whose fastest design found does not go forward has no point on the front
    candidates.retain(|p| p.answer.speed() > 0.0);
    let kept = non_dominated(&candidates, |p| {
        (p.answer.speed(), p.answer.evaluation.performance.mu_max)
    });
    let dropped = front.points.len() - kept.len();
    Ok((kept, dropped))
}

/// The designs a simulated front's point at `fp` starts from besides the spread: the
/// formula's point there, the last point's design, and the secant prediction from the last
/// two (`before`: each point's target and design, in order).
fn designs_near(fp: &FrontPoint, before: &[(f64, Design<f64>)]) -> Vec<Design<f64>> {
    let mut near = vec![fp.evaluation.design.to_design()];
    near.extend(before.last().map(|(_, d)| *d));
    if let [.., (ta, a), (tb, b)] = before {
        near.push(study::secant(a, b, (fp.tau - tb) / (tb - ta)));
    }
    near
}

/// The search of a front's point up to its certificate, with `w`'s settings (restoring every
/// spread start or not) from the designs `near`; where no start walks without restoring the
/// spread, searched again with it; `None` where no design meets its target.
fn search_point<'a>(
    problem: &'a Problem,
    w: &WalkSettings,
    restore: bool,
    near: &[Design<f64>],
    runs: &SharedRuns,
) -> Result<Option<Searched<'a>>, ParetoError> {
    let w = WalkSettings {
        restore_spread: restore,
        ..*w
    };
    let hood = Neighbourhood {
        near,
        runs: Some(runs),
    };
    match walk::search_near(problem, &problem.simulation, &w, hood, &|| {}) {
        Ok(s) => Ok(Some(s)),
        Err(WalkError::Infeasible(_)) if !restore => search_point(problem, &w, true, near, runs),
        Err(e) => unsolved(e).map(|()| None),
    }
}

/// A point without an answer: none where no design met its target (the front drops it),
/// else the error.
fn unsolved(e: WalkError) -> Result<(), ParetoError> {
    match e {
        WalkError::Infeasible(_) => Ok(()),
        WalkError::Problem(e) => Err(e.into()),
        WalkError::Settings(e) => Err(e.into()),
    }
}

/// One point of a front as a study reports it, in either model.
#[derive(Debug, Clone)]
pub struct FrontRow {
    /// The tolerance target.
    pub tau: f64,
    /// The answer there.
    pub answer: Answer,
    /// The formula optimum's KKT residual (none in the simulation model).
    pub kkt_residual: Option<f64>,
}

impl FrontRow {
    /// A point of the formula's front as an answer of the formula model.
    pub fn of_formula(p: &FrontPoint) -> Self {
        FrontRow {
            tau: p.tau,
            answer: Answer {
                model: SpeedModel::Formula,
                evaluation: p.evaluation.clone(),
                status: Some(p.status),
                active: Vec::new(),
                simulation: p.simulation.clone(),
            },
            kkt_residual: Some(p.kkt_residual),
        }
    }
}

/// A front as a study reports it: its rows in the model asked for, and the formula's front,
/// whose anchors every report shows.
#[derive(Debug, Clone)]
pub struct StudiedFront {
    /// The model whose speed the rows maximise.
    pub model: SpeedModel,
    /// The non-dominated points.
    pub rows: Vec<FrontRow>,
    /// Points dropped as dominated or unsolved, or (in simulation) where the fastest design
    /// found does not go forward.
    pub dropped: usize,
    /// The formula's front.
    pub formula: Front,
}

/// The front of `model`'s speed against `mu_max`: the formula's front ([`pareto`]), then in
/// the simulation model its simulated front ([`simulated_front`], with `walk`'s lighter
/// search for studies that share their runs, [`study::shared_continuation`]), or with
/// `validate` the formula front's points simulated for their verdicts. `progress` is called
/// as each simulated point ends.
pub fn studied_front(
    problem: &Problem,
    settings: &ParetoSettings,
    (model, walk, validate): (SpeedModel, &WalkSettings, bool),
    progress: &(dyn Fn() + Sync),
) -> Result<StudiedFront, ParetoError> {
    let mut formula = pareto(problem, settings)?;
    let (rows, dropped) = match model {
        SpeedModel::Simulation => {
            let w = study::shared_continuation(walk);
            let (points, dropped) = simulated_front(problem, &formula, &w, progress)?;
            let rows = points
                .into_iter()
                .map(|p| FrontRow {
                    tau: p.tau,
                    answer: p.answer,
                    kkt_residual: None,
                })
                .collect();
            (rows, dropped)
        }
        SpeedModel::Formula => {
            if validate {
                self::validate(problem, &mut formula);
            }
            let rows = formula.points.iter().map(FrontRow::of_formula).collect();
            (rows, formula.dropped)
        }
    };
    Ok(StudiedFront {
        model,
        rows,
        dropped,
        formula,
    })
}
