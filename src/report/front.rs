//! `pareto`'s report: the front as a table, JSON, CSV columns and a chart.

use serde_json::{Value, json};

use super::columns::{Column, all_of};
use super::study::{answer_columns, answer_json, verdict_cell};
use super::{plot, si};
use crate::evaluate::{DesignReport, PerformanceReport};
use crate::pareto::{FrontPoint, FrontRow, StudiedFront};
use crate::problem::{Problem, SpeedModel};
use crate::verdict::Verdict;

/// `pareto --json`: `{"model", "points": [{"tau", ...answer, "kkt_residual"}], "anchors":
/// {"fastest", "most_tolerant"}, "dropped"}`.
pub fn front_json(f: &StudiedFront) -> Value {
    let anchor = |p: &FrontPoint| row_json(&FrontRow::of_formula(p));
    json!({
        "model": f.model.name(),
        "points": f.rows.iter().map(row_json).collect::<Vec<_>>(),
        "anchors": {"fastest": anchor(&f.formula.fastest), "most_tolerant": anchor(&f.formula.most_tolerant)},
        "dropped": f.dropped,
    })
}

fn row_json(r: &FrontRow) -> Value {
    let mut j = answer_json(json!({"tau": r.tau}), &r.answer);
    if let Some(k) = r.kkt_residual {
        j["kkt_residual"] = json!(k);
    }
    j
}

/// `pareto --csv`: the target, the model's speed, the design and the formula's figures, then
/// the answer's columns.
pub fn front_columns<'a>() -> Vec<Column<'a, FrontRow>> {
    let design = |name: &'static str, unit, f: fn(&DesignReport) -> f64| {
        Column::number(name, unit, move |r: &FrontRow| {
            f(&r.answer.evaluation.design)
        })
    };
    let figure = |name: &'static str, unit, f: fn(&PerformanceReport) -> f64| {
        Column::number(name, unit, move |r: &FrontRow| {
            f(&r.answer.evaluation.performance)
        })
    };
    let mut columns = vec![
        Column::number("tau", "1", |r: &FrontRow| r.tau),
        Column::number("speed", "m/s", |r: &FrontRow| r.answer.speed()),
        figure("mu_max", "1", |q| q.mu_max),
        design("piezo_thickness", "m", |d| d.piezo_thickness),
        design("metal_thickness", "m", |d| d.metal_thickness),
        design("leg_length", "m", |d| d.leg_length),
        design("leg_width", "m", |d| d.leg_width),
        design("body_mass", "kg", |d| d.body_mass),
        design("voltage", "V", |d| d.voltage),
        design("frequency", "Hz", |d| d.frequency),
        figure("step_length", "m", |q| q.step_length),
        figure("natural_frequency", "Hz", |q| q.natural_frequency),
        figure("frequency_ratio", "1", |q| q.frequency_ratio),
        figure("zeta", "1", |q| q.zeta),
        figure("alpha_f", "1", |q| q.alpha_f),
        figure("theta", "m/s", |q| q.theta),
        figure("tip_deflection", "m", |q| q.tip_deflection),
        figure("total_mass", "kg", |q| q.total_mass),
        figure("leg_mass", "kg", |q| q.leg_mass),
        figure("electric_field", "V/m", |q| q.electric_field),
    ];
    columns.extend(all_of(answer_columns(), |r: &FrontRow| &r.answer));
    columns
}

