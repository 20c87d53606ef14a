//! A legend outside the plot: a strip above it, the entries in as many columns as fit its
//! width, so that it covers no data (a paper figure's legend).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::page::Metrics;
use super::{FONT, PlotError, Series, Style};

/// The entries' layout: how many columns, their width, the entries laid out in them (row
/// by row, by their place in the series) and those on rows of their own (too wide for a
/// column), and the strip's height, pixels.
pub struct Strip {
    columns: usize,
    column_width: i32,
    narrow: Vec<usize>,
    wide: Vec<usize>,
    /// The strip's height.
    pub height: u32,
}

impl Strip {
    fn rows(&self) -> usize {
        self.narrow.len().div_ceil(self.columns) + self.wide.len()
    }
}

/// The key, the space after it and between columns, in units.
const KEY: f64 = 18.0;
const AFTER_KEY: f64 = 6.0;
const BETWEEN: f64 = 16.0;
/// The most columns a legend takes.
const MOST_COLUMNS: usize = 4;

/// One entry's width: its key and its text.
fn entry_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    m: &Metrics,
) -> Result<i32, PlotError> {
    let font = (FONT, m.text).into_font();
    let (w, _) = area
        .estimate_text_size(name, &TextStyle::from(font))
        .map_err(super::draw::draw_err)?;
    Ok(w as i32 + m.px(KEY + AFTER_KEY) as i32)
}

/// The entries of `widths` in `columns` columns across `width` pixels: those that fit a
/// column, and those that take a row of their own.
fn in_columns(widths: &[i32], width: i32, columns: usize, between: i32) -> Strip {
    let column_width = (width - between * (columns as i32 - 1)) / columns as i32;
    let (narrow, wide) = (0..widths.len()).partition(|&i| widths[i] <= column_width);
    Strip {
        columns,
        column_width,
        narrow,
        wide,
        height: 0,
    }
}

/// The layout of `named` series' entries in `width` pixels: the columns (up to
/// [`MOST_COLUMNS`]) that take the fewest rows.
pub fn layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    named: &[&Series],
    width: i32,
    m: &Metrics,
) -> Result<Strip, PlotError> {
    let widths = named
        .iter()
        .map(|s| entry_width(area, &s.name, m))
        .collect::<Result<Vec<_>, _>>()?;
    let between = m.px(BETWEEN) as i32;
    let mut best = (1..=MOST_COLUMNS.min(widths.len().max(1)))
        .map(|n| in_columns(&widths, width, n, between))
        .min_by_key(|s| (s.rows(), usize::MAX - s.columns))
        .unwrap_or_else(|| in_columns(&widths, width, 1, between));
    best.height = (best.rows() as f64 * 1.3 * m.text) as u32 + m.px(4.0);
    Ok(best)
}

/// The row and column of each entry of `strip`, by the entry's place among the series.
fn cells(strip: &Strip) -> Vec<(usize, (usize, usize))> {
    let n = strip.columns;
    let rows = strip.narrow.len().div_ceil(n);
    let mut out: Vec<_> = strip
        .narrow
        .iter()
        .enumerate()
        .map(|(k, &i)| (i, (k / n, k % n)))
        .chain(
            strip
                .wide
                .iter()
                .enumerate()
                .map(|(k, &i)| (i, (rows + k, 0))),
        )
        .collect();
    out.sort_unstable();
    out
}

/// Draws the entries of `named` (each in its colour) from `(x, y)`, the strip's top left.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    strip: &Strip,
    named: &[(&Series, RGBColor)],
    (x, y): (i32, i32),
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let font = TextStyle::from((FONT, m.text).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let (key, between) = (m.px(KEY) as i32, m.px(BETWEEN) as i32);
    let line = (1.3 * m.text) as i32;
    for (i, (row, col)) in cells(strip) {
        let (s, colour) = named[i];
        let left = x + col as i32 * (strip.column_width + between);
        let mid = y + row as i32 * line + line / 2;
        draw_key(area, s.style, colour, (left, mid), key, m)?;
        let at = (left + key + m.px(AFTER_KEY) as i32, mid);
        area.draw(&Text::new(s.name.clone(), at, font.clone()))
            .map_err(super::draw::draw_err)?;
    }
    Ok(())
}

/// A series' key `key` pixels wide, from `(x, y)` (its middle left).
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: Style,
    colour: RGBColor,
    (x, y): (i32, i32),
    key: i32,
    m: &Metrics,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let err = super::draw::draw_err;
    let half = m.px(5.0) as i32;
    match style {
        Style::Rings => area
            .draw(&Circle::new(
                (x + key / 2, y),
                m.px(5.0),
                colour.stroke_width(m.px(2.0)),
            ))
            .map_err(err),
        Style::Shade | Style::Bars => area
            .draw(&Rectangle::new(
                [(x, y - half), (x + key, y + half)],
                colour.mix(0.25).filled(),
            ))
            .map_err(err),
        Style::Line | Style::LineAndMarkers => {
            area.draw(&PathElement::new(
                vec![(x, y), (x + key, y)],
                colour.stroke_width(m.px(2.0)),
            ))
            .map_err(err)?;
            if style == Style::LineAndMarkers {
                area.draw(&Circle::new((x + key / 2, y), m.px(3.0), colour.filled()))
                    .map_err(err)?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seven short entries and a long one across 980 pixels: three columns of 316 take the
    /// seven in three rows and the long one a row of its own (four rows; one column would
    /// take eight, four columns of 233 would leave the 250-pixel entries out).
    #[test]
    fn short_entries_share_rows_and_a_long_one_takes_its_own() {
        let widths = [200, 250, 250, 250, 250, 250, 250, 900];
        let best = (1..=MOST_COLUMNS)
            .map(|n| in_columns(&widths, 980, n, 16))
            .min_by_key(|s| (s.rows(), usize::MAX - s.columns))
            .expect("a layout");
        assert_eq!((best.columns, best.rows()), (3, 4));
        assert_eq!(best.wide, [7]);
        let cells = cells(&best);
        assert_eq!(cells[0], (0, (0, 0)));
        assert_eq!(cells[3], (3, (1, 0)));
        assert_eq!(cells[7], (7, (3, 0)));
    }
}
