//! A fixed design against the file's `[bounds]`: `evaluate` says which values lie outside
//! the ranges `optimize` would keep to.

use schemars::JsonSchema;
use serde::Serialize;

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

/// A `[design]` value against its `[bounds]` range, SI.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct BoundRow {
    /// The variable's key.
    pub variable: &'static str,
    /// The design's value.
    pub value: f64,
    /// The range's low end.
    pub low: f64,
    /// The range's high end.
    pub high: f64,
    /// Whether the value lies in the range.
    pub within: bool,
}

/// Each bounded variable of `design` against its range.
pub fn bound_rows(bounds: &Bounds, design: &DesignReport) -> Vec<BoundRow> {
    rows(bounds, design)
        .into_iter()
        .map(|(v, x, low, high, at)| BoundRow {
            variable: v.key(),
            value: x,
            low,
            high,
            within: at == "ok",
        })
        .collect()
}
