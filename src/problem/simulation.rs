//! The simulation's settings, each limit named once and checked by [`SimulationSettings::validate`],
//! which the problem-file reader, the command line and the library all call.

use serde::Serialize;

use super::limits::{self, SettingsError};
pub use super::limits::{MAX_CYCLES, MAX_MODES};

/// The modal damping ratio: one value, or a range whose two ends and geometric middle are
/// each simulated, the worst of them counting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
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

/// How the leg's structural damping is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum DampingModel {
    /// `C_n = 2 xi sqrt(K_n M_nn)` on each modal coordinate, `xi` from `damping_ratio`.
    Modal,
    /// `C = alpha M + beta K` on the modal coordinates (`M` the tip-fixed modal mass),
    /// `alpha` and `beta` set so that the damping ratio is `ratios[i]` at `frequencies[i]`.
    Rayleigh {
        /// The damping ratios `[xi1, xi2]`.
        ratios: [f64; 2],
        /// The frequencies they hold at, Hz.
        frequencies: [f64; 2],
    },
}

impl DampingModel {
    /// The name in problem files and reports.
    pub fn name(self) -> &'static str {
        match self {
            DampingModel::Modal => "modal",
            DampingModel::Rayleigh { .. } => "rayleigh",
        }
    }

    /// `(alpha, beta)` of `C = alpha M + beta K` from two ratios at two frequencies:
    /// `xi(w) = alpha/(2 w) + beta w/2` at `w_i = 2 pi f_i` (`None` for the modal model).
    pub fn rayleigh_coefficients(self) -> Option<(f64, f64)> {
        let DampingModel::Rayleigh {
            ratios: [x1, x2],
            frequencies: [f1, f2],
        } = self
        else {
            return None;
        };
        let (w1, w2) = (
            2.0 * std::f64::consts::PI * f1,
            2.0 * std::f64::consts::PI * f2,
        );
        let beta = 2.0 * (x2 * w2 - x1 * w1) / (w2 * w2 - w1 * w1);
        let alpha = 2.0 * x1 * w1 - beta * w1 * w1;
        Some((alpha, beta))
    }

    fn check(self) -> Result<(), (&'static str, String, &'static str)> {
        let DampingModel::Rayleigh {
            ratios,
            frequencies,
        } = self
        else {
            return Ok(());
        };
        if !ratios.iter().all(|x| (0.0..1.0).contains(x)) {
            let value = format!("[{}, {}]", ratios[0], ratios[1]);
            return Err(("rayleigh_ratios", value, "two ratios in [0, 1)"));
        }
        let [f1, f2] = frequencies;
        if !(f1 > 0.0 && f1 < f2 && f2.is_finite()) {
            let value = format!("[{f1} Hz, {f2} Hz]");
            return Err((
                "rayleigh_frequencies",
                value,
                "two positive frequencies, the first below the second",
            ));
        }
        // alpha or beta below zero would feed energy into some modes
        match self.rayleigh_coefficients() {
            Some((a, b)) if a >= 0.0 && b >= 0.0 => Ok(()),
            _ => Err((
                "rayleigh_ratios",
                format!("[{}, {}]", ratios[0], ratios[1]),
                "ratios whose mass and stiffness coefficients are both >= 0 (xi2/xi1 between f1/f2 and f2/f1)",
            )),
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
    /// Whether the tip's vertical motion is simulated: the normal force `N(t)` of the
    /// leg's foreshortening, lift-off, flight and touchdown (docs/src/model.md, "Vertical motion").
    pub vertical: bool,
    /// The damping convention.
    pub damping_model: DampingModel,
    /// Relative error per step of the vertical model's slip integrator.
    pub vertical_tolerance: f64,
}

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
            max_cycles: 8000,
            settle: 1e-6,
            require_settled: false,
            steps_per_half: 64,
            samples_per_cycle: 12.0,
            vertical: false,
            damping_model: DampingModel::Modal,
            vertical_tolerance: 1e-10,
        }
    }
}

impl SimulationSettings {
    /// The damping ratios simulated, one run each: `damping_ratio`'s cases under the modal
    /// model; one run under Rayleigh damping (its ratio there is reported per run).
    pub fn damping_cases(&self) -> Vec<f64> {
        match self.damping_model {
            DampingModel::Modal => self.damping_ratio.cases(),
            DampingModel::Rayleigh { .. } => vec![f64::NAN],
        }
    }

    /// Checks every setting against its range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        limits::whole("modes", self.modes, 1, MAX_MODES)?;
        if let Err(rule) = self.damping_ratio.check() {
            return Err(SettingsError::new(
                "damping_ratio",
                self.damping_ratio,
                rule,
            ));
        }
        // the library also takes an infinite static friction: a pinned tip
        if self.static_friction != f64::INFINITY {
            limits::friction("static_friction", self.static_friction)?;
        }
        limits::friction("kinetic_friction", self.kinetic_friction)?;
        if self.kinetic_friction > self.static_friction {
            let rule = "at most the static friction";
            return Err(SettingsError::new(
                "kinetic_friction",
                self.kinetic_friction,
                rule,
            ));
        }
        if let Some(c) = self.cycles {
            limits::whole("cycles", c, 1, MAX_CYCLES)?;
        }
        limits::whole("max_cycles", self.max_cycles, 1, MAX_CYCLES)?;
        if !(self.settle > 0.0 && self.settle < 1.0) {
            return Err(SettingsError::new("settle", self.settle, "in (0, 1)"));
        }
        if let Err((key, value, rule)) = self.damping_model.check() {
            return Err(SettingsError::new(key, value, rule));
        }
        if !(self.vertical_tolerance >= 1e-14 && self.vertical_tolerance <= 1e-3) {
            let value = self.vertical_tolerance;
            return Err(SettingsError::new(
                "vertical_tolerance",
                value,
                "in [1e-14, 1e-3]",
            ));
        }
        Ok(())
    }

    /// The settings with static friction `static_friction`, the kinetic one lowered to it
    /// where above (a kinetic coefficient that is given as well is set after this).
    pub fn with_static_friction(mut self, static_friction: f64) -> Self {
        self.static_friction = static_friction;
        self.kinetic_friction = self.kinetic_friction.min(static_friction);
        self
    }

    /// The settings with the substrate friction as both friction coefficients.
    pub fn with_friction(mut self, friction: f64) -> Self {
        self.static_friction = friction;
        self.kinetic_friction = friction;
        self
    }
}