/// `pareto`'s table, under a title naming the problem and its file.
pub fn front_table(title: &str, f: &StudiedFront) -> String {
    let mut s = format!(
        "{title}: Pareto front ({} model), {} points ({} dropped as dominated or unsolved)\n",
        f.model.name(),
        f.rows.len(),
        f.dropped
    );
    s.push_str(&format!(
        "  {:>10} {:>14} {:>14} {:>10} {:>12} {:>12} {:>12} {:>10}  {}\n",
        "tau", "speed", "formula", "mu_max", "h_p", "L", "f", "KKT", "verdict"
    ));
    for r in &f.rows {
        let (d, q) = (
            &r.answer.evaluation.design,
            &r.answer.evaluation.performance,
        );
        s.push_str(&format!(
            "  {:>10.5} {:>14} {:>14} {:>10.5} {:>12} {:>12} {:>12} {:>10}  {}\n",
            r.tau,
            si(r.answer.speed(), "m/s"),
            si(q.speed, "m/s"),
            q.mu_max,
            si(d.piezo_thickness, "m"),
            si(d.leg_length, "m"),
            si(d.frequency, "Hz"),
            r.kkt_residual
                .map_or("-".to_string(), |k| format!("{k:.1e}")),
            verdict_cell(&r.answer)
        ));
    }
    let (fast, tolerant) = (&f.formula.fastest, &f.formula.most_tolerant);
    s.push_str(&format!(
        "formula anchors: fastest {} at mu_max {:.5}; most tolerant {} at mu_max {:.5}\n",
        si(fast.evaluation.performance.speed, "m/s"),
        fast.evaluation.performance.mu_max,
        si(tolerant.evaluation.performance.speed, "m/s"),
        tolerant.evaluation.performance.mu_max
    ));
    s
}

/// `pareto --plot`: the front, its points that do not walk as the formula says, the formula
/// anchors named, and the floor's own friction as a line.
pub fn front_chart(problem: &Problem, f: &StudiedFront) -> plot::Chart {
    let at = |r: &FrontRow| {
        (
            r.answer.evaluation.performance.mu_max,
            r.answer.speed() * 1e3,
        )
    };
    let mut series = vec![plot::Series {
        name: format!("Pareto front ({} model)", f.model.name()),
        points: f.rows.iter().map(at).collect(),
        style: plot::Style::LineAndMarkers,
    }];
    let not_walking: Vec<(f64, f64)> = f
        .rows
        .iter()
        .filter(|r| {
            r.answer
                .validation()
                .is_some_and(|v| v.verdict != Verdict::Walks)
        })
        .map(at)
        .collect();
    if f.model == SpeedModel::Formula && !not_walking.is_empty() {
        series.push(plot::Series {
            name: "does not walk as the formula says (simulation)".into(),
            points: not_walking,
            style: plot::Style::Rings,
        });
    }
    series.push(floor_line(problem, f));
    plot::Chart {
        title: format!("{}: speed against roughness tolerance", problem.name),
        x_label: "mu_max (roughness tolerance)".into(),
        y_label: "average speed (mm/s)".into(),
        series,
        labels: anchor_labels(f),
        legend: plot::Legend::UpperRight,
        ..Default::default()
    }
}

/// The formula anchors' labels (in the formula model, whose front they end).
fn anchor_labels(f: &StudiedFront) -> Vec<(f64, f64, String)> {
    if f.model != SpeedModel::Formula {
        return Vec::new();
    }
    let label = |p: &FrontPoint, what: &str| {
        let d = &p.evaluation.design;
        (
            p.evaluation.performance.mu_max,
            p.evaluation.performance.speed * 1e3,
            format!(
                "{what}: h_p {}, L {}, f {}",
                si(d.piezo_thickness, "m"),
                si(d.leg_length, "m"),
                si(d.frequency, "Hz")
            ),
        )
    };
    vec![
        label(&f.formula.fastest, "fastest"),
        label(&f.formula.most_tolerant, "most tolerant"),
    ]
}

/// The floor's own mu as a vertical line: below it no design moves.
fn floor_line(problem: &Problem, f: &StudiedFront) -> plot::Series {
    let top = f.rows.iter().map(|r| r.answer.speed() * 1e3).fold(
        f.formula.fastest.evaluation.performance.speed * 1e3,
        f64::max,
    );
    plot::Series {
        name: format!(
            "the floor's mu = {} (no motion at mu_max below it)",
            problem.friction
        ),
        points: vec![(problem.friction, 0.0), (problem.friction, top)],
        style: plot::Style::Line,
    }
}
