//! The paper's figures, computed by the model: Fig. 3 (`alpha_F*mu_max` against `zeta`) and
//! Fig. 4 (`v/theta` against `zeta` for several `alpha_F*mu`).

use crate::model::performance::{normalised_mu_max, normalised_speed, zeta_independent_point};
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

/// Fig. 4: for each `alpha_F*mu` level, `(zeta, v/theta)`.
pub fn figure4(points: usize) -> Vec<(f64, Vec<(f64, f64)>)> {
    figure4_levels()
        .into_iter()
        .map(|am| {
            (
                am,
                zetas(points)
                    .map(|z| (z, normalised_speed(z, am)))
                    .collect(),
            )
        })
        .collect()
}

/// Fig. 3 as a chart.
pub fn figure3_chart(points: usize) -> Chart {
    Chart {
        title: "Fig. 3: roughness tolerance against leg-mass share".into(),
        x_label: "zeta = m_leg / m".into(),
        y_label: "alpha_F * mu_max".into(),
        series: vec![Series {
            name: "alpha_F mu_max (eq. 44)".into(),
            points: figure3(points),
            style: Style::Line,
        }],
        labels: vec![],
        ..Default::default()
    }
}

/// Fig. 4 as a chart.
pub fn figure4_chart(points: usize) -> Chart {
    let (am, v) = zeta_independent_point();
    Chart {
        title: "Fig. 4: normalised speed against leg-mass share".into(),
        x_label: "zeta = m_leg / m".into(),
        y_label: "v / theta".into(),
        series: figure4(points)
            .into_iter()
            .map(|(level, pts)| Series {
                name: format!("alpha_F mu = {level:.4}"),
                points: pts,
                style: Style::Line,
            })
            .collect(),
        labels: vec![(
            0.5,
            v,
            format!("common point: alpha_F mu = {am:.4}, v/theta = {v:.4}"),
        )],
        ..Default::default()
    }
}
