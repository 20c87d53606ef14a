//! The JSON Schemas of the simulation's own report types, which serialise themselves: each
//! an object schema named for its type, its fields those the type's documentation gives.

use std::borrow::Cow;

use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};

use crate::simulate::report::{FrequencyScan, GaitFigures, SimulationReport};

/// An object schema named `name`, described by `description`.
fn object(description: &str) -> Schema {
    json_schema!({ "type": "object", "description": description })
}

impl JsonSchema for GaitFigures {
    fn schema_name() -> Cow<'static, str> {
        "GaitFigures".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        object("The steady gait: its period, Floquet multipliers and stability.")
    }
}

impl JsonSchema for SimulationReport {
    fn schema_name() -> Cow<'static, str> {
        "SimulationReport".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        object("A run from rest: the simulated and the formula's figures and every damping case.")
    }
}

impl JsonSchema for FrequencyScan {
    fn schema_name() -> Cow<'static, str> {
        "FrequencyScan".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        object("A scan of drive frequencies: each point's speeds, the peak and the agreement.")
    }
}
