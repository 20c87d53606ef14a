//! `sweep`'s report: the steps as a table, JSON, CSV columns and a chart, with the steps
//! where the active set changes and those that violate a constraint marked.

use schemars::JsonSchema;
use serde::Serialize;

use super::columns::{Column, all_of};
use super::study::{AnswerDocument, answer_columns, leg_columns, status_cell, verdict_cell};
use super::{plot, si};
use crate::model::Variable;
use crate::problem::SpeedModel;
use crate::study::Point;
use crate::sweep::SweepParameter;

/// One row of a sweep's report: the step, and whether its active set differs from the step
/// before.
pub struct SweepRow<'a> {
    /// The step, at its value.
    pub point: &'a Point<f64>,
    /// Whether the active set changed here.
    pub changed: bool,
}

/// The rows of a sweep's report, each marked where its active set changes.
pub fn sweep_rows(points: &[Point<f64>]) -> Vec<SweepRow<'_>> {
    let changes = active_set_changes(points);
    points
        .iter()
        .zip(changes)
        .map(|(point, changed)| SweepRow { point, changed })
        .collect()
}

/// For each step, whether its active set differs from the step before (never the first;
/// always false for a fixed design, which has none).
fn active_set_changes(points: &[Point<f64>]) -> Vec<bool> {
    let mut out = vec![false; points.len()];
    for (i, pair) in points.windows(2).enumerate() {
        out[i + 1] = pair[0].status.is_some() && pair[0].active != pair[1].active;
    }
    out
}

/// The constraints a step's design violates, by name.
fn violated(a: &Point<f64>) -> Vec<&'static str> {
    a.evaluation
        .constraints
        .iter()
        .filter(|c| !c.satisfied)
        .map(|c| c.kind.name())
        .collect()
}

/// `sweep --csv`: the parameter, the status, the speeds and figures, the leg, the marks,
/// then the answer's columns.
pub fn sweep_columns<'a>(param: SweepParameter) -> Vec<Column<'a, SweepRow<'a>>> {
    let unit = param.dimension().si_unit();
    let number = |name: &'static str, unit, f: fn(&Point<f64>) -> f64| {
        Column::number(name, unit, move |r: &SweepRow<'a>| f(answer(r)))
    };
    let text = |name: &'static str, f: fn(&SweepRow<'a>) -> String| Column::text(name, f);
    let mut columns = vec![
        Column::number(param.name(), unit, |r: &SweepRow<'a>| r.point.at),
        text("status", |r| status_cell(r.point).to_string()),
        number("speed", "m/s", Point::speed),
        number("mu_max", "1", |a| a.evaluation.performance.mu_max),
        number("natural_frequency", "Hz", |a| {
            a.evaluation.performance.natural_frequency
        }),
        number("frequency_ratio", "1", |a| {
            a.evaluation.performance.frequency_ratio
        }),
    ];
    columns.extend(all_of(leg_columns(), |r: &SweepRow<'a>| {
        &answer(r).evaluation.design
    }));
    columns.extend([
        number("body_mass", "kg", |a| a.evaluation.design.body_mass),
        number("tip_deflection", "m", |a| {
            a.evaluation.performance.tip_deflection
        }),
        number("electric_field", "V/m", |a| {
            a.evaluation.performance.electric_field
        }),
        text("active", |r| r.point.active.join(" ")),
        text("active_set_changed", |r| r.changed.to_string()),
        text("violated", |r| violated(r.point).join(" ")),
        text("model", |r| r.point.model.name().to_string()),
    ]);
    columns.extend(all_of(answer_columns(), answer));
    columns
}

/// A row's answer.
fn answer<'r>(r: &'r SweepRow<'_>) -> &'r Point<f64> {
    r.point
}

/// One value of a sweep and the answer there.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SweepPointDocument {
    /// The parameter's value, SI.
    pub value: f64,
    /// The answer at it.
    #[serde(flatten)]
    pub answer: AnswerDocument,
}

/// `sweep --json`: the parameter, its SI unit, whether each value is optimised, the points.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SweepDocument {
    /// The parameter's name.
    pub parameter: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// Whether each value is re-optimised.
    pub optimize: bool,
    /// Every value, in order.
    pub points: Vec<SweepPointDocument>,
}

impl SweepDocument {
    /// The document of the sweep of `param` at `points`.
    pub fn of(param: SweepParameter, optimizing: bool, points: &[Point<f64>]) -> Self {
        let points = points
            .iter()
            .map(|p| SweepPointDocument {
                value: p.at,
                answer: AnswerDocument::of(p),
            })
            .collect();
        Self {
            parameter: param.name(),
            unit: param.dimension().si_unit(),
            optimize: optimizing,
            points,
        }
    }
}

/// A note for stderr when a whole-number parameter's steps are not the evenly spaced values
/// asked for (rounded, and repeats run once).
pub fn whole_number_note(
    param: SweepParameter,
    (from, to, steps): (f64, f64, usize),
    ran: &[f64],
) -> Option<String> {
    let whole = ran.iter().all(|v| v.fract() == 0.0);
    let spacing = if steps > 1 {
        (to - from) / (steps - 1) as f64
    } else {
        0.0
    };
    let even = ran.len() == steps && from.fract() == 0.0 && spacing.fract() == 0.0;
    (whole && !even).then(|| {
        let list: Vec<String> = ran.iter().map(|v| v.to_string()).collect();
        format!(
            "note: {} takes whole numbers: {steps} steps from {from} to {to} ran at {} (rounded; repeats run once)",
            param.name(),
            list.join(", ")
        )
    })
}

