//! The limits of every setting, each named once, and [`SettingsError`], the error of a value
//! outside them. The problem-file reader, the command line and the studies all check through
//! these (via each settings struct's `validate()`), so a rule and its message live here only.

use std::fmt::Display;
use std::ops::RangeInclusive;

/// A setting out of its range: the key (as in problem files), its value and the rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` must be {rule}, got {value}")]
pub struct SettingsError {
    /// The setting's key (under `[simulation]` for the simulation's settings).
    pub key: &'static str,
    /// The value given.
    pub value: String,
    /// What it must be.
    pub rule: String,
}

impl SettingsError {
    /// `key`'s `value` breaks `rule`.
    pub fn new(key: &'static str, value: impl Display, rule: impl Into<String>) -> Self {
        SettingsError {
            key,
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// The message placed after the key: `must be RULE, got VALUE`.
    pub fn message(&self) -> String {
        format!("must be {}, got {}", self.rule, self.value)
    }
}

/// Friction coefficients lie in `(0, MAX_FRICTION)`.
pub const MAX_FRICTION: f64 = 10.0;
/// The most legs of a robot.
pub const MAX_LEGS: u32 = 1000;
/// The number of legs a robot may have.
pub const LEGS: RangeInclusive<u32> = 1..=MAX_LEGS;
/// The least `[constraints] friction_margin` (below it the robot would not move), and its
/// default.
pub const MIN_FRICTION_MARGIN: f64 = 1.0;
/// The least `[constraints] min_frequency_ratio` (eq. 34's stick condition), and its default.
pub const MIN_FREQUENCY_RATIO: f64 = 2.0;
/// The most cantilever modes.
pub const MAX_MODES: usize = 10;
/// The most periods of one run.
pub const MAX_CYCLES: usize = 1_000_000;
/// The most starting points of one optimisation.
pub const MAX_STARTS: usize = 100_000;
/// The most worker threads a run is given.
pub const MAX_THREADS: usize = 1024;
/// The most values of a sweep.
pub const MAX_STEPS: usize = 100_000;
/// The most frequencies of a frequency scan.
pub const MAX_SCAN_POINTS: usize = 10_000;
/// The most samples of `[tolerances]` one robustness figure takes.
pub const MAX_SAMPLES: usize = 4096;

/// The rule of a whole number from `low` to `high`.
pub fn whole_rule(low: impl Display, high: impl Display) -> String {
    format!("a whole number from {low} to {high}")
}

/// A whole number `value` of `key` in `low..=high`.
pub fn whole(
    key: &'static str,
    value: usize,
    low: usize,
    high: usize,
) -> Result<(), SettingsError> {
    if (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(SettingsError::new(key, value, whole_rule(low, high)))
    }
}

/// A friction coefficient `value` of `key`: in `(0, MAX_FRICTION)`.
pub fn friction(key: &'static str, value: f64) -> Result<(), SettingsError> {
    if value > 0.0 && value < MAX_FRICTION {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            value,
            format!("in (0, {MAX_FRICTION})"),
        ))
    }
}

/// A number of legs given as a real number (a sweep's value): whole, in [`LEGS`].
pub fn legs(value: f64) -> Result<u32, SettingsError> {
    let (low, high) = (*LEGS.start(), *LEGS.end());
    if value.fract() == 0.0 && (f64::from(low)..=f64::from(high)).contains(&value) {
        Ok(value as u32)
    } else {
        Err(SettingsError::new("legs", value, whole_rule(low, high)))
    }
}

/// A positive finite `value` of `key` (a tolerance, a step).
pub fn positive(key: &'static str, value: f64) -> Result<(), SettingsError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(SettingsError::new(key, value, "a positive finite number"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_is_open_at_both_ends() {
        // the rule is the open interval (0, 10): both ends are refused, inside is taken
        assert!(friction("f", 0.0).is_err());
        assert!(friction("f", MAX_FRICTION).is_err());
        assert!(friction("f", 9.99).is_ok());
        let e = friction("substrate.friction", 12.0).unwrap_err();
        assert_eq!(e.message(), "must be in (0, 10), got 12");
    }

    #[test]
    fn legs_are_whole_and_bounded() {
        assert_eq!(legs(6.0), Ok(6));
        assert!(legs(2.5).is_err());
        assert!(legs(0.0).is_err());
        assert_eq!(legs(1000.0), Ok(1000));
        assert!(legs(1001.0).is_err());
    }
}
