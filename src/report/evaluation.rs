//! One design's report: its figures and constraints as a table, as JSON and as CSV columns.

use schemars::JsonSchema;
use serde::Serialize;

use super::columns::{Column, all_of};
use super::study::design_columns;
use super::study::validation_columns;
use crate::constraints::{ConstraintKind, ConstraintValue};
use crate::evaluate::{DesignReport, Evaluation, PerformanceReport};
use crate::numbers::{decimals, si, si_digits};
use crate::units::Dimension;
use crate::verdict::Validation;

/// A value in the unit of its constraint, readable; a violated constraint's to as many
/// digits as show the violation (up to 15).
fn constraint_number(c: &ConstraintValue, x: f64) -> String {
    let significant = if c.satisfied {
        4
    } else {
        (2.0 - c.slack.abs().log10().floor()).clamp(4.0, 15.0) as usize
    };
    match c.kind.dimension() {
        Dimension::DIMENSIONLESS if c.satisfied => format!("{x:.4}"),
        Dimension::DIMENSIONLESS => format!("{x:.*}", decimals(x, significant).max(4)),
        d => si_digits(x, d.si_unit(), significant),
    }
}

/// The text table of `evaluate`: the design, the formula's figures, the constraints.
pub fn evaluation_table(e: &Evaluation, title: &str) -> String {
    let mut s = design_block(e, title);
    s.push_str("\nperformance\n");
    s.push_str(&rows_text(&formula_rows(
        &e.performance,
        "average speed v",
        "step length d",
    )));
    s.push_str(&constraints_block(e));
    s
}

/// A table of the simulation model's answer: the design, then `lead` (the simulated speed
/// and the verdict) as its performance, the formula's figures after them, the constraints.
pub fn simulated_evaluation_table(e: &Evaluation, title: &str, lead: &[(&str, String)]) -> String {
    let mut s = design_block(e, title);
    s.push_str("\nperformance (simulated)\n");
    s.push_str(&rows_text(lead));
    s.push_str("\nthe formula's figures (eqs. 39-44)\n");
    s.push_str(&rows_text(&formula_rows(
        &e.performance,
        "formula speed v",
        "formula step length d",
    )));
    s.push_str(&constraints_block(e));
    s
}

/// Rows of a name and its value, aligned.
fn rows_text(rows: &[(&str, String)]) -> String {
    rows.iter()
        .map(|(k, v)| format!("  {k:<28} {v:>14}\n"))
        .collect()
}

/// The title and the design's values.
fn design_block(e: &Evaluation, title: &str) -> String {
    let d = &e.design;
    let rows = [
        ("piezo thickness h_p", si(d.piezo_thickness, "m")),
        ("metal thickness h_m", si(d.metal_thickness, "m")),
        ("leg length L", si(d.leg_length, "m")),
        ("leg width b", si(d.leg_width, "m")),
        ("body mass m_b", si(d.body_mass, "kg")),
        ("voltage V0", si(d.voltage, "V")),
        ("frequency f", si(d.frequency, "Hz")),
    ];
    format!("{title}\n\ndesign\n{}", rows_text(&rows))
}

/// The formula's figures, its speed and step named `speed` and `step`.
fn formula_rows(
    p: &PerformanceReport,
    speed: &'static str,
    step: &'static str,
) -> Vec<(&'static str, String)> {
    let motion = if p.net_motion {
        "yes".to_string()
    } else {
        "no (mu >= mu_max: the robot oscillates in place)".to_string()
    };
    vec![
        (speed, si(p.speed, "m/s")),
        (step, si(p.step_length, "m")),
        ("mu_max", format!("{:.6}", p.mu_max)),
        ("net motion", motion),
        ("natural frequency f0", si(p.natural_frequency, "Hz")),
        ("f/f0", format!("{:.4}", p.frequency_ratio)),
        ("zeta = m_leg/m", format!("{:.6}", p.zeta)),
        ("alpha_F", format!("{:.6}", p.alpha_f)),
        ("theta", si(p.theta, "m/s")),
        ("tip deflection at V0", si(p.tip_deflection, "m")),
        (
            "tip deflection at T/2",
            si(p.tip_deflection_half_period, "m"),
        ),
        ("electric field V0/h_p", si(p.electric_field, "V/m")),
        ("leg mass (all legs)", si(p.leg_mass, "kg")),
        ("total mass m", si(p.total_mass, "kg")),
    ]
}

/// The constraints' values against their limits.
fn constraints_block(e: &Evaluation) -> String {
    let mut s = String::from("\nconstraints\n");
    s.push_str(&format!(
        "  {:<22} {:>14} {:>3} {:>14}  {}\n",
        "name", "value", "", "limit", "status"
    ));
    for c in &e.constraints {
        let op = if c.kind.sense() == crate::constraints::Sense::Lower {
            ">="
        } else {
            "<="
        };
        let status = if c.satisfied {
            "ok".to_string()
        } else {
            format!("VIOLATED by {:.2e} of the limit", c.slack.abs())
        };
        s.push_str(&format!(
            "  {:<22} {:>14} {:>3} {:>14}  {status}{}\n",
            c.kind.name(),
            constraint_number(c, c.value),
            op,
            constraint_number(c, c.limit),
            key_note(c)
        ));
    }
    s
}

