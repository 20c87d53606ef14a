//! Every command's `--json` document on the shipped problems validates against the schema
//! `stickslip schema COMMAND` prints: the formula model's on every problem, the simulation
//! model's on one or two, all with short simulations.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// The settings that keep the simulation's runs short.
const SHORT: [&str; 4] = ["--modes", "1", "--cycles", "30"];
/// The settings that keep the simulation model's searches short.
const QUICK: [&str; 6] = ["--starts", "2", "--modes", "1", "--cycles", "30"];
const BIPED: &str = "problems/pzt4_aluminium_biped.toml";
const TOLERANT: &str = "problems/pzt5a_brass_quad_tolerances.toml";

/// The stdout of `stickslip args` as JSON (whatever the exit code).
fn json_of(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_stickslip"))
        .args(args)
        .arg("--quiet")
        .output()
        .expect("the binary runs");
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{args:?}: not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// Checks the document of `args` against the schema of `command`.
fn validates(command: &str, args: &[&str]) {
    let schema = json_of(&["schema", command]);
    let validator = jsonschema::validator_for(&schema).expect("a valid schema");
    let document = json_of(args);
    let errors: Vec<String> = validator
        .iter_errors(&document)
        .map(|e| format!("{e} at {}", e.instance_path()))
        .collect();
    assert!(
        errors.is_empty(),
        "{args:?} against `schema {command}`: {errors:#?}"
    );
}

/// `args` and then `more`.
fn with<'a>(args: &[&'a str], more: &[&'a str]) -> Vec<&'a str> {
    [args, more].concat()
}

/// The shipped problems.
fn problems() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir("problems")
        .expect("problems/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "the shipped problems: {files:?}");
    files
}

fn text(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

#[test]
fn every_command_has_a_schema_and_all_print_together() {
    let all = json_of(&["schema"]);
    let names: Vec<&str> = all
        .as_object()
        .expect("an object")
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "materials",
            "evaluate",
            "optimize",
            "simulate",
            "frequency-scan",
            "pareto",
            "sweep",
            "rank",
            "check"
        ]
    );
}

#[test]
fn materials_and_check_validate() {
    validates("materials", &["materials", "--json"]);
    validates(
        "check",
        &["check", "problems", "--model", "formula", "--json"],
    );
}

#[test]
fn evaluate_validates_on_every_shipped_problem() {
    for p in problems() {
        validates("evaluate", &with(&["evaluate", text(&p), "--json"], &SHORT));
        validates(
            "evaluate",
            &["evaluate", text(&p), "--json", "--no-validate"],
        );
    }
    let sampled = with(&["evaluate", TOLERANT, "--json", "--samples", "4"], &SHORT);
    validates("evaluate", &sampled);
}

#[test]
fn the_formula_optimum_validates_on_every_shipped_problem() {
    for p in problems() {
        let args = ["optimize", text(&p), "--model", "formula", "--json"];
        validates("optimize", &with(&args, &SHORT));
    }
}

#[test]
fn simulate_and_the_scan_validate_on_every_shipped_problem() {
    for p in problems() {
        validates("simulate", &with(&["simulate", text(&p), "--json"], &SHORT));
        let scan = [
            "simulate",
            text(&p),
            "--frequency-scan",
            "100",
            "2000",
            "3",
            "--json",
        ];
        validates("frequency-scan", &with(&scan, &SHORT));
    }
}

#[test]
fn the_simulation_models_optima_validate() {
    validates("optimize", &with(&["optimize", BIPED, "--json"], &QUICK));
    let robust = [
        "optimize",
        TOLERANT,
        "--json",
        "--objective",
        "p10",
        "--samples",
        "4",
    ];
    validates("optimize", &with(&robust, &QUICK));
}

#[test]
fn an_infeasible_problem_validates_in_both_models() {
    let source = std::fs::read_to_string(BIPED).expect("read");
    let infeasible = source.replace("max_tip_deflection = 0.02", "max_tip_deflection = 1e-9");
    assert_ne!(source, infeasible);
    let dir = tempfile::tempdir().expect("a folder");
    let file = dir.path().join("infeasible.toml");
    std::fs::write(&file, infeasible).expect("write");
    let formula = ["optimize", text(&file), "--model", "formula", "--json"];
    assert_eq!(json_of(&formula)["status"], "infeasible");
    validates("optimize", &formula);
    let simulation = with(&["optimize", text(&file), "--json"], &QUICK);
    assert_eq!(json_of(&simulation)["status"], "infeasible");
    validates("optimize", &simulation);
}

#[test]
fn the_formula_models_studies_validate_on_every_shipped_problem() {
    for p in problems() {
        let front = ["pareto", text(&p), "--points", "2", "--json"];
        validates("pareto", &with(&front, &SHORT));
        let fixed = [
            "sweep",
            text(&p),
            "--param",
            "voltage",
            "--from",
            "10",
            "--to",
            "60",
        ];
        validates(
            "sweep",
            &with(&with(&fixed, &["--steps", "2", "--json"]), &SHORT),
        );
        let rank = ["rank", text(&p), "--model", "formula", "--piezo", "PZT-5A"];
        validates(
            "rank",
            &with(&with(&rank, &["--metal", "brass", "--json"]), &SHORT),
        );
    }
    let sweep = [
        "sweep", BIPED, "--param", "friction", "--from", "0.2", "--to", "0.3",
    ];
    let optimizing = ["--steps", "2", "--optimize", "--model", "formula", "--json"];
    validates("sweep", &with(&with(&sweep, &optimizing), &SHORT));
}

#[test]
fn the_simulation_models_front_validates() {
    let front = [
        "pareto",
        BIPED,
        "--model",
        "simulation",
        "--points",
        "2",
        "--json",
    ];
    validates("pareto", &with(&front, &QUICK));
}
