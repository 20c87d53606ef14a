//! Why the simulation model has no design to answer with: no start meets the constraints,
//! and then the formula's multistart on the same constraints names what no design can meet,
//! as the formula model's infeasible answer does.

use std::fmt;

use crate::optimize::nlp::Nlp;
use crate::optimize::{self, Infeasibility, OptimizeSettings, Status, multistart};

/// Why no design was found.
#[derive(Debug, Clone, PartialEq)]
pub struct NoDesign {
    /// What failed, in words.
    pub reason: String,
    /// The constraint that the formula's least violating design violates most, and by how
    /// much (scaled): `None` when the constraints can be met (the search had no starts of
    /// its own, or none of its designs could be simulated).
    pub infeasibility: Option<Infeasibility>,
}

impl NoDesign {
    /// No design, for `reason`, on constraints that can be met.
    pub fn because(reason: &str) -> Self {
        NoDesign {
            reason: reason.to_string(),
            infeasibility: None,
        }
    }

    /// No start of the search meets the constraints of `nlp`: why, from the formula's
    /// multistart on them (`formula`'s starts and seed).
    pub fn no_start(nlp: &Nlp, formula: &OptimizeSettings) -> Self {
        let starts = multistart::latin_hypercube(nlp, formula.starts.max(1), formula.seed);
        let o = optimize::optimize_from(nlp, starts, formula, &|| {});
        let reason = "no formula optimum, design near or spread start meets the constraints";
        NoDesign {
            reason: reason.to_string(),
            infeasibility: o.infeasibility.filter(|_| o.status == Status::Infeasible),
        }
    }
}

impl fmt::Display for NoDesign {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.infeasibility {
            Some(i) => write!(
                f,
                "no start satisfied `{}`; its smallest scaled violation was {:.3e} (the formula model's multistart on the same constraints)",
                i.violated.name(),
                i.smallest_violation
            ),
            None => f.write_str(&self.reason),
        }
    }
}
