//! The front in the simulation model, and the front as a study reports it in either model:
//! the formula's front simulated for its verdicts, or a front of the simulated speed found by
//! continuation from the formula's points.

use rayon::prelude::*;

use super::{Front, ParetoError, ParetoSettings, non_dominated, pareto, with_tolerance};
use crate::direct_search::SearchSettings;
use crate::problem::{Problem, SpeedModel};
use crate::simulate::simulate;
use crate::study::{self, Plan, Point, PointByPoint, StudyError};

/// Simulates every point and both anchors of a front (in parallel) for the simulation's
/// verdict on each.
pub fn judge_front(problem: &Problem, front: &mut Front) {
    let mut all: Vec<&mut Point<f64>> = front.points.iter_mut().collect();
    all.push(&mut front.fastest);
    all.push(&mut front.most_tolerant);
    all.par_iter_mut().for_each(|p| {
        let d = p.evaluation.design.to_design();
        p.simulation = simulate(problem, &d, &problem.simulation, None).ok();
    });
}

/// The front of the simulated speed against `mu_max` (the formula's roughness criterion),
/// by the same epsilon-constraint targets as the formula's `front`: each point in order of
/// `tau`, started from the formula's point there, from its neighbour's refined design and
/// from the secant prediction of the last two ([`PointByPoint`]'s plan), with the ladder and `w`'s
/// spread starts besides; the targets differ only in a constraint, so every point's
/// objectives share their runs from rest, and each point's certificate runs beside the next
/// point's search. Returns the non-dominated points that go forward and the number dropped.
fn simulated_rows(
    problem: &Problem,
    front: &Front,
    w: &SearchSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<(Vec<Point<f64>>, usize), ParetoError> {
    let taus: Vec<f64> = front.points.iter().map(|p| p.at).collect();
    let problems: Vec<Problem> = taus.iter().map(|&t| with_tolerance(problem, t)).collect();
    let plan = Plan::PointByPoint(PointByPoint {
        settings: *w,
        given: Vec::new(),
        hints: front
            .points
            .iter()
            .map(|p| p.evaluation.design.to_design())
            .collect(),
        parameters: taus.clone(),
        shared_runs: true,
        pipelined: true,
        backward: false,
    });
    let answers = study::continue_along(&problems, plan, progress)
        .map_err(StudyError::into_error::<ParetoError>)?;
    // a target whose fastest design found does not go forward has no point on the front
    let candidates: Vec<Point<f64>> = answers
        .into_iter()
        .zip(taus)
        .filter(|(a, _)| a.solved() && a.speed() > 0.0)
        .map(|(a, tau)| a.at(tau))
        .collect();
    let kept = non_dominated(&candidates, |p| {
        (p.speed(), p.evaluation.performance.mu_max)
    });
    let dropped = front.points.len() - kept.len();
    Ok((kept, dropped))
}

/// A front as a study reports it: its rows in the model asked for, and the formula's front,
/// whose anchors every report shows.
#[derive(Debug, Clone)]
pub struct StudiedFront {
    /// The model whose speed the rows maximise.
    pub model: SpeedModel,
    /// The non-dominated points, each at its target `tau`.
    pub rows: Vec<Point<f64>>,
    /// Points dropped as dominated or unsolved, or (in simulation) where the fastest design
    /// found does not go forward.
    pub dropped: usize,
    /// The formula's front.
    pub formula: Front,
}

/// The front of `model`'s speed against `mu_max`: the formula's front ([`pareto`]), then in
/// the simulation model its simulated front (each point searched by continuation from the
/// formula's, the certificates beside the next search, the runs shared), or with `validate`
/// the formula front's points simulated for their verdicts. `progress` is called as each
/// simulated point ends.
pub fn studied_front(
    problem: &Problem,
    settings: &ParetoSettings,
    (model, walk, validate): (SpeedModel, &SearchSettings, bool),
    progress: &(dyn Fn() + Sync),
) -> Result<StudiedFront, ParetoError> {
    let mut formula = pareto(problem, settings)?;
    let (rows, dropped) = match model {
        SpeedModel::Simulation => simulated_rows(problem, &formula, walk, progress)?,
        SpeedModel::Formula => {
            if validate {
                judge_front(problem, &mut formula);
            }
            (formula.points.clone(), formula.dropped)
        }
    };
    Ok(StudiedFront {
        model,
        rows,
        dropped,
        formula,
    })
}
