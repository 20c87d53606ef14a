//! Drawing charts with plotters: each panel's axes and frame, each series in its style, the
//! labels and the legend, all sized by the page's [`Metrics`].

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::label_room::{self, grown};
use super::labels::{Placement, along, place, wrap};
use super::legend;
use super::page::Metrics;
use super::runs::runs;
use super::text::tick;
use super::{Chart, DENSE_SERIES, FONT, Legend, PlotError, Series, Style};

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

/// The major grid's darkness, and the minor grid's (a tenth of a major line's step).
const MAJOR_GRID: f64 = 0.15;
const MINOR_GRID: f64 = 0.04;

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

/// A text box's width and height, pixels.
type TextBox = (i32, i32);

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

/// The panel's layout in pixels: the margin, the areas of the tick labels, the title, the
/// legend's strip above the plot.
struct Layout {
    margin: u32,
    x_labels: u32,
    y_labels: u32,
    title: u32,
    legend: u32,
}

impl Layout {
    /// The layout of `chart` with the y axis `(y0, y1)` and a legend strip `legend` high.
    /// The layout of `chart` with its y tick labels `y_labels` wide and a legend strip
    /// `legend` high.
    fn of(chart: &Chart, m: &Metrics, y_labels: u32, legend: u32) -> Self {
        Layout {
            margin: m.px(12.0),
            x_labels: (2.5 * m.text) as u32 + m.px(7.0),
            y_labels,
            title: if m.titles && !chart.title.is_empty() {
                (1.6 * m.title) as u32
            } else {
                0
            },
            legend,
        }
    }

    /// The plotting area in an area `(width, height)` pixels: `(left, right), (top,
    /// bottom)`.
    fn plot_rect(&self, (width, height): (u32, u32)) -> ((i32, i32), (i32, i32)) {
        let top = self.margin + self.title + self.legend;
        (
            (
                (self.margin + self.y_labels) as i32,
                width.saturating_sub(self.margin) as i32,
            ),
            (
                top as i32,
                height.saturating_sub(self.margin + self.x_labels) as i32,
            ),
        )
    }

    /// The plotting area's height in an area `height` pixels tall.
    fn plot_height(&self, height: u32) -> f64 {
        let taken = 2 * self.margin + self.x_labels + self.title + self.legend;
        f64::from(height.saturating_sub(taken)).max(1.0)
    }
}

/// The width of `chart`'s y tick labels and axis name: its names' (a bar chart's), or its
/// widest number's (one of its axis's ends, characters about 0.62 of the text wide).
fn y_label_width(chart: &Chart, m: &Metrics) -> u32 {
    let name_width = chart.y_names.iter().map(|n| n.chars().count()).max();
    let ((_, _), (y0, y1)) = axes(chart).unwrap_or(((0.0, 1.0), (0.0, 1.0)));
    let ticks = [y0, y1].map(|y| tick(y, y1 - y0).chars().count());
    match name_width {
        Some(w) => m.px(12.0) + (0.54 * m.text * w as f64) as u32,
        None => ((0.62 * ticks[0].max(ticks[1]).max(2) as f64 + 2.0) * m.text) as u32,
    }
}

/// The y span raised so that a legend of `entries` lines at the top right has no data
/// behind it ([`Legend::AboveData`]), in an area `height` pixels tall.
fn raised_for_legend(
    span: (f64, f64),
    entries: usize,
    layout: &Layout,
    height: u32,
    m: &Metrics,
) -> (f64, f64) {
    // each line's text, the legend's margins and its offset from the frame
    let legend = entries as f64 * 1.25 * m.text + 2.0 * f64::from(m.px(10.0)) + m.text;
    grown(span, legend / layout.plot_height(height), (true, false))
}

