//! Pareto fronts of speed against roughness tolerance `mu_max` by the epsilon-constraint
//! method: the two anchors, then the fastest design with `mu_max >= tau` for targets between
//! them, solved by continuation from both ends ([`continuation`]).

use rayon::prelude::*;

use crate::continuation;
use crate::evaluate::Evaluation;
use crate::optimize::nlp::{Nlp, Objective};
use crate::optimize::{self, OptimizeSettings, Optimum, Status};
use crate::problem::limits;
use crate::problem::{Problem, ProblemError, SettingsError, SpeedModel};
use crate::simulate::report::{SimulationReport, simulate};
use crate::study::{self, Answer, Optimiser, StudyError};
use crate::walk::WalkSettings;

/// Settings of a front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParetoSettings {
    /// Number of tolerance targets (at least 2).
    pub points: usize,
    /// Only targets in this range of `mu_max`.
    pub tolerance_range: Option<(f64, f64)>,
    /// The optimiser's settings for every point.
    pub optimize: OptimizeSettings,
}

/// The most tolerance targets of a front.
pub const MAX_POINTS: usize = 10_000;

impl ParetoSettings {
    /// Checks every setting: 2 to [`MAX_POINTS`] targets, a tolerance range `0 < low <=
    /// high` (finite), and the optimiser's settings.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::whole("points", self.points, 2, MAX_POINTS)?;
        if let Some((low, high)) = self.tolerance_range
            && !(low.is_finite() && high.is_finite() && low > 0.0 && low <= high)
        {
            let rule = "two numbers A B with 0 < A <= B";
            return Err(SettingsError::new(
                "tolerance_range",
                format!("[{low}, {high}]"),
                rule,
            ));
        }
        self.optimize.validate()
    }
}

/// One point of the front.
#[derive(Debug, Clone)]
pub struct FrontPoint {
    /// The tolerance target `tau` (`mu_max >= tau`).
    pub tau: f64,
    /// The design and its performance.
    pub evaluation: Evaluation,
    /// The optimiser's status for this point.
    pub status: Status,
    /// KKT residual of this point.
    pub kkt_residual: f64,
    /// The run from rest of the design, once [`validate`] has simulated it.
    pub simulation: Option<SimulationReport>,
}

/// A front.
#[derive(Debug, Clone)]
pub struct Front {
    /// Non-dominated points by increasing `tau`.
    pub points: Vec<FrontPoint>,
    /// The fastest design (its `mu_max` is `tau_lo`).
    pub fastest: FrontPoint,
    /// The most tolerant design, the fastest among those.
    pub most_tolerant: FrontPoint,
    /// Points dropped as dominated or unsolved.
    pub dropped: usize,
}

/// Why no front.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParetoError {
    /// The problem file lacks what a front needs.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// Not even the fastest design is feasible.
    #[error("the problem is infeasible: no start satisfied `{0}`")]
    Infeasible(String),
    /// The requested tolerance range lies outside what the designs reach.
    #[error(
        "the tolerance range [{low}, {high}] is outside the reachable mu_max range [{tau_lo}, {tau_hi}]"
    )]
    OutOfRange {
        /// requested low end
        low: f64,
        /// requested high end
        high: f64,
        /// the fastest design's mu_max
        tau_lo: f64,
        /// the largest mu_max
        tau_hi: f64,
    },
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

fn point(tau: f64, o: &Optimum) -> FrontPoint {
    FrontPoint {
        tau,
        evaluation: o.evaluation.clone(),
        status: o.status,
        kkt_residual: o.certificate.kkt_residual,
        simulation: None,
    }
}

fn with_tolerance(problem: &Problem, tau: f64) -> Problem {
    let mut p = problem.clone();
    p.constraints.min_mu_max = Some(tau);
    p
}

fn usable(o: &Optimum) -> bool {
    o.status != Status::Infeasible
}

/// The ends of a front: the fastest design and the most tolerant one.
struct Anchors {
    fastest: Optimum,
    tolerant: Optimum,
    /// The fastest design's `mu_max`.
    tau_lo: f64,
    /// Just below the largest `mu_max` any design reaches.
    tau_hi_target: f64,
}

/// Solves both anchors: the fastest design, and beside it (in parallel) the largest
/// `mu_max`, then the fastest design at (almost) that `mu_max`.
fn anchors(problem: &Problem, opt: &OptimizeSettings) -> Result<Anchors, ParetoError> {
    let bounds = problem.require_bounds()?;
    let none = || {};
    let most_tolerant = || {
        let mut nlp = Nlp::new(problem, bounds);
        nlp.objective = Objective::MuMax;
        let starts = optimize::multistart::latin_hypercube(&nlp, opt.starts, opt.seed);
        optimize::optimize_from(&nlp, starts, opt, &none)
    };
    let (fastest, most) = rayon::join(|| optimize::optimize(problem, opt, &none), most_tolerant);
    let fastest = fastest?;
    if !usable(&fastest) {
        let name = fastest
            .infeasibility
            .map_or_else(|| "constraints".into(), |(n, _)| n);
        return Err(ParetoError::Infeasible(name));
    }
    let tau_lo = fastest.evaluation.performance.mu_max;
    let tau_hi_target = most.certificate.speed.max(tau_lo) * (1.0 - 1e-9);
    let tolerant = optimize::optimize(&with_tolerance(problem, tau_hi_target), opt, &none)?;
    Ok(Anchors {
        fastest,
        tolerant,
        tau_lo,
        tau_hi_target,
    })
}

