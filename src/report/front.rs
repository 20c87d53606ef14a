//! `pareto`'s report: the front as a table, JSON, CSV columns and a chart.

use schemars::JsonSchema;
use serde::Serialize;

use super::columns::{Column, all_of};
use super::evaluation::figure_columns;
use super::study::{AnswerDocument, answer_columns, design_columns, verdict_cell};
use super::{plot, si};
use crate::evaluate::PerformanceReport;
use crate::pareto::StudiedFront;
use crate::problem::{Problem, SpeedModel};
use crate::study::Point;
use crate::verdict::Verdict;

/// One point of a front: its target `tau`, the answer, and the KKT residual of a formula
/// optimum.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrontPointDocument {
    /// The epsilon-constraint target of `mu_max`.
    pub tau: f64,
    /// The answer at the target.
    #[serde(flatten)]
    pub answer: AnswerDocument,
    /// The KKT residual of a formula optimum.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kkt_residual: Option<f64>,
}

impl FrontPointDocument {
    fn of(r: &Point<f64>) -> Self {
        Self {
            tau: r.at,
            answer: AnswerDocument::of(r),
            kkt_residual: r.kkt_residual,
        }
    }
}

/// The formula front's two ends.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Anchors {
    /// The fastest design.
    pub fastest: FrontPointDocument,
    /// The design of the largest `mu_max`.
    pub most_tolerant: FrontPointDocument,
}

/// `pareto --json`: the model, the points, the formula front's anchors, and the targets
/// dropped.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrontDocument {
    /// The model of the speeds.
    pub model: &'static str,
    /// Every point, by target.
    pub points: Vec<FrontPointDocument>,
    /// The formula front's ends.
    pub anchors: Anchors,
    /// Targets that gave no point.
    pub dropped: usize,
}

impl FrontDocument {
    /// The document of `f`.
    pub fn of(f: &StudiedFront) -> Self {
        Self {
            model: f.model.name(),
            points: f.rows.iter().map(FrontPointDocument::of).collect(),
            anchors: Anchors {
                fastest: FrontPointDocument::of(&f.formula.fastest),
                most_tolerant: FrontPointDocument::of(&f.formula.most_tolerant),
            },
            dropped: f.dropped,
        }
    }
}

/// A row's formula figures.
fn performance(r: &Point<f64>) -> &PerformanceReport {
    &r.evaluation.performance
}

