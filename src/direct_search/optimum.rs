//! The simulation model's answer: the optimum, its constraints and bounds, the solver's
//! evidence, and why there may be none.

use serde::Serialize;

use crate::constraints::{ConstraintKind, ConstraintValue};
use crate::evaluate::Evaluation;
use crate::model::Variable;
use crate::optimize::Status;
use crate::optimize::kkt::End;
use crate::problem::ProblemError;
use crate::problem::limits::SettingsError;
use crate::simulate::report::SimulationReport;
use crate::verdict::Validation;

use super::infeasible::NoDesign;

/// What the optimiser did.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SearchReport {
    /// Starting points screened (ladder, designs near and spread).
    pub starts: usize,
    /// Of which formula optima of the ladder.
    pub ladder_starts: usize,
    /// Compass searches run.
    pub local_searches: usize,
    /// Where the reported design's search started.
    pub best_origin: String,
    /// Simulations run in all (search and confirmation); in a study whose points share
    /// their runs, only those no earlier point had run.
    pub simulations: usize,
    /// Periods simulated in all by those simulations: the search's cost in a figure that
    /// does not depend on the machine's load.
    pub periods: usize,
    /// The final poll's step, in log variables.
    pub poll_step: f64,
    /// The largest relative gain any feasible move of the final poll found.
    pub poll_gain: f64,
    /// The gain below which the poll counts as converged.
    pub gain_tolerance: f64,
    /// Wall time, s.
    pub wall_time: f64,
}

/// The optimum of the simulated speed.
#[derive(Debug, Clone)]
pub struct SearchOptimum {
    /// `optimal` when the final poll found no gain above tolerance.
    pub status: Status,
    /// The formula's figures and the constraints at the design.
    pub evaluation: Evaluation,
    /// The run from rest of the design.
    pub simulation: SimulationReport,
    /// The verdict on the formula's speed of the same design.
    pub validation: Validation,
    /// The solver's evidence.
    pub solver: SearchReport,
    /// The free variables with their bounds.
    pub bounds: Vec<(Variable, f64, f64)>,
    /// The constraints this model applies ([`super::objective::program`]).
    pub kinds: Vec<ConstraintKind>,
}

impl SearchOptimum {
    /// The constraints the model applies, each with whether it is active: within one poll
    /// step of its limit (the poll cannot resolve it more finely).
    pub fn constraints(&self) -> Vec<(&ConstraintValue, bool)> {
        self.evaluation
            .constraints
            .iter()
            .filter(|c| self.kinds.contains(&c.kind))
            .map(|c| (c, c.slack <= self.solver.poll_step))
            .collect()
    }

    /// Each free variable with its bounds and the end it sits on, if any (the search stops
    /// exactly on a bound).
    pub fn bounds(&self) -> Vec<(Variable, f64, f64, Option<End>)> {
        self.bounds
            .iter()
            .map(|&(v, low, high)| {
                let x = self.evaluation.design.get(v);
                let end = if x <= low {
                    Some(End::Lower)
                } else if x >= high {
                    Some(End::Upper)
                } else {
                    None
                };
                (v, low, high, end)
            })
            .collect()
    }

    /// The active constraints and bounds by name: `max_field`, `leg_length:upper`.
    pub fn active_names(&self) -> Vec<String> {
        let constraints = self
            .constraints()
            .into_iter()
            .filter(|(_, active)| *active)
            .map(|(c, _)| c.kind.name().to_string());
        let bounds = self
            .bounds()
            .into_iter()
            .filter_map(|(v, _, _, end)| end.map(|e| format!("{}:{}", v.key(), end_name(e))));
        constraints.chain(bounds).collect()
    }
}

/// `lower` or `upper`.
pub fn end_name(e: End) -> &'static str {
    match e {
        End::Lower => "lower",
        End::Upper => "upper",
    }
}

/// Why the simulation model has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// The problem file lacks what optimising needs.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// No start met the constraints.
    #[error("no feasible design found: {0}")]
    Infeasible(NoDesign),
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}
