//! The paper's figures, computed by the model: Fig. 3 (`alpha_F*mu_max` against `zeta`) and
//! Fig. 4 (`v/theta` against `zeta` for several `alpha_F*mu`).

use crate::model::performance::{normalised_mu_max, normalised_speed, zeta_independent_point};
use crate::report::columns::Column;
use crate::report::plot::text::plain;
use crate::report::plot::{Chart, Series, Style};

/// Points of `zeta` from 0 to 1.
fn zetas(points: usize) -> impl Iterator<Item = f64> {
    let n = points.max(2);
    (0..n).map(move |i| i as f64 / (n - 1) as f64)
}

/// Fig. 3: `(zeta, alpha_F*mu_max)`.
pub fn figure3(points: usize) -> Vec<(f64, f64)> {
    zetas(points).map(|z| (z, normalised_mu_max(z))).collect()
}

/// The `alpha_F*mu` values of Fig. 4: the paper's 0.1 to 0.5 and the common point of eq. 45.
pub fn figure4_levels() -> Vec<f64> {
    let mut levels = vec![0.0, 0.1, 0.2, 0.3, zeta_independent_point().0, 0.4, 0.5];
    levels.sort_by(f64::total_cmp);
    levels
}

/// Fig. 3's CSV columns, of its points `(zeta, alpha_F*mu_max)`.
pub fn figure3_columns<'a>() -> Vec<Column<'a, (f64, f64)>> {
    vec![
        Column::number("zeta", "1", |p: &(f64, f64)| p.0),
        Column::number("alpha_f_mu_max", "1", |p: &(f64, f64)| p.1),
    ]
}

/// Fig. 4 as CSV rows: `zeta`, then `v/theta` at each level of [`figure4_levels`].
pub fn figure4_rows(points: usize) -> Vec<(f64, Vec<f64>)> {
    let levels = figure4_levels();
    zetas(points)
        .map(|z| {
            (
                z,
                levels.iter().map(|&am| normalised_speed(z, am)).collect(),
            )
        })
        .collect()
}

/// The CSV columns of [`figure4_rows`].
pub fn figure4_columns<'a>() -> Vec<Column<'a, (f64, Vec<f64>)>> {
    let mut columns = vec![Column::number("zeta", "1", |r: &(f64, Vec<f64>)| r.0)];
    for (i, am) in figure4_levels().into_iter().enumerate() {
        let name = format!("v_over_theta_at_alpha_f_mu_{am:.4}");
        columns.push(Column::number(name, "1", move |r: &(f64, Vec<f64>)| r.1[i]));
    }
    columns
}

/// Fig. 3 as a chart.
pub fn figure3_chart(points: usize) -> Chart {
    Chart {
        title: "Fig. 3: roughness tolerance against leg-mass share".into(),
        x_label: "ζ = m_leg / m".into(),
        y_label: "α_F μ_max".into(),
        series: vec![Series {
            name: "α_F μ_max (eq. 44)".into(),
            points: figure3(points),
            style: Style::Line,
            colour: None,
        }],
        labels: vec![],
        ..Default::default()
    }
}

/// Where Fig. 4's lines all cross: `v/theta` is linear in `zeta` with a slope linear in
/// `alpha_F*mu`, so every line passes through the point where the `alpha_F*mu` term
/// vanishes, `zeta* = g(0)/(g(0) - g(1))` with `g(zeta)` the difference of the lines at
/// `alpha_F*mu` 0 and 1; there `v/theta` is eq. 46's value (outside `zeta <= 1`, where no
/// robot is, so the paper's figure shows only the flat line through it).
pub fn figure4_crossing() -> (f64, f64) {
    let g = |z: f64| normalised_speed(z, 0.0) - normalised_speed(z, 1.0);
    let zeta = g(0.0) / (g(0.0) - g(1.0));
    (zeta, normalised_speed(zeta, 0.0))
}

/// Fig. 4 as a chart: the lines over `zeta` from 0 to 1 (what a robot can have), drawn on
/// to their common crossing.
pub fn figure4_chart(points: usize) -> Chart {
    let (am, _) = zeta_independent_point();
    let (zeta, v) = figure4_crossing();
    let reach = zeta.max(1.0) * 1.05;
    let n = points.max(2);
    Chart {
        title: "Fig. 4: normalised speed against leg-mass share (lines drawn on past ζ = 1 to their crossing)".into(),
        x_label: "ζ = m_leg / m".into(),
        y_label: "v / θ".into(),
        series: figure4_levels()
            .into_iter()
            .map(|level| Series {
                name: format!("α_F μ = {}", plain((level * 1e4).round() / 1e4)),
                points: (0..n)
                    .map(|i| {
                        let z = reach * i as f64 / (n - 1) as f64;
                        (z, normalised_speed(z, level))
                    })
                    .collect(),
                style: Style::Line,
                colour: None,
            })
            .chain(std::iter::once(Series {
                // named in the legend, clear of the curves
                name: format!(
                    "common point: ζ {zeta:.3}, v/θ {v:.4} (flat at α_F μ {am:.4})"
                ),
                points: vec![(zeta, v)],
                style: Style::Rings,
                colour: None,
            }))
            .collect(),
        bands: vec![(1.0, reach)],
        legend: crate::report::plot::Legend::UpperRight,
        ..Default::default()
    }
}
