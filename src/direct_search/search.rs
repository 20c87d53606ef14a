//! Compass search (a generalised pattern search) as an argmin [`Solver`]: poll `x +- s e_j`
//! along every log variable (moves past a bound stop on it), move to the best feasible
//! improvement and double `s`, or halve `s` when none improves. It needs no derivatives and
//! stalls on no kink: the simulated speed has both where the stick-slip pattern changes.
//! Infeasible polls are discarded (an extreme barrier).
//!
//! # Reference
//! T. G. Kolda, R. M. Lewis, V. Torczon, "Optimization by direct search: new perspectives on
//! some classical and modern methods", SIAM Review 45 (2003) 385-482, sections 3 and 8.

use argmin::core::{
    Error, IterState, KV, Problem, Solver, State, TerminationReason, TerminationStatus,
};
use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::objective::Objective;
use crate::simulate::State as Motion;

/// The argmin state: the point in log variables, the cost minus the simulated speed.
pub type SearchState = IterState<DVector<f64>, (), (), (), (), f64>;

/// One poll around a point.
#[derive(Debug, Clone, PartialEq)]
pub struct Poll {
    /// The step, in log variables.
    pub step: f64,
    /// The best polled point and its simulated speed (`None` when no poll was feasible).
    pub best: Option<(DVector<f64>, f64)>,
    /// Its gain relative to the centre's speed (0 when nothing improved).
    pub gain: f64,
    /// Each damping case's state at the end of the best polled point's rating (its orbit,
    /// for a gait-rated objective).
    pub states: Vec<Motion>,
}

/// An orthonormal basis of `n` directions drawn from `seed` (QR of a Gaussian matrix): the
/// mesh-adaptive direct search's remedy for kinks that no coordinate direction crosses.
fn rotated_basis(n: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let g = DMatrix::from_fn(n, n, |_, _| {
        // Box-Muller
        let (u, v): (f64, f64) = (rng.random(), rng.random());
        (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    });
    g.qr().q()
}

/// The `2n` poll points of `x` at step `s` along the columns of `basis`, each clipped to
/// the box; one that leaves the feasible set is restored onto it (a least-change correction:
/// a move along the surface of the constraints it crossed); without repeats of `x` itself.
fn compass(
    objective: &Objective,
    x: &DVector<f64>,
    s: f64,
    basis: &DMatrix<f64>,
) -> Vec<DVector<f64>> {
    let nlp = &objective.nlp;
    let mut out: Vec<DVector<f64>> = Vec::with_capacity(2 * x.len());
    for j in 0..x.len() {
        for sign in [1.0, -1.0] {
            let mut y = x + basis.column(j) * (sign * s);
            for k in 0..y.len() {
                y[k] = y[k].clamp(nlp.lower[k], nlp.upper[k]);
            }
            if y == *x {
                continue;
            }
            let y = if objective.feasible(&y) {
                Some(y)
            } else {
                objective.restore(&y)
            };
            if let Some(y) = y.filter(|y| y != x) {
                out.push(y);
            }
        }
    }
    out
}

/// A polled point, its speed and its rating's states.
type PolledPoint = (DVector<f64>, (f64, Vec<Motion>));

/// Polls `x` (simulated speed `fx`, its rating's states `near`) at step `s` along each
/// variable, the points in parallel, each rated from `near`.
pub fn poll(objective: &Objective, x: &DVector<f64>, fx: f64, s: f64, near: &[Motion]) -> Poll {
    poll_along(
        objective,
        (x, fx, near),
        s,
        &DMatrix::identity(x.len(), x.len()),
    )
}

/// Polls `x` at step `s` along the columns of `basis`.
fn poll_along(
    objective: &Objective,
    (x, fx, near): (&DVector<f64>, f64, &[Motion]),
    s: f64,
    basis: &DMatrix<f64>,
) -> Poll {
    let points = compass(objective, x, s, basis);
    let rated: Vec<(f64, Vec<Motion>)> =
        points.par_iter().map(|y| objective.rate(y, near)).collect();
    let best = points
        .into_iter()
        .zip(rated)
        .filter(|(_, (v, _))| v.is_finite())
        .fold(None, |b: Option<PolledPoint>, (y, r)| match b {
            Some((_, (bv, _))) if bv >= r.0 => b,
            _ => Some((y, r)),
        });
    let gain = best.as_ref().map_or(0.0, |(_, (v, _))| {
        ((v - fx) / fx.abs().max(1e-300)).max(0.0)
    });
    let (best, states) = match best {
        Some((y, (v, states))) => (Some((y, v)), states),
        None => (None, Vec::new()),
    };
    Poll {
        step: s,
        best,
        gain,
        states,
    }
}

/// The compass search's settings and step.
#[derive(Debug, Clone, PartialEq)]
pub struct CompassSearch {
    /// The current step, in log variables.
    pub step: f64,
    /// The search ends when the step falls below this.
    pub min_step: f64,
    /// The largest step.
    pub max_step: f64,
    /// A poll must gain at least this fraction of the speed to count as an improvement.
    pub gain_tolerance: f64,
    /// The states of the current point's rating, which its polls are rated from (given for
    /// the start; empty: the start is rated from rest).
    pub centre: Vec<Motion>,
    /// Polls made so far (every other one along a rotated basis): a search resumed where it
    /// stopped polls as the whole search would have.
    pub polls: u64,
}

/// The objective argmin holds for the solver.
fn objective_of<'o, 'a>(problem: &Problem<&'o Objective<'a>>) -> Result<&'o Objective<'a>, Error> {
    problem
        .problem
        .ok_or_else(|| Error::msg("the search needs its objective"))
}

impl<'o, 'a> Solver<&'o Objective<'a>, SearchState> for CompassSearch {
    fn name(&self) -> &str {
        "compass search of the simulated speed"
    }

    fn init(
        &mut self,
        problem: &mut Problem<&'o Objective<'a>>,
        state: SearchState,
    ) -> Result<(SearchState, Option<KV>), Error> {
        let objective = objective_of(problem)?;
        let x = state
            .get_param()
            .ok_or_else(|| Error::msg("the search needs a starting point"))?
            .clone();
        let (value, states) = objective.rate(&x, &self.centre);
        self.centre = states;
        Ok((state.param(x).cost(-value), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<&'o Objective<'a>>,
        mut state: SearchState,
    ) -> Result<(SearchState, Option<KV>), Error> {
        let objective = objective_of(problem)?;
        let x = state
            .take_param()
            .ok_or_else(|| Error::msg("the search lost its point"))?;
        let fx = -state.get_cost();
        // every other poll along a seeded rotation of the coordinate directions
        let k = self.polls;
        self.polls += 1;
        let basis = if k.is_multiple_of(2) {
            DMatrix::identity(x.len(), x.len())
        } else {
            rotated_basis(x.len(), k)
        };
        let p = poll_along(objective, (&x, fx, &self.centre), self.step, &basis);
        match p.best {
            Some((y, fy))
                if p.gain > self.gain_tolerance || (!fx.is_finite() && fy.is_finite()) =>
            {
                self.step = (2.0 * self.step).min(self.max_step);
                self.centre = p.states;
                Ok((state.param(y).cost(-fy), None))
            }
            _ => {
                self.step *= 0.5;
                let state = state.param(x).cost(-fx);
                if self.step < self.min_step {
                    Ok((
                        state.terminate_with(TerminationReason::SolverConverged),
                        None,
                    ))
                } else {
                    Ok((state, None))
                }
            }
        }
    }

    fn terminate(&mut self, _state: &SearchState) -> TerminationStatus {
        TerminationStatus::NotTerminated
    }
}
