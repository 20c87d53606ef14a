//! The optimum of a robust goal beside the nominal optimum
//! ([`crate::robust::optimize_robust`]).

use serde_json::{Value, json};

use super::robustness::{robustness_json, robustness_table};
use super::si;
use super::walk::{walk_json, walk_table};
use crate::robust::{RobustOptimum, Robustness};

/// A robustness without its cases: the figures only.
fn figures_json(r: &Robustness) -> Value {
    json!({
        "samples": r.samples,
        "speed": r.speed,
        "walks_fraction": r.walks_fraction,
        "yield": r.yield_fraction,
        "worst": r.worst.as_ref().map(|c| json!({
            "description": c.draw.description, "speed": c.speed,
        })),
    })
}

/// `optimize --objective p10|yield --json`: the answer as the simulation model reports
/// one, its `robustness`, and `objective: {goal, searched, search, nominal}`.
pub fn robust_json(o: &RobustOptimum) -> Value {
    let mut v = walk_json(&o.optimum);
    v["robustness"] = robustness_json(&o.robustness);
    let n = &o.nominal;
    v["objective"] = json!({
        "goal": o.goal.name(),
        "searched": o.searched,
        "search": {
            "polls": o.search.polls,
            "ratings": o.search.ratings,
            "converged": o.search.converged,
        },
        "nominal": {
            "design": walk_json(n)["design"],
            "speed": n.simulation.simulated.speed,
            "robustness": figures_json(&o.nominal_robustness),
        },
    });
    v
}

/// The text report: the answer, its robustness, and both designs side by side.
pub fn robust_table(o: &RobustOptimum, title: &str) -> String {
    let mut s = format!(
        "objective: {} over [tolerances], from the nominal optimum (figures: runs from rest)\n",
        o.goal.name()
    );
    s.push_str(&walk_table(&o.optimum, title));
    s.push_str(&robustness_table(&o.robustness));
    let (a, b) = (&o.robustness, &o.nominal_robustness);
    let row = |name: &str, x: String, y: String| format!("  {name:<24} {x:>14} {y:>14}\n");
    let percent = |x: f64| format!("{:.0}%", 100.0 * x);
    s.push_str(&format!(
        "\nbeside the nominal optimum, on the same samples\n  {:<24} {:>14} {:>14}\n",
        "", "this design", "nominal"
    ));
    let speed = |w: &crate::walk::WalkOptimum| si(w.simulation.simulated.speed, "m/s");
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
