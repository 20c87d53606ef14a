//! Local searches raced by successive halving: every search runs a first rung of polls,
//! the better half of them the next, and so on until one is left to finish. The searches
//! of a rung run in parallel and are ranked by their speeds only, so the outcome does not
//! depend on the thread count.
//!
//! # Reference
//! K. Jamieson, A. Talwalkar, "Non-stochastic best arm identification and hyperparameter
//! optimization", AISTATS 2016 (successive halving).

use argmin::core::{Executor, State, TerminationReason, TerminationStatus};
use nalgebra::DVector;
use rayon::prelude::*;

use super::SearchSettings;
use super::objective::Objective;
use super::search::CompassSearch;
use crate::simulate::State as SimState;

/// The polls of the first rung; each later rung doubles it.
const FIRST_RUNG: u64 = 8;

/// A compass search under way.
#[derive(Debug, Clone)]
pub struct Leg {
    /// Its point, in log variables.
    pub x: DVector<f64>,
    /// Its point's speed (minus infinity before its first rung).
    pub fx: f64,
    /// The solver: its step, its centre's states and its polls so far.
    pub solver: CompassSearch,
    /// Whether it has converged (its step fell below the smallest).
    pub done: bool,
}

impl Leg {
    /// A search from `x0`, rated from `near`, with steps from `first` down to `last`.
    pub fn new(
        x0: &DVector<f64>,
        near: &[SimState],
        w: &SearchSettings,
        (first, last): (f64, f64),
    ) -> Self {
        Leg {
            x: x0.clone(),
            fx: f64::NEG_INFINITY,
            solver: CompassSearch {
                step: first,
                min_step: last,
                max_step: 1.0,
                gain_tolerance: w.gain_tolerance * 0.1,
                centre: near.to_vec(),
                polls: 0,
            },
            done: false,
        }
    }

    /// The search run on for at most `polls` more polls (none once it has converged).
    pub fn advance(self, objective: &Objective, polls: u64) -> Leg {
        if self.done || polls == 0 {
            return self;
        }
        let run = Executor::new(objective, self.solver.clone())
            .configure(|s| s.param(self.x.clone()).max_iters(polls))
            .timer(false)
            .run();
        let Ok(r) = run else {
            return Leg { done: true, ..self };
        };
        let state = r.state();
        let converged = matches!(
            state.get_termination_status(),
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        );
        match state.get_param() {
            Some(x) => Leg {
                x: x.clone(),
                fx: -state.get_cost(),
                done: converged,
                solver: r.solver,
            },
            None => Leg { done: true, ..self },
        }
    }
}

/// The searches `legs` raced within `most` polls each: every rung runs the better half of
/// the last (ranked by speed, ties to the earlier leg) for twice the last rung's polls, the
/// last rung to `most`. Returns every leg as it stopped, in the given order.
pub fn race(objective: &Objective, legs: Vec<Leg>, most: u64) -> Vec<Leg> {
    let mut legs = legs;
    let mut running: Vec<usize> = (0..legs.len()).collect();
    let (mut spent, mut rung) = (0, FIRST_RUNG);
    while !running.is_empty() && spent < most {
        let polls = if running.len() == 1 {
            most - spent
        } else {
            rung.min(most - spent)
        };
        let advanced: Vec<Leg> = running
            .par_iter()
            .map(|&i| legs[i].clone().advance(objective, polls))
            .collect();
        for (&i, leg) in running.iter().zip(advanced) {
            legs[i] = leg;
        }
        spent += polls;
        rung *= 2;
        running.sort_by(|&a, &b| legs[b].fx.total_cmp(&legs[a].fx).then(a.cmp(&b)));
        running.truncate(running.len().div_ceil(2));
        running.retain(|&i| !legs[i].done);
    }
    legs
}
