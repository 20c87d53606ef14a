//! The exact steps of a phase: short enough against its fastest mode that no event is
//! stepped over, and few enough to run; a design that needs more is refused with the value
//! that makes it so.

use std::f64::consts::PI;
use std::fmt;

use crate::numbers::si;

/// The most exact steps a half-period may take.
pub const MAX_STEPS_PER_HALF: f64 = 2e5;

/// Below this ratio of the drive frequency to the leg's natural frequency, the drive is
/// what makes a simulation too long (stick-slip drives run at `f >= 2 f0`); above it, the
/// number of modes is.
const SLOW_DRIVE: f64 = 0.5;

/// A phase whose fastest mode needs more exact steps than [`MAX_STEPS_PER_HALF`].
#[derive(Debug, Clone, PartialEq)]
pub struct TooStiff {
    /// `stick` or `slip`.
    pub phase: &'static str,
    /// The steps a half-period would take.
    pub steps: f64,
    /// The drive frequency `f`, Hz.
    pub frequency: f64,
    /// The leg's natural frequency `f0` (eq. 30), Hz.
    pub natural_frequency: f64,
    /// The piezo thickness and the leg length, m: the design values that set `f0`.
    pub leg: (f64, f64),
    /// The modes simulated.
    pub modes: usize,
}

impl fmt::Display for TooStiff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let need = format!(
            "the {} phase's fastest mode needs {:.0} steps per half-period (at most {MAX_STEPS_PER_HALF:.0})",
            self.phase, self.steps
        );
        let ratio = self.frequency / self.natural_frequency;
        if ratio < SLOW_DRIVE {
            write!(
                f,
                "the drive frequency {} is {ratio:.3e} of the leg's natural frequency f0 = {} \
                 (piezo thickness {}, leg length {}): {need}; a stick-slip drive runs at f >= 2 f0",
                si(self.frequency, "Hz"),
                si(self.natural_frequency, "Hz"),
                si(self.leg.0, "m"),
                si(self.leg.1, "m"),
            )
        } else {
            write!(f, "{need} with {} modes: use fewer modes", self.modes)
        }
    }
}

impl std::error::Error for TooStiff {}

/// The exact step of a half-period `half` (s) against a phase's fastest mode `w` (rad/s):
/// `per_cycle` steps a cycle of that mode, at least `least` a half-period. `Err` holds the
/// steps it would take.
pub fn exact_step(half: f64, w: f64, per_cycle: f64, least: usize) -> Result<f64, f64> {
    let n = (half * w / (2.0 * PI) * per_cycle).ceil().max(least as f64);
    if n.is_nan() || n > MAX_STEPS_PER_HALF {
        Err(n)
    } else {
        Ok(half / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stiff(frequency: f64) -> TooStiff {
        TooStiff {
            phase: "stick",
            steps: 317_043.0,
            frequency,
            natural_frequency: 813.1e3,
            leg: (127e-3, 10e-3),
            modes: 3,
        }
    }

    /// A drive far below the leg's natural frequency is named, with the values that set it.
    #[test]
    fn a_slow_drive_names_the_frequency_and_the_leg() {
        let shown = stiff(400.0).to_string();
        // 400 / 813.1e3 = 4.919e-4
        assert!(
            shown.starts_with(
                "the drive frequency 400.0 Hz is 4.919e-4 of the leg's natural frequency f0 = 813.1 kHz \
                 (piezo thickness 127.0 mm, leg length 10.00 mm)"
            ),
            "{shown}"
        );
        assert!(shown.contains("317043 steps per half-period (at most 200000)"));
        assert!(!shown.contains("fewer modes"), "{shown}");
    }

    /// A drive at a stick-slip frequency that still needs too many steps blames the modes.
    #[test]
    fn a_fast_drive_blames_the_modes() {
        let shown = stiff(2.0 * 813.1e3).to_string();
        assert!(shown.ends_with("with 3 modes: use fewer modes"), "{shown}");
    }

    /// Steps are a cycle of the fastest mode in `per_cycle` parts, never fewer than `least`.
    #[test]
    fn steps_follow_the_fastest_mode() {
        // half 1 ms, mode 1 kHz: one cycle a half-period, 20.5 parts of it round up to 21
        let w = 2.0 * PI * 1e3;
        assert_eq!(exact_step(1e-3, w, 20.5, 4), Ok(1e-3 / 21.0));
        assert_eq!(exact_step(1e-3, w, 20.5, 50), Ok(1e-3 / 50.0));
        // 5e3 cycles of the mode a half-period take 1.025e5 steps, 2e4 cycles 4.1e5: above
        // the 2e5 allowed
        assert!(exact_step(1e-3, 5e3 * w, 20.5, 4).is_ok());
        let too_many = exact_step(1e-3, 2e4 * w, 20.5, 4);
        assert!(
            matches!(too_many, Err(n) if (n - 410_000.0).abs() <= 1.0),
            "{too_many:?}"
        );
    }
}