/// The constraint in the terms of the file's key, where the key is not the limit itself:
/// ` (mu_max/mu = 4.73 >= 3.0)` for `friction_margin`, whose key is the margin.
fn key_note(c: &ConstraintValue) -> String {
    if c.kind != ConstraintKind::FrictionMargin || c.limit_per_key <= 0.0 {
        return String::new();
    }
    let (ratio, margin) = (c.value / c.limit_per_key, c.limit / c.limit_per_key);
    let significant = if c.satisfied {
        3
    } else {
        (2.0 - c.slack.abs().log10().floor()).clamp(3.0, 15.0) as usize
    };
    format!(
        " (mu_max/mu = {ratio:.*} >= {})",
        decimals(ratio, significant),
        short(margin)
    )
}

/// A key's value as a file writes it, one decimal at least: `3.0`, `3.5`, `1.05`.
fn short(x: f64) -> String {
    let t = format!("{x:.10}");
    let t = t.trim_end_matches('0');
    if t.ends_with('.') {
        format!("{t}0")
    } else {
        t.to_string()
    }
}

/// One constraint of a document: its name, value, limit, whether it is met, its slack,
/// and the SI unit of the value and the limit.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ConstraintRow {
    /// The constraint's name.
    pub name: &'static str,
    /// Its value at the design, SI.
    pub value: f64,
    /// Its limit, SI.
    pub limit: f64,
    /// Whether the value keeps to the limit.
    pub satisfied: bool,
    /// The scaled slack: positive when met.
    pub slack: f64,
    /// The SI unit of `value` and `limit`.
    pub unit: &'static str,
}

impl ConstraintRow {
    /// The row of `c`.
    pub fn of(c: &ConstraintValue) -> Self {
        Self {
            name: c.kind.name(),
            value: c.value,
            limit: c.limit,
            satisfied: c.satisfied,
            slack: c.slack,
            unit: c.kind.dimension().si_unit(),
        }
    }
}

/// A design's evaluation in SI units: the design, the formula's figures, the constraints.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct EvaluationDocument {
    /// The design's values.
    pub design: DesignReport,
    /// The formula's figures.
    pub performance: PerformanceReport,
    /// Every constraint of the problem.
    pub constraints: Vec<ConstraintRow>,
}

impl EvaluationDocument {
    /// The document of `e`.
    pub fn of(e: &Evaluation) -> Self {
        Self {
            design: e.design,
            performance: e.performance,
            constraints: e.constraints.iter().map(ConstraintRow::of).collect(),
        }
    }
}

/// The formula's figures of a design: name, SI unit, value; each written once for every CSV.
type Figure = (&'static str, &'static str, fn(&PerformanceReport) -> f64);
const FIGURES: [Figure; 13] = [
    ("speed", "m/s", |p| p.speed),
    ("step_length", "m", |p| p.step_length),
    ("mu_max", "1", |p| p.mu_max),
    ("natural_frequency", "Hz", |p| p.natural_frequency),
    ("frequency_ratio", "1", |p| p.frequency_ratio),
    ("zeta", "1", |p| p.zeta),
    ("alpha_f", "1", |p| p.alpha_f),
    ("theta", "m/s", |p| p.theta),
    ("tip_deflection", "m", |p| p.tip_deflection),
    ("tip_deflection_half_period", "m", |p| {
        p.tip_deflection_half_period
    }),
    ("total_mass", "kg", |p| p.total_mass),
    ("leg_mass", "kg", |p| p.leg_mass),
    ("electric_field", "V/m", |p| p.electric_field),
];

/// The columns of the formula's figures named in `names`, in that order (every figure when
/// `names` is empty).
pub fn figure_columns<'a>(names: &[&str]) -> Vec<Column<'a, PerformanceReport>> {
    let picked = |&(name, _, _): &&Figure| names.is_empty() || names.contains(name);
    let mut figures: Vec<&Figure> = FIGURES.iter().filter(picked).collect();
    if !names.is_empty() {
        figures.sort_by_key(|f| names.iter().position(|n| *n == f.0));
    }
    figures
        .into_iter()
        .map(|&(name, unit, value)| Column::number(name, unit, value))
        .collect()
}

/// One design's CSV columns (SI): the design, the formula's figures, and each of `e`'s
/// constraints' value, limit and whether it is met.
pub fn evaluation_columns<'a>(e: &Evaluation) -> Vec<Column<'a, Evaluation>> {
    let mut columns = all_of(design_columns(), |e: &Evaluation| &e.design);
    columns.extend(all_of(figure_columns(&[]), |e: &Evaluation| &e.performance));
    for (i, c) in e.constraints.iter().enumerate() {
        let (name, unit) = (c.kind.name(), c.kind.dimension().si_unit());
        columns.extend([
            Column::number(name, unit, move |e: &Evaluation| e.constraints[i].value),
            Column::number(format!("{name}_limit"), unit, move |e: &Evaluation| {
                e.constraints[i].limit
            }),
            Column::text(format!("{name}_satisfied"), move |e: &Evaluation| {
                e.constraints[i].satisfied.to_string()
            }),
        ]);
    }
    columns
}

/// A design's evaluation and the simulation's verdict on it, where simulated: the CSV row of
/// `evaluate` and `optimize`.
pub type Verdicted = (Evaluation, Option<Validation>);

/// The CSV columns of a [`Verdicted`] row whose evaluation has `e`'s constraints.
pub fn verdicted_columns<'a>(e: &Evaluation) -> Vec<Column<'a, Verdicted>> {
    let mut columns = all_of(evaluation_columns(e), |r: &Verdicted| &r.0);
    columns.extend(validation_columns(|r: &Verdicted| r.1));
    columns
}
