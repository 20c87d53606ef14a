//! The simulation's settings, each limit named once and checked by [`SimulationSettings::validate`],
//! which the problem-file reader, the command line and the library all call.

use serde::Serialize;

/// The modal damping ratio: one value, or a range whose two ends and geometric middle are
/// each simulated, the worst of them counting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Damping {
    /// One damping ratio, in `[0, 1)`.
    Ratio(f64),
    /// `[low, high]` with `0 < low < high < 1`.
    Range([f64; 2]),
}

impl Damping {
    /// The ratios simulated: the value, or the range's low end, geometric middle and high end.
    pub fn cases(self) -> Vec<f64> {
        match self {
            Damping::Ratio(x) => vec![x],
            Damping::Range([low, high]) => vec![low, (low * high).sqrt(), high],
        }
    }

    fn check(self) -> Result<(), &'static str> {
        let ok = match self {
            Damping::Ratio(x) => (0.0..1.0).contains(&x),
            Damping::Range([low, high]) => low > 0.0 && low < high && high < 1.0,
        };
        if ok {
            Ok(())
        } else {
            Err("a ratio in [0, 1), or a range [low, high] with 0 < low < high < 1")
        }
    }
}

impl std::fmt::Display for Damping {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Damping::Ratio(x) => write!(f, "{x}"),
            Damping::Range([a, b]) => write!(f, "[{a}, {b}]"),
        }
    }
}

/// The `[simulation]` settings, and the simulator's numerical ones (not file keys).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimulationSettings {
    /// Number of cantilever modes, 1 to [`MAX_MODES`].
    pub modes: usize,
    /// Modal damping ratio `xi`, or a range of it.
    pub damping_ratio: Damping,
    /// Static friction coefficient (default: the substrate's; the library also takes
    /// infinity, a pinned tip).
    pub static_friction: f64,
    /// Kinetic friction coefficient (default: the substrate's), not above the static one.
    pub kinetic_friction: f64,
    /// A fixed number of periods; `None` runs until settled or `max_cycles`.
    pub cycles: Option<usize>,
    /// The most periods a run until settled takes.
    pub max_cycles: usize,
    /// Relative spread of the last periods' steps below which the motion counts as settled.
    pub settle: f64,
    /// Whether the simulation-model optimiser refuses designs whose motion does not settle.
    pub require_settled: bool,
    /// Exact steps per half-period at least; finer where the fastest mode needs it.
    pub steps_per_half: usize,
    /// Exact steps per cycle of the fastest mode: how finely the event functions are
    /// sampled for sign changes (the solution itself is exact at any step).
    pub samples_per_cycle: f64,
}

/// The most cantilever modes.
pub const MAX_MODES: usize = 10;
/// The most periods of one run.
pub const MAX_CYCLES: usize = 1_000_000;
/// The default damping ratio.
pub const DEFAULT_DAMPING: f64 = 0.01;

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            modes: 3,
            damping_ratio: Damping::Ratio(DEFAULT_DAMPING),
            static_friction: 0.3,
            kinetic_friction: 0.3,
            cycles: None,
            max_cycles: 2000,
            settle: 1e-6,
            require_settled: false,
            steps_per_half: 64,
            samples_per_cycle: 12.0,
        }
    }
}

/// A setting out of its range: the key (as in problem files), its value and the rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}` must be {rule}, got {value}")]
pub struct SettingsError {
    /// The problem-file key under `[simulation]`.
    pub key: &'static str,
    /// The value given.
    pub value: String,
    /// What it must be.
    pub rule: &'static str,
}

fn friction_ok(x: f64) -> bool {
    x > 0.0 && x < 10.0
}

impl SimulationSettings {
    /// Checks every setting against its range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let fail = |key, value: String, rule| Err(SettingsError { key, value, rule });
        if !(1..=MAX_MODES).contains(&self.modes) {
            return fail(
                "modes",
                self.modes.to_string(),
                "a whole number from 1 to 10",
            );
        }
        if let Err(rule) = self.damping_ratio.check() {
            return fail("damping_ratio", self.damping_ratio.to_string(), rule);
        }
        // the library also takes an infinite static friction: a pinned tip
        if !(friction_ok(self.static_friction) || self.static_friction == f64::INFINITY) {
            return fail(
                "static_friction",
                self.static_friction.to_string(),
                "in (0, 10)",
            );
        }
        if !friction_ok(self.kinetic_friction) {
            return fail(
                "kinetic_friction",
                self.kinetic_friction.to_string(),
                "in (0, 10)",
            );
        }
        if self.kinetic_friction > self.static_friction {
            return fail(
                "kinetic_friction",
                self.kinetic_friction.to_string(),
                "at most the static friction",
            );
        }
        let cycles_ok = |c: usize| (1..=MAX_CYCLES).contains(&c);
        if let Some(c) = self.cycles.filter(|&c| !cycles_ok(c)) {
            return fail("cycles", c.to_string(), "a whole number from 1 to 1000000");
        }
        if !cycles_ok(self.max_cycles) {
            return fail(
                "max_cycles",
                self.max_cycles.to_string(),
                "a whole number from 1 to 1000000",
            );
        }
        if !(self.settle > 0.0 && self.settle < 1.0) {
            return fail("settle", self.settle.to_string(), "in (0, 1)");
        }
        Ok(())
    }

    /// The settings with the substrate friction as both friction coefficients.
    pub fn with_friction(mut self, friction: f64) -> Self {
        self.static_friction = friction;
        self.kinetic_friction = friction;
        self
    }
}
