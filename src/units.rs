//! Quantities with units: `"127 um"`, `"1.5 kHz"`, `"-171 pm/V"` into SI numbers.
//!
//! A unit is a product of symbols, each with an optional SI prefix and an optional integer
//! exponent, separated by `*`, `.` or `/` (everything after a `/` is in the denominator):
//! `kg/m^3`, `V/um`, `N/m^2`, `pC/N`. The parser tracks the dimension in the base
//! (metre, kilogram, second, volt) so that a quantity of the wrong kind is refused.

use std::fmt;

/// A physical dimension as exponents of metre, kilogram, second and volt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    /// metre
    pub m: i8,
    /// kilogram
    pub kg: i8,
    /// second
    pub s: i8,
    /// volt
    pub v: i8,
}

impl Dimension {
    const fn new(m: i8, kg: i8, s: i8, v: i8) -> Self {
        Dimension { m, kg, s, v }
    }
    /// A pure number.
    pub const DIMENSIONLESS: Dimension = Dimension::new(0, 0, 0, 0);
    /// A length, metre.
    pub const LENGTH: Dimension = Dimension::new(1, 0, 0, 0);
    /// A mass, kilogram.
    pub const MASS: Dimension = Dimension::new(0, 1, 0, 0);
    /// A frequency, hertz.
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1, 0);
    /// A voltage, volt.
    pub const VOLTAGE: Dimension = Dimension::new(0, 0, 0, 1);
    /// An electric field, volt per metre.
    pub const FIELD: Dimension = Dimension::new(-1, 0, 0, 1);
    /// A stress or elastic modulus, pascal.
    pub const MODULUS: Dimension = Dimension::new(-1, 1, -2, 0);
    /// A mass density, kilogram per cubic metre.
    pub const DENSITY: Dimension = Dimension::new(-3, 1, 0, 0);
    /// A piezoelectric strain coefficient, metre per volt (= coulomb per newton).
    pub const PIEZO_COEFFICIENT: Dimension = Dimension::new(1, 0, 0, -1);
    /// A speed, metre per second.
    pub const SPEED: Dimension = Dimension::new(1, 0, -1, 0);

    fn mul(self, o: Dimension, power: i8) -> Dimension {
        Dimension::new(
            self.m + o.m * power,
            self.kg + o.kg * power,
            self.s + o.s * power,
            self.v + o.v * power,
        )
    }

    /// The SI unit written for this dimension, as used in messages and CSV headers.
    pub fn si_unit(self) -> &'static str {
        match self {
            d if d == Self::DIMENSIONLESS => "1",
            d if d == Self::LENGTH => "m",
            d if d == Self::MASS => "kg",
            d if d == Self::FREQUENCY => "Hz",
            d if d == Self::VOLTAGE => "V",
            d if d == Self::FIELD => "V/m",
            d if d == Self::MODULUS => "Pa",
            d if d == Self::DENSITY => "kg/m^3",
            d if d == Self::PIEZO_COEFFICIENT => "m/V",
            d if d == Self::SPEED => "m/s",
            _ => "SI",
        }
    }

    /// What a quantity of this dimension is called, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            d if d == Self::DIMENSIONLESS => "a pure number",
            d if d == Self::LENGTH => "a length",
            d if d == Self::MASS => "a mass",
            d if d == Self::FREQUENCY => "a frequency",
            d if d == Self::VOLTAGE => "a voltage",
            d if d == Self::FIELD => "an electric field",
            d if d == Self::MODULUS => "an elastic modulus",
            d if d == Self::DENSITY => "a density",
            d if d == Self::PIEZO_COEFFICIENT => "a piezoelectric coefficient",
            d if d == Self::SPEED => "a speed",
            _ => "a quantity of another kind",
        }
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.describe(), self.si_unit())
    }
}

/// Why a quantity string could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// No number at the start of the string.
    #[error("`{0}` does not start with a number")]
    NoNumber(String),
    /// The number is NaN or infinite.
    #[error("`{0}` is not a finite number")]
    NotFinite(String),
    /// A unit symbol that is not known.
    #[error(
        "unknown unit `{unit}` in `{text}` (known: m, g, s, Hz, V, Pa, N, C, mil with SI prefixes p n u µ m c k M G)"
    )]
    UnknownUnit {
        /// the symbol
        unit: String,
        /// the whole text
        text: String,
    },
    /// The unit has the wrong dimension.
    #[error("`{text}` is {found}, expected {expected}")]
    WrongDimension {
        /// the whole text
        text: String,
        /// what it is
        found: Dimension,
        /// what it should be
        expected: Dimension,
    },
}