/// `pareto --csv`: the target, the model's speed, the design and the formula's figures, then
/// the answer's columns.
pub fn front_columns<'a>() -> Vec<Column<'a, Point<f64>>> {
    let mut columns = vec![
        Column::number("tau", "1", |r: &Point<f64>| r.at),
        Column::number("speed", "m/s", Point::speed),
    ];
    columns.extend(all_of(figure_columns(&["mu_max"]), performance));
    columns.extend(all_of(design_columns(), |r: &Point<f64>| {
        &r.evaluation.design
    }));
    let figures = [
        "step_length",
        "natural_frequency",
        "frequency_ratio",
        "zeta",
        "alpha_f",
        "theta",
        "tip_deflection",
        "total_mass",
        "leg_mass",
        "electric_field",
    ];
    columns.extend(all_of(figure_columns(&figures), performance));
    columns.extend(answer_columns());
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
        let (d, q) = (&r.evaluation.design, &r.evaluation.performance);
        s.push_str(&format!(
            "  {:>10.5} {:>14} {:>14} {:>10.5} {:>12} {:>12} {:>12} {:>10}  {}\n",
            r.at,
            si(r.speed(), "m/s"),
            si(q.speed, "m/s"),
            q.mu_max,
            si(d.piezo_thickness, "m"),
            si(d.leg_length, "m"),
            si(d.frequency, "Hz"),
            r.kkt_residual
                .map_or("-".to_string(), |k| format!("{k:.1e}")),
            verdict_cell(r)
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
    let at = |r: &Point<f64>| (r.evaluation.performance.mu_max, r.speed() * 1e3);
    let mut series = vec![plot::Series {
        name: format!("Pareto front ({} model)", f.model.name()),
        points: f.rows.iter().map(at).collect(),
        style: plot::Style::LineAndMarkers,
        colour: None,
    }];
    let not_walking: Vec<(f64, f64)> = f
        .rows
        .iter()
        .filter(|r| r.validation().is_some_and(|v| v.verdict != Verdict::Walks))
        .map(at)
        .collect();
    if f.model == SpeedModel::Formula && !not_walking.is_empty() {
        series.push(plot::Series {
            name: "does not walk as the formula says (simulation)".into(),
            points: not_walking,
            style: plot::Style::Rings,
            colour: None,
        });
    }
    series.push(floor_line(problem, f));
    plot::Chart {
        title: format!("{}: speed against roughness tolerance", problem.name),
        x_label: "μ_max (roughness tolerance)".into(),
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
    let label = |p: &Point<f64>, what: &str| {
        let d = &p.evaluation.design;
        (
            p.evaluation.performance.mu_max,
            p.evaluation.performance.speed * 1e3,
            format!(
                "{what}: h_p {}, L {}, f {}",
                plot::text::si(d.piezo_thickness, "m"),
                plot::text::si(d.leg_length, "m"),
                plot::text::si(d.frequency, "Hz")
            ),
        )
    };
    vec![
        label(&f.formula.fastest, "fastest"),
        label(&f.formula.most_tolerant, "most tolerant"),
    ]
}

/// The floor's own mu as a vertical line, as high as the points drawn, in the floor's colour
/// in either model: below it no design moves. (The formula's anchors are drawn only in the formula model: a simulated front's
/// speeds can be a fraction of the formula's fastest, and a line up to it would squash them.)
fn floor_line(problem: &Problem, f: &StudiedFront) -> plot::Series {
    let anchor = match f.model {
        SpeedModel::Formula => f.formula.fastest.evaluation.performance.speed * 1e3,
        SpeedModel::Simulation => 0.0,
    };
    let top = f
        .rows
        .iter()
        .map(|r| r.speed() * 1e3)
        .fold(anchor, f64::max);
    plot::Series {
        name: format!(
            "the floor's μ = {} (no motion at μ_max below it)",
            problem.friction
        ),
        points: vec![(problem.friction, 0.0), (problem.friction, top)],
        style: plot::Style::Line,
        colour: Some(plot::FLOOR_COLOUR),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::direct_search::SearchSettings;
    use crate::pareto::{ParetoSettings, studied_front};

    /// The floor's line has the floor's colour in either model's front, wherever it comes in
    /// the series (after the rings of the formula's front, second in the simulation's).
    #[test]
    fn the_floor_has_one_colour_in_both_models() {
        let p = Problem::from_file(std::path::Path::new("problems/pzt5a_brass_quad.toml"))
            .expect("the quad");
        let settings = ParetoSettings {
            points: 3,
            tolerance_range: None,
            optimize: Default::default(),
        };
        let mut f = studied_front(
            &p,
            &settings,
            (SpeedModel::Formula, &SearchSettings::default(), true),
            &|| {},
        )
        .expect("a front");
        let floor = |f: &StudiedFront| {
            let chart = front_chart(&p, f);
            let i = chart
                .series
                .iter()
                .position(|s| s.name.starts_with("the floor's"))
                .expect("the floor's line");
            (i, chart.series[i].colour)
        };
        let formula = floor(&f);
        f.model = SpeedModel::Simulation;
        let simulation = floor(&f);
        assert_ne!(formula.0, simulation.0, "the line's place differs");
        assert_eq!(formula.1, Some(plot::FLOOR_COLOUR));
        assert_eq!(simulation.1, Some(plot::FLOOR_COLOUR));
    }
}
