//! A folder's check: every problem re-optimised and compared with its expected file (or,
//! blessing, the expected files rewritten), as `stickslip check` and Python's `check` report it.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::{Change, Expected, ExpectedFile, Reading, compare};
use crate::direct_search::{self, SearchSettings};
use crate::document::{CheckDocument, CheckRow, VERSION};
use crate::optimize::{self, OptimizeSettings, Status};
use crate::problem::{Problem, SpeedModel};
use crate::report;
use crate::verdict;

/// What a check compares, and how.
#[derive(Debug, Clone)]
pub struct CheckSettings {
    /// Relative tolerance for speed, mu_max and each design variable.
    pub rtol: f64,
    /// The models whose optima are checked.
    pub models: Vec<SpeedModel>,
    /// The formula model's multistart.
    pub optimize: OptimizeSettings,
    /// The simulation model's search.
    pub walk: SearchSettings,
    /// Rewrite the expected files that changed instead of checking them.
    pub bless: bool,
}

/// Why a check could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// The tolerance is not a non-negative number.
    #[error("rtol must be a non-negative number, got {0}")]
    Rtol(f64),
    /// The one problem asked for is not in the folder.
    #[error("{name}: no {name}.toml in {dir}")]
    NoSuchProblem {
        /// The file stem asked for.
        name: String,
        /// The folder.
        dir: String,
    },
    /// A folder or file that cannot be read or written, or a folder without problems.
    #[error("{0}")]
    Files(String),
    /// An expected file that is not one (rewrite it with `bless`).
    #[error("{file}: not an expected file: {message}")]
    BadExpected {
        /// The expected file.
        file: String,
        /// What is wrong, with the line and column.
        message: String,
    },
    /// A problem that cannot be optimised (it lacks bounds).
    #[error("{file}: {message}")]
    Problem {
        /// The problem file.
        file: String,
        /// Why.
        message: String,
    },
}

/// A check's report: the table, the JSON document, and whether anything failed.
#[derive(Debug, Clone)]
pub struct CheckReport {
    /// One line (or block) a problem.
    pub text: String,
    /// The check's document.
    pub json: CheckDocument,
    /// Whether anything moved, lacked an expected file, or could not be blessed.
    pub failed: bool,
}

/// The `*.toml` files of `dir`, sorted; with `only` (a file stem), just that one. Checks
/// `settings` first.
pub fn problem_files(
    dir: &Path,
    only: Option<&str>,
    settings: &CheckSettings,
) -> Result<Vec<PathBuf>, CheckError> {
    if !(settings.rtol.is_finite() && settings.rtol >= 0.0) {
        return Err(CheckError::Rtol(settings.rtol));
    }
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CheckError::Files(format!("cannot read folder {}: {e}", dir.display())))?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(CheckError::Files(format!(
            "no problem files (*.toml) in {}",
            dir.display()
        )));
    }
    if let Some(name) = only {
        files.retain(|f| stem_of(f) == name);
        if files.is_empty() {
            return Err(CheckError::NoSuchProblem {
                name: name.to_string(),
                dir: dir.display().to_string(),
            });
        }
    }
    Ok(files)
}