/// A unit symbol: its scale to SI and its dimension.
fn symbol(sym: &str) -> Option<(f64, Dimension)> {
    Some(match sym {
        "m" => (1.0, Dimension::LENGTH),
        "g" => (1e-3, Dimension::MASS),
        "s" => (1.0, Dimension::new(0, 0, 1, 0)),
        "Hz" => (1.0, Dimension::FREQUENCY),
        "V" => (1.0, Dimension::VOLTAGE),
        "Pa" => (1.0, Dimension::MODULUS),
        "N" => (1.0, Dimension::new(1, 1, -2, 0)),
        // coulomb = joule per volt = kg m^2 s^-2 V^-1
        "C" => (1.0, Dimension::new(2, 1, -2, -1)),
        // the thousandth of an inch of piezo datasheets (V/mil)
        "mil" => (25.4e-6, Dimension::LENGTH),
        _ => return None,
    })
}

fn prefix(p: &str) -> Option<f64> {
    Some(match p {
        "p" => 1e-12,
        "n" => 1e-9,
        "u" | "µ" | "μ" => 1e-6,
        "m" => 1e-3,
        "c" => 1e-2,
        "k" => 1e3,
        "M" => 1e6,
        "G" => 1e9,
        _ => return None,
    })
}

/// A prefixed symbol such as `um`, `kHz`, `GPa`; a whole symbol wins over a prefix
/// (`m` is metre, `mil` is mil).
fn prefixed_symbol(token: &str) -> Option<(f64, Dimension)> {
    if let Some(s) = symbol(token) {
        return Some(s);
    }
    let first = token.chars().next()?;
    let rest = &token[first.len_utf8()..];
    let p = prefix(&token[..first.len_utf8()])?;
    let (scale, dim) = symbol(rest)?;
    Some((p * scale, dim))
}

/// Parses a unit expression into its scale to SI and its dimension. An empty unit is a pure
/// number.
pub fn parse_unit(unit: &str, text: &str) -> Result<(f64, Dimension), UnitError> {
    let unknown = |u: &str| UnitError::UnknownUnit {
        unit: u.to_string(),
        text: text.to_string(),
    };
    let mut scale = 1.0;
    let mut dim = Dimension::DIMENSIONLESS;
    let unit = unit.trim();
    if unit.is_empty() {
        return Ok((scale, dim));
    }
    let mut sign: i8 = 1;
    let mut token = String::new();
    let mut flush = |token: &mut String, sign: i8| -> Result<(), UnitError> {
        let t = token.trim();
        if t.is_empty() {
            return Err(unknown(unit));
        }
        // `m^3`, or `m3` (no symbol ends in a digit)
        let digits = t.trim_end_matches(|c: char| c.is_ascii_digit());
        let (sym, exp) = match t.split_once('^') {
            Some((s, e)) => (s, e.parse::<i8>().map_err(|_| unknown(t))?),
            None if digits.len() < t.len() && !digits.is_empty() => (
                digits,
                t[digits.len()..].parse::<i8>().map_err(|_| unknown(t))?,
            ),
            None => (t, 1),
        };
        if !(-4..=4).contains(&exp) {
            return Err(unknown(t));
        }
        let (s, d) = prefixed_symbol(sym).ok_or_else(|| unknown(sym))?;
        let power = exp * sign;
        scale *= s.powi(i32::from(power));
        dim = dim.mul(d, power);
        token.clear();
        Ok(())
    };
    // whether a factor stands before the next operator
    let mut factor = false;
    for c in unit.chars() {
        let operator = matches!(c, '/' | '*' | '.' | '·');
        if operator || c.is_whitespace() {
            if !token.is_empty() {
                flush(&mut token, sign)?;
                factor = true;
            }
            if operator {
                if !factor {
                    return Err(unknown(unit));
                }
                factor = false;
                if c == '/' {
                    sign = -1;
                }
            }
        } else {
            token.push(c);
        }
    }
    flush(&mut token, sign)?;
    Ok((scale, dim))
}

/// The number and the unit of a quantity's text: `("127", "um")` of `"127 um"` or `"127um"`
/// (the unit trimmed; either may be empty).
pub fn split_quantity(text: &str) -> (&str, &str) {
    let t = text.trim();
    let split = t
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && t[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|n| n.is_ascii_digit() || n == '-' || n == '+')))
        })
        .map_or(t.len(), |(i, _)| i);
    let (number, unit) = t.split_at(split);
    (number, unit.trim())
}

