//! One design's report: its figures and constraints as a table, as JSON and as CSV columns.

use serde_json::{Value, json};

use super::columns::{Column, all_of};
use super::numbers::{decimals, si, si_digits};
use super::study::validation_columns;
use crate::constraints::ConstraintValue;
use crate::evaluate::{DesignReport, Evaluation, PerformanceReport};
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

/// The text table of `evaluate`.
pub fn evaluation_table(e: &Evaluation, title: &str) -> String {
    let d = &e.design;
    let p = &e.performance;
    let mut s = String::new();
    s.push_str(&format!("{title}\n\ndesign\n"));
    let rows = [
        ("piezo thickness h_p", si(d.piezo_thickness, "m")),
        ("metal thickness h_m", si(d.metal_thickness, "m")),
        ("leg length L", si(d.leg_length, "m")),
        ("leg width b", si(d.leg_width, "m")),
        ("body mass m_b", si(d.body_mass, "kg")),
        ("voltage V0", si(d.voltage, "V")),
        ("frequency f", si(d.frequency, "Hz")),
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<28} {v:>14}\n"));
    }
    s.push_str("\nperformance\n");
    let motion = if p.net_motion {
        "yes".to_string()
    } else {
        "no (mu >= mu_max: the robot oscillates in place)".to_string()
    };
    let rows = [
        ("average speed v", si(p.speed, "m/s")),
        ("step length d", si(p.step_length, "m")),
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
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<28} {v:>14}\n"));
    }
    s.push_str("\nconstraints\n");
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
            "  {:<22} {:>14} {:>3} {:>14}  {}\n",
            c.kind.name(),
            constraint_number(c, c.value),
            op,
            constraint_number(c, c.limit),
            status
        ));
    }
    s
}

/// One constraint as JSON: `name, value, limit, satisfied` and its slack.
pub fn constraint_json(c: &ConstraintValue) -> Value {
    json!({
        "name": c.kind.name(),
        "value": c.value,
        "limit": c.limit,
        "satisfied": c.satisfied,
        "slack": c.slack,
        "unit": c.kind.dimension().si_unit(),
    })
}

/// `evaluate --json`: `{"design", "performance", "constraints"}` in SI units.
pub fn evaluation_json(e: &Evaluation) -> Value {
    json!({
        "design": e.design,
        "performance": e.performance,
        "constraints": e.constraints.iter().map(constraint_json).collect::<Vec<_>>(),
    })
}

/// One design's CSV columns (SI): the design, the formula's figures, and each of `e`'s
/// constraints' value, limit and whether it is met.
pub fn evaluation_columns<'a>(e: &Evaluation) -> Vec<Column<'a, Evaluation>> {
    let design = |name: &'static str, unit, f: fn(&DesignReport) -> f64| {
        Column::number(name, unit, move |e: &Evaluation| f(&e.design))
    };
    let figure = |name: &'static str, unit, f: fn(&PerformanceReport) -> f64| {
        Column::number(name, unit, move |e: &Evaluation| f(&e.performance))
    };
    let mut columns = vec![
        design("piezo_thickness", "m", |d| d.piezo_thickness),
        design("metal_thickness", "m", |d| d.metal_thickness),
        design("leg_length", "m", |d| d.leg_length),
        design("leg_width", "m", |d| d.leg_width),
        design("body_mass", "kg", |d| d.body_mass),
        design("voltage", "V", |d| d.voltage),
        design("frequency", "Hz", |d| d.frequency),
        figure("speed", "m/s", |p| p.speed),
        figure("step_length", "m", |p| p.step_length),
        figure("mu_max", "1", |p| p.mu_max),
        figure("natural_frequency", "Hz", |p| p.natural_frequency),
        figure("frequency_ratio", "1", |p| p.frequency_ratio),
        figure("zeta", "1", |p| p.zeta),
        figure("alpha_f", "1", |p| p.alpha_f),
        figure("theta", "m/s", |p| p.theta),
        figure("tip_deflection", "m", |p| p.tip_deflection),
        figure("tip_deflection_half_period", "m", |p| {
            p.tip_deflection_half_period
        }),
        figure("total_mass", "kg", |p| p.total_mass),
        figure("leg_mass", "kg", |p| p.leg_mass),
        figure("electric_field", "V/m", |p| p.electric_field),
    ];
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
