//! Reports of the simulation model's optimum and of the simulation's verdict on a formula
//! answer.

use serde_json::{Value, json};

use super::{constraint_json, evaluation_json, evaluation_table, si};
use crate::constraints::ConstraintKind;
use crate::optimize::Status;
use crate::simulate::report::SimulationReport;
use crate::verdict::{Validation, Verdict};
use crate::walk::WalkOptimum;

/// `"validation": {"verdict", "simulated_speed", "ratio", "settled", "slip_fraction"}`.
pub fn validation_json(v: &Validation) -> Value {
    json!({
        "verdict": v.verdict.name(),
        "simulated_speed": v.simulated_speed,
        "ratio": v.ratio,
        "settled": v.settled,
        "slip_fraction": v.slip_fraction,
    })
}

/// One line: the verdict and the two speeds.
pub fn validation_line(v: &Validation, formula_speed: f64) -> String {
    let ratio = v.ratio.map_or_else(
        || "formula speed 0".to_string(),
        |r| format!("{:.3} of the formula", r),
    );
    format!(
        "simulation verdict: {} (simulated {}, formula {}, {ratio}, slip fraction {:.3}, {})",
        v.verdict.name(),
        si(v.simulated_speed, "m/s"),
        si(formula_speed, "m/s"),
        v.slip_fraction,
        if v.settled { "settled" } else { "not settled" }
    )
}

/// A warning for stderr when the verdict is not `walks`.
pub fn validation_warning(v: &Validation, what: &str) -> Option<String> {
    (v.verdict != Verdict::Walks).then(|| {
        format!(
            "warning: {what}: the simulation says `{}`: the formula's speed is not what this leg does",
            v.verdict.name()
        )
    })
}

/// `"simulated"` of the simulation model's answers.
pub fn simulated_json(r: &SimulationReport) -> Value {
    let s = &r.simulated;
    json!({
        "speed": s.speed,
        "step_length": s.step_length,
        "step_spread": s.step_spread,
        "slip_fraction": s.slip_fraction,
        "settled": s.settled,
        "orbit_period": s.orbit_period,
        "periods": r.periods,
        "cases": r.cases.iter().map(|c| json!({
            "damping_ratio": c.damping_ratio,
            "speed": c.speed,
            "settled": c.settled,
            "slip_fraction": c.slip_fraction,
        })).collect::<Vec<_>>(),
    })
}

/// Whether a constraint of the simulation model's optimum is active: within one poll step of
/// its limit (the poll cannot resolve it more finely).
fn near(slack: f64, step: f64) -> bool {
    slack <= step
}

/// The constraints the simulation model applies.
fn applies(o: &WalkOptimum, kind: ConstraintKind) -> bool {
    kind != ConstraintKind::MinFrequencyRatio || o.min_frequency_ratio_given
}

/// `optimize --model simulation --json`.
pub fn walk_json(o: &WalkOptimum) -> Value {
    let mut v = evaluation_json(&o.evaluation);
    let step = o.solver.poll_step;
    let constraints: Vec<Value> = o
        .evaluation
        .constraints
        .iter()
        .filter(|c| applies(o, c.kind))
        .map(|c| {
            let mut j = constraint_json(c);
            j["active"] = json!(near(c.slack, step));
            j
        })
        .collect();
    let bounds: Vec<Value> = o
        .bounds
        .iter()
        .map(|&(var, low, high)| {
            let value = o.evaluation.design.get(var);
            let end = if value <= low {
                Some("lower")
            } else if value >= high {
                Some("upper")
            } else {
                None
            };
            json!({"variable": var.key(), "low": low, "high": high, "value": value,
                   "active": end.is_some(), "end": end})
        })
        .collect();
    let mut out = json!({ "model": "simulation", "status": status_name(o.status) });
    out["design"] = v["design"].take();
    out["performance"] = v["performance"].take();
    out["simulated"] = simulated_json(&o.simulation);
    out["validation"] = validation_json(&o.validation);
    out["constraints"] = json!(constraints);
    out["bounds"] = json!(bounds);
    out["solver"] = serde_json::to_value(&o.solver).unwrap_or(Value::Null);
    out
}

fn status_name(s: Status) -> &'static str {
    super::optimum::status_name(s)
}

/// The text report of `optimize --model simulation`.
pub fn walk_table(o: &WalkOptimum, title: &str) -> String {
    let mut s = format!(
        "model: simulation (the time-domain simulation's average speed)\nstatus: {}\n\n",
        status_name(o.status)
    );
    s.push_str(&evaluation_table(&o.evaluation, title));
    let r = &o.simulation;
    s.push_str(&format!(
        "\nspeed of this design       {:>14} simulated   {:>14} formula\n",
        si(r.simulated.speed, "m/s"),
        si(r.analytic.speed, "m/s")
    ));
    s.push_str(&format!(
        "{}\n",
        validation_line(&o.validation, r.analytic.speed)
    ));
    let orbit = match (r.settled, r.orbit_period) {
        (true, 1) => "settled".to_string(),
        (true, k) => format!("settled to a period-{k} orbit"),
        _ => "NOT settled (mean of the last periods)".to_string(),
    };
    s.push_str(&format!(
        "{} modes, {} periods from rest, {orbit}; slip fraction {:.3}\n",
        r.modes, r.periods, r.simulated.slip_fraction
    ));
    if r.cases.len() > 1 {
        for c in &r.cases {
            s.push_str(&format!(
                "  damping {:<8.4} {:>14}  {}\n",
                c.damping_ratio,
                si(c.speed, "m/s"),
                if c.settled { "settled" } else { "NOT settled" }
            ));
        }
    }
    s.push_str("\nwithin one poll step of their limits (no shadow prices in this model)\n");
    let mut any = false;
    for c in o
        .evaluation
        .constraints
        .iter()
        .filter(|c| applies(o, c.kind))
    {
        if near(c.slack, o.solver.poll_step) {
            any = true;
            s.push_str(&format!("  {}\n", c.kind.name()));
        }
    }
    for &(var, low, high) in &o.bounds {
        let value = o.evaluation.design.get(var);
        if value <= low || value >= high {
            any = true;
            let end = if value <= low { "lower" } else { "upper" };
            s.push_str(&format!("  {} ({end} bound)\n", var.key()));
        }
    }
    if !any {
        s.push_str("  none\n");
    }
    let w = &o.solver;
    s.push_str(&format!(
        "\nsolver: {} starts ({} formula optima under frequency caps), {} compass searches, best from {}\n\
         {} simulations, final poll at step {} (log) gained {:.2e} (tolerance {:.0e}), wall time {:.2} s\n",
        w.starts, w.ladder_starts, w.local_searches, w.best_origin, w.simulations, w.poll_step,
        w.poll_gain, w.gain_tolerance, w.wall_time
    ));
    s
}