/// The box of each label's `lines`, pixels.
fn label_sizes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lines: &[Vec<String>],
    m: &Metrics,
) -> Vec<(i32, i32)> {
    let font = TextStyle::from((FONT, m.text).into_font());
    let measure = |t: &str| area.estimate_text_size(t, &font).map_or(0, |s| s.0 as i32);
    let line = (1.2 * m.text) as i32;
    lines
        .iter()
        .map(|l| {
            let width = l.iter().map(|t| measure(t)).max().unwrap_or(0);
            (width, line * l.len() as i32)
        })
        .collect()
}

/// Each label of `chart` in lines no wider than half the plot, `plot_width` pixels wide.
fn label_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    plot_width: i32,
    m: &Metrics,
) -> Vec<Vec<String>> {
    let font = TextStyle::from((FONT, m.text).into_font());
    let measure = |t: &str| area.estimate_text_size(t, &font).map_or(0, |s| s.0 as i32);
    chart
        .labels
        .iter()
        .map(|(_, _, text)| wrap(text, plot_width / 2, measure))
        .collect()
}

/// The panel's frame: title, axes, tick labels (names on a bar chart's y axis, whole numbers
/// only where `x_whole`, otherwise no more decimals than the axis needs) and the grid.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    chart: &Chart,
    ((x0, x1), (y0, y1)): Span,
    (layout, m): (&Layout, &Metrics),
) -> Result<Context<'a, DB>, PlotError>
where
    DB::ErrorType: 'static,
{
    let mut builder = ChartBuilder::on(area);
    if layout.title > 0 {
        builder.caption(&chart.title, (FONT, m.title));
    }
    let mut ctx = builder
        .margin(layout.margin)
        .margin_top(layout.margin + layout.legend)
        .x_label_area_size(layout.x_labels)
        .y_label_area_size(layout.y_labels)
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
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let x_tick = |x: &f64| tick(*x, x_span);
    let y_tick = |y: &f64| tick(*y, y_span);
    let (w, h) = area.dim_in_pixel();
    // as many ticks as fit their labels: a label about five texts wide, two and a half tall
    let x_count = ((f64::from(w) / (6.0 * m.text)) as usize).clamp(3, 11);
    let y_count = ((layout.plot_height(h) / (2.5 * m.text)) as usize).clamp(3, 11);
    let mut mesh = ctx.configure_mesh();
    mesh.x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style((FONT, m.text))
        .axis_desc_style((FONT, m.text))
        .bold_line_style(BLACK.mix(MAJOR_GRID).stroke_width(m.px(1.0)))
        .light_line_style(BLACK.mix(MINOR_GRID).stroke_width(m.px(1.0)))
        .axis_style(BLACK.stroke_width(m.px(1.0)))
        .set_all_tick_mark_size(m.px(5.0))
        .x_labels(x_count)
        .y_labels(y_count)
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick);
    if !m.minor_grid {
        mesh.max_light_lines(0);
    }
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

/// The colour of the series at place `i`.
fn colour_of(s: &Series, i: usize) -> RGBColor {
    COLOURS[s.colour.unwrap_or(i) % COLOURS.len()]
}

