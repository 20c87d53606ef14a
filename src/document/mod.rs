//! Each command's result document, the one type that both front ends (the command line's
//! `--json` and the Python module) serialise: its fields in their order are the document's
//! keys in theirs, and [`schema::schema`] derives its JSON Schema from the same type.

pub mod schema;

use schemars::JsonSchema;
use serde::Serialize;

use crate::check::Change;
use crate::evaluate::Evaluation;
use crate::materials::{self, Metal, Piezo};
use crate::problem::Problem;
use crate::report::EvaluationDocument;
use crate::report::bounds::{BoundRow, bound_rows};
use crate::report::optimum::OptimumDocument;
use crate::report::search::{NoDesignDocument, SearchDocument, ValidationDocument};
use crate::robust::Robustness;

/// The tool's version, as every document that names it gives it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The problem a document answers: its name, and the file as given (`null` for a problem
/// not read from a file).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ProblemStamp {
    /// The problem's name.
    pub name: String,
    /// The problem's file, as given.
    pub file: Option<String>,
}

/// A document after the problem it answers and the tool's version.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Stamped<T> {
    /// The problem answered.
    pub problem: ProblemStamp,
    /// The tool's version.
    pub version: &'static str,
    /// The command's own document.
    #[serde(flatten)]
    pub document: T,
}

impl<T> Stamped<T> {
    /// `document` after `problem`, read from `file`, and the version.
    pub fn new(problem: &Problem, file: Option<&str>, document: T) -> Self {
        Self {
            problem: ProblemStamp {
                name: problem.name.clone(),
                file: file.map(str::to_string),
            },
            version: VERSION,
            document,
        }
    }
}

/// A metal of the library with the other names it goes by.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct MetalEntry {
    /// The metal.
    #[serde(flatten)]
    pub metal: Metal,
    /// Its other names.
    pub aliases: Vec<&'static str>,
}

/// `materials --json`: the tool's version, the piezos, and the metals with their aliases.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct MaterialsDocument {
    /// The tool's version.
    pub version: &'static str,
    /// Every piezo of the library.
    pub piezos: Vec<Piezo>,
    /// Every metal of the library.
    pub metals: Vec<MetalEntry>,
}

impl MaterialsDocument {
    /// The library's document.
    pub fn new() -> Self {
        let metals = materials::metals()
            .into_iter()
            .map(|m| MetalEntry {
                aliases: materials::metal_aliases(&m.name),
                metal: m,
            })
            .collect();
        Self {
            version: VERSION,
            piezos: materials::piezos(),
            metals,
        }
    }
}

impl Default for MaterialsDocument {
    fn default() -> Self {
        Self::new()
    }
}

/// `evaluate --json`: the evaluation; where the problem has bounds, each variable against
/// them; with a simulation, its verdict, and the robustness over `[tolerances]` where the
/// problem has them.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct EvaluateDocument {
    /// The design, the formula's figures, the constraints.
    #[serde(flatten)]
    pub evaluation: EvaluationDocument,
    /// Each bounded variable against its range.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bounds: Option<Vec<BoundRow>>,
    /// The simulation's verdict.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationDocument>,
    /// The spread of the speed over `[tolerances]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robustness: Option<Robustness>,
}

impl EvaluateDocument {
    /// The document of `e`, before any simulation's verdict.
    pub fn new(problem: &Problem, e: &Evaluation) -> Self {
        Self {
            evaluation: EvaluationDocument::of(e),
            bounds: problem.bounds.as_ref().map(|b| bound_rows(b, &e.design)),
            validation: None,
            robustness: None,
        }
    }
}

/// The formula model's optimum as `optimize` reports it: the model, the optimum, and the
/// simulation's verdict on it unless switched off or infeasible.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FormulaOptimumDocument {
    /// `formula`.
    pub model: &'static str,
    /// The optimum and its certificate.
    #[serde(flatten)]
    pub optimum: OptimumDocument,
    /// The simulation's verdict.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationDocument>,
}

impl FormulaOptimumDocument {
    /// The document of `optimum`, without a verdict.
    pub fn new(optimum: OptimumDocument) -> Self {
        Self {
            model: "formula",
            optimum,
            validation: None,
        }
    }
}

/// `optimize --json`: the formula model's optimum, the simulation model's (nominal or
/// robust), or the simulation model's answer without a design.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum OptimizeDocument {
    /// The formula model's optimum.
    Formula(Box<FormulaOptimumDocument>),
    /// The simulation model's optimum.
    Simulation(Box<SearchDocument>),
    /// No design meets the constraints.
    NoDesign(NoDesignDocument),
}

/// One problem of a check: its file stem, the result, and what moved or was blessed.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CheckRow {
    /// The problem's file stem.
    pub problem: String,
    /// `ok`, `moved`, `missing_expected`, `blessed`, `unchanged` or `not_blessed`.
    pub result: &'static str,
    /// What moved (`moved`) or changed (`blessed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub changes: Option<Vec<Change>>,
}

impl CheckRow {
    /// The row of the problem `stem`.
    pub fn new(stem: &str, result: &'static str, changes: Option<Vec<Change>>) -> Self {
        Self {
            problem: stem.to_string(),
            result,
            changes,
        }
    }
}

/// `check --json`: the tool's version, the folder, whether every problem passed, the
/// tolerance, and each problem.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CheckDocument {
    /// The tool's version.
    pub version: &'static str,
    /// The folder checked.
    pub folder: String,
    /// Whether every problem passed.
    pub passed: bool,
    /// The relative tolerance.
    pub rtol: f64,
    /// Each problem.
    pub problems: Vec<CheckRow>,
}
