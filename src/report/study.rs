//! The parts of a study's report every study shares: an answer's speeds and verdict as JSON,
//! CSV columns and table cells, and the verdict summary.

use schemars::JsonSchema;
use serde::Serialize;

use super::columns::Column;
use super::search::{SimulatedDocument, ValidationDocument};
use crate::evaluate::{DesignReport, PerformanceReport};
use crate::model::Variable;
use crate::optimize::Status;
use crate::study::Point;
use crate::verdict::{Validation, Verdict};

/// A study point's answer: the model and status, the model's, the formula's and the
/// simulated speeds, `mu_max`, the design and the formula's figures, the active set, the run
/// from rest and the verdict (`null` where not simulated).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct AnswerDocument {
    /// The model that chose the design.
    pub model: &'static str,
    /// `optimal`, `infeasible`, `not_converged`, or `evaluated` for a fixed design.
    pub status: &'static str,
    /// The model's speed, m/s.
    pub speed: f64,
    /// The formula's speed, m/s.
    pub formula_speed: f64,
    /// The simulated speed, m/s.
    pub simulated_speed: Option<f64>,
    /// The roughness tolerance `mu_max` (eq. 44).
    pub mu_max: f64,
    /// The design's values.
    pub design: DesignReport,
    /// The formula's figures.
    pub performance: PerformanceReport,
    /// The constraints and bounds at their limits.
    pub active: Vec<String>,
    /// The run from rest.
    pub simulated: Option<SimulatedDocument>,
    /// The simulation's verdict.
    pub validation: Option<ValidationDocument>,
}

impl AnswerDocument {
    /// The document of `a`.
    pub fn of<K>(a: &Point<K>) -> Self {
        let q = &a.evaluation.performance;
        Self {
            model: a.model.name(),
            status: status_cell(a),
            speed: a.speed(),
            formula_speed: q.speed,
            simulated_speed: a.simulation.as_ref().map(|r| r.simulated.speed),
            mu_max: q.mu_max,
            design: a.evaluation.design,
            performance: *q,
            active: a.active.clone(),
            simulated: a.simulation.as_ref().map(SimulatedDocument::of),
            validation: a.validation().as_ref().map(ValidationDocument::of),
        }
    }
}

/// The CSV columns every study's row ends with: the formula's speed and the simulation's
/// verdict on it (empty where not simulated).
pub fn answer_columns<'a, K: 'a>() -> Vec<Column<'a, Point<K>>> {
    let mut columns = vec![Column::number("formula_speed", "m/s", |a: &Point<K>| {
        a.evaluation.performance.speed
    })];
    columns.extend(validation_columns(Point::<K>::validation));
    columns
}

/// The CSV columns of the simulation's verdict on a design, read by `get` from a row (empty
/// where not simulated).
pub fn validation_columns<'a, T: 'a>(
    get: impl Fn(&T) -> Option<Validation> + Copy + 'a,
) -> Vec<Column<'a, T>> {
    let text = move |f: fn(&Validation) -> String| {
        move |row: &T| get(row).as_ref().map_or(String::new(), f)
    };
    vec![
        Column::optional("simulated_speed", "m/s", move |row: &T| {
            get(row).map(|v| v.simulated_speed)
        }),
        Column::text("verdict", text(|v| v.verdict.name().to_string())),
        Column::text("settled", text(|v| v.settled.to_string())),
    ]
}

/// The table cell of an answer's verdict: `walks (1.21)`, or `-` where not simulated.
pub fn verdict_cell<K>(a: &Point<K>) -> String {
    match a.validation() {
        Some(v) => match v.ratio {
            Some(r) => format!("{} ({r:.2})", v.verdict.name()),
            None => v.verdict.name().to_string(),
        },
        None => "-".to_string(),
    }
}

/// A stderr warning counting the answers whose verdict is not `walks`, if any.
pub fn verdict_warning<'a, K: 'a>(
    answers: impl Iterator<Item = &'a Point<K>>,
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
pub fn status_cell<K>(a: &Point<K>) -> &'static str {
    a.status.map_or("evaluated", Status::name)
}

/// A design variable's CSV column: its key, its SI unit, its value.
fn variable_column<'a>(v: Variable) -> Column<'a, DesignReport> {
    Column::number(v.key(), v.dimension().si_unit(), move |d: &DesignReport| {
        d.get(v)
    })
}

/// The leg's design variables in the order every study's CSV lists them: `h_p`, `h_m`, `L`,
/// `w`, `V0`, `f`, SI.
pub fn leg_columns<'a>() -> Vec<Column<'a, DesignReport>> {
    Variable::ALL
        .into_iter()
        .filter(|&v| v != Variable::BodyMass)
        .map(variable_column)
        .collect()
}

/// The whole design in the order a design's own CSV lists it: the leg's dimensions, the
/// body mass, then the drive.
pub fn design_columns<'a>() -> Vec<Column<'a, DesignReport>> {
    let mut columns = leg_columns();
    columns.insert(4, variable_column(Variable::BodyMass));
    columns
}