/// A parameter in words, the unit its axis is drawn in, and that unit's size in SI.
fn axis(param: SweepParameter) -> (&'static str, &'static str, f64) {
    match param {
        SweepParameter::Friction => ("floor friction coefficient μ", "", 1.0),
        SweepParameter::Legs => ("number of legs", "", 1.0),
        SweepParameter::Modes => ("cantilever modes simulated", "", 1.0),
        SweepParameter::DampingRatio => ("modal damping ratio", "", 1.0),
        SweepParameter::MaxVoltage => ("maximum voltage", "V", 1.0),
        SweepParameter::MaxFrequency => ("maximum drive frequency", "Hz", 1.0),
        SweepParameter::MaxLegLength => ("maximum leg length", "mm", 1e-3),
        SweepParameter::Design(v) => match v {
            Variable::BodyMass => ("body mass", "g", 1e-3),
            Variable::PiezoThickness => ("piezo thickness", "µm", 1e-6),
            Variable::MetalThickness => ("metal thickness", "µm", 1e-6),
            Variable::LegLength => ("leg length", "mm", 1e-3),
            Variable::LegWidth => ("leg width", "mm", 1e-3),
            Variable::Voltage => ("voltage amplitude", "V", 1.0),
            Variable::Frequency => ("drive frequency", "Hz", 1.0),
        },
    }
}

/// `sweep --plot`: the speed at each step (and the formula answers' simulated speed), with
/// active-set changes, violations and steps whose simulation does not settle ringed.
pub fn sweep_chart(
    name: &str,
    param: SweepParameter,
    label: &str,
    rows: &[SweepRow],
) -> plot::Chart {
    let (words, unit, size) = axis(param);
    let at = |r: &SweepRow, speed: f64| (r.point.at / size, speed * 1e3);
    let speed_at = |r: &&SweepRow| at(r, r.point.speed());
    let mut series = vec![plot::Series {
        name: label.to_string(),
        points: rows.iter().map(|r| speed_at(&r)).collect(),
        style: plot::Style::LineAndMarkers,
        colour: None,
    }];
    let simulated: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.point.model == SpeedModel::Formula)
        .filter_map(|r| r.point.validation().map(|v| at(r, v.simulated_speed)))
        .collect();
    let marked = |keep: &dyn Fn(&SweepRow) -> bool| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| keep(r))
            .map(|r| speed_at(&r))
            .collect()
    };
    let extra = [
        (
            "the same designs, simulated",
            simulated,
            plot::Style::LineAndMarkers,
        ),
        (
            "the active set changes here",
            marked(&|r| r.changed),
            plot::Style::Rings,
        ),
        (
            "violates a constraint",
            marked(&|r| !violated(r.point).is_empty()),
            plot::Style::Rings,
        ),
        (
            "its run from rest does not settle",
            marked(&|r| r.point.validation().is_some_and(|v| !v.settled)),
            plot::Style::Rings,
        ),
    ];
    for (name, points, style) in extra {
        if !points.is_empty() {
            series.push(plot::Series {
                name: name.into(),
                points,
                style,
                colour: None,
            });
        }
    }
    let x_label = if unit.is_empty() {
        words.to_string()
    } else {
        format!("{words} ({unit})")
    };
    plot::Chart {
        title: format!("{name}: speed against {words}"),
        x_label,
        y_label: "average speed (mm/s)".into(),
        series,
        x_whole: matches!(param, SweepParameter::Legs | SweepParameter::Modes),
        ..Default::default()
    }
}

/// `sweep`'s table under `title`.
pub fn sweep_table(
    title: &str,
    param: SweepParameter,
    optimizing: bool,
    rows: &[SweepRow],
) -> String {
    let mut s = format!("{title}\n");
    s.push_str(&format!(
        "  {:>14} {:>14} {:>14} {:>10} {:>12} {:>9}  {:<20} {}\n",
        param.name(),
        "speed",
        "formula",
        "mu_max",
        "f0",
        "f/f0",
        "verdict",
        if optimizing {
            "status: active (* the active set changes)"
        } else {
            "violated constraints"
        }
    ));
    for r in rows {
        let line = step_line(param, r);
        s.push_str(line.trim_end());
        s.push('\n');
    }
    s
}

/// One step's line of [`sweep_table`].
fn step_line(param: SweepParameter, r: &SweepRow) -> String {
    let (a, value) = (r.point, r.point.at);
    let q = &a.evaluation.performance;
    let unit = param.dimension().si_unit();
    let v = if unit == "1" && value.fract() == 0.0 {
        format!("{value}")
    } else if unit == "1" {
        format!("{value:.5}")
    } else {
        si(value, unit)
    };
    let extra = match a.status {
        Some(st) => format!(
            "{}{}: {}",
            if r.changed { "* " } else { "" },
            st.name(),
            a.active.join(" ")
        ),
        None => violated(a).join(" "),
    };
    format!(
        "  {:>14} {:>14} {:>14} {:>10.5} {:>12} {:>9.3}  {:<20} {extra}",
        v,
        si(a.speed(), "m/s"),
        si(q.speed, "m/s"),
        q.mu_max,
        si(q.natural_frequency, "Hz"),
        q.frequency_ratio,
        verdict_cell(a),
    )
}
