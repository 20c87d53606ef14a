//! The plots of `simulate`: the frequency scan, and the trajectory's last periods.

use super::{plot, si};
use crate::model::Design;
use crate::model::performance::GRAVITY;
use crate::problem::{Problem, SimulationSettings};
use crate::simulate::Sample;
use crate::simulate::report::FrequencyScan;

/// A vertical line at `x` from `y0` to `y1`, named in the legend.
fn marker(name: String, x: f64, (y0, y1): (f64, f64)) -> plot::Series {
    plot::Series {
        name,
        points: vec![(x, y0), (x, y1)],
        style: plot::Style::Line,
        colour: None,
    }
}

/// The scan beside the formula's line, with `f0`, `2 f0`, the peak, the agreement ceiling
/// and the unsettled points marked.
pub fn scan_chart(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    scan: &FrequencyScan,
) -> plot::Chart {
    let f0 = problem
        .model
        .evaluate(design, problem.friction)
        .natural_frequency;
    let curve = |speed: &dyn Fn(&crate::simulate::report::ScanPoint) -> f64| {
        scan.points
            .iter()
            .map(|p| (p.frequency, speed(p) * 1e3))
            .collect::<Vec<_>>()
    };
    let simulated = curve(&|p| p.simulated_speed);
    let formula = curve(&|p| p.analytic_speed);
    let ys = simulated.iter().chain(&formula).map(|p| p.1);
    let span = ys.fold((0.0f64, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
    let (low, high) = (
        scan.points[0].frequency,
        scan.points[scan.points.len() - 1].frequency,
    );
    let mut series = vec![
        plot::Series {
            name: format!("simulated, {} modes", settings.modes),
            points: simulated,
            style: plot::Style::LineAndMarkers,
            colour: None,
        },
        plot::Series {
            name: "formula (eqs. 39-42)".into(),
            points: formula,
            style: plot::Style::Line,
            colour: None,
        },
    ];
    for (name, f) in [("f0", f0), ("2 f0", 2.0 * f0)] {
        if (low..=high).contains(&f) {
            series.push(marker(format!("{name} = {}", si(f, "Hz")), f, span));
        }
    }
    series.push(marker(
        format!("simulated peak, {}", si(scan.peak_frequency, "Hz")),
        scan.peak_frequency,
        span,
    ));
    if let Some(c) = scan.agreement_ceiling {
        series.push(marker(
            format!("formula within 10% up to {}", si(c, "Hz")),
            c,
            span,
        ));
    }
    let unsettled: Vec<(f64, f64)> = scan
        .points
        .iter()
        .filter(|p| !p.settled)
        .map(|p| (p.frequency, p.simulated_speed * 1e3))
        .collect();
    if !unsettled.is_empty() {
        series.push(plot::Series {
            name: "not settled".into(),
            points: unsettled,
            style: plot::Style::Rings,
            colour: None,
        });
    }
    plot::Chart {
        title: format!("{}: speed against drive frequency", problem.name),
        x_label: "drive frequency (Hz)".into(),
        y_label: "average speed (mm/s)".into(),
        series,
        legend: plot::Legend::AboveData,
        ..Default::default()
    }
}

/// The spans of time (ms) over which `phase` holds, for shaded bands.
fn spans(samples: &[&Sample], phase: impl Fn(&Sample) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for s in samples {
        match (phase(s), start) {
            (true, None) => start = Some(s.time * 1e3),
            (false, Some(a)) => {
                out.push((a, s.time * 1e3));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(last)) = (start, samples.last()) {
        out.push((a, last.time * 1e3));
    }
    out
}

/// The last `periods` periods: the tip's and the body's displacement from where the body
/// was when they start, the drive voltage, and the friction force within its `+-mu m g`
/// limits; slip phases shaded grey, each legend above the data.
pub fn trajectory_charts(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    samples: &[Sample],
    periods: f64,
) -> Vec<plot::Chart> {
    let t_end = samples.last().map_or(0.0, |s| s.time);
    let shown: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.time >= t_end - periods / design.frequency)
        .collect();
    let bands = spans(&shown, |s| s.slipping && !s.flying);
    let flights = spans(&shown, |s| s.flying);
    let line = |name: &str, f: &dyn Fn(&Sample) -> f64| plot::Series {
        name: name.to_string(),
        points: shown.iter().map(|s| (s.time * 1e3, f(s))).collect(),
        style: plot::Style::Line,
        colour: None,
    };
    let weight = problem.model.evaluate(design, problem.friction).total_mass * GRAVITY * 1e3;
    let (hold, slide) = (
        settings.static_friction * weight,
        settings.kinetic_friction * weight,
    );
    let (t0, t1) = (shown.first().map_or(0.0, |s| s.time * 1e3), t_end * 1e3);
    let level = |name: String, y: f64| plot::Series {
        name,
        points: vec![(t0, y), (t1, y)],
        style: plot::Style::Line,
        colour: None,
    };
    let panel = |title: &str, y_label: &str, series: Vec<plot::Series>| plot::Chart {
        title: title.to_string(),
        x_label: "time (ms); grey: the tip slips".into(),
        y_label: y_label.to_string(),
        series,
        bands: bands.clone(),
        legend: plot::Legend::AboveData,
        ..Default::default()
    };
    let origin = shown.first().map_or(0.0, |s| s.body);
    let mut positions = panel(
        &format!("{}: displacement over the last periods", problem.name),
        &format!("displacement since {} (µm)", plot::text::si(t0 * 1e-3, "s")),
        vec![
            line("body", &|s| (s.body - origin) * 1e6),
            line("tip", &|s| (s.tip - origin) * 1e6),
        ],
    );
    if !flights.is_empty() {
        positions.series.push(plot::Series {
            name: "tip in flight".into(),
            points: flights,
            style: plot::Style::Shade,
            colour: None,
        });
    }
    let voltage = panel(
        "drive voltage (eq. 1)",
        "voltage (V)",
        vec![line("V(t)", &|s| s.voltage)],
    );
    let mut friction = panel(
        "friction force on the tip",
        "friction (mN)",
        vec![
            line("friction", &|s| s.friction * 1e3),
            level(format!("+μ_s m g = {hold:.3} mN (static limit)"), hold),
            level(format!("−μ_s m g = −{hold:.3} mN"), -hold),
        ],
    );
    if slide < hold {
        friction
            .series
            .push(level(format!("±μ_k m g = {slide:.3} mN (sliding)"), slide));
        friction.series.push(level(String::new(), -slide));
    }
    friction.y_range = Some((-1.15 * hold, 1.15 * hold));
    let mut charts = vec![positions, voltage, friction];
    if settings.vertical {
        charts.push(panel(
            "normal force on the tip (0 in flight)",
            "N / (m g)",
            vec![line("normal force", &|s| s.normal_force / (weight * 1e-3))],
        ));
    }
    charts
}
