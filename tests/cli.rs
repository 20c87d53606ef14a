//! The real binary: every bad input gets exit 2 and a message naming what
//! is wrong, never a panic; shipped problems evaluate and optimise; results do not depend
//! on the thread count; a closed pipe is not a panic.

mod support;

use std::path::Path;
use std::process::{Command, Output, Stdio};

use support::{bin, run, temp_dir, text, write};

/// A valid problem that bad cases edit.
const GOOD: &str = r#"name = "good"
[materials]
piezo = "PZT-5A"
metal = "brass"
[robot]
legs = 2
body_mass = "2 g"
thickness_rule = "wang"
[substrate]
friction = 0.3
[bounds]
piezo_thickness = ["50 um", "300 um"]
leg_length = ["4 mm", "12 mm"]
leg_width = ["1 mm", "3 mm"]
voltage = ["10 V", "100 V"]
frequency = ["10 Hz", "2 kHz"]
[constraints]
friction_margin = 1.2
[design]
piezo_thickness = "127 um"
leg_length = "10 mm"
leg_width = "2 mm"
voltage = "60 V"
frequency = "1 kHz"
"#;

fn replace(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

/// A bad problem file: (case, file text, what the message must name).
type BadCase = (&'static str, String, &'static str);

/// Every bad problem file the tests try.
fn bad_cases() -> Vec<BadCase> {
    [
        bad_syntax_and_keys(),
        bad_units_and_numbers(),
        bad_rules_and_tables(),
    ]
    .concat()
}

/// Files broken in their syntax or their keys.
fn bad_syntax_and_keys() -> Vec<BadCase> {
    vec![
        ("syntax error", replace("legs = 2", "legs = = 2"), "line 6"),
        (
            "unclosed string",
            replace("\"PZT-5A\"", "\"PZT-5A"),
            "line 3",
        ),
        (
            "unknown top-level key",
            format!("colour = \"red\"\n{GOOD}"),
            "colour",
        ),
        (
            "unknown table",
            format!("{GOOD}[extras]\nx = 1\n"),
            "extras",
        ),
        (
            "unknown key in robot",
            replace("legs = 2", "legs = 2\nwings = 2"),
            "wings",
        ),
        (
            "unknown key in bounds",
            replace(
                "leg_width = [\"1 mm\", \"3 mm\"]",
                "leg_width = [\"1 mm\", \"3 mm\"]\nleg_height = \"1 mm\"",
            ),
            "leg_height",
        ),
    ]
}

/// Files with a unit, a material or a number out of its domain.
fn bad_units_and_numbers() -> Vec<BadCase> {
    vec![
        (
            "unknown unit",
            replace("\"2 g\"", "\"2 stone\""),
            "robot.body_mass",
        ),
        (
            "wrong dimension",
            replace("\"2 g\"", "\"2 mm\""),
            "robot.body_mass",
        ),
        (
            "unknown piezo",
            replace("\"PZT-5A\"", "\"PZT-9Z\""),
            "materials.piezo",
        ),
        (
            "unknown metal",
            replace("\"brass\"", "\"unobtainium\""),
            "materials.metal",
        ),
        (
            "negative size",
            replace("leg_length = \"10 mm\"", "leg_length = \"-10 mm\""),
            "design.leg_length",
        ),
        (
            "zero size",
            replace("leg_width = \"2 mm\"", "leg_width = 0"),
            "design.leg_width",
        ),
        (
            "zero lower bound",
            replace("[\"10 V\", \"100 V\"]", "[0, \"100 V\"]"),
            "bounds.voltage",
        ),
        (
            "nan",
            replace("friction = 0.3", "friction = nan"),
            "substrate.friction",
        ),
        (
            "nan string",
            replace("\"2 g\"", "\"NaN g\""),
            "robot.body_mass",
        ),
        (
            "infinite",
            replace("friction = 0.3", "friction = inf"),
            "substrate.friction",
        ),
        (
            "infinite upper frequency",
            replace("[\"10 Hz\", \"2 kHz\"]", "[\"10 Hz\", inf]"),
            "bounds.frequency",
        ),
        (
            "low > high",
            replace("[\"4 mm\", \"12 mm\"]", "[\"12 mm\", \"4 mm\"]"),
            "bounds.leg_length",
        ),
        (
            "friction too high",
            replace("friction = 0.3", "friction = 12"),
            "substrate.friction",
        ),
        (
            "friction zero",
            replace("friction = 0.3", "friction = 0"),
            "substrate.friction",
        ),
        (
            "margin below 1",
            replace("friction_margin = 1.2", "friction_margin = 0.8"),
            "constraints.friction_margin",
        ),
        (
            "ratio below 2",
            replace("friction_margin = 1.2", "min_frequency_ratio = 1.5"),
            "constraints.min_frequency_ratio",
        ),
    ]
}

/// Files that break a rule of the problem: margins, thickness rules, the tables and bounds it
/// needs.
fn bad_rules_and_tables() -> Vec<BadCase> {
    vec![
        (
            "metal thickness under wang",
            replace(
                "leg_length = \"10 mm\"",
                "leg_length = \"10 mm\"\nmetal_thickness = \"100 um\"",
            ),
            "design.metal_thickness",
        ),
        (
            "body mass twice",
            replace(
                "frequency = [\"10 Hz\", \"2 kHz\"]",
                "frequency = [\"10 Hz\", \"2 kHz\"]\nbody_mass = [\"1 g\", \"3 g\"]",
            ),
            "bounds.body_mass",
        ),
        (
            "missing materials",
            GOOD.replace("[materials]\npiezo = \"PZT-5A\"\nmetal = \"brass\"\n", ""),
            "materials",
        ),
        (
            "missing friction",
            replace("friction = 0.3", ""),
            "substrate.friction",
        ),
        (
            "missing bound",
            replace("leg_width = [\"1 mm\", \"3 mm\"]\n", ""),
            "bounds.leg_width",
        ),
        (
            "wrong type legs",
            replace("legs = 2", "legs = \"two\""),
            "robot.legs",
        ),
        (
            "fractional legs",
            replace("legs = 2", "legs = 2.5"),
            "robot.legs",
        ),
        (
            "bad thickness rule",
            replace("thickness_rule = \"wang\"", "thickness_rule = \"thick\""),
            "robot.thickness_rule",
        ),
        (
            "bound with three values",
            replace("[\"4 mm\", \"12 mm\"]", "[\"4 mm\", \"8 mm\", \"12 mm\"]"),
            "bounds.leg_length",
        ),
        (
            "inline piezo missing d31",
            replace(
                "piezo = \"PZT-5A\"",
                "piezo = { youngs_modulus = \"61 GPa\", density = \"7750 kg/m^3\", max_field = \"0.5 V/um\" }",
            ),
            "materials.piezo.d31",
        ),
        (
            "inline metal wrong unit",
            replace(
                "metal = \"brass\"",
                "metal = { youngs_modulus = \"100 kg\", density = \"8500 kg/m^3\" }",
            ),
            "materials.metal.youngs_modulus",
        ),
        (
            "string where table",
            replace("[substrate]\nfriction = 0.3", "substrate = \"rough\""),
            "substrate",
        ),
        (
            "simulation modes out of range",
            format!("{GOOD}[simulation]\nmodes = 0\n"),
            "simulation.modes",
        ),
        (
            "kinetic above static",
            format!("{GOOD}[simulation]\nstatic_friction = 0.2\nkinetic_friction = 0.4\n"),
            "simulation.kinetic_friction",
        ),
        (
            "tip deflection fraction above 1",
            replace("friction_margin = 1.2", "max_tip_deflection = 2"),
            "constraints.max_tip_deflection",
        ),
    ]
}

#[test]
fn every_bad_problem_file_gets_exit_2_and_names_the_key() {
    let dir = temp_dir();
    let cases = bad_cases();
    assert!(cases.len() >= 30);
    for (i, (case, body, key)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{i}.toml"), body.as_bytes());
        for cmd in ["evaluate", "optimize"] {
            let o = run(&[
                cmd,
                p.to_str().expect("path"),
                "--starts",
                "2",
                "--model",
                "formula",
            ][..if cmd == "evaluate" { 2 } else { 6 }]);
            let msg = text(&o);
            assert_eq!(o.status.code(), Some(2), "{case} ({cmd}): {msg}");
            assert!(
                msg.contains(key),
                "{case} ({cmd}): message does not name `{key}`: {msg}"
            );
            assert!(!msg.contains("panicked"), "{case}: {msg}");
        }
    }
}

#[test]
fn errors_give_line_and_column() {
    let dir = temp_dir();
    let p = write(
        dir.path(),
        "x.toml",
        replace("[\"4 mm\", \"12 mm\"]", "[\"12 mm\", \"4 mm\"]").as_bytes(),
    );
    let o = run(&["evaluate", p.to_str().expect("path")]);
    let msg = text(&o);
    // leg_length is on line 13 of GOOD; its value starts at column 14.
    assert!(msg.contains("line 13, column 14"), "{msg}");
    assert!(msg.contains("low 0.012 > high 0.004"), "{msg}");
}

#[test]
fn files_that_are_not_problems_get_exit_2() {
    let dir = temp_dir();
    let empty = write(dir.path(), "empty.toml", b"");
    let binary = write(
        dir.path(),
        "binary.toml",
        &[0u8, 159, 146, 150, 255, 0, 1, 2],
    );
    let big = write(dir.path(), "big.toml", &vec![b'#'; 10 * 1024 * 1024]);
    let missing = dir.path().join("missing.toml");
    for (case, path, needle) in [
        ("empty", empty, "materials"),
        ("binary", binary, "not a text file"),
        ("10 MB", big, "materials"),
        ("directory", dir.path().to_path_buf(), "cannot read"),
        ("missing", missing, "cannot read"),
    ] {
        let start = std::time::Instant::now();
        let o = run(&["evaluate", path.to_str().expect("path")]);
        let msg = text(&o);
        assert_eq!(o.status.code(), Some(2), "{case}: {msg}");
        assert!(msg.contains(needle), "{case}: {msg}");
        assert!(start.elapsed().as_secs() < 20, "{case} took too long");
    }
}

#[test]
fn usage_errors_get_exit_2_and_help_exit_0() {
    assert_eq!(run(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(run(&["optimize"]).status.code(), Some(2));
    assert_eq!(
        run(&[
            "optimize",
            "--model",
            "formula",
            "problems/pzt5a_brass_quad.toml",
            "--starts",
            "0"
        ])
        .status
        .code(),
        Some(2)
    );
    for sub in ["evaluate", "optimize", "materials", "paper"] {
        let o = run(&[sub, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{sub}");
    }
}

#[test]
fn shipped_problems_evaluate() {
    for entry in std::fs::read_dir("problems").expect("problems") {
        let p = entry.expect("entry").path();
        if p.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let o = run(&["evaluate", p.to_str().expect("path"), "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        for key in [
            "speed",
            "step_length",
            "mu_max",
            "natural_frequency",
            "zeta",
            "alpha_f",
            "theta",
            "tip_deflection",
            "total_mass",
            "leg_mass",
            "electric_field",
        ] {
            assert!(v["performance"][key].is_number(), "{key}");
        }
        assert!(v["performance"]["net_motion"].is_boolean());
        for key in [
            "piezo_thickness",
            "metal_thickness",
            "leg_length",
            "leg_width",
            "body_mass",
            "voltage",
            "frequency",
        ] {
            assert!(v["design"][key].as_f64().is_some_and(|x| x > 0.0), "{key}");
        }
        assert!(v["constraints"].as_array().is_some_and(|c| {
            c.iter()
                .all(|c| c["name"].is_string() && c["satisfied"].is_boolean())
        }));
    }
}

#[test]
fn strict_evaluate_fails_on_a_violated_constraint() {
    let dir = temp_dir();
    // 150 V over 127 um is 1.18 V/um, above PZT-5A's 0.5 V/um.
    let p = write(
        dir.path(),
        "hot.toml",
        replace("voltage = \"60 V\"", "voltage = \"150 V\"").as_bytes(),
    );
    let path = p.to_str().expect("path");
    assert_eq!(run(&["evaluate", path]).status.code(), Some(0));
    let o = run(&["evaluate", path, "--strict"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("VIOLATED"));
}

#[test]
fn infeasible_problem_exits_3_naming_the_constraint() {
    let dir = temp_dir();
    // A 500 g body on two small legs: mu_max cannot reach 1.2*0.3 anywhere in the bounds.
    let p = write(
        dir.path(),
        "heavy.toml",
        replace("body_mass = \"2 g\"", "body_mass = \"500 g\"").as_bytes(),
    );
    let o = run(&[
        "optimize",
        "--model",
        "formula",
        p.to_str().expect("path"),
        "--json",
        "--starts",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["status"], "infeasible");
    assert_eq!(v["infeasibility"]["constraint"], "friction_margin");
    assert!(
        v["infeasibility"]["smallest_violation"]
            .as_f64()
            .is_some_and(|x| x > 0.0)
    );
}

fn without_wall_time(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(s) = v.get_mut("solver").and_then(|s| s.as_object_mut()) {
        s.remove("wall_time");
    }
    v
}

#[test]
fn optimize_json_is_identical_across_thread_counts() {
    let p = "problems/pzt4_aluminium_biped.toml";
    let one = run(&[
        "optimize",
        "--model",
        "formula",
        p,
        "--json",
        "--threads",
        "1",
        "--seed",
        "7",
    ]);
    let two = run(&[
        "optimize",
        "--model",
        "formula",
        p,
        "--json",
        "--threads",
        "2",
        "--seed",
        "7",
    ]);
    assert_eq!(one.status.code(), Some(0));
    let a: serde_json::Value = serde_json::from_slice(&one.stdout).expect("json");
    let b: serde_json::Value = serde_json::from_slice(&two.stdout).expect("json");
    assert_eq!(without_wall_time(a), without_wall_time(b));
}

#[test]
fn optimize_with_every_variable_fixed_is_an_evaluation() {
    // regression: no free variable used to panic in the SQP's eigen-decomposition
    let dir = temp_dir();
    let body = GOOD
        .replace("[\"50 um\", \"300 um\"]", "\"127 um\"")
        .replace("[\"4 mm\", \"12 mm\"]", "\"10 mm\"")
        .replace("[\"1 mm\", \"3 mm\"]", "\"2 mm\"")
        .replace("[\"10 V\", \"100 V\"]", "\"60 V\"")
        .replace("[\"10 Hz\", \"2 kHz\"]", "\"1 kHz\"");
    let p = write(dir.path(), "fixed.toml", body.as_bytes());
    let o = run(&[
        "optimize",
        "--model",
        "formula",
        p.to_str().expect("path"),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let e = run(&["evaluate", p.to_str().expect("path"), "--json"]);
    let w: serde_json::Value = serde_json::from_slice(&e.stdout).expect("json");
    // the same design, up to the exp(ln x) round trip of the log variables
    let (a, b) = (
        v["performance"]["speed"].as_f64().expect("speed"),
        w["performance"]["speed"].as_f64().expect("speed"),
    );
    assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    assert_eq!(v["bounds"].as_array().map(Vec::len), Some(0));
}

#[test]
fn optimize_out_writes_the_json_file() {
    let dir = temp_dir();
    let out = dir.path().join("opt.json");
    let o = run(&[
        "optimize",
        "--model",
        "formula",
        "problems/pzt5a_brass_quad.toml",
        "--out",
        out.to_str().expect("path"),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&out).expect("file")).expect("json");
    assert_eq!(v["status"], "optimal");
    assert!(
        v["solver"]["kkt_residual"]
            .as_f64()
            .is_some_and(|k| k < 1e-8)
    );
    assert!(v["bounds"].as_array().is_some_and(|b| {
        b.iter()
            .all(|b| b["shadow_price"].is_number() && b["active"].is_boolean())
    }));
    // no temporary file is left beside it
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 1);
}

#[test]
fn closed_pipe_is_not_a_panic() {
    let mut child = bin()
        .args(["materials"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("wait");
    assert_ne!(
        o.status.code(),
        Some(101),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
}

#[test]
fn paper_figures_are_written() {
    let dir = temp_dir();
    let o = run(&[
        "paper",
        "--out",
        dir.path().to_str().expect("path"),
        "--points",
        "11",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let fig3 = std::fs::read_to_string(dir.path().join("fig3.csv")).expect("fig3");
    let last = fig3.lines().last().expect("rows");
    // zeta = 1: a2/a4 = 0.6515 (Fig. 3's right end)
    let y: f64 = last
        .split(',')
        .nth(1)
        .expect("col")
        .parse()
        .expect("number");
    assert!((y - 0.6515).abs() < 5e-5);
    assert!(dir.path().join("fig3.svg").exists() && dir.path().join("fig4.svg").exists());
    let fig4 = std::fs::read_to_string(dir.path().join("fig4.csv")).expect("fig4");
    assert!(fig4.lines().next().expect("header").contains("0.3673"));
}

#[test]
fn check_passes_on_shipped_problems_and_fails_when_a_material_moves() {
    // the shipped expected files hold.
    let o = run(&["check", "problems", "--quiet", "--model", "formula"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // A temp copy with the PZT-4 modulus changed from 80 to 82 GPa must fail, naming the
    // problem and a design variable that moved.
    let dir = temp_dir();
    let copy = dir.path().join("problems");
    std::fs::create_dir_all(copy.join("expected")).expect("mkdir");
    let name = "pzt4_aluminium_biped";
    let body = std::fs::read_to_string(format!("problems/{name}.toml")).expect("read");
    let changed = body.replacen(
        "youngs_modulus = \"80 GPa\"",
        "youngs_modulus = \"82 GPa\"",
        1,
    );
    assert_ne!(body, changed);
    write(&copy, &format!("{name}.toml"), changed.as_bytes());
    std::fs::copy(
        format!("problems/expected/{name}.json"),
        copy.join(format!("expected/{name}.json")),
    )
    .expect("copy");
    let o = run(&[
        "check",
        copy.to_str().expect("path"),
        "--json",
        "--model",
        "formula",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let p = &v["problems"][0];
    assert_eq!(p["problem"], "pzt4_aluminium_biped");
    assert_eq!(p["result"], "moved");
    let moved: Vec<&str> = p["changes"]
        .as_array()
        .expect("changes")
        .iter()
        .filter_map(|c| c["quantity"].as_str())
        .collect();
    assert!(
        moved.contains(&"formula: speed") && moved.contains(&"formula: frequency"),
        "{moved:?}"
    );
    // --bless rewrites it, after which the copy passes.
    assert_eq!(
        run(&[
            "check",
            copy.to_str().expect("path"),
            "--bless",
            "--model",
            "formula"
        ])
        .status
        .code(),
        Some(0)
    );
    assert_eq!(
        run(&["check", copy.to_str().expect("path"), "--model", "formula"])
            .status
            .code(),
        Some(0)
    );
}

/// A changed verdict fails the check as a moved optimum does: the quad's formula optimum
/// simulates `backwards` (its expected file says so); a file that says `walks` fails with
/// the verdict named, old and new.
#[test]
fn check_fails_when_a_verdict_changes() {
    let dir = temp_dir();
    let copy = dir.path().join("problems");
    std::fs::create_dir_all(copy.join("expected")).expect("mkdir");
    let name = "pzt5a_brass_quad";
    std::fs::copy(
        format!("problems/{name}.toml"),
        copy.join(format!("{name}.toml")),
    )
    .expect("copy");
    let expected = std::fs::read_to_string(format!("problems/expected/{name}.json")).expect("read");
    let walks = expected.replacen("\"verdict\": \"backwards\"", "\"verdict\": \"walks\"", 1);
    assert_ne!(expected, walks, "the shipped record says backwards");
    write(&copy, &format!("expected/{name}.json"), walks.as_bytes());
    let o = run(&[
        "check",
        copy.to_str().expect("path"),
        "--json",
        "--model",
        "formula",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let changes = v["problems"][0]["changes"].as_array().expect("changes");
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(changes[0]["quantity"], "formula: verdict");
    assert_eq!(changes[0]["old"], "walks");
    assert_eq!(changes[0]["new"], "backwards");
}

#[test]
fn check_without_expected_file_fails() {
    let dir = temp_dir();
    write(dir.path(), "p.toml", GOOD.as_bytes());
    let o = run(&[
        "check",
        dir.path().to_str().expect("path"),
        "--model",
        "formula",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("no expected result"));
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let o = run(&[
        "simulate",
        "problems/pzt5a_brass_quad.toml",
        "--json",
        "--cycles",
        "40",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert!(v["settled"].is_boolean());
    for k in ["periods", "modes", "relative_difference"] {
        assert!(v[k].is_number(), "{k}");
    }
    for k in [
        "speed",
        "step_length",
        "step_spread",
        "slip_fraction",
        "peak_friction",
        "stick_fundamental",
    ] {
        assert!(v["simulated"][k].is_number(), "simulated.{k}");
    }
    for k in ["speed", "step_length", "natural_frequency"] {
        assert!(v["analytic"][k].is_number(), "analytic.{k}");
    }
    assert_eq!(v["periods"], 40);
    assert_eq!(v["modes"], 3);
    let scan = run(&[
        "simulate",
        "problems/pzt5a_brass_quad.toml",
        "--json",
        "--cycles",
        "30",
        "--frequency-scan",
        "300 Hz",
        "1.5 kHz",
        "4",
    ]);
    assert_eq!(scan.status.code(), Some(0), "{}", text(&scan));
    let s: serde_json::Value = serde_json::from_slice(&scan.stdout).expect("json");
    assert_eq!(s["points"].as_array().map(Vec::len), Some(4));
    assert!(s["peak_frequency"].is_number());
    // The ceiling is the last frequency of the leading points whose simulated speed is within
    // 10% of the formula's, or null when the first point already disagrees.
    let agrees = |p: &serde_json::Value| {
        let (sim, formula) = (p["simulated_speed"].as_f64(), p["analytic_speed"].as_f64());
        let (sim, formula) = (sim.expect("simulated"), formula.expect("analytic"));
        formula != 0.0 && ((sim - formula) / formula).abs() <= 0.1
    };
    let points = s["points"].as_array().expect("points");
    let leading = points.iter().take_while(|p| agrees(p)).last();
    assert_eq!(
        s["agreement_ceiling"],
        leading.map_or(serde_json::Value::Null, |p| p["frequency"].clone())
    );
    assert_eq!(
        run(&[
            "simulate",
            "problems/pzt5a_brass_quad.toml",
            "--frequency-scan",
            "1 kHz",
            "10 mm",
            "3"
        ])
        .status
        .code(),
        Some(2)
    );
    assert_eq!(
        run(&[
            "simulate",
            "problems/pzt5a_brass_quad.toml",
            "--damping",
            "1.5"
        ])
        .status
        .code(),
        Some(2)
    );
    // a trajectory too large to hold is refused up front, not run out of memory
    let o = run(&[
        "simulate",
        "problems/pzt5a_brass_quad.toml",
        "--cycles",
        "1000000",
        "--csv",
        "/dev/null",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("fewer --cycles"));
}

#[test]
fn optimize_validate_simulates_the_optimum() {
    let o = run(&[
        "optimize",
        "--model",
        "formula",
        "problems/pzt4_aluminium_biped.toml",
        "--json",
        "--cycles",
        "40",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["model"], "formula");
    let sim = v["validation"]["simulated_speed"].as_f64().expect("speed");
    let formula = v["performance"]["speed"].as_f64().expect("speed");
    let ratio = v["validation"]["ratio"].as_f64().expect("ratio");
    assert!((ratio - sim / formula).abs() < 1e-12);
    assert!(sim.is_finite());
}

/// The same command with `--threads 1` and with `--threads 2`.
fn at_one_and_two_threads(args: &[&str]) -> (Output, Output) {
    let with = |t: &str| run(&[args, &["--threads", t]].concat());
    (with("1"), with("2"))
}

/// Asserts that a command succeeds and prints the same with one thread and with two.
fn assert_thread_count_changes_nothing(args: &[&str]) {
    let (a, b) = at_one_and_two_threads(args);
    assert_eq!(a.status.code(), Some(0), "{}", text(&a));
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn pareto_and_check_json_are_identical_across_thread_counts() {
    assert_thread_count_changes_nothing(&[
        "pareto",
        "problems/pzt4_aluminium_biped.toml",
        "--json",
        "--points",
        "6",
        "--starts",
        "8",
    ]);
    let check = |t: &str| {
        run(&[
            "check",
            "problems",
            "--json",
            "--threads",
            t,
            "--model",
            "formula",
        ])
    };
    let (a, b) = (check("1"), check("2"));
    assert_eq!(a.status.code(), Some(0), "{}", text(&a));
    assert_eq!(a.stdout, b.stdout);
    // and across runs
    assert_eq!(check("2").stdout, b.stdout);
}

#[test]
fn sigint_leaves_the_old_output_whole() {
    let dir = temp_dir();
    let out = dir.path().join("front.csv");
    std::fs::write(&out, "old contents\n").expect("write");
    // A front that would take minutes: interrupted long before it writes.
    let mut child = bin()
        .args([
            "pareto",
            "problems/pzt5a_brass_quad.toml",
            "--points",
            "5000",
            "--csv",
            out.to_str().expect("path"),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(killed.success());
    let status = child.wait().expect("wait");
    assert!(!status.success());
    assert_eq!(
        std::fs::read_to_string(&out).expect("read"),
        "old contents\n"
    );
}

/// Runs the binary under `umask` (set by the shell, which then execs it).
#[cfg(unix)]
fn run_with_umask(umask: &str, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("umask {umask} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_stickslip"))
        .args(args)
        .output()
        .expect("run stickslip under sh")
}

#[cfg(unix)]
fn mode(path: &Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path)
        .expect("written")
        .permissions()
        .mode()
        & 0o777
}

/// `optimize --out FILE` under a umask; it must succeed.
#[cfg(unix)]
fn optimize_out_with_umask(umask: &str, out: &Path) {
    let args = [
        "optimize",
        "--model",
        "formula",
        "problems/pzt5a_brass_quad.toml",
        "--quiet",
    ];
    let o = run_with_umask(
        umask,
        &[&args[..], &["--out", out.to_str().expect("path")]].concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

/// Written files respect the umask: 0644 under 022, as a plain create gives.
#[cfg(unix)]
#[test]
fn written_files_are_0644_under_umask_022() {
    let dir = temp_dir();
    let json = dir.path().join("opt.json");
    optimize_out_with_umask("022", &json);
    assert_eq!(mode(&json), 0o644, "{:o}", mode(&json));
    // A CSV and a PNG, which the bitmap backend writes by name.
    let (csv, png) = (dir.path().join("front.csv"), dir.path().join("front.png"));
    let o = run_with_umask(
        "022",
        &[
            "pareto",
            "problems/pzt5a_brass_quad.toml",
            "--points",
            "3",
            "--csv",
            csv.to_str().expect("path"),
            "--plot",
            png.to_str().expect("path"),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!((mode(&csv), mode(&png)), (0o644, 0o644));
    // A file written over keeps its own mode, as with a plain create.
    std::fs::set_permissions(&json, std::os::unix::fs::PermissionsExt::from_mode(0o640))
        .expect("chmod");
    optimize_out_with_umask("022", &json);
    assert_eq!(mode(&json), 0o640, "{:o}", mode(&json));
    // no temporary file is left beside them
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 3);
}

/// ... and 0600 under 077.
#[cfg(unix)]
#[test]
fn written_files_are_0600_under_umask_077() {
    let dir = temp_dir();
    let json = dir.path().join("opt.json");
    optimize_out_with_umask("077", &json);
    assert_eq!(mode(&json), 0o600, "{:o}", mode(&json));
}

/// A failed write names the file the user asked for, not a temporary one.
#[test]
fn a_write_into_a_missing_folder_names_the_users_path() {
    let dir = temp_dir();
    for name in ["opt.json", "front.png"] {
        let target = dir.path().join("missing").join(name);
        let target = target.to_str().expect("path");
        let flag = if name.ends_with(".png") {
            "--plot"
        } else {
            "--out"
        };
        let args = if flag == "--plot" {
            vec!["pareto", "problems/pzt5a_brass_quad.toml", "--points", "3"]
        } else {
            vec![
                "optimize",
                "--model",
                "formula",
                "problems/pzt5a_brass_quad.toml",
                "--quiet",
            ]
        };
        let o = bin().args(args).args([flag, target]).output().expect("run");
        let message = text(&o);
        assert_eq!(o.status.code(), Some(2), "{message}");
        assert!(message.contains(target), "{message}");
        assert!(!message.contains(".stickslip-"), "{message}");
        assert!(!message.contains("at path"), "{message}");
    }
}

#[test]
fn simulation_model_json_is_identical_across_thread_counts() {
    let (a, b) = at_one_and_two_threads(&[
        "optimize",
        "problems/pzt4_aluminium_biped.toml",
        "--json",
        "--starts",
        "6",
        "--modes",
        "1",
    ]);
    assert_eq!(a.status.code(), Some(0), "{}", text(&a));
    let strip = |o: &std::process::Output| {
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        v["solver"]["wall_time"] = serde_json::Value::Null;
        v
    };
    let (va, vb) = (strip(&a), strip(&b));
    assert_eq!(va["model"], "simulation");
    assert!(va["simulated"]["speed"].as_f64().expect("speed") > 0.0);
    assert_eq!(va, vb);
}

/// Continuation (sweeps) and the ranking's parallel pairs decide nothing by timing: the same
/// JSON for one thread and two.
#[test]
fn formula_sweep_and_rank_json_are_identical_across_thread_counts() {
    assert_thread_count_changes_nothing(&[
        "sweep",
        "problems/pzt5a_brass_quad.toml",
        "--param",
        "friction",
        "--from",
        "0.1",
        "--to",
        "0.5",
        "--steps",
        "7",
        "--optimize",
        "--model",
        "formula",
        "--no-validate",
        "--json",
    ]);
    assert_thread_count_changes_nothing(&[
        "rank",
        "problems/pzt5a_brass_quad.toml",
        "--piezo",
        "PZT-5A",
        "--model",
        "formula",
        "--no-validate",
        "--json",
    ]);
}

/// Every kind of bad output path fails at once with exit 2 and one message naming it, before
/// the work (a simulation-model optimum takes seconds), and writes nothing.
#[test]
fn bad_output_paths_fail_before_the_work() {
    let dir = temp_dir();
    let root = dir.path();
    let file = write(root, "plain.txt", b"not a folder");
    let checked = root.join("checked");
    std::fs::create_dir(&checked).expect("dir");
    write(&checked, "p.toml", GOOD.as_bytes());
    write(&checked, "expected", b"a file, not a folder");
    let path = |p: &Path| p.to_str().expect("path").to_string();
    let (under_file, missing) = (
        |n: &str| path(&file.join(n)),
        |n: &str| path(&root.join("missing").join(n)),
    );
    let quad = "problems/pzt5a_brass_quad.toml";
    let sweep = "sweep QUAD --param legs --from 2 --to 6 --plot";
    // (command line, QUAD for the problem and PATH for the bad path; the path; the reason)
    let cases = [
        (
            "optimize QUAD --out PATH",
            "o.txt".to_string(),
            "must end in .toml or .json",
        ),
        ("optimize QUAD --out PATH", missing("o.toml"), "no folder"),
        ("optimize QUAD --csv PATH", under_file("o.csv"), "no folder"),
        (
            "pareto QUAD --plot PATH",
            "f.pdf".into(),
            "must end in .svg or .png",
        ),
        ("pareto QUAD --plot PATH", missing("f.png"), "no folder"),
        ("rank QUAD --csv PATH", missing("r.csv"), "no folder"),
        (
            &format!("{sweep} PATH"),
            "s.jpg".into(),
            "must end in .svg or .png",
        ),
        ("simulate QUAD --csv PATH", path(&checked), "is a folder"),
        ("evaluate QUAD --csv PATH", missing("e.csv"), "no folder"),
        (
            "paper --out PATH",
            "figures.pdf".into(),
            "must end in .svg or .png",
        ),
        ("paper --out PATH", under_file("figs"), "is not a folder"),
        (
            "check PATH --bless",
            path(&checked),
            "/expected: not a folder",
        ),
    ];
    for (line, named, why) in cases {
        let args: Vec<String> = line
            .split(' ')
            .map(|a| a.replace("QUAD", quad).replace("PATH", &named))
            .collect();
        let before = std::fs::read_dir(root).expect("dir").count();
        let started = std::time::Instant::now();
        let o = bin().args(&args).arg("--quiet").output().expect("run");
        let message = text(&o);
        assert_eq!(o.status.code(), Some(2), "{line}: {message}");
        let took = started.elapsed().as_secs_f64();
        assert!(took < 3.0, "{line} took {took} s");
        assert_eq!(
            message.matches(named.as_str()).count(),
            1,
            "{line}: {message}"
        );
        assert!(message.contains(why), "{line}: {message}");
        assert!(
            message.matches("os error").count() <= 1,
            "{line}: {message}"
        );
        assert_eq!(message.lines().count(), 1, "{line}: {message}");
        assert_eq!(
            std::fs::read_dir(root).expect("dir").count(),
            before,
            "{line}"
        );
        assert_eq!(
            std::fs::read_dir(&checked).expect("dir").count(),
            2,
            "{line}"
        );
        assert!(
            !Path::new(&named).exists() || named == path(&checked),
            "{named}"
        );
    }
}

/// `paper --out DIR/NAME.png` creates a missing DIR, as a folder for --out is created.
#[test]
fn paper_creates_the_missing_folder_of_its_plot_file() {
    let dir = temp_dir();
    let plot = dir.path().join("new").join("deeper").join("p.png");
    let o = run(&[
        "paper",
        "--out",
        plot.to_str().expect("path"),
        "--points",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(dir.path().join("new/deeper/p-fig3.png").is_file());
    assert!(dir.path().join("new/deeper/p-fig4.csv").is_file());
}

/// A plot that cannot be written says what the system said once, not twice.
#[test]
fn a_failed_plot_write_says_the_reason_once() {
    let o = run(&[
        "pareto",
        "problems/pzt5a_brass_quad.toml",
        "--plot",
        "/nonexistent/f.png",
    ]);
    let message = text(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert_eq!(
        message.trim(),
        "stickslip: --plot /nonexistent/f.png: no folder /nonexistent"
    );
}

/// `evaluate --model` says that evaluate reports both models and which commands take the
/// flag, instead of clap's suggestion of `--modes`.
#[test]
fn evaluate_model_says_which_commands_take_it() {
    for args in [
        &[
            "evaluate",
            "problems/pzt5a_brass_quad.toml",
            "--model",
            "formula",
        ][..],
        &[
            "evaluate",
            "--model",
            "simulation",
            "problems/pzt5a_brass_quad.toml",
        ],
        &["evaluate", "problems/pzt5a_brass_quad.toml", "--model"],
    ] {
        let o = run(args);
        let message = text(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(
            message.trim(),
            "stickslip: evaluate has no --model: it reports both models; \
             --model is taken by optimize, pareto, rank, sweep, check"
        );
    }
}

/// A misspelt material is answered with the library's names and the nearest of them.
#[test]
fn a_misspelt_material_suggests_the_nearest_name() {
    let dir = temp_dir();
    let cases = [
        (
            replace("metal = \"brass\"", "metal = \"bras\""),
            "unknown metal `bras`",
            "did you mean `brass`?",
        ),
        (
            replace("\"PZT-5A\"", "\"PZT-5AA\""),
            "unknown piezo `PZT-5AA`",
            "did you mean `PZT-5A`?",
        ),
    ];
    for (source, unknown, hint) in cases {
        let p = write(dir.path(), "p.toml", source.as_bytes());
        let o = run(&["evaluate", p.to_str().expect("path"), "--no-validate"]);
        let message = text(&o);
        assert_eq!(o.status.code(), Some(2), "{message}");
        assert!(
            message.contains(unknown) && message.contains("(known: "),
            "{message}"
        );
        assert!(message.contains(hint), "{message}");
    }
    let far = write(
        dir.path(),
        "far.toml",
        replace("\"brass\"", "\"wood\"").as_bytes(),
    );
    let message = text(&run(&["evaluate", far.to_str().expect("path")]));
    assert!(
        message.contains("unknown metal `wood`") && !message.contains("did you mean"),
        "{message}"
    );
    let o = run(&[
        "rank",
        "problems/pzt5a_brass_quad.toml",
        "--metal",
        "titanum",
        "--model",
        "formula",
    ]);
    let message = text(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(message.contains("unknown metal `titanum`"), "{message}");
    assert!(message.contains("did you mean `titanium`?"), "{message}");
}

/// An unknown key is named by its parsed path, whatever comment its table's header carries:
/// `init`'s template with a misspelt bound, and a key misspelt under every commented header.
#[test]
fn unknown_keys_under_commented_headers_are_named_by_path() {
    let dir = temp_dir();
    let template = dir.path().join("t.toml");
    let o = run(&["init", template.to_str().expect("path")]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let source = std::fs::read_to_string(&template).expect("template");
    let (head, tail) = source.split_once("\n[bounds]").expect("[bounds]");
    let (header, rest) = tail.split_once('\n').expect("header line");
    assert!(header.contains('#'), "{header}");
    let edited = format!("{head}\n[bounds]{header}\nleg_lenght = \"5 mm\"\n{rest}");
    let p = write(dir.path(), "t.toml", edited.as_bytes());
    let message = text(&run(&["evaluate", p.to_str().expect("path")]));
    assert!(message.contains("key `bounds.leg_lenght`"), "{message}");
    assert!(!message.contains("what optimize"), "{message}");
    for table in [
        "materials",
        "robot",
        "substrate",
        "bounds",
        "constraints",
        "design",
    ] {
        let commented: String = GOOD
            .lines()
            .map(|l| match l.strip_prefix('[') {
                Some(_) => format!("{l}    # a comment [with] brackets = and equals\n"),
                None => format!("{l}\n"),
            })
            .collect();
        let header = format!("[{table}]    # a comment [with] brackets = and equals\n");
        let source = commented.replacen(&header, &format!("{header}zzz_{table} = 1\n"), 1);
        assert_ne!(source, commented, "{table}");
        let p = write(dir.path(), "c.toml", source.as_bytes());
        let message = text(&run(&[
            "evaluate",
            p.to_str().expect("path"),
            "--no-validate",
        ]));
        assert!(
            message.contains(&format!("key `{table}.zzz_{table}`")),
            "{message}"
        );
        assert!(!message.contains("a comment"), "{message}");
    }
}
