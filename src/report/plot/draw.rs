//! Drawing charts with plotters: each panel's axes and frame, each series in its style, the
//! labels and the legend.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Chart, DENSE_SERIES, FONT, PlotError, Series, Style};

const COLOURS: [RGBColor; 8] = [
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

pub(super) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return None;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1e-12) * 0.1
    };
    Some((lo - pad, hi + pad))
}

/// A chart's drawing context: its axes over `f64` in both directions.
type Context<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel's span: `(x0, x1)` and `(y0, y1)`.
type Span = ((f64, f64), (f64, f64));

/// The ranges of a chart's axes: its points and labels, padded; `y_range` where given; the
/// names' places for a bar chart, whose bars start at 0.
fn axes(chart: &Chart) -> Result<Span, PlotError> {
    let all = || {
        chart
            .series
            .iter()
            .filter(|s| s.style != Style::Shade)
            .flat_map(|s| s.points.iter().copied())
            .chain(chart.labels.iter().map(|l| (l.0, l.1)))
    };
    let bars = chart.series.iter().any(|s| s.style == Style::Bars);
    let (mut x0, x1) = range(all().map(|p| p.0)).ok_or(PlotError::Empty)?;
    let (y0, y1) = match (chart.y_range, chart.y_names.is_empty()) {
        (Some(r), _) => r,
        (None, true) => range(all().map(|p| p.1)).ok_or(PlotError::Empty)?,
        (None, false) => (-0.6, chart.y_names.len() as f64 - 0.4),
    };
    if bars {
        x0 = x0.min(0.0);
    }
    Ok(((x0, x1), (y0, y1)))
}

/// The panel's frame: title, axes, tick labels (names on a bar chart's y axis, whole numbers
/// only where `x_whole`) and the mesh.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    chart: &Chart,
    ((x0, x1), (y0, y1)): Span,
) -> Result<Context<'a, DB>, PlotError>
where
    DB::ErrorType: 'static,
{
    let name_width = chart.y_names.iter().map(|n| n.chars().count()).max();
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(name_width.map_or(70, |w| 12 + 7 * w as u32))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let names = |y: &f64| {
        let i = y.round();
        let named = (y - i).abs() < 1e-6 && i >= 0.0;
        named
            .then(|| chart.y_names.get(i as usize).cloned())
            .flatten()
            .unwrap_or_default()
    };
    let whole = |x: &f64| {
        if (x - x.round()).abs() < 1e-9 {
            format!("{x:.0}")
        } else {
            String::new()
        }
    };
    let mut mesh = ctx.configure_mesh();
    mesh.x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FONT, 13));
    if !chart.y_names.is_empty() {
        mesh.y_labels(chart.y_names.len())
            .y_label_formatter(&names)
            .disable_y_mesh();
    }
    if chart.x_whole {
        let ticks = (x1.floor() - x0.ceil()) as usize + 1;
        mesh.x_labels(ticks.clamp(2, 20) * 2)
            .x_label_formatter(&whole);
    }
    mesh.draw().map_err(draw_err)?;
    Ok(ctx)
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let span = axes(chart)?;
    let ((x0, x1), (y0, y1)) = span;
    let mut ctx = frame(area, chart, span)?;
    ctx.draw_series(chart.bands.iter().map(|&(a, b)| {
        Rectangle::new(
            [(a, y0), (b, y1)],
            RGBColor(200, 200, 200).mix(0.45).filled(),
        )
    }))
    .map_err(draw_err)?;
    for (i, s) in chart.series.iter().enumerate() {
        draw_one(&mut ctx, s, COLOURS[i % COLOURS.len()], span)?;
    }
    for (x, y, text) in &chart.labels {
        // above the marker, towards the middle of the panel, so no label leaves it
        let right_half = *x > 0.5 * (x0 + x1);
        let (dx, h) = if right_half {
            (-8, HPos::Right)
        } else {
            (8, HPos::Left)
        };
        let style = TextStyle::from((FONT, 13).into_font()).pos(Pos::new(h, VPos::Bottom));
        let marker = EmptyElement::at((*x, *y))
            + Circle::new((0, 0), 5, BLACK.filled())
            + Text::new(text.clone(), (dx, -6), style);
        ctx.draw_series(std::iter::once(marker)).map_err(draw_err)?;
    }
    if chart.series.iter().any(|s| !s.name.is_empty()) {
        ctx.configure_series_labels()
            .position(chart.legend.position())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// Draws one series in its style, with its legend entry where it has a name.
fn draw_one<DB: DrawingBackend>(
    ctx: &mut Context<'_, DB>,
    s: &Series,
    colour: RGBColor,
    ((x0, x1), (y0, y1)): Span,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let pts: Vec<_> = s
        .points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        // a shaded band's points are spans of x, not values of y
        .map(|p| match s.style {
            Style::Shade => p,
            _ => (p.0, p.1.clamp(y0, y1)),
        })
        .collect();
    match s.style {
        Style::Shade if pts.is_empty() => {}
        Style::Shade => {
            let fill = colour.mix(0.25).filled();
            ctx.draw_series(
                pts.iter()
                    .map(|&(a, b)| Rectangle::new([(a.max(x0), y0), (b.min(x1), y1)], fill)),
            )
            .map_err(draw_err)?
            .label(s.name.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], fill));
        }
        Style::Bars => {
            ctx.draw_series(
                pts.iter().map(|&(x, y)| {
                    Rectangle::new([(0.0, y - 0.35), (x, y + 0.35)], colour.filled())
                }),
            )
            .map_err(draw_err)?;
        }
        Style::Rings => {
            let rings = ctx
                .draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, 7, colour.stroke_width(2))),
                )
                .map_err(draw_err)?;
            if !s.name.is_empty() {
                rings
                    .label(s.name.clone())
                    .legend(move |(x, y)| Circle::new((x + 9, y), 5, colour.stroke_width(2)));
            }
        }
        Style::Line | Style::LineAndMarkers => draw_line(ctx, s, colour, &pts)?,
    }
    Ok(())
}

/// A line series, with markers at its points for [`Style::LineAndMarkers`].
fn draw_line<DB: DrawingBackend>(
    ctx: &mut Context<'_, DB>,
    s: &Series,
    colour: RGBColor,
    pts: &[(f64, f64)],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    // plotters' bitmap backend draws a thick polyline with steep jumps out of its panel
    // (plotters-rs/plotters#549): dense traces get a 1-pixel line
    let width = if pts.len() > DENSE_SERIES { 1 } else { 2 };
    let line = ctx
        .draw_series(LineSeries::new(pts.to_vec(), colour.stroke_width(width)))
        .map_err(draw_err)?;
    // an unnamed series has no legend entry
    if !s.name.is_empty() {
        line.label(s.name.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
        });
    }
    if s.style == Style::LineAndMarkers {
        ctx.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
            .map_err(draw_err)?;
    }
    Ok(())
}

pub(super) fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    charts: &[Chart],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let panels = root.split_evenly((charts.len().max(1), 1));
    for (area, chart) in panels.iter().zip(charts) {
        draw_chart(area, chart)?;
    }
    root.present().map_err(draw_err)
}
