//! `rank`'s report: the material pairs by optimal speed as a table, JSON, CSV columns and a
//! bar chart.

use schemars::JsonSchema;
use serde::Serialize;

use super::columns::{Column, all_of};
use super::study::{AnswerDocument, answer_columns, leg_columns, status_cell, verdict_cell};
use super::{plot, si};
use crate::problem::SpeedModel;
use crate::study::{Pair, Point};

/// A ranked row and its place (1 for the fastest).
pub type Placed<'a> = (usize, &'a Point<Pair>);

/// The rows of a ranking with their places.
pub fn placed(rows: &[Point<Pair>]) -> Vec<Placed<'_>> {
    rows.iter().enumerate().map(|(i, r)| (i + 1, r)).collect()
}

fn answer<'r>(r: &'r Placed<'_>) -> &'r Point<Pair> {
    r.1
}

/// One pair of a ranking: its place, the pair, the answer, and whether it is the problem's
/// own pair.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RankedDocument {
    /// The place, 1 for the fastest.
    pub rank: usize,
    /// The piezo's name.
    pub piezo: String,
    /// The metal's name.
    pub metal: String,
    /// The pair's answer.
    #[serde(flatten)]
    pub answer: AnswerDocument,
    /// Whether it is the problem's own pair.
    pub own: bool,
}

/// `rank --json`: the model and the pairs, fastest first.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RankingDocument {
    /// The model of the speeds.
    pub model: &'static str,
    /// Every pair, fastest first.
    pub ranking: Vec<RankedDocument>,
}

impl RankingDocument {
    /// The document of the ranking `rows` in `model`.
    pub fn of(model: SpeedModel, rows: &[Point<Pair>]) -> Self {
        let ranking = placed(rows)
            .iter()
            .map(|&(place, row)| RankedDocument {
                rank: place,
                piezo: row.at.piezo.name.clone(),
                metal: row.at.metal.name.clone(),
                answer: AnswerDocument::of(row),
                own: row.at.own,
            })
            .collect();
        Self {
            model: model.name(),
            ranking,
        }
    }
}

/// `rank --csv`: the place, the pair, the status and speeds, the leg, the active set, then
/// the answer's columns.
pub fn rank_columns<'a>() -> Vec<Column<'a, Placed<'a>>> {
    let mut columns: Vec<Column<'a, Placed<'a>>> = vec![
        Column::text("rank", |r: &Placed| r.0.to_string()),
        Column::text("piezo", |r: &Placed| r.1.at.piezo.name.clone()),
        Column::text("metal", |r: &Placed| r.1.at.metal.name.clone()),
        Column::text("own", |r: &Placed| r.1.at.own.to_string()),
        Column::text("status", |r: &Placed| status_cell(answer(r)).to_string()),
        Column::number("speed", "m/s", |r: &Placed| answer(r).speed()),
        Column::number("mu_max", "1", |r: &Placed| {
            answer(r).evaluation.performance.mu_max
        }),
    ];
    columns.extend(all_of(leg_columns(), |r: &Placed<'a>| {
        &answer(r).evaluation.design
    }));
    columns.push(Column::text("active", |r: &Placed| {
        answer(r).active.join(" ")
    }));
    columns.extend(all_of(answer_columns(), answer));
    columns
}

/// A pair's name in tables and plots; the file's own marked.
fn pair_name(row: &Point<Pair>) -> String {
    let r = &row.at;
    let mark = if r.own { " (this file)" } else { "" };
    format!("{} / {}{mark}", r.piezo.name, r.metal.name)
}

/// `rank --plot`: each pair's speed as a bar, fastest at the top, the file's own pair in
/// its own colour.
pub fn rank_chart(name: &str, model: SpeedModel, rows: &[Point<Pair>]) -> plot::Chart {
    let n = rows.len();
    let bars = |own: bool| plot::Series {
        name: String::new(),
        points: rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.solved() && r.at.own == own)
            .map(|(i, r)| (r.speed() * 1e3, (n - 1 - i) as f64))
            .collect(),
        style: plot::Style::Bars,
        colour: None,
    };
    plot::Chart {
        title: format!(
            "{name}: optimal speed by material pair ({} model)",
            model.name()
        ),
        x_label: "average speed (mm/s)".into(),
        y_label: String::new(),
        series: vec![bars(false), bars(true)],
        y_names: rows.iter().rev().map(pair_name).collect(),
        ..Default::default()
    }
}

/// `rank`'s table under `title`.
pub fn rank_table(title: &str, model: SpeedModel, rows: &[Point<Pair>]) -> String {
    let mut s = format!(
        "{title}: material pairs by optimal speed ({} model; * the file's own materials)\n",
        model.name()
    );
    s.push_str(&format!(
        "  {:>3} {:<9} {:<18} {:>13} {:>13} {:>9} {:>10} {:>10} {:>10}  {:<20} {}\n",
        "#", "piezo", "metal", "speed", "formula", "mu_max", "h_p", "L", "f", "verdict", "active"
    ));
    for (place, a) in placed(rows) {
        let r = &a.at;
        let (d, q) = (&a.evaluation.design, &a.evaluation.performance);
        let speed = if a.solved() {
            si(a.speed(), "m/s")
        } else {
            "infeasible".to_string()
        };
        let piezo = format!("{}{}", if r.own { "*" } else { "" }, r.piezo.name);
        s.push_str(&format!(
            "  {:>3} {:<9} {:<18} {:>13} {:>13} {:>9.4} {:>10} {:>10} {:>10}  {:<20} {}\n",
            place,
            piezo,
            r.metal.name,
            speed,
            si(q.speed, "m/s"),
            q.mu_max,
            si(d.piezo_thickness, "m"),
            si(d.leg_length, "m"),
            si(d.frequency, "Hz"),
            verdict_cell(a),
            a.active.join(" ")
        ));
    }
    s
}