/// One panel, its y tick labels `y_labels` wide (the widest of a figure's panels, so that
/// stacked panels' axes line up).
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    y_labels: u32,
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (width, height) = area.dim_in_pixel();
    let named: Vec<(&Series, RGBColor)> = chart
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.name.is_empty())
        .map(|(i, s)| (s, colour_of(s, i)))
        .collect();
    let margin = m.px(12.0);
    let strip = match m.legend_outside && !named.is_empty() {
        true => {
            let series: Vec<&Series> = named.iter().map(|n| n.0).collect();
            let room = width.saturating_sub(2 * margin) as i32;
            Some(legend::layout(area, &series, room, m)?)
        }
        false => None,
    };
    let mut span = axes(chart)?;
    let layout = Layout::of(chart, m, y_labels, strip.as_ref().map_or(0, |s| s.height));
    if chart.legend == Legend::AboveData && strip.is_none() {
        span.1 = raised_for_legend(span.1, named.len(), &layout, height, m);
    }
    let rect = layout.plot_rect((width, height));
    let lines = label_lines(area, chart, rect.0.1 - rect.0.0, m);
    let sizes = label_sizes(area, &lines, m);
    span.1 = label_room::with_room(chart, span, rect, &sizes, m.px(8.0) as i32);
    let ((_, _), (y0, y1)) = span;
    let mut ctx = frame(area, chart, span, (&layout, m))?;
    ctx.draw_series(chart.bands.iter().map(|&(a, b)| {
        Rectangle::new(
            [(a, y0), (b, y1)],
            RGBColor(200, 200, 200).mix(0.45).filled(),
        )
    }))
    .map_err(draw_err)?;
    for (i, s) in chart.series.iter().enumerate() {
        draw_one(&mut ctx, s, colour_of(s, i), span, m)?;
    }
    draw_labels(&mut ctx, chart, (span, &lines, &sizes), m)?;
    match strip {
        Some(strip) => {
            legend::draw(area, &strip, &named, (margin as i32, margin as i32), m)?;
        }
        None if !named.is_empty() => {
            ctx.configure_series_labels()
                .position(chart.legend.position())
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.stroke_width(m.px(1.0)))
                .margin(m.px(10.0))
                .legend_area_size(m.px(30.0))
                .label_font((FONT, m.text))
                .draw()
                .map_err(draw_err)?;
        }
        None => {}
    }
    Ok(())
}

/// The chart's labelled points (`lines`, each label's): a marker each, its text beside it
/// towards the middle of the panel, above or below, whichever is clear of the drawn series.
fn draw_labels<DB: DrawingBackend>(
    ctx: &mut Context<'_, DB>,
    chart: &Chart,
    (((x0, x1), _), lines, sizes): (Span, &[Vec<String>], &[TextBox]),
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let drawn: Vec<(i32, i32)> = chart
        .series
        .iter()
        .filter(|s| !matches!(s.style, Style::Shade | Style::Bars))
        .flat_map(|s| {
            let px: Vec<_> = s.points.iter().map(|p| ctx.backend_coord(p)).collect();
            along(&px, 3)
        })
        .collect();
    let font = TextStyle::from((FONT, m.text).into_font());
    let gap = m.px(8.0) as i32;
    let (xs, ys) = ctx.plotting_area().get_pixel_range();
    let bounds = ((xs.start, xs.end), (ys.start, ys.end));
    let line = (1.2 * m.text) as i32;
    for (((x, y, _), lines), &size) in chart.labels.iter().zip(lines).zip(sizes) {
        let width = size.0;
        let marker = ctx.backend_coord(&(*x, *y));
        let leftward = *x > 0.5 * (x0 + x1);
        let Placement { left, top, .. } = place(marker, size, gap, leftward, &drawn, bounds);
        let (h, anchor) = if leftward {
            (HPos::Right, left + width)
        } else {
            (HPos::Left, left)
        };
        // the text placed from the marker, which the panel's coordinates put on the canvas
        let dot = EmptyElement::at((*x, *y)) + Circle::new((0, 0), m.px(5.0), BLACK.filled());
        ctx.draw_series(std::iter::once(dot)).map_err(draw_err)?;
        for (i, l) in lines.iter().enumerate() {
            let at = (anchor - marker.0, top + i as i32 * line - marker.1);
            let style = font.pos(Pos::new(h, VPos::Top));
            let text = EmptyElement::at((*x, *y)) + Text::new(l.clone(), at, style);
            ctx.draw_series(std::iter::once(text)).map_err(draw_err)?;
        }
    }
    Ok(())
}

