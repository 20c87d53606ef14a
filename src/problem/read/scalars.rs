//! Single values of a problem file: numbers with units, whole numbers, strings, booleans and
//! pairs, each checked once here (finite, of a sign, in a range) with an error on its line.

use toml::Value;

use super::Reader;
use crate::problem::ProblemError;
use crate::problem::limits;
use crate::problem::raw::Item;
use crate::units::{Dimension, parse_quantity};

/// The TOML type of `v`, as error messages name it.
pub(super) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// The sign a number must have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Sign {
    /// Above zero (a length, a modulus).
    Positive,
    /// Either sign but not zero (`d31`, negative for PZT).
    Nonzero,
}

impl Sign {
    fn holds(self, x: f64) -> bool {
        match self {
            Sign::Positive => x > 0.0,
            Sign::Nonzero => x != 0.0,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Sign::Positive => "positive",
            Sign::Nonzero => "nonzero",
        }
    }
}

impl Reader<'_> {
    /// A number from a TOML value: a plain number is SI, a string carries its unit.
    pub(super) fn value_quantity(
        &self,
        v: &Value,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            Value::String(s) => {
                parse_quantity(s, dim).map_err(|e| self.err(item, key, e.to_string()))?
            }
            other => {
                return Err(self.err(
                    item,
                    key,
                    format!(
                        "expected {} as a number or a string with a unit, found {}",
                        dim,
                        type_name(other)
                    ),
                ));
            }
        };
        if !x.is_finite() {
            return Err(self.err(item, key, format!("{x} is not a finite number")));
        }
        Ok(x)
    }

    /// The number of `item` in dimension `dim`.
    pub(super) fn quantity(
        &self,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        self.value_quantity(item.get_ref(), item, key, dim)
    }

    /// The number of `item` in dimension `dim`, of sign `sign`.
    pub(super) fn signed(
        &self,
        item: &Item,
        key: &str,
        dim: Dimension,
        sign: Sign,
    ) -> Result<f64, ProblemError> {
        let x = self.quantity(item, key, dim)?;
        if !sign.holds(x) {
            return Err(self.err(
                item,
                key,
                format!("must be {}, got {x} {}", sign.name(), dim.si_unit()),
            ));
        }
        Ok(x)
    }

    /// The positive number of `item` in dimension `dim`.
    pub(super) fn positive(
        &self,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        self.signed(item, key, dim, Sign::Positive)
    }

    /// A pure number at `key`, if given, that `ok` accepts; otherwise the error says `rule`
    /// and the value (`{rule}, got {x}`).
    pub(super) fn pure_number(
        &self,
        item: Option<&Item>,
        key: &str,
        ok: impl Fn(f64) -> bool,
        rule: &str,
    ) -> Result<Option<f64>, ProblemError> {
        let Some(item) = item else { return Ok(None) };
        let x = self.quantity(item, key, Dimension::DIMENSIONLESS)?;
        if ok(x) {
            Ok(Some(x))
        } else {
            Err(self.err(item, key, format!("{rule}, got {x}")))
        }
    }

    /// A whole number from `low` to `high`.
    pub(super) fn integer(
        &self,
        item: &Item,
        key: &str,
        low: i64,
        high: i64,
    ) -> Result<i64, ProblemError> {
        match item.get_ref() {
            Value::Integer(i) if (low..=high).contains(i) => Ok(*i),
            Value::Integer(i) => Err(self.err(
                item,
                key,
                format!("must be {}, got {i}", limits::whole_rule(low, high)),
            )),
            other => Err(self.err(
                item,
                key,
                format!("expected a whole number, found {}", type_name(other)),
            )),
        }
    }

    pub(super) fn string<'v>(&self, item: &'v Item, key: &str) -> Result<&'v str, ProblemError> {
        match item.get_ref() {
            Value::String(s) => Ok(s),
            other => Err(self.err(
                item,
                key,
                format!("expected a string, found {}", type_name(other)),
            )),
        }
    }

    pub(super) fn boolean(&self, item: &Item, key: &str) -> Result<bool, ProblemError> {
        match item.get_ref() {
            Value::Boolean(b) => Ok(*b),
            other => Err(self.err(
                item,
                key,
                format!("expected true or false, found {}", type_name(other)),
            )),
        }
    }

    /// Two numbers of dimension `dim` (`[a, b]`) at `key`.
    pub(super) fn pair(
        &self,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<[f64; 2], ProblemError> {
        match item.get_ref() {
            Value::Array(a) if a.len() == 2 => Ok([
                self.value_quantity(&a[0], item, key, dim)?,
                self.value_quantity(&a[1], item, key, dim)?,
            ]),
            other => Err(self.err(
                item,
                key,
                format!("expected two values [a, b], found {}", type_name(other)),
            )),
        }
    }
}
