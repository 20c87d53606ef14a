//! What the studies (ranking, sweeps, fronts) share: the optimiser of one problem in either
//! model ([`Optimise`]), the driver that continues it along a sequence of problems
//! ([`sequence`]), and one point type ([`Point`]) that carries the formula's figures, the run
//! from rest of its design, and so the simulation's verdict.

mod optimiser;
mod point;
pub mod sequence;

pub use optimiser::{Optimise, Optimiser, Seeds};
pub use point::{Pair, Point};
pub use sequence::{Plan, PointByPoint, continue_along};

use rayon::prelude::*;

use crate::model::Design;
use crate::problem::{Problem, ProblemError, SettingsError};
use crate::simulate::simulate;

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

/// Simulates, in parallel, each solved point that has no run yet, under its own problem's
/// `[simulation]` (a design that cannot be simulated keeps none).
pub fn judge_all<K: Send>(points: &mut [(&Problem, &mut Point<K>)]) {
    points.par_iter_mut().for_each(|(problem, a)| {
        if a.simulation.is_none() && a.solved() {
            let d = a.evaluation.design.to_design();
            a.simulation = simulate(problem, &d, &problem.simulation, None).ok();
        }
    });
}