/// The targets' range: the settings' range cut to what the designs reach.
fn target_range(
    settings: &ParetoSettings,
    a: &Anchors,
    tau_hi: f64,
) -> Result<(f64, f64), ParetoError> {
    let Some((low, high)) = settings.tolerance_range else {
        return Ok((a.tau_lo, a.tau_hi_target));
    };
    let (l, h) = (low.max(a.tau_lo), high.min(a.tau_hi_target));
    if l > h {
        return Err(ParetoError::OutOfRange {
            low,
            high,
            tau_lo: a.tau_lo,
            tau_hi,
        });
    }
    Ok((l, h))
}

/// The points no other point beats in both speed and `mu_max`.
fn non_dominated(candidates: &[FrontPoint]) -> Vec<FrontPoint> {
    let key = |p: &FrontPoint| {
        (
            p.evaluation.performance.speed,
            p.evaluation.performance.mu_max,
        )
    };
    candidates
        .iter()
        .enumerate()
        .filter(|&(i, c)| {
            let (v, m) = key(c);
            !candidates.iter().enumerate().any(|(j, o)| {
                let (vo, mo) = key(o);
                j != i
                    && vo >= v * (1.0 - 1e-12)
                    && mo >= m * (1.0 - 1e-12)
                    && (vo > v * (1.0 + 1e-9) || mo > m * (1.0 + 1e-9))
            })
        })
        .map(|(_, c)| c.clone())
        .collect()
}

/// The front of a problem.
pub fn pareto(problem: &Problem, settings: &ParetoSettings) -> Result<Front, ParetoError> {
    settings.validate()?;
    let opt = &settings.optimize;
    let a = anchors(problem, opt)?;
    let tau_hi = if usable(&a.tolerant) {
        a.tolerant.evaluation.performance.mu_max
    } else {
        a.tau_lo
    };
    let (low, high) = target_range(settings, &a, tau_hi)?;
    let n = settings.points;
    let taus: Vec<f64> = (0..n)
        .map(|k| low + (high - low) * k as f64 / (n - 1) as f64)
        .collect();
    let problems: Vec<Problem> = taus.iter().map(|&t| with_tolerance(problem, t)).collect();
    // The ends of the sequence where they are problems solved already: the fastest design
    // is the optimum at tau_lo (its own mu_max), the tolerant one at tau_hi.
    let first = if low == a.tau_lo {
        Some(continuation::warm(&problems[0], opt, problem, &a.fastest)?)
    } else {
        None
    };
    let last = (high == a.tau_hi_target && usable(&a.tolerant)).then(|| a.tolerant.clone());
    let solved = continuation::solve_sequence(&problems, opt, (first, last), &|| {})?;
    let candidates: Vec<FrontPoint> = taus
        .iter()
        .zip(&solved)
        .filter(|(_, o)| usable(o))
        .map(|(&t, o)| point(t, o))
        .collect();
    let points = non_dominated(&candidates);
    Ok(Front {
        dropped: n - points.len(),
        points,
        fastest: point(a.tau_lo, &a.fastest),
        most_tolerant: point(tau_hi, &a.tolerant),
    })
}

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
/// `tau`, started from the formula's point there and from its neighbour's simulated optimum
/// (continuation), with `w`'s spread starts besides, then a backward pass
/// ([`study::backward_pass`]). Returns the non-dominated points and the number dropped.
pub fn simulated_front(
    problem: &Problem,
    front: &Front,
    w: &WalkSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<(Vec<SimulatedPoint>, usize), ParetoError> {
    let optimiser = Optimiser::Simulation(*w);
    let mut candidates: Vec<SimulatedPoint> = Vec::new();
    for fp in &front.points {
        let mut near = vec![fp.evaluation.design.to_design()];
        if let Some(prev) = candidates.last() {
            near.push(prev.answer.evaluation.design.to_design());
        }
        let answer = study::solve(&with_tolerance(problem, fp.tau), &optimiser, &near)
            .map_err(StudyError::into_error::<ParetoError>)?;
        progress();
        if answer.solved() {
            candidates.push(SimulatedPoint {
                tau: fp.tau,
                answer,
            });
        }
    }
    let key = |p: &SimulatedPoint| (p.answer.speed(), p.answer.evaluation.performance.mu_max);
    let kept: Vec<SimulatedPoint> = candidates
        .iter()
        .filter(|c| {
            let (v, m) = key(c);
            !candidates.iter().any(|o| {
                let (vo, mo) = key(o);
                vo >= v && mo >= m && (vo > v * (1.0 + 1e-9) || mo > m * (1.0 + 1e-9))
            })
        })
        .cloned()
        .collect();
    let dropped = front.points.len() - kept.len();
    Ok((kept, dropped))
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
    /// Points dropped as dominated or unsolved.
    pub dropped: usize,
    /// The formula's front.
    pub formula: Front,
}

/// The front of `model`'s speed against `mu_max`: the formula's front ([`pareto`]), then in
/// the simulation model its simulated front ([`simulated_front`], with `walk`'s lighter
/// continuation search), or with `validate` the formula front's points simulated for their
/// verdicts. `progress` is called as each simulated point ends.
pub fn studied_front(
    problem: &Problem,
    settings: &ParetoSettings,
    (model, walk, validate): (SpeedModel, &WalkSettings, bool),
    progress: &(dyn Fn() + Sync),
) -> Result<StudiedFront, ParetoError> {
    let mut formula = pareto(problem, settings)?;
    let (rows, dropped) = match model {
        SpeedModel::Simulation => {
            let w = study::continuation(walk);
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
