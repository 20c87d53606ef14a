//! Reports: readable tables, JSON, CSV and plots, and files written atomically.

pub mod optimum;
pub mod plot;
pub mod walk;

use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};

use crate::constraints::ConstraintValue;
use crate::evaluate::Evaluation;

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed to disk,
/// then renamed over the target, so an interrupted run leaves the old file whole.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// A number with an SI prefix: `si(1.27e-4, "m")` is `"127 um"`.
pub fn si(value: f64, unit: &str) -> String {
    if !value.is_finite() {
        return format!("{value} {unit}");
    }
    if value == 0.0 {
        return format!("0 {unit}");
    }
    // kilograms are shown in grams and milligrams.
    let (value, unit) = if unit == "kg" {
        (value * 1e3, "g")
    } else {
        (value, unit)
    };
    const PREFIXES: [(f64, &str); 9] = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "u"),
        (1e-9, "n"),
        (1e-12, "p"),
        (1e-15, "f"),
    ];
    let mag = value.abs();
    let (scale, p) = PREFIXES
        .iter()
        .copied()
        .find(|(s, _)| mag >= *s * 0.9995)
        .unwrap_or((1e-15, "f"));
    let x = value / scale;
    let digits = if x.abs() >= 99.95 {
        1
    } else if x.abs() >= 9.995 {
        2
    } else {
        3
    };
    format!("{x:.digits$} {p}{unit}")
}

/// A value in the unit of its constraint, readable.
fn constraint_number(c: &ConstraintValue, x: f64) -> String {
    match c.kind.unit() {
        "1" => format!("{x:.4}"),
        u => si(x, u),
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
        let status = if c.satisfied { "ok" } else { "VIOLATED" };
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
        "unit": c.kind.unit(),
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
