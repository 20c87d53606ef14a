//! Magnitudes no stick-slip microrobot has: a bare number in a file is SI, so `leg_length =
//! 10` is a 10 m leg, and a prefix slip (`"127 mm"` for `"127 um"`) is a thousand times off.
//! Values past these limits are legal but warned about, in the unit they were written in,
//! with the range designers use and, where one prefix away lands in it, the value meant.
//! The limits live here only.

use toml::{Spanned, Value};

use super::Location;
use super::raw::RawVariables;
use crate::model::Variable;
use crate::units::{Dimension, parse_quantity, split_quantity};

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

/// Each design variable in words, and the range its values usually take in a microrobot's
/// leg (a warning quotes it; every value in it is well inside [`LARGEST`] and
/// [`THINNEST_LAYER`]).
pub const TYPICAL: [(Variable, &str, &str, &str); 7] = [
    (Variable::PiezoThickness, "piezo thickness", "20 um", "2 mm"),
    (Variable::MetalThickness, "metal thickness", "10 um", "2 mm"),
    (Variable::LegLength, "leg length", "1 mm", "50 mm"),
    (Variable::LegWidth, "leg width", "100 um", "10 mm"),
    (Variable::Voltage, "voltage", "1 V", "1 kV"),
    (Variable::Frequency, "frequency", "10 Hz", "100 kHz"),
    (Variable::BodyMass, "body mass", "10 mg", "100 g"),
];

/// The SI prefixes a suggestion may swap in, by power of ten (micro as `u`, as messages
/// write it).
const PREFIXES: [(&str, i32); 8] = [
    ("p", -12),
    ("n", -9),
    ("u", -6),
    ("m", -3),
    ("", 0),
    ("k", 3),
    ("M", 6),
    ("G", 9),
];

/// The symbol a dimension's prefixes go on, and its size in SI (`g` is 1e-3 kg).
fn base_unit(dim: Dimension) -> Option<(&'static str, f64)> {
    match dim {
        d if d == Dimension::LENGTH => Some(("m", 1.0)),
        d if d == Dimension::MASS => Some(("g", 1e-3)),
        d if d == Dimension::FREQUENCY => Some(("Hz", 1.0)),
        d if d == Dimension::VOLTAGE => Some(("V", 1.0)),
        _ => None,
    }
}

/// Whether `x` (SI) of `v` is past [`LARGEST`] or [`THINNEST_LAYER`].
fn implausible(v: Variable, x: f64) -> bool {
    let largest = LARGEST
        .iter()
        .find(|(w, _)| *w == v)
        .map_or(f64::INFINITY, |l| l.1);
    let layer = matches!(v, Variable::PiezoThickness | Variable::MetalThickness);
    x > largest || (layer && x > 0.0 && x < THINNEST_LAYER)
}

/// A value as the file writes it: its number's text, and its unit (`None` for a bare
/// number, which is SI).
struct Written {
    number: String,
    unit: Option<String>,
}

impl Written {
    fn of(value: &Value) -> Option<Written> {
        let (number, unit) = match value {
            Value::Integer(i) => (i.to_string(), None),
            Value::Float(f) => (f.to_string(), None),
            Value::String(s) => {
                let (number, unit) = split_quantity(s);
                (number.to_string(), Some(unit.to_string()))
            }
            _ => return None,
        };
        Some(Written { number, unit })
    }

    /// The value as found: `127 mm`, or a bare number in its SI unit (`127 m`).
    fn shown(&self, dim: Dimension) -> String {
        let unit = self.unit.as_deref().unwrap_or(dim.si_unit());
        format!("{} {unit}", self.number)
    }

    /// The power of ten of the written unit's prefix on `base` (a bare number's SI unit:
    /// 3 for `kg`), if it is one of [`PREFIXES`] (or `µ`).
    fn exponent(&self, dim: Dimension, base: &str) -> Option<i32> {
        let unit = self.unit.as_deref().unwrap_or(dim.si_unit());
        let prefix = unit.strip_suffix(base)?.replace(['µ', 'μ'], "u");
        PREFIXES.iter().find(|p| p.0 == prefix).map(|p| p.1)
    }

    /// The same number under the prefix nearest the written one that lands in `[low, high]`
    /// (SI), as text (`127 um`).
    fn meant(&self, dim: Dimension, (low, high): (f64, f64)) -> Option<String> {
        let (base, size) = base_unit(dim)?;
        let written = self.exponent(dim, base)?;
        let number: f64 = self.number.parse().ok()?;
        PREFIXES
            .iter()
            .filter(|p| p.1 != written)
            .filter(|p| (low..=high).contains(&(number * 10f64.powi(p.1) * size)))
            .min_by_key(|p| (p.1 - written).abs())
            .map(|p| format!("{} {}{base}", self.number, p.0))
    }
}

/// The warning on `value` (`x` in SI) of `v` at `key` on `line`, if it is implausible.
fn warning(key: &str, line: usize, v: Variable, value: &Value, x: f64) -> Option<String> {
    if !implausible(v, x) {
        return None;
    }
    let (_, words, low, high) = TYPICAL.iter().find(|t| t.0 == v)?;
    let dim = v.dimension();
    let written = Written::of(value)?;
    let range = (
        parse_quantity(low, dim).ok()?,
        parse_quantity(high, dim).ok()?,
    );
    let mut s = format!(
        "warning: {key} (line {line}): {} is an unusual {words}: {low} to {high} is typical",
        written.shown(dim)
    );
    let meant = written.meant(dim, range);
    match (&written.unit, meant) {
        (Some(_), Some(m)) => s.push_str(&format!("; did you mean {m}?")),
        (None, Some(m)) => s.push_str(&format!("; a plain number is SI: did you mean \"{m}\"?")),
        (None, None) => s.push_str("; a plain number is SI"),
        (Some(_), None) => {}
    }
    Some(s)
}

