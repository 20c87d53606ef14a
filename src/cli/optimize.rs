//! `optimize` and `check`.

use std::path::Path;

use anyhow::Context;
use serde_json::json;

use stickslip::check::{self, Expected, ExpectedFile};
use stickslip::evaluate::Evaluation;
use stickslip::optimize::{self, Status};
use stickslip::problem::{Problem, SimulationSettings, SpeedModel};
use stickslip::report::{self};
use stickslip::verdict::Validation;
use stickslip::{verdict, walk};

use super::common::*;
use super::{
    EXIT_CHECK_FAILED, EXIT_INFEASIBLE, EXIT_NOT_CONVERGED, EXIT_OK, Failure, ModelArgs, RunArgs,
    SimArgs, emit,
};

/// An optimisation's report: the table, the JSON, the exit code, the status, and the
/// design (the least violating one of an infeasible formula problem) with the simulation's
/// verdict on it.
struct Answered {
    text: String,
    json: serde_json::Value,
    code: u8,
    status: &'static str,
    design: Option<Evaluation>,
    validation: Option<Validation>,
}

pub fn optimize(
    path: &Path,
    run: &RunArgs,
    as_json: bool,
    (out, csv): (Option<&Path>, Option<&Path>),
    model: &ModelArgs,
    sim: &SimArgs,
) -> Result<u8, Failure> {
    let problem = load(path)?;
    let settings = simulation_settings(&problem, sim)?;
    let title = format!("{} ({})", problem.name, path.display());
    let chosen = speed_model(&problem, model, SpeedModel::Simulation);
    let mut a = match chosen {
        SpeedModel::Simulation => simulated(path, &problem, &settings, run, &title)?,
        SpeedModel::Formula => formula(path, &problem, &settings, run, model, &title)?,
    };
    a.json = stamped(&problem, path, a.json);
    if let Some(out) = out {
        if is_toml(out) {
            hand_off(path, &problem, chosen, &a, out)?;
        } else {
            save(out, json_text(&a.json).as_bytes())?;
        }
    }
    if let Some(csv) = csv {
        save_optimum_csv(csv, chosen, &a)?;
    }
    emit(&if as_json { json_text(&a.json) } else { a.text });
    Ok(a.code)
}

/// `optimize --csv`: the model, the status, the design with its figures and constraints,
/// and the simulation's verdict, as one row.
fn save_optimum_csv(csv: &Path, model: SpeedModel, a: &Answered) -> Result<(), Failure> {
    let Some(e) = &a.design else {
        return Err(Failure::input(anyhow::anyhow!(
            "no design to write into {}: the problem has no feasible design",
            csv.display()
        )));
    };
    let (columns, figures) = report::evaluation_csv(e);
    let mut header = vec!["model".to_string(), "status".to_string()];
    header.extend(columns);
    header.extend(VALIDATION_COLUMNS.map(String::from));
    let mut cells = vec![model.name().to_string(), a.status.to_string()];
    cells.extend(figures);
    cells.extend(validation_cells(a.validation.as_ref()));
    save_csv(csv, header, vec![cells])
}

