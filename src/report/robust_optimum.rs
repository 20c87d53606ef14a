//! The optimum of a robust goal beside the nominal optimum
//! ([`crate::robust::optimize_robust`]).

use schemars::JsonSchema;
use serde::Serialize;

use super::robustness::robustness_table;
use super::search::{SearchDocument, search_table};
use super::si;
use crate::evaluate::DesignReport;
use crate::robust::{Quantiles, RobustOptimum, Robustness};

/// The slowest sampled robot in brief: its description and speed.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct WorstCase {
    /// What was drawn.
    pub description: String,
    /// Its speed, m/s.
    pub speed: f64,
}

/// A robustness without its cases: the figures only.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RobustnessFigures {
    /// The samples.
    pub samples: usize,
    /// The quantiles of the counted speeds.
    pub speed: Quantiles,
    /// The share of the samples that walk.
    pub walks_fraction: f64,
    /// The share that walk at the yield's speed or faster.
    #[serde(rename = "yield")]
    pub yield_fraction: f64,
    /// The slowest case, if any.
    pub worst: Option<WorstCase>,
}

impl RobustnessFigures {
    fn of(r: &Robustness) -> Self {
        Self {
            samples: r.samples,
            speed: r.speed,
            walks_fraction: r.walks_fraction,
            yield_fraction: r.yield_fraction,
            worst: r.worst.as_ref().map(|c| WorstCase {
                description: c.draw.description.clone(),
                speed: c.speed,
            }),
        }
    }
}

/// The robust search's evidence.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RobustSearch {
    /// Polls made.
    pub polls: usize,
    /// Designs rated.
    pub ratings: usize,
    /// Whether the search converged.
    pub converged: bool,
}

/// The nominal optimum the robust search started from.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct NominalDocument {
    /// Its design.
    pub design: DesignReport,
    /// Its simulated speed, m/s.
    pub speed: f64,
    /// Its robustness on the same samples.
    pub robustness: RobustnessFigures,
}

/// `objective` of a robust optimum: the goal, whether the search's end was taken, the
/// search's evidence and the nominal optimum.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ObjectiveDocument {
    /// `p10` or `yield`.
    pub goal: &'static str,
    /// Whether the search's end is the answer (else the nominal optimum is).
    pub searched: bool,
    /// The search's evidence.
    pub search: RobustSearch,
    /// The nominal optimum.
    pub nominal: NominalDocument,
}

/// `optimize --objective p10|yield --json`: the answer as the simulation model reports
/// one, its `robustness`, and its `objective`.
pub fn robust_document(o: &RobustOptimum) -> SearchDocument {
    let n = &o.nominal;
    SearchDocument {
        robustness: Some(o.robustness.clone()),
        objective: Some(ObjectiveDocument {
            goal: o.goal.name(),
            searched: o.searched,
            search: RobustSearch {
                polls: o.search.polls,
                ratings: o.search.ratings,
                converged: o.search.converged,
            },
            nominal: NominalDocument {
                design: n.evaluation.design,
                speed: n.simulation.simulated.speed,
                robustness: RobustnessFigures::of(&o.nominal_robustness),
            },
        }),
        ..SearchDocument::of(&o.optimum)
    }
}

/// The text report: the answer, its robustness, and both designs side by side.
pub fn robust_table(o: &RobustOptimum, title: &str) -> String {
    let mut s = format!(
        "objective: {} over [tolerances], from the nominal optimum (figures: runs from rest)\n",
        o.goal.name()
    );
    s.push_str(&search_table(&o.optimum, title));
    s.push_str(&robustness_table(&o.robustness));
    let (a, b) = (&o.robustness, &o.nominal_robustness);
    let row = |name: &str, x: String, y: String| format!("  {name:<24} {x:>14} {y:>14}\n");
    let percent = |x: f64| format!("{:.0}%", 100.0 * x);
    s.push_str(&format!(
        "\nbeside the nominal optimum, on the same samples\n  {:<24} {:>14} {:>14}\n",
        "", "this design", "nominal"
    ));
    let speed = |w: &crate::direct_search::SearchOptimum| si(w.simulation.simulated.speed, "m/s");
    s.push_str(&row(
        "speed at the design",
        speed(&o.optimum),
        speed(&o.nominal),
    ));
    for (name, x, y) in [
        ("p10", a.speed.p10, b.speed.p10),
        ("p50", a.speed.p50, b.speed.p50),
        ("p90", a.speed.p90, b.speed.p90),
    ] {
        s.push_str(&row(name, si(x, "m/s"), si(y, "m/s")));
    }
    s.push_str(&row(
        "walk",
        percent(a.walks_fraction),
        percent(b.walks_fraction),
    ));
    s.push_str(&row(
        "yield",
        percent(a.yield_fraction),
        percent(b.yield_fraction),
    ));
    let (da, db) = (&o.optimum.evaluation.design, &o.nominal.evaluation.design);
    for (v, _, _) in &o.optimum.bounds {
        let unit = v.dimension().si_unit();
        s.push_str(&row(v.key(), si(da.get(*v), unit), si(db.get(*v), unit)));
    }
    let c = &o.search;
    s.push_str(&format!(
        "robust search: {} polls, {} designs rated on {} samples by their steady gaits, {}{}\n",
        c.polls,
        c.ratings,
        a.samples,
        if c.converged {
            "converged"
        } else {
            "out of polls"
        },
        if o.searched {
            ""
        } else {
            "; its end was no better from rest: the nominal optimum is the answer"
        }
    ));
    s
}
