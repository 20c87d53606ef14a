//! `init`: a commented template problem to start from.

use super::args::InitArgs;
use super::common::save;
use super::{EXIT_OK, Failure, emit};

/// The template: every table, each key explained, a design that evaluates and bounds that
/// optimise (tested).
const TEMPLATE: &str = include_str!("template.toml");

pub fn init(a: &InitArgs) -> Result<u8, Failure> {
    let path = &a.file;
    if !a.force && path.exists() {
        return Err(Failure::input(anyhow::anyhow!(
            "{} exists; give --force to overwrite it",
            path.display()
        )));
    }
    save(path, TEMPLATE.as_bytes())?;
    emit(&format!(
        "wrote {0}; next: stickslip evaluate {0}, stickslip optimize {0}\n",
        path.display()
    ));
    Ok(EXIT_OK)
}
