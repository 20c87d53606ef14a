//! Reports of the simulation model's optimum and of the simulation's verdict on a formula
//! answer.

use serde_json::{Value, json};

use super::{constraint_json, evaluation_json, si, simulated_evaluation_table};
use crate::simulate::report::{SimulationReport, VerticalFigures};
use crate::verdict::{Validation, Verdict};
use crate::walk::{NoDesign, WalkError, WalkOptimum, end_name};

/// `"vertical": {"lambda", "simulated", "min_normal_force_ratio", "lift_offs",
/// "flight_fraction"}` (the last three `null` without the vertical model).
pub fn vertical_json(v: &VerticalFigures) -> Value {
    json!({
        "lambda": v.lambda,
        "simulated": v.simulated,
        "min_normal_force_ratio": v.min_normal_force_ratio,
        "lift_offs": v.lift_offs,
        "flight_fraction": v.flight_fraction,
    })
}

/// The vertical figures in words: `Lambda 0.94; least N 0.00 m g, 2.0 lift-offs a period,
/// flight 0.120 of it`.
pub fn vertical_line(v: &VerticalFigures) -> String {
    let mut s = format!("Lambda {:.3}", v.lambda);
    match (v.min_normal_force_ratio, v.lift_offs, v.flight_fraction) {
        (Some(n), Some(l), Some(f)) => s.push_str(&format!(
            "; least normal force {n:.3} m g, {l:.2} lift-offs a period, in flight {f:.3} of it"
        )),
        _ => s.push_str(" (vertical motion not simulated; `vertical = true` in [simulation])"),
    }
    s
}

/// `"validation": {"verdict", "simulated_speed", "ratio", "settled", "slip_fraction",
/// "vertical"}`.
pub fn validation_json(v: &Validation) -> Value {
    json!({
        "verdict": v.verdict.name(),
        "simulated_speed": v.simulated_speed,
        "ratio": v.ratio,
        "settled": v.settled,
        "slip_fraction": v.slip_fraction,
        "vertical": v.vertical.as_ref().map(vertical_json),
    })
}

/// One line: the verdict and the two speeds.
pub fn validation_line(v: &Validation, formula_speed: f64) -> String {
    let ratio = v.ratio.map_or_else(
        || "formula speed 0".to_string(),
        |r| format!("{:.3} of the formula", r),
    );
    let vertical = v
        .vertical
        .as_ref()
        .map_or(String::new(), |x| format!("; {}", vertical_line(x)));
    format!(
        "simulation verdict: {} (simulated {}, formula {}, {ratio}, slip fraction {:.3}, {}{vertical})",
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
        "vertical": vertical_json(&s.vertical),
        "gait": s.gait,
        "cases": r.cases.iter().map(|c| json!({
            "damping_ratio": c.damping_ratio,
            "speed": c.speed,
            "settled": c.settled,
            "slip_fraction": c.slip_fraction,
            "gait": c.gait,
        })).collect::<Vec<_>>(),
    })
}

/// `optimize --model simulation --json` without a design: `{"model", "status", "reason"}`,
/// and the formula's `infeasibility` where no design meets the constraints.
pub fn no_design_json(e: &NoDesign) -> Value {
    let mut out = json!({
        "model": "simulation",
        "status": "infeasible",
        "reason": WalkError::Infeasible(e.clone()).to_string(),
    });
    if let Some(i) = &e.infeasibility {
        out["infeasibility"] = super::optimum::infeasibility_json(i);
    }
    out
}

/// `optimize --model simulation --json`.
pub fn walk_json(o: &WalkOptimum) -> Value {
    let mut v = evaluation_json(&o.evaluation);
    let constraints: Vec<Value> = o
        .constraints()
        .into_iter()
        .map(|(c, active)| {
            let mut j = constraint_json(c);
            j["active"] = json!(active);
            j
        })
        .collect();
    let bounds: Vec<Value> = o
        .bounds()
        .into_iter()
        .map(|(var, low, high, end)| {
            json!({"variable": var.key(), "low": low, "high": high,
                   "value": o.evaluation.design.get(var),
                   "active": end.is_some(), "end": end.map(end_name)})
        })
        .collect();
    let mut out = json!({ "model": "simulation", "status": o.status.name() });
    out["design"] = v["design"].take();
    out["performance"] = v["performance"].take();
    out["simulated"] = simulated_json(&o.simulation);
    out["validation"] = validation_json(&o.validation);
    out["constraints"] = json!(constraints);
    out["bounds"] = json!(bounds);
    out["solver"] = serde_json::to_value(&o.solver).unwrap_or(Value::Null);
    out
}

/// The simulation model's performance: the simulated speed, the verdict against the
/// formula, the simulated step and slip fraction.
fn simulated_rows(o: &WalkOptimum) -> Vec<(&'static str, String)> {
    let (s, v) = (&o.simulation.simulated, &o.validation);
    let verdict = match v.ratio {
        Some(r) => format!("{} ({r:.3} of the formula)", v.verdict.name()),
        None => format!("{} (formula speed 0)", v.verdict.name()),
    };
    vec![
        ("simulated speed v", si(s.speed, "m/s")),
        ("verdict", verdict),
        ("simulated step length d", si(s.step_length, "m")),
        ("slip fraction", format!("{:.3}", s.slip_fraction)),
    ]
}

/// The text report of `optimize --model simulation`.
pub fn walk_table(o: &WalkOptimum, title: &str) -> String {
    let mut s = format!(
        "model: simulation (the time-domain simulation's average speed)\nstatus: {}\n\n",
        o.status.name()
    );
    let r = &o.simulation;
    s.push_str(&simulated_evaluation_table(
        &o.evaluation,
        title,
        &simulated_rows(o),
    ));
    let orbit = match (r.settled, r.orbit_period) {
        (true, 1) => "settled".to_string(),
        (true, k) => format!("settled to a period-{k} orbit"),
        _ => "NOT settled (mean of the last periods)".to_string(),
    };
    s.push_str(&format!(
        "\nsimulation: {} modes, {} periods from rest, {orbit}; slip fraction {:.3}\n{}\ngait: {}\n",
        r.modes,
        r.periods,
        r.simulated.slip_fraction,
        vertical_line(&r.simulated.vertical),
        super::simulation::gait_line(
            r.simulated.gait.as_ref(),
            o.evaluation.design.frequency,
            r.simulated.vertical.simulated
        )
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
    let active = o.active_names();
    for name in &active {
        match name.split_once(':') {
            Some((variable, end)) => s.push_str(&format!("  {variable} ({end} bound)\n")),
            None => s.push_str(&format!("  {name}\n")),
        }
    }
    if active.is_empty() {
        s.push_str("  none\n");
    }
    let w = &o.solver;
    s.push_str(&format!(
        "\nsolver: {} starts ({} formula optima under frequency caps), {} compass searches, best from {}\n\
         {} simulations ({} periods), final poll at step {} (log) gained {:.2e} (tolerance {:.0e}), wall time {:.2} s\n",
        w.starts, w.ladder_starts, w.local_searches, w.best_origin, w.simulations, w.periods, w.poll_step,
        w.poll_gain, w.gain_tolerance, w.wall_time
    ));
    s
}
