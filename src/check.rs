//! Regression checks of optimal designs: what an optimum was (an expected file written on
//! purpose, `check --bless`) against what it is now.

use serde::{Deserialize, Serialize};

mod run;
pub use run::{CheckError, CheckReport, CheckSettings, check, problem_files};

use crate::direct_search::{SearchOptimum, end_name};
use crate::evaluate::DesignReport;
use crate::model::Variable;
use crate::optimize::{Optimum, Status};
use crate::verdict::Verdict;

/// What a problem's optimum is expected to be.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Expected {
    /// The problem's name.
    pub problem: String,
    /// `optimal`, `infeasible` or `not_converged`.
    #[serde(deserialize_with = "status_serde::deserialize")]
    pub status: Status,
    /// Average speed, m/s.
    pub speed: f64,
    /// Roughness tolerance.
    pub mu_max: f64,
    /// The design variables, SI, by key.
    pub design: std::collections::BTreeMap<String, f64>,
    /// Active constraints and bounds (`max_field`, `leg_length:upper`), sorted.
    pub active: Vec<String>,
    /// The simulation's verdict on the optimum (`walks`, `backwards`, ...); `None` where
    /// it was not simulated (an infeasible answer, a design the simulation cannot run).
    #[serde(default)]
    pub verdict: Option<Verdict>,
}

impl Expected {
    fn new(
        problem: &str,
        status: Status,
        (speed, mu_max): (f64, f64),
        design: &DesignReport,
        (mut active, verdict): (Vec<String>, Option<Verdict>),
    ) -> Self {
        active.sort();
        Expected {
            problem: problem.to_string(),
            status,
            speed,
            mu_max,
            design: Variable::ALL
                .iter()
                .map(|v| (v.key().to_string(), design.get(*v)))
                .collect(),
            active,
            verdict,
        }
    }

    /// The expected record of the formula model's optimum, with the simulation's `verdict`
    /// on it.
    pub fn of(problem: &str, o: &Optimum, verdict: Option<Verdict>) -> Self {
        let active = o
            .certificate
            .constraints
            .iter()
            .filter(|c| c.active)
            .map(|c| c.kind.name().to_string())
            .chain(o.certificate.bounds.iter().filter_map(|b| {
                b.active
                    .map(|e| format!("{}:{}", b.variable.key(), end_name(e)))
            }))
            .collect();
        let p = &o.evaluation.performance;
        Expected::new(
            problem,
            o.status,
            (p.speed, p.mu_max),
            &o.evaluation.design,
            (active, verdict),
        )
    }

    /// The expected record of the simulation model's optimum (its speed the simulated one).
    pub fn of_search(problem: &str, o: &SearchOptimum) -> Self {
        let speeds = (
            o.simulation.simulated.speed,
            o.evaluation.performance.mu_max,
        );
        Expected::new(
            problem,
            o.status,
            speeds,
            &o.evaluation.design,
            (o.active_names(), Some(o.validation.verdict)),
        )
    }
}

/// [`Status`] read from expected files by its own [`Status::name`] (it derives no
/// `Deserialize`); written by its own `Serialize`.
mod status_serde {
    use serde::{Deserialize, Deserializer, de::Error};

    use crate::optimize::Status;

    /// Every status. The match below stops compiling when `Status` gains a variant, until
    /// it is added here.
    const STATUSES: [Status; 3] = [Status::Optimal, Status::Infeasible, Status::NotConverged];
    const _: fn(Status) = |s| match s {
        Status::Optimal | Status::Infeasible | Status::NotConverged => {}
    };

    /// A status, or an error naming the key and the value (the JSON reader adds the line).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Status, D::Error> {
        let name = String::deserialize(d)?;
        STATUSES
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| {
                let known: Vec<String> =
                    STATUSES.iter().map(|s| format!("`{}`", s.name())).collect();
                D::Error::custom(format_args!(
                    "key `status`: unknown status `{name}`, expected one of {}",
                    known.join(", ")
                ))
            })
    }
}

/// An expected file: each model's optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExpectedFile {
    /// The formula model's optimum.
    pub formula: Option<Expected>,
    /// The simulation model's optimum.
    pub simulation: Option<Expected>,
}

impl ExpectedFile {
    /// Whether every model's optimum was solved (only then is it blessed).
    pub fn solved(&self) -> bool {
        [&self.formula, &self.simulation]
            .into_iter()
            .flatten()
            .all(|e| e.status == Status::Optimal)
    }
}

/// A value of an expected record: a number (SI), or text (a status, an active set).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum Reading {
    /// A number, SI.
    Number(f64),
    /// A status, an active set, or `missing`.
    Text(String),
}

impl std::fmt::Display for Reading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reading::Number(x) => write!(f, "{x:.10e}"),
            Reading::Text(t) => f.write_str(t),
        }
    }
}