/// The warnings on the values of `[design]` and `[bounds]` (each end of a range) past
/// [`LARGEST`] or [`THINNEST_LAYER`], in the file's order of tables, once each.
pub(super) fn warnings(
    source: &str,
    tables: [(&str, Option<&Spanned<RawVariables>>); 2],
) -> Vec<String> {
    let mut out = Vec::new();
    for (table, raw) in tables {
        let Some(raw) = raw else { continue };
        for (v, entry) in Variable::ALL.into_iter().zip(raw.get_ref().entries()) {
            let Some(item) = entry else { continue };
            let key = format!("{table}.{}", v.key());
            let line = Location::of_offset(source, item.span().start).line;
            let values = match item.get_ref() {
                Value::Array(a) => a.iter().rev().collect(),
                one => vec![one],
            };
            let dim = v.dimension();
            let of = |value: &Value| {
                let x = match value {
                    Value::Integer(i) => *i as f64,
                    Value::Float(f) => *f,
                    Value::String(s) => parse_quantity(s, dim).ok()?,
                    _ => return None,
                };
                warning(&key, line, v, value, x)
            };
            // a range warns on its high end, else its low end: one warning a key
            out.extend(values.into_iter().find_map(of));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(key: &str, v: Variable, value: Value) -> Option<String> {
        let x = match &value {
            Value::String(s) => parse_quantity(s, v.dimension()).expect("a quantity"),
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            _ => unreachable!(),
        };
        warning(key, 7, v, &value, x)
    }

    /// A prefix slip is shown as written, with the typical range and the value one prefix
    /// away that lands in it: 127 mm is past the 5 mm limit, 127 um is in 20 um to 2 mm.
    #[test]
    fn a_prefix_slip_is_shown_as_written_with_the_value_meant() {
        let w = shown(
            "design.piezo_thickness",
            Variable::PiezoThickness,
            Value::String("127 mm".into()),
        );
        assert_eq!(
            w.as_deref(),
            Some(
                "warning: design.piezo_thickness (line 7): 127 mm is an unusual piezo thickness: \
                 20 um to 2 mm is typical; did you mean 127 um?"
            )
        );
        // under 1 um, one prefix up: 0.127 um meant as 0.127 mm (127 um)
        let thin = shown(
            "design.piezo_thickness",
            Variable::PiezoThickness,
            Value::String("0.127um".into()),
        );
        assert!(thin.is_some_and(|w| w.ends_with("0.127 um is an unusual piezo thickness: 20 um to 2 mm is typical; did you mean 0.127 mm?")));
        // 2 MHz is past 1 MHz; 2 kHz is in 10 Hz to 100 kHz
        let fast = shown(
            "bounds.frequency",
            Variable::Frequency,
            Value::String("2 MHz".into()),
        );
        assert!(fast.is_some_and(|w| w.ends_with("did you mean 2 kHz?")));
    }

    /// A bare number is SI: shown in the SI unit, and the string meant suggested.
    #[test]
    fn a_bare_number_is_shown_in_si_with_the_string_meant() {
        // 127 m of piezo; 127 um is typical
        let w = shown(
            "design.piezo_thickness",
            Variable::PiezoThickness,
            Value::Integer(127),
        );
        assert!(
            w.as_deref().is_some_and(|w| w.ends_with(
                "127 m is an unusual piezo thickness: 20 um to 2 mm is typical; a plain number is SI: did you mean \"127 um\"?"
            )),
            "{w:?}"
        );
        // a bare mass is in kg: 2 kg of body, 2 g meant
        let m = shown("design.body_mass", Variable::BodyMass, Value::Integer(2));
        assert!(
            m.is_some_and(|w| w.contains("2 kg is an unusual body mass")
                && w.ends_with("did you mean \"2 g\"?"))
        );
    }

    /// A value with no prefix away in the typical range gets the range alone; plausible
    /// values get nothing.
    #[test]
    fn no_suggestion_without_a_prefix_that_fits_and_no_warning_when_plausible() {
        // 6 mm: 6 um is below 20 um; nothing else fits
        let w = shown(
            "design.piezo_thickness",
            Variable::PiezoThickness,
            Value::String("6 mm".into()),
        );
        assert!(w.is_some_and(|w| w.ends_with("20 um to 2 mm is typical")));
        let ok = shown(
            "design.piezo_thickness",
            Variable::PiezoThickness,
            Value::String("127 um".into()),
        );
        assert_eq!(ok, None);
    }

    /// Every typical range lies inside the plausible limits, so no typical value warns.
    #[test]
    fn the_typical_ranges_are_plausible() {
        for (v, _, low, high) in TYPICAL {
            for end in [low, high] {
                let x = parse_quantity(end, v.dimension()).expect("a quantity");
                assert!(!implausible(v, x), "{v:?} {end}");
            }
        }
    }
}