fn is_toml(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// `--out FILE.toml`: the input problem with `[design]` set to the optimum, under a header
/// naming the model, both speeds and the date.
fn hand_off(
    path: &Path,
    problem: &Problem,
    model: SpeedModel,
    a: &Answered,
    out: &Path,
) -> Result<(), Failure> {
    let Some(e) = a.design.as_ref().filter(|_| a.code != EXIT_INFEASIBLE) else {
        return Err(Failure::input(anyhow::anyhow!(
            "no optimum to write into {}: the problem has no feasible design",
            out.display()
        )));
    };
    let simulated = a.validation.as_ref().map_or_else(
        || "not simulated (--no-validate)".to_string(),
        |v| report::si(v.simulated_speed, "m/s"),
    );
    let header = format!(
        "Written by stickslip {} `optimize` on {} from {}: the {} model's optimum.\n\
         Formula speed {}, simulated speed {}.",
        env!("CARGO_PKG_VERSION"),
        report::handoff::today(),
        path.display(),
        model.name(),
        report::si(e.performance.speed, "m/s"),
        simulated
    );
    let source =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = report::handoff::problem_with_design(&source, problem, &e.design, &header)
        .map_err(in_file(path))?;
    save(out, text.as_bytes())
}

/// The simulation model's optimum: its table, JSON and exit code.
fn simulated(
    path: &Path,
    problem: &Problem,
    settings: &SimulationSettings,
    run: &RunArgs,
    title: &str,
) -> Result<Answered, Failure> {
    let w = walk_settings(run)?;
    let bar = progress_bar(
        (w.starts + walk::starts::LADDER.len() + 1) as u64,
        run.quiet,
        1,
    );
    let tick = || bar.inc(1);
    let result = with_threads(run.threads, || walk::optimize(problem, settings, &w, &tick))?;
    bar.finish_and_clear();
    let o = match result {
        Ok(o) => o,
        Err(walk::WalkError::Problem(e)) => return Err(in_file(path)(e)),
        Err(walk::WalkError::Settings(e)) => return Err(flag_error(e)),
        Err(e @ walk::WalkError::Infeasible(_)) => {
            eprintln!("stickslip: {}: {e}", path.display());
            let json = serde_json::json!({"model": "simulation", "status": "infeasible", "reason": e.to_string()});
            return Ok(Answered {
                text: format!("status: infeasible\n{e}\n"),
                json,
                code: EXIT_INFEASIBLE,
                status: "infeasible",
                design: None,
                validation: None,
            });
        }
    };
    if let Some(w) = report::walk::validation_warning(&o.validation, "the simulated optimum") {
        eprintln!("{w}");
    }
    Ok(Answered {
        text: report::walk::walk_table(&o, title),
        json: report::walk::walk_json(&o),
        code: exit_code(o.status),
        status: report::optimum::status_name(o.status),
        design: Some(o.evaluation),
        validation: Some(o.validation),
    })
}

/// The formula model's optimum with the simulation's verdict on it.
fn formula(
    path: &Path,
    problem: &Problem,
    settings: &SimulationSettings,
    run: &RunArgs,
    model: &ModelArgs,
    title: &str,
) -> Result<Answered, Failure> {
    let bar = progress_bar(run.starts, run.quiet, 1);
    let tick = || bar.inc(1);
    let formula = settings_of(run)?;
    let optimum = with_threads(run.threads, || optimize::optimize(problem, &formula, &tick))?
        .map_err(in_file(path))?;
    bar.finish_and_clear();
    let mut json = serde_json::json!({"model": "formula"});
    for (k, v) in report::optimum::optimum_json(&optimum)
        .as_object()
        .into_iter()
        .flatten()
    {
        json[k] = v.clone();
    }
    let mut text = format!(
        "model: formula (eqs. 39-42)\n{}",
        report::optimum::optimum_table(&optimum, title)
    );
    let mut code = exit_code(optimum.status);
    let mut validation = None;
    if !model.no_validate && optimum.status != Status::Infeasible {
        let design = optimum.evaluation.design.to_design();
        let (v, _) = verdict::validate(problem, &design, settings)
            .map_err(|e| Failure::input(anyhow::anyhow!("simulation of the optimum: {e}")))?;
        json["validation"] = report::walk::validation_json(&v);
        text.push_str(&format!(
            "\n{}\n",
            report::walk::validation_line(&v, optimum.evaluation.performance.speed)
        ));
        if let Some(w) = report::walk::validation_warning(&v, "the formula optimum") {
            eprintln!("{w}");
            if model.strict && code == EXIT_OK {
                code = EXIT_CHECK_FAILED;
            }
        }
        validation = Some(v);
    }
    Ok(Answered {
        text,
        json,
        code,
        status: report::optimum::status_name(optimum.status),
        design: Some(optimum.evaluation),
        validation,
    })
}

fn exit_code(s: Status) -> u8 {
    match s {
        Status::Optimal => EXIT_OK,
        Status::Infeasible => EXIT_INFEASIBLE,
        Status::NotConverged => EXIT_NOT_CONVERGED,
    }
}

/// Each model's expected record of a problem's optimum now, for the models checked.
fn optimum_now(
    problem: &Problem,
    models: &[SpeedModel],
    run: &RunArgs,
) -> Result<ExpectedFile, String> {
    let mut now = ExpectedFile {
        formula: None,
        simulation: None,
    };
    for m in models {
        match m {
            SpeedModel::Formula => {
                let s = settings_of(run).map_err(|f| f.to_string())?;
                let o = optimize::optimize(problem, &s, &|| {}).map_err(|e| e.to_string())?;
                now.formula = Some(Expected::of(&problem.name, &o));
            }
            SpeedModel::Simulation => {
                let w = walk_settings(run).map_err(|f| f.to_string())?;
                let o = walk::optimize(problem, &problem.simulation, &w, &|| {})
                    .map_err(|e| e.to_string())?;
                now.simulation = Some(Expected::of_walk(&problem.name, &o));
            }
        }
    }
    Ok(now)
}

/// The `*.toml` files of a folder, sorted.
fn problem_files(dir: &Path) -> Result<Vec<std::path::PathBuf>, Failure> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Failure::input(anyhow::anyhow!(
            "no problem files (*.toml) in {}",
            dir.display()
        )));
    }
    Ok(files)
}