/// Checks (or blesses) `problems`, read from `files` in `dir`; `progress` is called as each
/// problem's optima are found (in parallel, on the current rayon pool).
pub fn check(
    dir: &Path,
    files: &[PathBuf],
    problems: &[Problem],
    settings: &CheckSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<CheckReport, CheckError> {
    let optima: Vec<_> = problems
        .par_iter()
        .map(|p| {
            let o = optimum_now(p, settings);
            progress();
            o
        })
        .collect();
    let expected_dir = dir.join("expected");
    let (mut failed, mut rows, mut text) = (false, Vec::new(), String::new());
    for (file, now) in files.iter().zip(optima) {
        let now = now.map_err(|message| CheckError::Problem {
            file: file.display().to_string(),
            message,
        })?;
        let stem = stem_of(file);
        let path = expected_dir.join(format!("{stem}.json"));
        let outcome = if settings.bless {
            // blessing rewrites an expected file that cannot be read
            let old = read_expected(&path).ok().flatten();
            bless_one(&path, &stem, old, now, settings.rtol)?
        } else {
            let old = read_expected(&path)?;
            check_one(dir, (&path, &stem), old, &now, settings.rtol)
        };
        failed |= outcome.failed;
        text.push_str(&outcome.text);
        rows.push(outcome.row);
    }
    let json = CheckDocument {
        version: VERSION,
        folder: dir.display().to_string(),
        passed: !failed,
        rtol: settings.rtol,
        problems: rows,
    };
    Ok(CheckReport { text, json, failed })
}

/// The expected file at `path`; `None` when there is none.
fn read_expected(path: &Path) -> Result<Option<ExpectedFile>, CheckError> {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(CheckError::Files(format!(
                "cannot read {}: {e}",
                path.display()
            )));
        }
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| CheckError::BadExpected {
            file: path.display().to_string(),
            message: e.to_string(),
        })
}

/// Each model's expected record of a problem's optimum now, for the models checked.
fn optimum_now(problem: &Problem, settings: &CheckSettings) -> Result<ExpectedFile, String> {
    let mut now = ExpectedFile {
        formula: None,
        simulation: None,
    };
    for m in &settings.models {
        match m {
            SpeedModel::Formula => {
                let o = optimize::optimize(problem, &settings.optimize, &|| {})
                    .map_err(|e| e.to_string())?;
                let verdict = (o.status != Status::Infeasible)
                    .then(|| {
                        let design = o.evaluation.design.to_design();
                        verdict::judge(problem, &design, &problem.simulation).ok()
                    })
                    .flatten()
                    .map(|(v, _)| v.verdict);
                now.formula = Some(Expected::of(&problem.name, &o, verdict));
            }
            SpeedModel::Simulation => {
                let o =
                    direct_search::optimize(problem, &problem.simulation, &settings.walk, &|| {})
                        .map_err(|e| e.to_string())?;
                now.simulation = Some(Expected::of_search(&problem.name, &o));
            }
        }
    }
    Ok(now)
}

fn stem_of(file: &Path) -> String {
    file.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

/// The changes of one model's record, named by model.
fn model_changes(
    model: &str,
    old: Option<&Expected>,
    now: Option<&Expected>,
    rtol: f64,
) -> Vec<Change> {
    match (old, now) {
        (_, None) => Vec::new(),
        (None, Some(_)) => vec![Change {
            quantity: format!("{model}: expected record"),
            old: Reading::Text("missing".into()),
            new: Reading::Text("present".into()),
            relative_change: None,
        }],
        (Some(o), Some(n)) => compare(o, n, rtol)
            .into_iter()
            .map(|mut c| {
                c.quantity = format!("{model}: {}", c.quantity);
                c
            })
            .collect(),
    }
}

/// Everything that moved between an expected file and the optimum now (a model not
/// checked now does not count).
fn file_changes(old: &ExpectedFile, now: &ExpectedFile, rtol: f64) -> Vec<Change> {
    let mut changes = model_changes("formula", old.formula.as_ref(), now.formula.as_ref(), rtol);
    changes.extend(model_changes(
        "simulation",
        old.simulation.as_ref(),
        now.simulation.as_ref(),
        rtol,
    ));
    changes
}

/// What one problem's check says: a line of the table and a JSON row, and whether it failed.
struct Outcome {
    text: String,
    row: CheckRow,
    failed: bool,
}

/// Blessing: writes the expected file when something moved (a model not checked keeps its
/// old record), and says what changed.
fn bless_one(
    path: &Path,
    stem: &str,
    old: Option<ExpectedFile>,
    now: ExpectedFile,
    rtol: f64,
) -> Result<Outcome, CheckError> {
    if !now.solved() {
        return Ok(Outcome {
            text: format!("NOT blessed {stem}: not every model solved\n"),
            row: CheckRow::new(stem, "not_blessed", None),
            failed: true,
        });
    }
    let empty = ExpectedFile {
        formula: None,
        simulation: None,
    };
    let changes = file_changes(old.as_ref().unwrap_or(&empty), &now, rtol);
    if old.is_some() && changes.is_empty() {
        return Ok(Outcome {
            text: format!("{stem}: unchanged (within rtol {rtol:e}), not rewritten\n"),
            row: CheckRow::new(stem, "unchanged", None),
            failed: false,
        });
    }
    let keep = old.unwrap_or(empty);
    let merged = ExpectedFile {
        formula: now.formula.or(keep.formula),
        simulation: now.simulation.or(keep.simulation),
    };
    write_expected(path, &merged)?;
    let what: Vec<&str> = changes.iter().map(|c| c.quantity.as_str()).collect();
    Ok(Outcome {
        text: format!(
            "blessed {} (changed: {})\n",
            path.display(),
            what.join(", ")
        ),
        row: CheckRow::new(stem, "blessed", Some(changes)),
        failed: false,
    })
}

/// Writes an expected file atomically, its folder created if missing.
fn write_expected(path: &Path, expected: &ExpectedFile) -> Result<(), CheckError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| CheckError::Files(format!("cannot create {}: {e}", dir.display())))?;
    }
    let body = serde_json::to_string_pretty(expected)
        .map_err(|e| CheckError::Files(format!("json: {e}")))?
        + "\n";
    report::write_atomic(path, body.as_bytes())
        .map_err(|e| CheckError::Files(format!("cannot write {}: {e}", path.display())))
}

