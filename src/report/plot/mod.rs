//! Line plots with plotters, as SVG or PNG by the file's extension, written atomically, for
//! a screen or for a paper ([`Page`]).
//!
//! Text is laid out (and, in PNG, drawn) with DejaVu Sans compiled into the binary
//! (`assets/fonts/`, with its licence), so plots need no system fonts or font libraries; it
//! has the micro sign and the Greek letters figures write (`µm`, `μ_max`, `ζ`).

mod draw;
mod label_room;
mod labels;
mod legend;
mod page;
mod runs;
pub mod text;

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use draw::draw_all;
pub use page::{DPI, Format, Look, PAPER_PANEL, Page, SCREEN_PANEL, Size};

/// Points above which a line series is drawn 1 pixel wide.
const DENSE_SERIES: usize = 1000;

/// The family every text of a plot uses. The embedded font is registered under this name, so
/// PNG text is drawn with it and SVG text is measured with it; an SVG names the family and
/// its viewer draws the text with its own sans-serif face.
const FONT: &str = "sans-serif";

/// DejaVu Sans 2.37, unmodified (`assets/fonts/LICENSE`).
static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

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
    /// The palette colour at this index (as [`FLOOR_COLOUR`]); `None`: the series' place
    /// in its chart.
    pub colour: Option<usize>,
}

/// The colour of the floor's friction line, in every chart that draws one.
pub const FLOOR_COLOUR: usize = 2;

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
    /// Top right, with the y axis raised so that no data lies behind it.
    AboveData,
}

impl Legend {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            Legend::UpperRight | Legend::AboveData => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }
}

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
    /// The file could not be written. The message names the path; what the system said is
    /// the source, as an error chain (`{:#}` of anyhow) shows it.
    #[error("cannot write {path}")]
    Io {
        /// the path
        path: String,
        /// what the system said
        #[source]
        source: std::io::Error,
    },
}

/// Draws the charts stacked vertically into `path` (`.svg` or `.png`), atomically, each
/// panel [`SCREEN_PANEL`].
pub fn save(path: &Path, charts: &[Chart]) -> Result<(), PlotError> {
    save_page(path, charts, &Page::default())
}

/// [`save`] for `page`.
pub fn save_page(path: &Path, charts: &[Chart], page: &Page) -> Result<(), PlotError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match ext.as_deref() {
        Some("svg") => Format::Svg,
        Some("png") => Format::Png,
        _ => return Err(PlotError::Format(path.display().to_string())),
    };
    embedded_font()?;
    let rows = charts.iter().map(|c| c.y_names.len()).max().unwrap_or(0);
    let canvas = page.canvas(format, charts.len(), rows);
    let io = |source: std::io::Error| PlotError::Io {
        path: path.display().to_string(),
        source,
    };
    match format {
        Format::Svg => {
            let mut text = String::new();
            draw_all(
                SVGBackend::with_string(&mut text, canvas.pixels).into_drawing_area(),
                charts,
                &canvas.metrics,
            )?;
            let text = page::declare_millimetres(text, &canvas);
            super::write_atomic(path, text.as_bytes()).map_err(io)
        }
        Format::Png => {
            // The bitmap backend writes a file by name: draw into a temporary file beside the
            // target, then rename it over, so the old file stays whole until the new is done.
            // The backend truncates the staged file, which keeps its mode (see write_atomic).
            let staged = super::Staged::beside(path).map_err(io)?;
            draw_all(
                BitMapBackend::new(staged.path(), canvas.pixels).into_drawing_area(),
                charts,
                &canvas.metrics,
            )?;
            staged.commit(path).map_err(io)
        }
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

    /// A failed write names the path once and what the system said once, as a chain.
    #[test]
    fn a_failed_write_says_the_reason_once() {
        let chart = Chart {
            series: vec![Series {
                name: "line".into(),
                points: vec![(0.0, 0.0), (1.0, 1.0)],
                style: Style::Line,
                colour: None,
            }],
            ..Chart::default()
        };
        for name in ["f.svg", "f.png"] {
            let path = Path::new("/nonexistent-folder").join(name);
            let e = anyhow::Error::from(
                save(&path, std::slice::from_ref(&chart)).expect_err("no folder"),
            );
            let shown = format!("{e:#}");
            assert!(shown.starts_with(&format!("cannot write {}: ", path.display())));
            assert_eq!(shown.matches("os error 2").count(), 1, "{shown}");
        }
    }
}