/// Draws one series in its style, with its legend entry where it has a name.
fn draw_one<DB: DrawingBackend>(
    ctx: &mut Context<'_, DB>,
    s: &Series,
    colour: RGBColor,
    ((x0, x1), (y0, y1)): Span,
    m: &Metrics,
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
    let (key, half) = (m.px(18.0) as i32, m.px(5.0) as i32);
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
            .legend(move |(x, y)| Rectangle::new([(x, y - half), (x + key, y + half)], fill));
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
            let width = m.px(2.0);
            let rings = ctx
                .draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, m.px(7.0), colour.stroke_width(width))),
                )
                .map_err(draw_err)?;
            if !s.name.is_empty() {
                let r = m.px(5.0);
                rings.label(s.name.clone()).legend(move |(x, y)| {
                    Circle::new((x + key / 2, y), r, colour.stroke_width(width))
                });
            }
        }
        Style::Line | Style::LineAndMarkers => draw_line(ctx, s, colour, &pts, m)?,
    }
    Ok(())
}

/// A line series, with markers at its points for [`Style::LineAndMarkers`].
fn draw_line<DB: DrawingBackend>(
    ctx: &mut Context<'_, DB>,
    s: &Series,
    colour: RGBColor,
    pts: &[(f64, f64)],
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    // a dense trace gets a 1-pixel line; a thick line is drawn in runs that meet at its
    // sharp turns, where plotters' mitres would spike ([`runs`])
    let width = if pts.len() > DENSE_SERIES {
        1
    } else {
        m.px(2.0)
    };
    let style = colour.stroke_width(width);
    let (xs, ys) = ctx.plotting_area().get_pixel_range();
    let (x, y) = (
        ctx.plotting_area().get_x_range(),
        ctx.plotting_area().get_y_range(),
    );
    let scale = (
        f64::from(xs.end - xs.start) / (x.end - x.start),
        f64::from(ys.end - ys.start) / (y.end - y.start),
    );
    let parts = if width > 1 {
        runs(pts, scale)
    } else {
        vec![pts.to_vec()]
    };
    let line = ctx
        .draw_series(parts.into_iter().map(|run| PathElement::new(run, style)))
        .map_err(draw_err)?;
    // an unnamed series has no legend entry
    if !s.name.is_empty() {
        let (key, key_width) = (m.px(18.0) as i32, m.px(2.0));
        line.label(s.name.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + key, y)], colour.stroke_width(key_width))
        });
    }
    if s.style == Style::LineAndMarkers {
        let r = m.px(3.0);
        ctx.draw_series(pts.iter().map(|&p| Circle::new(p, r, colour.filled())))
            .map_err(draw_err)?;
    }
    Ok(())
}

pub(super) fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    charts: &[Chart],
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let panels = root.split_evenly((charts.len().max(1), 1));
    let y_labels = charts
        .iter()
        .map(|c| y_label_width(c, m))
        .max()
        .unwrap_or(0);
    for (area, chart) in panels.iter().zip(charts) {
        draw_chart(area, chart, y_labels, m)?;
    }
    root.present().map_err(draw_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A legend above the data takes the top of the panel: the y axis grows by its share of
    /// the plotting height. Three 13-pixel lines, 10-pixel margins and a 13-pixel offset are
    /// 81.75 pixels; in a 560-pixel screen panel the plotting area is 560 - 24 - 39 - 32 =
    /// 465 pixels (margins, tick labels, title), so the top grows by 81.75/465 of the new
    /// height.
    #[test]
    fn a_legend_above_the_data_raises_the_y_axis_by_its_height() {
        let m = super::super::Page::default()
            .canvas(super::super::Format::Png, 1, 0)
            .metrics;
        let chart = Chart {
            title: "t".into(),
            ..Chart::default()
        };
        let layout = Layout::of(&chart, &m, 50, 0);
        assert_eq!(layout.plot_height(560), 465.0);
        let (y0, y1) = raised_for_legend((-1.0, 1.0), 3, &layout, 560, &m);
        assert_eq!(y0, -1.0);
        let share = 81.75 / 465.0;
        let expected = 1.0 + 2.0 * share / (1.0 - share);
        assert!((y1 - expected).abs() < 1e-12, "{y1} against {expected}");
    }
}
