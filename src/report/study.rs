//! The parts of a study's report every study shares: an answer's speeds and verdict as JSON,
//! CSV columns and table cells, and the verdict summary.

use serde_json::{Value, json};

use super::optimum::status_name;
use super::walk::{simulated_json, validation_json};
use crate::study::Answer;
use crate::verdict::Verdict;

/// `head` (a study's own keys: `tau`, `rank`, `value`) followed by `{"model", "status",
/// "speed", "formula_speed", "simulated_speed", "mu_max", "design", "performance", "active",
/// "simulated", "validation"}`: `speed` is the model's.
pub fn answer_json(mut head: Value, a: &Answer) -> Value {
    let q = &a.evaluation.performance;
    let body = json!({
        "model": a.model.name(),
        "status": status_cell(a),
        "speed": a.speed(),
        "formula_speed": q.speed,
        "simulated_speed": a.simulation.as_ref().map(|r| r.simulated.speed),
        "mu_max": q.mu_max,
        "design": a.evaluation.design,
        "performance": q,
        "active": a.active,
        "simulated": a.simulation.as_ref().map(simulated_json),
        "validation": a.validation().as_ref().map(validation_json),
    });
    for (k, v) in body.as_object().into_iter().flatten() {
        head[k] = v.clone();
    }
    head
}

/// `rank --json`: `{"model", "ranking": [{"rank", "piezo", "metal", ...answer, "own"}]}`.
pub fn ranking_json(model: crate::problem::SpeedModel, rows: &[crate::rank::RankRow]) -> Value {
    let rows: Vec<Value> = rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let r = &row.ranked;
            let head = json!({"rank": i + 1, "piezo": r.piezo.name, "metal": r.metal.name});
            let mut j = answer_json(head, &r.answer);
            j["own"] = json!(row.own);
            j
        })
        .collect();
    json!({ "model": model.name(), "ranking": rows })
}

/// The CSV columns [`answer_cells`] fills.
pub const ANSWER_COLUMNS: [&str; 4] = [
    "formula_speed [m/s]",
    "simulated_speed [m/s]",
    "verdict",
    "settled",
];

/// An answer's cells under [`ANSWER_COLUMNS`] (empty where not simulated).
pub fn answer_cells(a: &Answer) -> Vec<String> {
    let v = a.validation();
    vec![
        a.evaluation.performance.speed.to_string(),
        v.map_or(String::new(), |v| v.simulated_speed.to_string()),
        v.map_or(String::new(), |v| v.verdict.name().to_string()),
        v.map_or(String::new(), |v| v.settled.to_string()),
    ]
}

/// The table cell of an answer's verdict: `walks (1.21)`, or `-` where not simulated.
pub fn verdict_cell(a: &Answer) -> String {
    match a.validation() {
        Some(v) => match v.ratio {
            Some(r) => format!("{} ({r:.2})", v.verdict.name()),
            None => v.verdict.name().to_string(),
        },
        None => "-".to_string(),
    }
}

/// A stderr warning counting the answers whose verdict is not `walks`, if any.
pub fn verdict_warning<'a>(
    answers: impl Iterator<Item = &'a Answer>,
    what: &str,
) -> Option<String> {
    let (mut bad, mut all) = (0, 0);
    for v in answers.filter_map(|a| a.validation()) {
        all += 1;
        bad += usize::from(v.verdict != Verdict::Walks);
    }
    (bad > 0).then(|| {
        format!(
            "warning: {bad} of {all} {what} do not walk as the formula says in simulation (see the verdict column)"
        )
    })
}

/// How an answer's optimisation ended (`evaluated` for a fixed design).
pub fn status_cell(a: &Answer) -> &'static str {
    a.status.map_or("evaluated", status_name)
}

/// The CSV headers of [`leg_cells`].
pub const LEG_COLUMNS: [&str; 6] = [
    "piezo_thickness [m]",
    "metal_thickness [m]",
    "leg_length [m]",
    "leg_width [m]",
    "voltage [V]",
    "frequency [Hz]",
];

/// The leg's design variables in the order every study's CSV lists them: `h_p`, `h_m`, `L`,
/// `w`, `V0`, `f`, SI.
pub fn leg_cells(d: &crate::evaluate::DesignReport) -> [f64; 6] {
    [
        d.piezo_thickness,
        d.metal_thickness,
        d.leg_length,
        d.leg_width,
        d.voltage,
        d.frequency,
    ]
}
