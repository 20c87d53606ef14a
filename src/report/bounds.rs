//! A fixed design against the file's `[bounds]`: `evaluate` says which values lie outside
//! the ranges `optimize` would keep to.

use serde_json::{Value, json};

use super::si;
use crate::evaluate::DesignReport;
use crate::model::Variable;
use crate::problem::Bounds;

/// Where a value lies against its range.
fn place(x: f64, low: f64, high: f64) -> &'static str {
    if x < low {
        "BELOW"
    } else if x > high {
        "ABOVE"
    } else {
        "ok"
    }
}

/// Each bounded variable: the key, the value, the range and where the value lies.
fn rows(bounds: &Bounds, design: &DesignReport) -> Vec<(Variable, f64, f64, f64, &'static str)> {
    Variable::ALL
        .into_iter()
        .filter_map(|v| {
            let r = bounds.get(v)?;
            let x = design.get(v);
            Some((v, x, r.low, r.high, place(x, r.low, r.high)))
        })
        .collect()
}

/// The table section: each `[design]` value against its `[bounds]` range.
pub fn bounds_table(bounds: &Bounds, design: &DesignReport) -> String {
    let mut s = String::from("\ndesign against [bounds]\n");
    for (v, x, low, high, at) in rows(bounds, design) {
        let unit = v.dimension().si_unit();
        s.push_str(&format!(
            "  {:<22} {:>14}  in [{}, {}]  {at}\n",
            v.key(),
            si(x, unit),
            si(low, unit),
            si(high, unit)
        ));
    }
    s
}

/// `"bounds": [{"variable", "value", "low", "high", "within"}]`, SI.
pub fn bounds_json(bounds: &Bounds, design: &DesignReport) -> Value {
    let rows: Vec<Value> = rows(bounds, design)
        .into_iter()
        .map(|(v, x, low, high, at)| {
            json!({"variable": v.key(), "value": x, "low": low, "high": high, "within": at == "ok"})
        })
        .collect();
    json!(rows)
}
