//! The robust optimum: from the nominal optimum, a compass search in the log variables on
//! the robust goal ([`Goal`]) over the common samples of the tolerance box, under the
//! problem's constraints at the nominal design. Each sample of a poll point is rated by its
//! steady gait solved for from the same sample's orbit at the poll's centre (Newton, a few
//! periods; from rest along the damping path where the centre's has none), with the search
//! settings for a run where there is no stable gait: a search's values. The answer's own
//! figures are runs from rest ([`super::robustness()`]).

use nalgebra::DVector;
use rayon::prelude::*;

use super::goal::Goal;
use super::robustness::{broken, percentile};
use super::sample::{draw, latin_hypercube};
use super::tolerances::Tolerances;
use crate::direct_search::objective::Objective;
use crate::problem::{Problem, SimulationSettings};
use crate::simulate::State;
use crate::simulate::{Warmup, simulate_from};
use crate::verdict::SLIP_LIMIT;

/// The robust goal of a problem over its tolerance box.
pub struct RobustObjective<'a> {
    /// The simulation model's program: feasibility, the box, points to designs.
    pub objective: &'a Objective<'a>,
    /// The settings of a sample's run where it has no stable gait (the search's).
    pub settings: SimulationSettings,
    /// The tolerances.
    pub tol: &'a Tolerances,
    /// The goal.
    pub goal: Goal,
    unit: Vec<Vec<f64>>,
}

/// A point's rating: its goal's value and each sample's end state (empty where none).
pub type Rating = (f64, Vec<Vec<State>>);

impl<'a> RobustObjective<'a> {
    /// The goal `goal` of `objective`'s problem over `tol`, its samples' runs with
    /// `settings`.
    pub fn new(
        objective: &'a Objective<'a>,
        settings: SimulationSettings,
        tol: &'a Tolerances,
        goal: Goal,
    ) -> Self {
        let unit = latin_hypercube(tol.dimensions(), tol.samples, tol.seed);
        RobustObjective {
            objective,
            settings,
            tol,
            goal,
            unit,
        }
    }

    fn problem(&self) -> &Problem {
        self.objective.nlp.problem
    }

    /// One sample's speed, whether it walks, and its end state, from `near`.
    fn sample(&self, x: &DVector<f64>, u: &[f64], near: &[State]) -> (f64, bool, Vec<State>) {
        let problem = self.problem();
        let design = self.objective.nlp.design(x);
        let d = draw(self.tol, problem, &design, &self.settings, u);
        let (p, s) = d.problem_and_settings(problem, &self.settings);
        if !broken(&p, &d.design).is_empty() {
            return (0.0, false, Vec::new());
        }
        let warmup = Warmup {
            states: near.to_vec(),
            search: true,
            gait: true,
            ..Warmup::default()
        };
        match simulate_from(&p, &d.design, &s, None, &warmup) {
            Ok((r, ends)) => {
                let v = r.simulated.speed;
                let walks = v > 0.0 && r.settled && r.simulated.slip_fraction <= SLIP_LIMIT;
                (v, walks, ends)
            }
            Err(_) => (0.0, false, Vec::new()),
        }
    }

    /// The goal's value at `x` (minus infinity where infeasible), its samples rated from
    /// `near` (one state list a sample; from rest where empty).
    pub fn rate(&self, x: &DVector<f64>, near: &[Vec<State>]) -> Rating {
        if !self.objective.feasible(x) {
            return (f64::NEG_INFINITY, Vec::new());
        }
        let runs: Vec<(f64, bool, Vec<State>)> = self
            .unit
            .par_iter()
            .enumerate()
            .map(|(i, u)| self.sample(x, u, near.get(i).map_or(&[], Vec::as_slice)))
            .collect();
        let mut sorted: Vec<f64> = runs.iter().map(|r| r.0).collect();
        sorted.sort_by(f64::total_cmp);
        let n = runs.len().max(1) as f64;
        let fast = runs
            .iter()
            .filter(|r| r.1 && r.0 >= self.tol.min_speed)
            .count();
        let mean = sorted.iter().sum::<f64>() / n;
        let value = self
            .goal
            .value(percentile(&sorted, 10), fast as f64 / n, mean)
            .unwrap_or(f64::NEG_INFINITY);
        (value, runs.into_iter().map(|r| r.2).collect())
    }
}

/// What the compass search did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compass {
    /// Points rated.
    pub ratings: usize,
    /// Polls.
    pub polls: usize,
    /// Whether the last poll, at the last step, found no gain.
    pub converged: bool,
}

/// The poll points of `x` at `step`: `+-step` along each log variable, in the box, restored
/// onto the feasible set where they leave it.
fn poll_points(o: &Objective, x: &DVector<f64>, step: f64) -> Vec<DVector<f64>> {
    let mut out = Vec::new();
    for j in 0..x.len() {
        for sign in [1.0, -1.0] {
            let mut y = x.clone();
            y[j] = (y[j] + sign * step).clamp(o.nlp.lower[j], o.nlp.upper[j]);
            if y == *x {
                continue;
            }
            if o.feasible(&y) {
                out.push(y);
            } else if let Some(z) = o.restore(&y) {
                out.push(z);
            }
        }
    }
    out
}

/// A compass search on `r` from `x0`, polling opportunistically: the first poll point (in
/// the order of `poll_points`) that gains replaces the centre, and the next poll tries
/// the same move first; the step halves when none gains, from `first` down to `last`, at
/// most `max_polls` polls.
pub fn compass(
    r: &RobustObjective,
    x0: DVector<f64>,
    (first, last): (f64, f64),
    max_polls: usize,
) -> (DVector<f64>, f64, Compass) {
    let (mut x, (mut fx, mut states)) = (x0.clone(), r.rate(&x0, &[]));
    let mut c = Compass {
        ratings: 1,
        polls: 0,
        converged: false,
    };
    let (mut step, mut lead) = (first, 0);
    while c.polls < max_polls {
        let mut points = poll_points(r.objective, &x, step);
        let turn = lead.min(points.len());
        points.rotate_left(turn);
        c.polls += 1;
        let gain = points.iter().enumerate().find_map(|(i, y)| {
            c.ratings += 1;
            let rated = r.rate(y, &states);
            (rated.0 > fx).then(|| (i, y.clone(), rated))
        });
        match gain {
            Some((i, y, (fy, s))) => {
                lead = (lead + i) % points.len().max(1);
                (x, fx, states) = (y, fy, s);
            }
            None if step / 2.0 < last => {
                c.converged = true;
                break;
            }
            None => (step, lead) = (step / 2.0, 0),
        }
    }
    (x, fx, c)
}
