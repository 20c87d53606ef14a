//! The page a figure is drawn on: its look (for a screen, or for print), its size in pixels
//! or millimetres, and the resolution a PNG is printed at; from them the canvas in pixels and
//! the sizes of text, lines and markers on it.

/// How a figure looks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Look {
    /// For a screen: titles, text sized in pixels, a minor grid.
    #[default]
    Screen,
    /// For a paper, as it goes in: no titles, 7 pt text (the embedded sans), the legend
    /// above the plot, no minor grid, a one-column size by default.
    Paper,
}

impl Look {
    /// The look of a name (`screen`, `paper`, any case).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "screen" => Some(Look::Screen),
            "paper" => Some(Look::Paper),
            _ => None,
        }
    }
}

/// A figure's size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Size {
    /// Pixels, width and height.
    Pixels(u32, u32),
    /// Millimetres, width and height: a PNG gets them at its resolution, an SVG declares
    /// them (and is drawn at 96 pixels an inch inside).
    Millimetres(f64, f64),
}

/// The least and most pixels of a side.
const PIXELS: std::ops::RangeInclusive<u32> = 200..=10_000;
/// The least and most millimetres of a side.
const MILLIMETRES: std::ops::RangeInclusive<f64> = 20.0..=1000.0;
/// The resolutions a PNG may be printed at, dots per inch.
pub const DPI: std::ops::RangeInclusive<u32> = 50..=2400;

impl Size {
    /// `WxH` in pixels (`900x560`), or in millimetres with the unit on both sides
    /// (`85mmx60mm`, `85 mm x 60 mm`).
    pub fn parse(text: &str) -> Result<Size, String> {
        let bad = || {
            format!(
                "--size must be WIDTHxHEIGHT in pixels ({} to {}) or in millimetres \
                 (`85mmx60mm`, {} to {} mm), got `{text}`",
                PIXELS.start(),
                PIXELS.end(),
                MILLIMETRES.start(),
                MILLIMETRES.end()
            )
        };
        let t: String = text
            .to_ascii_lowercase()
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        let (w, h) = t.split_once('x').ok_or_else(bad)?;
        match (w.strip_suffix("mm"), h.strip_suffix("mm")) {
            (Some(w), Some(h)) => {
                let (w, h): (f64, f64) =
                    (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
                let ok = MILLIMETRES.contains(&w) && MILLIMETRES.contains(&h);
                ok.then_some(Size::Millimetres(w, h)).ok_or_else(bad)
            }
            (None, None) => {
                let (w, h): (u32, u32) =
                    (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
                let ok = PIXELS.contains(&w) && PIXELS.contains(&h);
                ok.then_some(Size::Pixels(w, h)).ok_or_else(bad)
            }
            _ => Err(bad()),
        }
    }
}

/// What a figure is drawn for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Page {
    /// Its look.
    pub look: Look,
    /// Its size in all; `None`: [`SCREEN_PANEL`] or [`PAPER_PANEL`] a panel, stacked.
    pub size: Option<Size>,
    /// The resolution a PNG is printed at (it sets the pixels of a size in millimetres, and
    /// of a point of paper text).
    pub dpi: u32,
}

impl Default for Page {
    fn default() -> Self {
        Page {
            look: Look::Screen,
            size: None,
            dpi: 300,
        }
    }
}

/// A screen figure's default size, per panel, in pixels.
pub const SCREEN_PANEL: (u32, u32) = (900, 560);
/// A paper figure's default size, per panel, in millimetres: one column.
pub const PAPER_PANEL: (f64, f64) = (85.0, 60.0);
/// A paper bar chart's default height: its axis's room and each bar's (7 pt text and its
/// leading), millimetres.
const PAPER_ROOM: f64 = 15.0;
const PAPER_ROW: f64 = 3.5;

/// An SVG's pixels an inch (CSS pixels): its drawing's scale inside a size in millimetres.
const SVG_DPI: f64 = 96.0;

/// The file a figure is written to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Vector graphics.
    Svg,
    /// A bitmap.
    Png,
}

/// The canvas of a figure: its pixels, the size an SVG declares, and how large things are
/// drawn on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width and height, pixels.
    pub pixels: (u32, u32),
    /// The SVG's declared `width` and `height` in millimetres, for a size in millimetres.
    pub millimetres: Option<(f64, f64)>,
    /// Sizes on the canvas.
    pub metrics: Metrics,
}

/// Sizes on a canvas, in its pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Whether titles are drawn.
    pub titles: bool,
    /// Whether the minor grid is drawn.
    pub minor_grid: bool,
    /// Whether legends go in a strip above the plot (else inside it, where the chart says).
    pub legend_outside: bool,
    /// A title's text.
    pub title: f64,
    /// Every other text: ticks, axis names, legends, point labels.
    pub text: f64,
    /// One unit of lines, markers and margins (a screen's pixel).
    pub unit: f64,
}

