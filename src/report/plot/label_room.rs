//! The room the y axis keeps for point labels: a label above its marker at the top of the
//! data, or below it at the bottom, needs the axis to reach past the data by its height.
//! Room is kept only at the ends where a label goes, as [`place`] would place it.

use super::labels::{along, place};
use super::{Chart, Style};

/// A panel's span: `(x0, x1)` and `(y0, y1)`.
type Span = ((f64, f64), (f64, f64));

/// `(y0, y1)` grown at the `top` and `bottom` ends by `share` of the new height each.
pub fn grown((y0, y1): (f64, f64), share: f64, (top, bottom): (bool, bool)) -> (f64, f64) {
    let ends = f64::from(u8::from(top) + u8::from(bottom));
    let share = share.min(0.6 / ends.max(1.0));
    let grow = (y1 - y0) * share / (1.0 - ends * share);
    (
        if bottom { y0 - grow } else { y0 },
        if top { y1 + grow } else { y1 },
    )
}

/// The y span of `chart` (its data's `span`) with room for its labels of `sizes` (pixels,
/// each with `gap` to its marker), in a plot of `rect` pixels (`(x0, x1), (y0, y1)`, y down).
pub fn with_room(
    chart: &Chart,
    ((x0, x1), span): Span,
    rect: ((i32, i32), (i32, i32)),
    sizes: &[(i32, i32)],
    gap: i32,
) -> (f64, f64) {
    let Some(tallest) = sizes.iter().map(|s| s.1).max() else {
        return span;
    };
    let ((left, right), (top, bottom)) = rect;
    let share = f64::from(tallest + 2 * gap) / f64::from((bottom - top).max(1));
    let both = grown(span, share, (true, true));
    let px = |(x, y): (f64, f64)| {
        let fx = (x - x0) / (x1 - x0);
        let fy = (y - both.0) / (both.1 - both.0);
        (
            left + (fx * f64::from(right - left)) as i32,
            bottom - (fy * f64::from(bottom - top)) as i32,
        )
    };
    let drawn: Vec<(i32, i32)> = chart
        .series
        .iter()
        .filter(|s| !matches!(s.style, Style::Shade | Style::Bars))
        .flat_map(|s| along(&s.points.iter().map(|&p| px(p)).collect::<Vec<_>>(), 3))
        .collect();
    let (inner_top, inner_bottom) = (px((x0, span.1)).1, px((x0, span.0)).1);
    let mut needs = (false, false);
    for ((x, y, _), &size) in chart.labels.iter().zip(sizes) {
        let leftward = *x > 0.5 * (x0 + x1);
        let p = place(px((*x, *y)), size, gap, leftward, &drawn, rect);
        needs.0 |= !p.below && p.top < inner_top;
        needs.1 |= p.below && p.top + size.1 > inner_bottom;
    }
    grown(span, share, needs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plot::Series;

    /// Each grown end takes `share` of the new height: 0.2 of 2.5 is 0.5 at one end; both
    /// ends of 0.2 make the span 2 / 0.6.
    #[test]
    fn each_grown_end_takes_its_share_of_the_new_height() {
        assert_eq!(grown((0.0, 2.0), 0.2, (true, false)), (0.0, 2.5));
        let (a, b) = grown((0.0, 2.0), 0.2, (true, true));
        assert!((b - a - 2.0 / 0.6).abs() < 1e-12 && (a + b - 2.0).abs() < 1e-12);
        assert_eq!(grown((0.0, 2.0), 0.2, (false, false)), (0.0, 2.0));
    }

    /// A line falling from (0, 10) to (10, 0): a label at its top goes above-right of it,
    /// clear of the line, so the top grows; a label at its bottom would sit on the line
    /// above-left of it and goes below, so the bottom grows. The other end stays.
    #[test]
    fn room_is_kept_only_where_a_label_goes() {
        let chart = |at: (f64, f64)| Chart {
            series: vec![Series {
                name: String::new(),
                points: vec![(0.0, 10.0), (10.0, 0.0)],
                style: Style::Line,
                colour: None,
            }],
            labels: vec![(at.0, at.1, "label".into())],
            ..Chart::default()
        };
        let span = ((0.0, 10.0), (0.0, 10.0));
        let rect = ((60, 860), (20, 520));
        let size = [(100, 13)];
        let (y0, y1) = with_room(&chart((0.0, 10.0)), span, rect, &size, 8);
        assert!(y0 == 0.0 && y1 > 10.0, "{y0} {y1}");
        let (y0, y1) = with_room(&chart((10.0, 0.0)), span, rect, &size, 8);
        assert!(y0 < 0.0 && y1 == 10.0, "{y0} {y1}");
    }
}
