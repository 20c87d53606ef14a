//! Magnitudes no stick-slip microrobot has: a bare number in a file is SI, so `leg_length =
//! 10` is a 10 m leg. Values past these limits are legal but warned about; the limits live
//! here only.

use super::Problem;
use crate::model::Variable;

/// The largest plausible value of each design variable, SI, with the reason: a leg over
/// 20 cm, a layer over 5 mm, a body over 1 kg, a drive over 10 kV or 1 MHz.
pub const LARGEST: [(Variable, f64); 7] = [
    (Variable::PiezoThickness, 5e-3),
    (Variable::MetalThickness, 5e-3),
    (Variable::LegLength, 0.2),
    (Variable::LegWidth, 0.05),
    (Variable::Voltage, 1e4),
    (Variable::Frequency, 1e6),
    (Variable::BodyMass, 1.0),
];

/// The smallest plausible layer: a piezo or metal layer under 1 um (a bare `127` meant as
/// um would be 127 m; `1.27e-7` meant as m is 0.127 um).
pub const THINNEST_LAYER: f64 = 1e-6;

/// A warning for one value of `key`, if it is past a limit.
fn warning(key: &str, v: Variable, x: f64) -> Option<String> {
    let largest = LARGEST
        .iter()
        .find(|(w, _)| *w == v)
        .map_or(f64::INFINITY, |l| l.1);
    let unit = v.dimension().si_unit();
    let layer = matches!(v, Variable::PiezoThickness | Variable::MetalThickness);
    if x > largest {
        Some(format!(
            "warning: {key} = {x} {unit} is more than any microrobot's ({largest} {unit}); a plain number is SI: did you mean a string with a unit (\"10 mm\")?"
        ))
    } else if layer && x > 0.0 && x < THINNEST_LAYER {
        Some(format!(
            "warning: {key} = {x} {unit} is thinner than any layer ({THINNEST_LAYER} {unit})"
        ))
    } else {
        None
    }
}

impl Problem {
    /// Warnings on the `[design]` and `[bounds]` values past [`LARGEST`] or
    /// [`THINNEST_LAYER`].
    pub fn magnitude_warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        for v in Variable::ALL {
            if let Some(d) = &self.design {
                out.extend(warning(&format!("design.{}", v.key()), v, d.get(v)));
            }
            if let Some(r) = self.bounds.as_ref().and_then(|b| b.get(v)) {
                let key = format!("bounds.{}", v.key());
                out.extend(warning(&key, v, r.high).or_else(|| warning(&key, v, r.low)));
            }
        }
        out.dedup();
        out
    }
}
