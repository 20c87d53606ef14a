//! Figure text: numbers with the micro sign (`µm`, where tables write `um`), and tick
//! labels with no more decimals than their axis needs (`400`, not `400.0`).

use crate::numbers;

/// A number with an SI prefix, as a figure writes it: `si(8e-5, "m")` is `"80.00 µm"`.
pub fn si(value: f64, unit: &str) -> String {
    let s = numbers::si(value, unit);
    match s.split_once(' ') {
        Some((number, rest)) if rest.starts_with('u') && rest != unit => {
            format!("{number} µ{}", &rest[1..])
        }
        _ => s,
    }
}

/// `x` in decimal, without trailing zeros: `0.1`, `0.3673`, `2`.
pub fn plain(x: f64) -> String {
    trimmed(format!("{x:.10}"))
}

/// A number's text without the zeros after its last significant decimal, and `-0` as `0`.
fn trimmed(t: String) -> String {
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" { "0".to_string() } else { t }
}

/// A tick label on an axis spanning `span`: the decimals that tell ticks a tenth of the
/// span apart, then no trailing zeros (`400`, `0.5`, `607.6`).
pub fn tick(x: f64, span: f64) -> String {
    let decimals = if span > 0.0 && span.is_finite() {
        (-(span / 10.0).log10()).ceil().clamp(0.0, 12.0) as usize
    } else {
        6
    };
    trimmed(format!("{x:.decimals$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn micro_is_the_micro_sign_and_the_rest_stays() {
        assert_eq!(si(8e-5, "m"), "80.00 µm");
        assert_eq!(si(2e3, "Hz"), "2.000 kHz");
        // a mass is shown in grams
        assert_eq!(si(5e-9, "kg"), "5.000 µg");
        // a unit that starts with u is not a prefix
        assert_eq!(si(5.0, "u"), "5.000 u");
    }

    #[test]
    fn ticks_carry_only_the_decimals_their_axis_needs() {
        // an axis of 0 to 1000: whole numbers
        assert_eq!(tick(400.0, 1000.0), "400");
        assert_eq!(tick(0.0, 1000.0), "0");
        assert_eq!(tick(1042.0, 1000.0), "1042");
        // 0.5 to 0.65: two decimals at most, trailing zeros dropped
        assert_eq!(tick(0.52, 0.15), "0.52");
        assert_eq!(tick(0.6, 0.15), "0.6");
        // 607.5 to 609 ms: one decimal where it tells ticks apart
        assert_eq!(tick(607.6, 1.5), "607.6");
        assert_eq!(tick(608.0, 1.5), "608");
        // rounding noise and negative zero
        assert_eq!(tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick(-0.0000001, 10.0), "0");
        assert_eq!(plain(0.1), "0.1");
        assert_eq!(plain(0.3673), "0.3673");
        assert_eq!(plain(2.0), "2");
    }
}