/// Parses `"127 um"` (or `"127um"`) into a value in SI units, checking its dimension.
pub fn parse_quantity(text: &str, expected: Dimension) -> Result<f64, UnitError> {
    let t = text.trim();
    let (number, unit) = split_quantity(t);
    let lower = t.to_ascii_lowercase();
    if lower.starts_with("nan") || lower.contains("inf") {
        return Err(UnitError::NotFinite(text.to_string()));
    }
    let value: f64 = number
        .parse()
        .map_err(|_| UnitError::NoNumber(text.to_string()))?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite(text.to_string()));
    }
    let (scale, dim) = parse_unit(unit, text)?;
    if dim != expected {
        return Err(UnitError::WrongDimension {
            text: text.to_string(),
            found: dim,
            expected,
        });
    }
    let si = value * scale;
    if !si.is_finite() {
        return Err(UnitError::NotFinite(text.to_string()));
    }
    Ok(si)
}

/// A value from the command line: a quantity with its unit (`"3 mm"`), or a plain number in
/// SI units (`"0.003"`), as a plain number in a problem file is.
pub fn parse_value(text: &str, expected: Dimension) -> Result<f64, UnitError> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => parse_quantity(text, expected),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn the_units_of_problem_files() {
        let cases = [
            ("127 um", Dimension::LENGTH, 127e-6),
            ("127µm", Dimension::LENGTH, 127e-6),
            ("2 g", Dimension::MASS, 2e-3),
            ("1.5 kHz", Dimension::FREQUENCY, 1500.0),
            ("150 V", Dimension::VOLTAGE, 150.0),
            ("0.5 V/um", Dimension::FIELD, 5e5),
            ("1.2 kV/mm", Dimension::FIELD, 1.2e6),
            ("61 GPa", Dimension::MODULUS, 61e9),
            ("7750 kg/m^3", Dimension::DENSITY, 7750.0),
            ("7.75 g/cm^3", Dimension::DENSITY, 7750.0),
            ("-171 pm/V", Dimension::PIEZO_COEFFICIENT, -171e-12),
            ("-171 pC/N", Dimension::PIEZO_COEFFICIENT, -171e-12),
            ("200 N/m^2", Dimension::MODULUS, 200.0),
            ("10 V/mil", Dimension::FIELD, 10.0 / 25.4e-6),
            ("1e-3 m", Dimension::LENGTH, 1e-3),
            ("0.3", Dimension::DIMENSIONLESS, 0.3),
            ("7750 kg/m3", Dimension::DENSITY, 7750.0),
            ("0.5 V / um", Dimension::FIELD, 5e5),
        ];
        for (text, dim, si) in cases {
            let got = parse_quantity(text, dim).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(close(got, si), "{text}: {got} != {si}");
        }
    }

    #[test]
    fn a_plain_number_on_the_command_line_is_si() {
        assert!(close(parse_value("3", Dimension::LENGTH).expect("3"), 3.0));
        assert!(close(
            parse_value(" 1e-3 ", Dimension::LENGTH).expect("1e-3"),
            1e-3
        ));
        assert!(close(
            parse_value("3 mm", Dimension::LENGTH).expect("3 mm"),
            3e-3
        ));
        assert!(parse_value("3 g", Dimension::LENGTH).is_err());
        assert!(parse_value("inf", Dimension::LENGTH).is_err());
        assert!(parse_value("NaN", Dimension::LENGTH).is_err());
    }

    #[test]
    fn wrong_dimension_and_unknown_units_are_refused() {
        assert!(matches!(
            parse_quantity("2 mm", Dimension::MASS),
            Err(UnitError::WrongDimension { .. })
        ));
        assert!(matches!(
            parse_quantity("2 furlong", Dimension::LENGTH),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("NaN m", Dimension::LENGTH),
            Err(UnitError::NotFinite(_))
        ));
        assert!(matches!(
            parse_quantity("inf Hz", Dimension::FREQUENCY),
            Err(UnitError::NotFinite(_))
        ));
        assert!(matches!(
            parse_quantity("um", Dimension::LENGTH),
            Err(UnitError::NoNumber(_))
        ));
        assert!(parse_quantity("1e400 m", Dimension::LENGTH).is_err());
    }
}