/// The check of one problem against its expected file.
fn check_one(
    dir: &Path,
    (path, stem): (&Path, &str),
    old: Option<ExpectedFile>,
    now: &ExpectedFile,
    rtol: f64,
) -> Outcome {
    let Some(old) = old else {
        return Outcome {
            text: format!(
                "{stem}: no expected result ({}); run `stickslip check {} --bless {stem}` on purpose\n",
                path.display(),
                dir.display()
            ),
            row: CheckRow::new(stem, "missing_expected", None),
            failed: true,
        };
    };
    let changes = file_changes(&old, now, rtol);
    if changes.is_empty() {
        let speeds: Vec<String> = [("formula", &now.formula), ("simulation", &now.simulation)]
            .into_iter()
            .filter_map(|(m, e)| {
                e.as_ref()
                    .map(|e| format!("{m} {}", report::si(e.speed, "m/s")))
            })
            .collect();
        return Outcome {
            text: format!("{stem}: ok ({}, within rtol {rtol:e})\n", speeds.join(", ")),
            row: CheckRow::new(stem, "ok", None),
            failed: false,
        };
    }
    Outcome {
        text: moved_table(stem, &changes),
        row: CheckRow::new(stem, "moved", Some(changes)),
        failed: true,
    }
}

/// The table of what moved in one problem.
fn moved_table(stem: &str, changes: &[Change]) -> String {
    let mut text = format!(
        "{stem}: MOVED\n  {:<30} {:>20} {:>20} {:>12}\n",
        "quantity", "old", "new", "rel. change"
    );
    for c in changes {
        let r = c
            .relative_change
            .map_or("-".to_string(), |r| format!("{r:.3e}"));
        text.push_str(&format!(
            "  {:<30} {:>20} {:>20} {:>12}\n",
            c.quantity,
            c.old.to_string(),
            c.new.to_string(),
            r
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_expected_file_is_none_and_a_bad_one_an_error() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("p.json");
        assert_eq!(read_expected(&path), Ok(None));
        std::fs::write(&path, "{\"formula\": {\"problem\": 3}}").expect("write");
        match read_expected(&path) {
            Err(CheckError::BadExpected { file, message }) => {
                assert_eq!(file, path.display().to_string());
                assert!(message.contains("line 1"), "{message}");
            }
            other => panic!("expected BadExpected, got {other:?}"),
        }
    }
}
