//! The JSON Schema of each command's `--json` document, derived from its type.

use schemars::{JsonSchema, Schema, generate::SchemaSettings};

use super::{CheckDocument, EvaluateDocument, MaterialsDocument, OptimizeDocument, Stamped};
use crate::report::front::FrontDocument;
use crate::report::rank::RankingDocument;
use crate::report::sweep::SweepDocument;
use crate::simulate::report::{FrequencyScan, SimulationReport};

/// A command whose `--json` document has a schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// `materials`.
    Materials,
    /// `evaluate`.
    Evaluate,
    /// `optimize`, either model.
    Optimize,
    /// `simulate`.
    Simulate,
    /// `simulate --frequency-scan`.
    FrequencyScan,
    /// `pareto`.
    Pareto,
    /// `sweep`.
    Sweep,
    /// `rank`.
    Rank,
    /// `check`.
    Check,
}

impl Command {
    /// Every command with a schema.
    pub const ALL: [Command; 9] = [
        Command::Materials,
        Command::Evaluate,
        Command::Optimize,
        Command::Simulate,
        Command::FrequencyScan,
        Command::Pareto,
        Command::Sweep,
        Command::Rank,
        Command::Check,
    ];

    /// The command's name, as `stickslip schema` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Command::Materials => "materials",
            Command::Evaluate => "evaluate",
            Command::Optimize => "optimize",
            Command::Simulate => "simulate",
            Command::FrequencyScan => "frequency-scan",
            Command::Pareto => "pareto",
            Command::Sweep => "sweep",
            Command::Rank => "rank",
            Command::Check => "check",
        }
    }

    /// The command named `name`.
    pub fn from_name(name: &str) -> Option<Command> {
        Command::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The schema of `T` (draft 2020-12).
fn of<T: JsonSchema>() -> Schema {
    SchemaSettings::draft2020_12()
        .into_generator()
        .into_root_schema_for::<T>()
}

/// The JSON Schema of `command`'s `--json` document, titled with the command.
pub fn schema(command: Command) -> Schema {
    let mut schema = document_schema(command);
    let line = match command {
        Command::FrequencyScan => "simulate --frequency-scan",
        c => c.name(),
    };
    let title = format!("stickslip {line} --json");
    schema.insert("title".into(), title.into());
    schema
}

fn document_schema(command: Command) -> Schema {
    match command {
        Command::Materials => of::<MaterialsDocument>(),
        Command::Evaluate => of::<Stamped<EvaluateDocument>>(),
        Command::Optimize => of::<Stamped<OptimizeDocument>>(),
        Command::Simulate => of::<Stamped<SimulationReport>>(),
        Command::FrequencyScan => of::<Stamped<FrequencyScan>>(),
        Command::Pareto => of::<Stamped<FrontDocument>>(),
        Command::Sweep => of::<Stamped<SweepDocument>>(),
        Command::Rank => of::<Stamped<RankingDocument>>(),
        Command::Check => of::<CheckDocument>(),
    }
}