/// The changes of one model's record, named by model.
fn model_changes(
    model: &str,
    old: Option<&Expected>,
    now: Option<&Expected>,
    rtol: f64,
) -> Vec<check::Change> {
    match (old, now) {
        (_, None) => Vec::new(),
        (None, Some(_)) => vec![check::Change {
            quantity: format!("{model}: expected record"),
            old: check::Reading::Text("missing".into()),
            new: check::Reading::Text("present".into()),
            relative_change: None,
        }],
        (Some(o), Some(n)) => check::compare(o, n, rtol)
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
fn file_changes(old: &ExpectedFile, now: &ExpectedFile, rtol: f64) -> Vec<check::Change> {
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
    row: serde_json::Value,
    failed: bool,
}

/// `--bless`: writes the expected file when something moved (a model not checked keeps
/// its old record), and says what changed.
fn bless_one(
    path: &Path,
    stem: &str,
    old: Option<ExpectedFile>,
    now: ExpectedFile,
    rtol: f64,
) -> Result<Outcome, Failure> {
    if !now.solved() {
        return Ok(Outcome {
            text: format!("NOT blessed {stem}: not every model solved\n"),
            row: json!({"problem": stem, "result": "not_blessed"}),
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
            row: json!({"problem": stem, "result": "unchanged"}),
            failed: false,
        });
    }
    let keep = old.unwrap_or(empty);
    let merged = ExpectedFile {
        formula: now.formula.or(keep.formula),
        simulation: now.simulation.or(keep.simulation),
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let body = serde_json::to_string_pretty(&merged).context("json")? + "\n";
    save(path, body.as_bytes())?;
    let what: Vec<&str> = changes.iter().map(|c| c.quantity.as_str()).collect();
    Ok(Outcome {
        text: format!(
            "blessed {} (changed: {})\n",
            path.display(),
            what.join(", ")
        ),
        row: json!({"problem": stem, "result": "blessed", "changes": changes}),
        failed: false,
    })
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
            row: json!({"problem": stem, "result": "missing_expected"}),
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
            row: json!({"problem": stem, "result": "ok"}),
            failed: false,
        };
    }
    let mut text = format!(
        "{stem}: MOVED\n  {:<30} {:>20} {:>20} {:>12}\n",
        "quantity", "old", "new", "rel. change"
    );
    for c in &changes {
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
    Outcome {
        text,
        row: json!({"problem": stem, "result": "moved", "changes": changes}),
        failed: true,
    }
}

fn stem_of(file: &Path) -> String {
    file.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

pub fn check(
    dir: &Path,
    bless: Option<&Option<String>>,
    rtol: f64,
    run: &RunArgs,
    model: Option<&str>,
    as_json: bool,
) -> Result<u8, Failure> {
    use rayon::prelude::*;
    if !(rtol.is_finite() && rtol >= 0.0) {
        return Err(Failure::input(anyhow::anyhow!(
            "--rtol must be a non-negative number, got {rtol}"
        )));
    }
    let models: Vec<SpeedModel> = match model.and_then(SpeedModel::from_name) {
        Some(m) => vec![m],
        None => vec![SpeedModel::Formula, SpeedModel::Simulation],
    };
    let mut files = problem_files(dir)?;
    if let Some(Some(name)) = bless {
        files.retain(|f| stem_of(f) == *name);
        if files.is_empty() {
            return Err(Failure::input(anyhow::anyhow!(
                "--bless {name}: no {name}.toml in {}",
                dir.display()
            )));
        }
    }
    let problems = files
        .iter()
        .map(|f| load(f))
        .collect::<Result<Vec<_>, _>>()?;
    let bar = progress_bar(problems.len() as u64, run.quiet, 1);
    let optima = with_threads(run.threads, || {
        problems
            .par_iter()
            .map(|p| {
                let o = optimum_now(p, &models, run);
                bar.inc(1);
                o
            })
            .collect::<Vec<_>>()
    })?;
    bar.finish_and_clear();
    let expected_dir = dir.join("expected");
    let (mut failed, mut rows, mut text) = (false, Vec::new(), String::new());
    for (file, now) in files.iter().zip(optima) {
        let now = now.map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", file.display())))?;
        let stem = stem_of(file);
        let path = expected_dir.join(format!("{stem}.json"));
        let old: Option<ExpectedFile> = std::fs::read_to_string(&path)
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok());
        let outcome = if bless.is_some() {
            bless_one(&path, &stem, old, now, rtol)?
        } else {
            check_one(dir, (&path, &stem), old, &now, rtol)
        };
        failed |= outcome.failed;
        text.push_str(&outcome.text);
        rows.push(outcome.row);
    }
    if as_json {
        emit(&json_text(
            &json!({"version": env!("CARGO_PKG_VERSION"), "folder": dir.display().to_string(),
                    "passed": !failed, "rtol": rtol, "problems": rows}),
        ));
    } else {
        emit(&text);
    }
    Ok(if failed { EXIT_CHECK_FAILED } else { EXIT_OK })
}
