//! The last step of the simulation model's optimiser: the refined design polled from rest
//! until no move along one variable gains more than the gain tolerance, and the report.
//! Apart from the search before it, so that a study can run one point's certificate beside
//! the next point's search.

use std::time::Instant;

use nalgebra::DVector;

use super::objective::Objective;
use super::search::{Poll, poll};
use super::{NoDesign, SearchError, SearchOptimum, SearchReport, SearchSettings};
use crate::evaluate::Evaluation;
use crate::model::{Design, Variable};
use crate::optimize::Status;
use crate::problem::Problem;
use crate::simulate::State;
use crate::verdict::Validation;

/// A point's search up to its certificate ([`search_near`](super::search_near)): the
/// refined design, its speed from rest, and what the search did.
#[derive(Debug)]
pub struct Searched<'a> {
    pub(super) search: Objective<'a>,
    pub(super) exact: Objective<'a>,
    pub(super) x: DVector<f64>,
    pub(super) states: Vec<State>,
    pub(super) fx: f64,
    pub(super) starts: usize,
    pub(super) ladder_starts: usize,
    pub(super) local_searches: usize,
    pub(super) origin: String,
    pub(super) warm_simulations: usize,
    pub(super) warm_periods: usize,
    pub(super) w: SearchSettings,
    pub(super) clock: Instant,
}

impl Searched<'_> {
    /// The refined design, before its polls from rest.
    pub fn design(&self) -> Design<f64> {
        self.exact.nlp.design(&self.x)
    }

    /// The refined design polled at [`SearchSettings::poll_step`] from rest until no move
    /// gains more than [`SearchSettings::gain_tolerance`] (`optimal`; or
    /// [`SearchSettings::max_confirmations`] rounds, `not_converged`), and its report.
    pub fn certify(self) -> Result<SearchOptimum, SearchError> {
        let w = &self.w;
        let (x, last) = polled(
            &self.exact,
            (self.x.clone(), self.states.clone()),
            self.fx,
            w,
        );
        let status = if last.gain > w.gain_tolerance {
            Status::NotConverged
        } else {
            Status::Optimal
        };
        let problem = self.exact.nlp.problem;
        let design = self.exact.nlp.design(&x);
        let simulation = self.exact.report(&x).ok_or_else(|| {
            SearchError::Infeasible(NoDesign::because("the optimum could not be simulated"))
        })?;
        let simulations =
            self.search.simulations() + self.exact.simulations() + self.warm_simulations;
        let periods = self.search.periods() + self.exact.periods() + self.warm_periods;
        Ok(SearchOptimum {
            status,
            evaluation: Evaluation::new(problem, &design),
            validation: Validation::of_report(&simulation),
            simulation,
            bounds: free_bounds(problem),
            kinds: self.exact.nlp.constraints.iter().map(|c| c.kind).collect(),
            solver: SearchReport {
                starts: self.starts,
                ladder_starts: self.ladder_starts,
                local_searches: self.local_searches,
                best_origin: self.origin,
                simulations,
                periods,
                poll_step: w.poll_step,
                poll_gain: last.gain,
                gain_tolerance: w.gain_tolerance,
                wall_time: self.clock.elapsed().as_secs_f64(),
            },
        })
    }
}

/// `x` (speed `fx` from rest) polled from rest, moved to the best poll while it gains more
/// than the gain tolerance, for at most the confirmation rounds; the end and its last poll.
fn polled(
    exact: &Objective,
    (mut x, mut states): (DVector<f64>, Vec<State>),
    mut fx: f64,
    w: &SearchSettings,
) -> (DVector<f64>, Poll) {
    let mut last = poll(exact, &x, fx, w.poll_step, &states);
    for _ in 0..w.max_confirmations {
        match &last.best {
            Some((y, fy)) if last.gain > w.gain_tolerance => {
                (x, fx, states) = (y.clone(), *fy, last.states.clone());
                last = poll(exact, &x, fx, w.poll_step, &states);
            }
            _ => break,
        }
    }
    (x, last)
}

/// The free variables and their bounds, for reports.
fn free_bounds(problem: &Problem) -> Vec<(Variable, f64, f64)> {
    let Some(b) = &problem.bounds else {
        return Vec::new();
    };
    b.free_variables()
        .into_iter()
        .filter_map(|v| b.get(v).map(|r| (v, r.low, r.high)))
        .collect()
}
