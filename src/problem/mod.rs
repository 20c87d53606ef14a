//! Problem files: TOML read into raw structs that keep every span, then checked into a
//! [`Problem`] whose every number is finite, positive where it must be, and in SI units.

mod design_json;
pub mod error;
pub mod limits;
pub mod magnitudes;
mod raw;
mod read;
pub mod simulation;

use std::path::Path;

pub use error::{LoadError, Location, ProblemError};
pub use limits::SettingsError;
use raw::RawProblem;
pub use simulation::{Damping, DampingModel, SimulationSettings};

pub use crate::robust::goal::Goal;
pub use crate::robust::tolerances::Tolerances;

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
    /// Whether `min_frequency_ratio` was written in the file (the simulation model applies it
    /// only then: the simulation itself tells whether the tip sticks).
    pub min_frequency_ratio_given: bool,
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
    /// `[optimize] model`, when the file chooses one.
    pub speed_model: Option<SpeedModel>,
    /// `[tolerances]`, when the file has them.
    pub tolerances: Option<Tolerances>,
    /// `[optimize] objective`, when the file chooses one (a robust one needs
    /// `[tolerances]`).
    pub objective: Option<Goal>,
    /// Warnings on the file's values no microrobot has ([`magnitudes`]), each naming its
    /// key and line, for the front end to show.
    pub warnings: Vec<String>,
    /// The file's last line, where the error of a table a command needs and the file lacks
    /// points.
    pub end: Location,
}

/// Which speed an optimisation maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedModel {
    /// The closed-form speed of eqs. 39-42.
    Formula,
    /// The time-domain simulation's average speed.
    Simulation,
}

impl SpeedModel {
    /// The model of a name (`"formula"`, `"simulation"`, any case).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "formula" => Some(SpeedModel::Formula),
            "simulation" => Some(SpeedModel::Simulation),
            _ => None,
        }
    }

    /// The name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            SpeedModel::Formula => "formula",
            SpeedModel::Simulation => "simulation",
        }
    }
}

impl Problem {
    /// Reads and checks a problem file.
    pub fn from_file(path: &Path) -> Result<Problem, LoadError> {
        let shown = path.display().to_string();
        let io = |source| LoadError::Io {
            path: shown.clone(),
            source,
        };
        let bytes = std::fs::read(path).map_err(io)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let reason = format!("not a text file (invalid UTF-8 at byte {at})");
            io(std::io::Error::new(std::io::ErrorKind::InvalidData, reason))
        })?;
        let stem = path.file_stem().map_or_else(
            || "problem".to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        Problem::from_toml(&text, &stem).map_err(|error| LoadError::Invalid { path: shown, error })
    }

    /// Checks a problem given as TOML text; `default_name` names it when `name` is absent.
    pub fn from_toml(source: &str, default_name: &str) -> Result<Problem, ProblemError> {
        // syntax first, so that a file that is not TOML at all (JSON, Markdown) says so
        source.parse::<toml::Table>().map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            let key = read::key_at(source, span.start);
            ProblemError::at(
                source,
                span,
                key,
                format!("not valid TOML: {}", e.message().trim()),
            )
        })?;
        let raw: RawProblem = toml::from_str(source).map_err(|e| read::shape_error(source, &e))?;
        read::Reader { source }.problem(raw, default_name)
    }

    /// The bounds, or an error naming `[bounds]` for commands that optimise.
    pub fn require_bounds(&self) -> Result<&Bounds, ProblemError> {
        self.bounds.as_ref().ok_or_else(|| {
            let why = "the [bounds] table is required to optimise";
            ProblemError::missing_table(self.end, "bounds", why)
        })
    }

    /// The fixed design, or an error naming `[design]` for commands that evaluate one.
    pub fn require_design(&self) -> Result<&Design<f64>, ProblemError> {
        self.design.as_ref().ok_or_else(|| {
            let why = "the [design] table is required to evaluate a design";
            ProblemError::missing_table(self.end, "design", why)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_is_not_text_keeps_the_reason_as_its_source() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("binary.toml");
        // `name = "` is 8 bytes, so the invalid byte 0xff is at byte 8
        std::fs::write(&path, b"name = \"\xff\"\n").expect("write");
        let e = Problem::from_file(&path).expect_err("not text");
        let LoadError::Io { source, .. } = &e else {
            panic!("expected Io, got {e:?}")
        };
        assert_eq!(source.kind(), std::io::ErrorKind::InvalidData);
        let chain = format!("{:#}", anyhow::Error::from(e));
        let expected = format!(
            "cannot read {}: not a text file (invalid UTF-8 at byte 8)",
            path.display()
        );
        assert_eq!(chain, expected);
    }

    #[test]
    fn a_missing_file_keeps_the_system_error() {
        let e = Problem::from_file(Path::new("/nonexistent/p.toml")).expect_err("missing");
        let source = std::error::Error::source(&e).expect("a source");
        let io = source.downcast_ref::<std::io::Error>().expect("io");
        assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    }
}
