//! Line plots with plotters, as SVG or PNG by the file's extension, written atomically.
//!
//! Text is laid out (and, in PNG, drawn) with DejaVu Sans compiled into the binary
//! (`assets/fonts/`, with its licence), so plots need no system fonts or font libraries.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

/// Points above which a line series is drawn 1 pixel wide.
const DENSE_SERIES: usize = 1000;

/// The family every text of a plot uses. The embedded font is registered under this name, so
/// PNG text is drawn with it and SVG text is measured with it; an SVG names the family and
/// its viewer draws the text with its own sans-serif face.
const FONT: &str = "sans-serif";

/// DejaVu Sans 2.37, unmodified (`assets/fonts/LICENSE`).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font under [`FONT`], once per process.
fn embedded_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw(
            "the embedded font could not be read".into(),
        ))
    }
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// The points, in order.
    pub points: Vec<(f64, f64)>,
    /// How the points are drawn.
    pub style: Style,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A line through the points.
    Line,
    /// A line with a dot at each point.
    LineAndMarkers,
    /// A ring around each point, no line: marks points of another series.
    Rings,
    /// Shaded bands across the panel: each point is an interval `(x_start, x_end)`.
    Shade,
    /// A horizontal bar from `x = 0` to each point's `x`, at its `y` (a row of
    /// [`Chart::y_names`]).
    Bars,
}

/// One panel: axes, lines and labelled points.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title above the panel.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Points with a text beside them.
    pub labels: Vec<(f64, f64, String)>,
    /// Names of the rows `y = 0, 1, ...` shown as the y axis's ticks (bar charts); empty
    /// for a numeric axis.
    pub y_names: Vec<String>,
    /// The y axis's range, when the data should not set it (values beyond are clamped).
    pub y_range: Option<(f64, f64)>,
    /// Spans of x shaded grey (a simulation's slip phases).
    pub bands: Vec<(f64, f64)>,
    /// Whole-number ticks on the x axis (legs, modes).
    pub x_whole: bool,
    /// Where the legend goes.
    pub legend: Legend,
}

/// The corner of the panel the legend sits in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// Right, half-way up.
    #[default]
    MiddleRight,
    /// Top right.
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

/// A PNG's default size, per panel.
pub const PANEL_SIZE: (u32, u32) = (900, 560);

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The extension is neither `.svg` nor `.png`.
    #[error("plot file `{0}` must end in .svg or .png")]
    Format(String),
    /// Nothing to draw.
    #[error("nothing to plot: no finite points")]
    Empty,
    /// plotters failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// the path
        path: String,
        /// what the system said
        #[source]
        source: std::io::Error,
    },
}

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

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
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

fn draw_all<DB: DrawingBackend>(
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

/// Draws the charts stacked vertically into `path` (`.svg` or `.png`), atomically, each
/// panel [`PANEL_SIZE`].
pub fn save(path: &Path, charts: &[Chart]) -> Result<(), PlotError> {
    save_sized(path, charts, None)
}

/// [`save`] at `size` pixels in all (default: [`PANEL_SIZE`] a panel).
pub fn save_sized(
    path: &Path,
    charts: &[Chart],
    size: Option<(u32, u32)>,
) -> Result<(), PlotError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    embedded_font()?;
    let size = size.unwrap_or((PANEL_SIZE.0, PANEL_SIZE.1 * charts.len().max(1) as u32));
    let io = |source: std::io::Error| PlotError::Io {
        path: path.display().to_string(),
        source,
    };
    match ext.as_deref() {
        Some("svg") => {
            let mut text = String::new();
            draw_all(
                SVGBackend::with_string(&mut text, size).into_drawing_area(),
                charts,
            )?;
            super::write_atomic(path, text.as_bytes()).map_err(io)
        }
        Some("png") => {
            // The bitmap backend writes a file by name: draw into a temporary file beside the
            // target, then rename it over, so the old file stays whole until the new is done.
            // The backend truncates the staged file, which keeps its mode (see write_atomic).
            let staged = super::Staged::beside(path).map_err(io)?;
            draw_all(
                BitMapBackend::new(staged.path(), size).into_drawing_area(),
                charts,
            )?;
            staged.commit(path).map_err(io)
        }
        _ => Err(PlotError::Format(path.display().to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded font draws visible glyphs: dark pixels where the text is, none without it.
    #[test]
    fn embedded_font_draws_text() {
        embedded_font().expect("font");
        let (w, h) = (200u32, 60u32);
        let dark = |with_text: bool| {
            let mut buf = vec![255u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                if with_text {
                    root.draw(&Text::new("Ag 0.5 mm/s", (10, 20), (FONT, 20)))
                        .expect("draw");
                }
                root.present().expect("present");
            }
            buf.chunks(3).filter(|p| p.iter().all(|&c| c < 128)).count()
        };
        assert_eq!(dark(false), 0);
        assert!(dark(true) > 50, "{} dark pixels", dark(true));
    }
}
