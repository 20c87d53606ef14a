//! Pareto fronts of speed against roughness tolerance `mu_max` by the epsilon-constraint
//! method: the two anchors, then the fastest design with `mu_max >= tau` for targets between
//! them, solved by continuation from both ends ([`study::continue_along`]).

mod simulated;

pub use simulated::{StudiedFront, judge_front, studied_front};

use crate::optimize::nlp::{Nlp, Objective};
use crate::optimize::{self, OptimizeSettings, Optimum, Status, multistart};
use crate::problem::limits;
use crate::problem::{Problem, ProblemError, SettingsError};
use crate::study::{self, Plan, Point, StudyError};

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

/// A front.
#[derive(Debug, Clone)]
pub struct Front {
    /// Non-dominated points by increasing `tau`, each at its target `tau` (`mu_max >= tau`).
    pub points: Vec<Point<f64>>,
    /// The fastest design (its `mu_max` is `tau_lo`).
    pub fastest: Point<f64>,
    /// The most tolerant design, the fastest among those.
    pub most_tolerant: Point<f64>,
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

/// A point of the formula's front: its optimum `p` at the target `tau`, listed without its
/// active set (the front's documents show none).
fn point<K>(tau: f64, p: Point<K>) -> Point<f64> {
    Point {
        active: Vec::new(),
        ..p.at(tau)
    }
}

/// [`point`] of an optimum.
fn point_of(tau: f64, o: &Optimum) -> Point<f64> {
    point(tau, Point::of_optimum(o.clone()))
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
            .map_or_else(|| "constraints".into(), |i| i.violated.name().to_string());
        return Err(ParetoError::Infeasible(name));
    }
    let tau_lo = fastest.evaluation.performance.mu_max;
    let tau_hi_target = most.certificate.objective.max(tau_lo) * (1.0 - 1e-9);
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

/// The candidates no other beats in both speed and `mu_max` (`key` gives the pair), in
/// order: one beats another where it is at least as good in both (to 1e-12 relative) and
/// better in one by more than 1e-9 relative.
fn non_dominated<T: Clone>(candidates: &[T], key: impl Fn(&T) -> (f64, f64)) -> Vec<T> {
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
    // (the fastest design's, started from its distinct local optima)
    let first = if low == a.tau_lo {
        let near = multistart::distinct(problem, &a.fastest)?;
        Some(multistart::optimize_near(&problems[0], opt, &near, (0, 0))?)
    } else {
        None
    };
    let last = (high == a.tau_hi_target && usable(&a.tolerant)).then(|| a.tolerant.clone());
    let plan = Plan::Branches {
        settings: *opt,
        ends: Box::new((first, last)),
    };
    let solved = study::continue_along(&problems, plan, &|| {})
        .map_err(StudyError::into_error::<ParetoError>)?;
    let candidates: Vec<Point<f64>> = taus
        .iter()
        .zip(solved)
        .filter(|(_, p)| p.solved())
        .map(|(&t, p)| point(t, p))
        .collect();
    let points = non_dominated(&candidates, |p| {
        let q = &p.evaluation.performance;
        (q.speed, q.mu_max)
    });
    Ok(Front {
        dropped: n - points.len(),
        points,
        fastest: point_of(a.tau_lo, &a.fastest),
        most_tolerant: point_of(tau_hi, &a.tolerant),
    })
}
