//! A design taken from the JSON `optimize` writes (`--json`, `--out x.json`), for
//! `evaluate --design` and `simulate --design`.

use serde_json::Value;

use super::{Problem, ProblemError};
use crate::model::{Design, ThicknessRule, Variable};

/// Two values the same to rounding of a JSON round trip (which is exact; the tolerance
/// covers files written by other tools).
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

impl Problem {
    /// The design of an `optimize` JSON (`{"design": {...}}`, SI units) for this problem:
    /// every variable the problem does not fix must be there, finite and positive; the metal
    /// thickness under Wang's rule follows from the rule; a body mass fixed in `[robot]` must
    /// agree with the JSON's, if it gives one.
    pub fn design_from_json(&self, text: &str) -> Result<Design<f64>, ProblemError> {
        let root: Value = serde_json::from_str(text).map_err(|e| {
            ProblemError::nowhere(
                super::error::WHOLE_FILE,
                format!(
                    "not valid JSON (line {}, column {}): {e}",
                    e.line(),
                    e.column()
                ),
            )
        })?;
        let table = root
            .get("design")
            .and_then(Value::as_object)
            .ok_or_else(|| {
                ProblemError::nowhere(
                    "design",
                    "no \"design\" object: give a JSON that `stickslip optimize --json` printed",
                )
            })?;
        let mut values = [0.0; 7];
        for v in Variable::ALL {
            let key = format!("design.{}", v.key());
            let given = table.get(v.key()).and_then(Value::as_f64);
            let fixed = match v {
                Variable::BodyMass => self.body_mass,
                _ => None,
            };
            values[v.index()] = match (given, fixed) {
                _ if v == Variable::MetalThickness
                    && self.model.thickness_rule == ThicknessRule::Wang =>
                {
                    0.0
                }
                (Some(x), Some(f)) if !same(x, f) => {
                    return Err(ProblemError::nowhere(
                        key,
                        format!("{x} kg in the JSON, but [robot] fixes it at {f} kg"),
                    ));
                }
                (_, Some(f)) => f,
                (Some(x), None) if x.is_finite() && x > 0.0 => x,
                (Some(x), None) => {
                    return Err(ProblemError::nowhere(
                        key,
                        format!("must be a positive number, got {x}"),
                    ));
                }
                (None, None) => {
                    return Err(ProblemError::nowhere(key, "missing in the JSON's design"));
                }
            };
        }
        Ok(Design::from_array(values))
    }
}
