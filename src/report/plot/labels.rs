//! Where a point's label goes: beside its marker on the side towards the middle of the
//! panel (so no label leaves it), above or below the marker, whichever covers fewer of the
//! chart's drawn pixels (so a label sits off its curve).

/// Where a label's text box goes: its top left corner, pixels, and whether it hangs below
/// its marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    /// The box's left edge.
    pub left: i32,
    /// The box's top edge.
    pub top: i32,
    /// Whether the box is below the marker; else above it.
    pub below: bool,
}

/// The placement of a label of `size` (pixels) at `marker`, `gap` pixels clear of it,
/// extending left where `leftward`, kept within `bounds` (pixels, `(x0, x1), (y0, y1)`)
/// sideways; above unless below covers fewer of `drawn` (a side that leaves `bounds` covers
/// everything).
pub fn place(
    marker: (i32, i32),
    size: (i32, i32),
    gap: i32,
    leftward: bool,
    drawn: &[(i32, i32)],
    ((bx0, bx1), (by0, by1)): ((i32, i32), (i32, i32)),
) -> Placement {
    let (w, h) = size;
    let mut left = if leftward {
        marker.0 - gap - w
    } else {
        marker.0 + gap
    };
    // shifted along, not off the plot: a long label's end stays inside
    left -= (left + w - bx1).max(0);
    left += (bx0 - left).max(0);
    let covered = |top: i32| {
        if top < by0 || top + h > by1 {
            return usize::MAX;
        }
        drawn
            .iter()
            .filter(|&&(x, y)| {
                x >= left - 2 && x <= left + w + 2 && y >= top - 2 && y <= top + h + 2
            })
            .count()
    };
    let (above, below) = (marker.1 - gap - h, marker.1 + gap);
    let below = covered(below) < covered(above);
    Placement {
        left,
        top: if below { marker.1 + gap } else { above },
        below,
    }
}

/// `text` in lines no wider than `width` pixels (as `measure` gives a text's width), broken
/// after `: ` and `, ` (a part wider than `width` keeps its own line).
pub fn wrap(text: &str, width: i32, measure: impl Fn(&str) -> i32) -> Vec<String> {
    let mut parts = Vec::new();
    let mut rest = text;
    while let Some(i) = rest
        .find([':', ','])
        .filter(|&i| rest[i + 1..].starts_with(' '))
    {
        parts.push(&rest[..=i]);
        rest = &rest[i + 2..];
    }
    parts.push(rest);
    let mut lines: Vec<String> = Vec::new();
    for part in parts {
        match lines.last_mut() {
            Some(line) if measure(&format!("{line} {part}")) <= width => {
                line.push(' ');
                line.push_str(part);
            }
            _ => lines.push(part.to_string()),
        }
    }
    lines
}

/// The pixels along a polyline through `points`, at most `step` pixels apart, for
/// [`place`]'s count.
pub fn along(points: &[(i32, i32)], step: i32) -> Vec<(i32, i32)> {
    let mut out = Vec::new();
    for pair in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let n = ((x1 - x0).abs().max((y1 - y0).abs()) + step.max(1) - 1) / step.max(1);
        let n = n.max(1);
        for i in 0..n {
            out.push((x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n));
        }
    }
    out.extend(points.last());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A front falling to its last point from the upper left: the label to the left of the
    /// point, above it, would sit on the curve; below it covers nothing.
    #[test]
    fn a_label_goes_below_where_the_curve_is_above() {
        let curve = along(&[(100, 50), (300, 180), (400, 200)], 3);
        let panel = ((0, 500), (0, 300));
        let p = place((400, 200), (150, 13), 8, true, &curve, panel);
        assert_eq!(
            p,
            Placement {
                left: 242,
                top: 208,
                below: true
            }
        );
        // at the top of a falling curve, to the right: above is clear
        let q = place((100, 50), (150, 13), 8, false, &curve, panel);
        assert_eq!(
            q,
            Placement {
                left: 108,
                top: 29,
                below: false
            }
        );
        // with no room above inside the panel, below it goes, curve or not
        let r = place(
            (100, 50),
            (150, 13),
            8,
            false,
            &curve,
            ((0, 500), (40, 300)),
        );
        assert!(r.below, "{r:?}");
    }

    /// A label longer than the room beside its marker is shifted back inside the panel:
    /// from x 408 a 150-pixel label would end at 558, past the panel's 500.
    #[test]
    fn a_long_label_is_shifted_inside_the_panel() {
        let p = place((400, 100), (150, 13), 8, false, &[], ((0, 500), (0, 300)));
        assert_eq!(p.left, 350);
    }

    /// Lines break after a colon or a comma, as many parts a line as fit.
    #[test]
    fn a_long_label_wraps_at_its_commas() {
        let text = "fastest: h_p 80.00 um, L 12.47 mm, f 2.000 kHz";
        // one pixel a character
        let width = |t: &str| t.chars().count() as i32;
        assert_eq!(wrap(text, 100, width), [text]);
        assert_eq!(
            wrap(text, 26, width),
            ["fastest: h_p 80.00 um,", "L 12.47 mm, f 2.000 kHz"]
        );
        assert_eq!(wrap("no breaks here", 3, width), ["no breaks here"]);
    }

    #[test]
    fn a_polyline_is_sampled_to_its_end() {
        let pts = along(&[(0, 0), (10, 0)], 3);
        assert_eq!(pts.first(), Some(&(0, 0)));
        assert_eq!(pts.last(), Some(&(10, 0)));
        assert!(pts.windows(2).all(|w| w[1].0 - w[0].0 <= 3));
    }
}