impl Metrics {
    /// `n` units in whole pixels, at least 1.
    pub fn px(&self, n: f64) -> u32 {
        (n * self.unit).round().max(1.0) as u32
    }
}

impl Page {
    /// The canvas of `panels` stacked panels in `format`, the tallest bar chart among them
    /// with `rows` bars (a paper panel's default height makes room for them).
    pub fn canvas(&self, format: Format, panels: usize, rows: usize) -> Canvas {
        let n = panels.max(1) as f64;
        let paper_height = PAPER_PANEL.1.max(PAPER_ROOM + PAPER_ROW * rows as f64);
        let dpi = match format {
            Format::Png => f64::from(self.dpi),
            Format::Svg => SVG_DPI,
        };
        let of_mm = |mm: f64| (mm / 25.4 * dpi).round().max(1.0) as u32;
        let size = self.size.unwrap_or(match self.look {
            Look::Screen => Size::Pixels(SCREEN_PANEL.0, SCREEN_PANEL.1 * n as u32),
            Look::Paper => Size::Millimetres(PAPER_PANEL.0, paper_height * n),
        });
        let (pixels, millimetres) = match size {
            Size::Pixels(w, h) => ((w, h), None),
            Size::Millimetres(w, h) => ((of_mm(w), of_mm(h)), Some((w, h))),
        };
        let metrics = match self.look {
            Look::Screen => Metrics {
                titles: true,
                minor_grid: true,
                legend_outside: false,
                title: 20.0,
                text: 13.0,
                unit: 1.0,
            },
            Look::Paper => {
                // a point is 1/72 inch; text at 7 pt (plotters sizes a font by 1.24 of its
                // em), a unit of 0.45 pt (a 2-unit line is 0.9 pt)
                let pt = dpi / 72.0;
                Metrics {
                    titles: false,
                    minor_grid: false,
                    legend_outside: true,
                    title: 8.0 * 1.24 * pt,
                    text: 7.0 * 1.24 * pt,
                    unit: 0.45 * pt,
                }
            }
        };
        Canvas {
            pixels,
            millimetres,
            metrics,
        }
    }
}

/// `svg` with its declared size in millimetres, where the canvas has one: the drawing keeps
/// its pixels as its `viewBox`.
pub fn declare_millimetres(svg: String, canvas: &Canvas) -> String {
    let Some((w, h)) = canvas.millimetres else {
        return svg;
    };
    let (pw, ph) = canvas.pixels;
    let from = format!("width=\"{pw}\" height=\"{ph}\"");
    svg.replacen(&from, &format!("width=\"{w}mm\" height=\"{h}mm\""), 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_in_pixels_or_millimetres() {
        assert_eq!(Size::parse("900x560"), Ok(Size::Pixels(900, 560)));
        assert_eq!(Size::parse("85mmx60mm"), Ok(Size::Millimetres(85.0, 60.0)));
        assert_eq!(
            Size::parse("85 mm x 60 mm"),
            Ok(Size::Millimetres(85.0, 60.0))
        );
        assert_eq!(
            Size::parse("85.5mmX60MM"),
            Ok(Size::Millimetres(85.5, 60.0))
        );
        for bad in [
            "85mmx60",
            "85x60mm",
            "100x100",
            "10mmx60mm",
            "x",
            "85 by 60",
        ] {
            let e = Size::parse(bad).expect_err(bad);
            assert!(e.contains(&format!("got `{bad}`")), "{e}");
        }
    }

    /// 85 mm at 300 dpi is 85/25.4*300 = 1004 pixels, 60 mm 709; an SVG draws them at 96
    /// an inch (321 x 227) and declares the millimetres.
    #[test]
    fn millimetres_are_pixels_at_the_resolution() {
        let page = Page {
            look: Look::Paper,
            ..Page::default()
        };
        let png = page.canvas(Format::Png, 1, 0);
        assert_eq!(png.pixels, (1004, 709));
        // 7 pt at 300 dpi: 7/72*300 = 29.2 pixels an em, 36.2 as plotters sizes fonts
        assert!((png.metrics.text - 36.17).abs() < 0.01);
        let svg = page.canvas(Format::Svg, 3, 0);
        assert_eq!(svg.pixels, (321, 680));
        assert_eq!(svg.millimetres, Some((85.0, 180.0)));
        let header = "<svg width=\"321\" height=\"680\" viewBox=\"0 0 321 680\"";
        assert_eq!(
            declare_millimetres(header.to_string(), &svg),
            "<svg width=\"85mm\" height=\"180mm\" viewBox=\"0 0 321 680\""
        );
        let screen = Page::default().canvas(Format::Png, 2, 29);
        assert_eq!(screen.pixels, (900, 1120));
        // a paper bar chart of 29 rows: 15 + 29 * 3.5 = 116.5 mm
        assert_eq!(
            page.canvas(Format::Svg, 1, 29).millimetres,
            Some((85.0, 116.5))
        );
        assert!(screen.metrics.titles && !png.metrics.titles);
    }
}
