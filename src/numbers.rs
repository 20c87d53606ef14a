//! Numbers for people: SI prefixes to a chosen number of significant digits, for the
//! reports and for the messages of every layer.

/// A number with an SI prefix: `si(1.27e-4, "m")` is `"127 um"`.
pub fn si(value: f64, unit: &str) -> String {
    si_digits(value, unit, 4)
}

/// Decimals that show `x` to `significant` digits (one fewer where rounding reaches the
/// next power of ten: 99.996 to four digits is `100.0`).
pub(crate) fn decimals(x: f64, significant: usize) -> usize {
    let magnitude = x.abs().log10().floor() as i64;
    let d = (significant as i64 - 1 - magnitude).max(0) as usize;
    let rounded: f64 = format!("{:.d$}", x.abs()).parse().unwrap_or(x.abs());
    if d > 0 && rounded >= 10f64.powi(magnitude as i32 + 1) {
        d - 1
    } else {
        d
    }
}

/// [`si`] to `significant` digits.
pub fn si_digits(value: f64, unit: &str, significant: usize) -> String {
    if !value.is_finite() {
        return format!("{value} {unit}");
    }
    if value == 0.0 {
        return format!("0 {unit}");
    }
    // kilograms are shown in grams and milligrams.
    let (value, unit) = if unit == "kg" {
        (value * 1e3, "g")
    } else {
        (value, unit)
    };
    const PREFIXES: [(f64, &str); 9] = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "u"),
        (1e-9, "n"),
        (1e-12, "p"),
        (1e-15, "f"),
    ];
    let mag = value.abs();
    let (scale, p) = PREFIXES
        .iter()
        .copied()
        .find(|(s, _)| mag >= *s * 0.9995)
        .unwrap_or((1e-15, "f"));
    let x = value / scale;
    let digits = decimals(x, significant);
    format!("{x:.digits$} {p}{unit}")
}