/// One thing that moved.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Change {
    /// What moved: `speed`, `mu_max`, a design variable, `active set`, `verdict` or
    /// `status`.
    pub quantity: String,
    /// The expected value.
    pub old: Reading,
    /// The value now.
    pub new: Reading,
    /// Relative change, for numbers.
    pub relative_change: Option<f64>,
}

fn relative(old: f64, new: f64) -> f64 {
    if old == new {
        0.0
    } else {
        (new - old).abs() / old.abs().max(new.abs()).max(1e-300)
    }
}

/// What moved beyond `rtol` from `old` to `new`.
pub fn compare(old: &Expected, new: &Expected, rtol: f64) -> Vec<Change> {
    let mut changes = Vec::new();
    if old.status != new.status {
        changes.push(Change {
            quantity: "status".into(),
            old: Reading::Text(old.status.name().into()),
            new: Reading::Text(new.status.name().into()),
            relative_change: None,
        });
    }
    let mut number = |q: &str, a: f64, b: f64| {
        let r = relative(a, b);
        if r > rtol || !r.is_finite() {
            changes.push(Change {
                quantity: q.to_string(),
                old: Reading::Number(a),
                new: Reading::Number(b),
                relative_change: Some(r),
            });
        }
    };
    number("speed", old.speed, new.speed);
    number("mu_max", old.mu_max, new.mu_max);
    for (k, &a) in &old.design {
        match new.design.get(k) {
            Some(&b) => number(k, a, b),
            None => number(k, a, f64::NAN),
        }
    }
    if old.verdict != new.verdict {
        let name = |v: Option<Verdict>| v.map_or("missing", Verdict::name).to_string();
        changes.push(Change {
            quantity: "verdict".into(),
            old: Reading::Text(name(old.verdict)),
            new: Reading::Text(name(new.verdict)),
            relative_change: None,
        });
    }
    if old.active != new.active {
        changes.push(Change {
            quantity: "active set".into(),
            old: Reading::Text(old.active.join(" ")),
            new: Reading::Text(new.active.join(" ")),
            relative_change: None,
        });
    }
    changes
}

#[cfg(test)]
mod tests {
    use super::*;

    const RECORD: &str = r#"{"problem": "p", "status": "STATUS", "speed": 0.1, "mu_max": 1.0,
        "design": {"leg_length": 0.01}, "active": ["max_field"]}"#;

    #[test]
    fn status_reads_and_writes_as_the_optimiser_names_it() {
        // the optimiser's own Serialize is the reference: each status an expected file holds
        // reads back as itself and writes as that name
        for status in [Status::Optimal, Status::Infeasible, Status::NotConverged] {
            let name = serde_json::to_value(status).expect("status");
            let name = name.as_str().expect("a string");
            let text = RECORD.replace("STATUS", name);
            let e: Expected = serde_json::from_str(&text).expect("a record");
            assert_eq!(e.status, status);
            let back = serde_json::to_value(&e).expect("json");
            assert_eq!(back["status"], name);
        }
    }

    /// A verdict that changes is a change, as a moved optimum is; a record written before
    /// expected files held verdicts has none, which differs from any verdict now.
    #[test]
    fn a_changed_or_missing_verdict_is_a_change() {
        let with = |verdict: &str| {
            let text = RECORD
                .replace("STATUS", "optimal")
                .replace("\"active\"", &format!("\"verdict\": {verdict}, \"active\""));
            serde_json::from_str::<Expected>(&text).expect("a record")
        };
        let walks = with("\"walks\"");
        assert_eq!(walks.verdict, Some(Verdict::Walks));
        assert!(compare(&walks, &walks, 0.0).is_empty());
        let backwards = with("\"backwards\"");
        let changes = compare(&walks, &backwards, 0.0);
        assert_eq!(changes.len(), 1, "{changes:?}");
        assert_eq!(changes[0].quantity, "verdict");
        assert_eq!(changes[0].old, Reading::Text("walks".into()));
        assert_eq!(changes[0].new, Reading::Text("backwards".into()));
        let old: Expected =
            serde_json::from_str(&RECORD.replace("STATUS", "optimal")).expect("a record");
        assert_eq!(old.verdict, None);
        let changes = compare(&old, &walks, 0.0);
        assert_eq!(changes[0].old, Reading::Text("missing".into()));
    }

    #[test]
    fn a_bad_status_names_key_value_and_line() {
        let text = RECORD.replace("STATUS", "optimall");
        let e = serde_json::from_str::<Expected>(&text).expect_err("not a status");
        let message = e.to_string();
        assert!(message.contains("key `status`"), "{message}");
        assert!(message.contains("`optimall`"), "{message}");
        // the status is on the first line of RECORD
        assert_eq!(e.line(), 1, "{message}");
        assert!(message.contains("line 1"), "{message}");
    }
}
