//! A polyline's runs between its sharp turns. plotters joins a thick polyline's segments
//! with mitres, and at a turn sharper than a right angle (a sawtooth's jump) the mitre
//! spikes far out of the panel (plotters-rs/plotters#549); drawn as runs that meet at such
//! turns, the line keeps its smooth joins everywhere else.

/// The runs of `pts`, each ending where the next starts, split at every turn sharper than a
/// right angle as drawn (`scale` is the pixels of one unit of x and of y).
pub fn runs(pts: &[(f64, f64)], (sx, sy): (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in pts.iter().enumerate() {
        run.push(p);
        let turn = pts
            .get(i.wrapping_sub(1))
            .zip(pts.get(i + 1))
            .is_some_and(|(a, b)| {
                let (u, v) = (
                    ((p.0 - a.0) * sx, (p.1 - a.1) * sy),
                    ((b.0 - p.0) * sx, (b.1 - p.1) * sy),
                );
                u.0 * v.0 + u.1 * v.1 < 0.0
            });
        if turn && i > 0 {
            out.push(std::mem::replace(&mut run, vec![p]));
        }
    }
    if run.len() > 1 || out.is_empty() {
        out.push(run);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sawtooth down to (1, -1), up to (1, 1), down again: it turns back at (1, -1) and at
    /// (1, 1), so three runs; a gentle bend stays one run.
    #[test]
    fn a_sawtooth_splits_at_its_jumps() {
        let saw = [(0.0, 0.0), (1.0, -1.0), (1.0, 1.0), (2.0, 0.0)];
        assert_eq!(
            runs(&saw, (1.0, 1.0)),
            [
                vec![(0.0, 0.0), (1.0, -1.0)],
                vec![(1.0, -1.0), (1.0, 1.0)],
                vec![(1.0, 1.0), (2.0, 0.0)],
            ]
        );
        let bend = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.5)];
        assert_eq!(runs(&bend, (1.0, 1.0)), [bend.to_vec()]);
        // the turn is measured as drawn: a step of (1, -1) then (0.1, 51) turns back in the
        // data's units, but with x drawn 100 times wider it bends less than a right angle
        let steep = [(0.0, 0.0), (1.0, -1.0), (1.1, 50.0)];
        assert_eq!(runs(&steep, (1.0, 1.0)).len(), 2);
        assert_eq!(runs(&steep, (100.0, 1.0)).len(), 1);
    }
}
