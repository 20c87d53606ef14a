//! Problem files: TOML read into raw structs that keep every span, then checked into a
//! [`Problem`] whose every number is finite, positive where it must be, and in SI units.

pub mod error;
mod raw;
mod read;

use std::path::Path;

pub use error::{LoadError, Location, ProblemError};
use raw::RawProblem;

use crate::model::{Design, LegModel, Variable};

/// The closed interval a design variable may take; `low == high` fixes it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Range {
    /// Lower end, SI.
    pub low: f64,
    /// Upper end, SI.
    pub high: f64,
}

impl Range {
    /// Whether the range is a single value.
    pub fn is_fixed(&self) -> bool {
        self.low == self.high
    }
}

/// The range of every design variable the model uses (`metal_thickness` is `None` under
/// Wang's rule, which sets it).
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    ranges: [Option<Range>; 7],
}

impl Bounds {
    /// The range of one variable (`None` only for the Wang rule's metal thickness).
    pub fn get(&self, v: Variable) -> Option<Range> {
        self.ranges[v.index()]
    }

    /// Replaces the range of one variable.
    pub fn set(&mut self, v: Variable, r: Range) {
        self.ranges[v.index()] = Some(r);
    }

    /// The variables that are free to move (a range with `low < high`).
    pub fn free_variables(&self) -> Vec<Variable> {
        Variable::ALL
            .into_iter()
            .filter(|v| self.get(*v).is_some_and(|r| !r.is_fixed()))
            .collect()
    }
}

/// The design limits of `[constraints]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Constraints {
    /// `mu_max >= friction_margin * mu`, at least 1.
    pub friction_margin: f64,
    /// `f >= min_frequency_ratio * f0`, at least 2 (eq. 34's stick condition).
    pub min_frequency_ratio: f64,
    /// Optional `f <= max_frequency_ratio * f0`.
    pub max_frequency_ratio: Option<f64>,
    /// `V0/h_p <= max_field`, V/m.
    pub max_field: f64,
    /// Whether `max_field` was written in the file (otherwise it is the piezo's own).
    pub max_field_given: bool,
    /// Optional quasi-static tip deflection limit, a fraction of `L`.
    pub max_tip_deflection: Option<f64>,
    /// Optional roughness tolerance target `mu_max >= tau`: not a file key; set by the
    /// Pareto sweep and by library users.
    pub min_mu_max: Option<f64>,
}

/// The `[simulation]` settings, and the simulator's numerical ones (not file keys).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimulationSettings {
    /// Number of cantilever modes, 1 to 10.
    pub modes: usize,
    /// Modal damping ratio `xi`, in `[0, 1)`.
    pub damping_ratio: f64,
    /// Static friction coefficient (default: the substrate's; the library also takes
    /// infinity, a pinned tip).
    pub static_friction: f64,
    /// Kinetic friction coefficient (default: the substrate's), not above the static one.
    pub kinetic_friction: f64,
    /// Periods to simulate.
    pub cycles: usize,
    /// Relative spread of the last periods' steps below which the motion counts as settled.
    pub settle: f64,
    /// Exact steps per half-period at least; finer where the fastest mode needs it.
    pub steps_per_half: usize,
    /// Exact steps per cycle of the fastest mode: how finely the event functions are
    /// sampled for sign changes (the solution itself is exact at any step).
    pub samples_per_cycle: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            modes: 3,
            damping_ratio: 0.01,
            static_friction: 0.3,
            kinetic_friction: 0.3,
            cycles: 200,
            settle: 1e-6,
            steps_per_half: 64,
            samples_per_cycle: 12.0,
        }
    }
}

/// A checked problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// `name`, or the file stem.
    pub name: String,
    /// Materials, legs and thickness rule.
    pub model: LegModel,
    /// The substrate's Coulomb friction coefficient `mu`, in (0, 10).
    pub friction: f64,
    /// `[robot] body_mass`, when fixed there.
    pub body_mass: Option<f64>,
    /// `[bounds]`, completed by the fixed body mass; `None` when the file has none.
    pub bounds: Option<Bounds>,
    /// `[constraints]` with defaults.
    pub constraints: Constraints,
    /// `[design]`, completed by fixed values; `None` when the file has none.
    pub design: Option<Design<f64>>,
    /// `[simulation]` with defaults.
    pub simulation: SimulationSettings,
}

impl Problem {
    /// Reads and checks a problem file.
    pub fn from_file(path: &Path) -> Result<Problem, LoadError> {
        let shown = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| LoadError::Io {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| LoadError::Io {
            path: shown.clone(),
            message: format!(
                "not a text file (invalid UTF-8 at byte {})",
                e.utf8_error().valid_up_to()
            ),
        })?;
        let stem = path.file_stem().map_or_else(
            || "problem".to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        Problem::from_toml(&text, &stem).map_err(|error| LoadError::Invalid { path: shown, error })
    }

    /// Checks a problem given as TOML text; `default_name` names it when `name` is absent.
    pub fn from_toml(source: &str, default_name: &str) -> Result<Problem, ProblemError> {
        let raw: RawProblem = toml::from_str(source).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            let key = read::key_at(source, span.start);
            ProblemError::at(source, span, key, e.message().trim().to_string())
        })?;
        read::Reader { source }.problem(raw, default_name)
    }

    /// The bounds, or an error naming `[bounds]` for commands that optimise.
    pub fn require_bounds(&self) -> Result<&Bounds, ProblemError> {
        self.bounds.as_ref().ok_or_else(|| {
            ProblemError::nowhere("bounds", "the [bounds] table is required to optimise")
        })
    }

    /// The fixed design, or an error naming `[design]` for commands that evaluate one.
    pub fn require_design(&self) -> Result<&Design<f64>, ProblemError> {
        self.design.as_ref().ok_or_else(|| {
            ProblemError::nowhere(
                "design",
                "the [design] table is required to evaluate a design",
            )
        })
    }
}
