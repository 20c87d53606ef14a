//! Reports of an optimisation: the design, its certificate and the solver's evidence.

use serde_json::{Value, json};

use super::{constraint_json, evaluation_json, evaluation_table, si};
use crate::optimize::kkt::End;
use crate::optimize::{Infeasibility, Optimum, Status};

/// `optimize --json`: `{"status", "design", "performance", "constraints", "bounds", "solver"}`.
pub fn optimum_json(o: &Optimum) -> Value {
    let mut v = evaluation_json(&o.evaluation);
    let constraints: Vec<Value> = o
        .evaluation
        .constraints
        .iter()
        .zip(&o.certificate.constraints)
        .map(|(c, cert)| {
            let mut j = constraint_json(c);
            j["active"] = json!(cert.active);
            j["multiplier"] = json!(cert.multiplier);
            // no prices at an infeasible point: they would price a point that is not one
            let price = |x: f64| json!((o.status != Status::Infeasible).then_some(x));
            j["shadow_price"] = price(cert.shadow_price);
            j["shadow_price_per_key_unit"] = price(cert.shadow_price * c.limit_per_key);
            j
        })
        .collect();
    let bounds: Vec<Value> = o
        .certificate
        .bounds
        .iter()
        .map(|b| {
            json!({
                "variable": b.variable.key(),
                "low": b.low,
                "high": b.high,
                "value": b.value,
                "active": b.active.is_some(),
                "end": b.active,
                "multiplier": b.multiplier,
                "shadow_price": b.shadow_price,
            })
        })
        .collect();
    let mut out = json!({ "status": o.status.name() });
    out["design"] = v["design"].take();
    out["performance"] = v["performance"].take();
    out["constraints"] = json!(constraints);
    out["bounds"] = json!(bounds);
    out["solver"] = json!({
        "starts": o.solver.starts,
        "converged_starts": o.solver.converged_starts,
        "merged_starts": o.solver.merged_starts,
        "best_start": o.solver.best_start,
        "best_ending": o.solver.best_ending,
        "iterations": o.solver.iterations,
        "qps": o.solver.qps,
        "best_iterations": o.solver.best_iterations,
        "best_qps": o.solver.best_qps,
        "kkt_residual": o.solver.kkt_residual,
        "stationarity": o.certificate.stationarity,
        "violation": o.certificate.violation,
        "complementarity": o.certificate.complementarity,
        "wall_time": o.solver.wall_time,
    });
    if let Some(i) = &o.infeasibility {
        out["infeasibility"] = infeasibility_json(i);
    }
    out
}

/// `"infeasibility": {"constraint", "smallest_violation"}` of an infeasible answer.
pub fn infeasibility_json(i: &Infeasibility) -> Value {
    json!({ "constraint": i.violated.name(), "smallest_violation": i.smallest_violation })
}

/// The text report of `optimize`.
pub fn optimum_table(o: &Optimum, title: &str) -> String {
    let mut s = format!("status: {}\n", o.status.name());
    if let Some(i) = &o.infeasibility {
        let (name, violation) = (i.violated.name(), i.smallest_violation);
        s.push_str(&format!(
            "infeasible: no start satisfied `{name}`; its smallest scaled violation was {violation:.3e}\n\
             (the design below is the least violating point found)\n"
        ));
    }
    s.push('\n');
    s.push_str(&evaluation_table(&o.evaluation, title));
    if o.status == Status::Infeasible {
        s.push_str(
            "\nno shadow prices: the point is infeasible (see the violated constraint above)\n",
        );
    } else {
        s.push_str(&shadow_prices(o));
    }
    s.push_str(&solver_lines(o));
    s
}

/// The active constraints and bounds with their shadow prices.
fn shadow_prices(o: &Optimum) -> String {
    let mut s = String::from(
        "\nactive constraints and bounds, with shadow prices (speed gained per unit the file's key is relaxed)\n",
    );
    let mut any = false;
    let constraints = o
        .evaluation
        .constraints
        .iter()
        .zip(&o.certificate.constraints);
    for (c, cert) in constraints.filter(|(_, cert)| cert.active) {
        any = true;
        let (unit, size) = c.kind.key_unit();
        s.push_str(&format!(
            "  {:<22} {} per {unit}\n",
            c.kind.name(),
            si(cert.shadow_price * c.limit_per_key * size, "m/s")
        ));
    }
    for b in o.certificate.bounds.iter().filter(|b| b.active.is_some()) {
        any = true;
        let end = if b.active == Some(End::Lower) {
            "lower"
        } else {
            "upper"
        };
        let unit = b.variable.dimension().si_unit();
        s.push_str(&format!(
            "  {:<22} {} per {unit} ({end} bound {})\n",
            b.variable.key(),
            si(b.shadow_price, "m/s"),
            si(
                if b.active == Some(End::Lower) {
                    b.low
                } else {
                    b.high
                },
                unit
            )
        ));
    }
    if !any {
        s.push_str("  none\n");
    }
    s
}

/// The solver's evidence.
fn solver_lines(o: &Optimum) -> String {
    let r = &o.solver;
    format!(
        "\nsolver: {} starts ({} stopped on joining an earlier start's basin), {} converged, best start {} ({}), {} SQP iterations and {} QPs in all ({} and {} for the best)\n\
         KKT residual {:.2e} (stationarity {:.2e}, violation {:.2e}, complementarity {:.2e}), wall time {:.1} ms\n",
        r.starts,
        r.merged_starts,
        r.converged_starts,
        r.best_start.map_or("-".to_string(), |b| b.to_string()),
        r.best_ending,
        r.iterations,
        r.qps,
        r.best_iterations,
        r.best_qps,
        r.kkt_residual,
        o.certificate.stationarity,
        o.certificate.violation,
        o.certificate.complementarity,
        r.wall_time * 1e3
    )
}
