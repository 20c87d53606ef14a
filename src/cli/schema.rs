//! `schema`: the JSON Schema of a command's `--json` document.

use stickslip::document::schema::{self, Command};

use super::args::SchemaArgs;
use super::common::json_text;
use super::{EXIT_OK, Failure, emit};

pub fn schema(a: &SchemaArgs) -> Result<u8, Failure> {
    let named = a.command.as_deref().and_then(Command::from_name);
    emit(&match named {
        Some(c) => json_text(&schema::schema(c)),
        None => {
            let all: serde_json::Map<String, serde_json::Value> = Command::ALL
                .into_iter()
                .map(|c| (c.name().to_string(), schema::schema(c).to_value()))
                .collect();
            json_text(&all)
        }
    });
    Ok(EXIT_OK)
}
