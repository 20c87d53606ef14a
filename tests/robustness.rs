//! Robustness: `[tolerances]` read and refused on their lines, the sample of the tolerance
//! box, every listed case re-run by `simulate` to its speed, the quantiles and the yield by
//! their rule, the fragility of a simulated optimum, and figures that do not depend on the
//! thread count.

mod common;
use common::shipped;

use std::process::Command;

use stickslip::model::{Design, ThicknessRule, Variable};
use stickslip::problem::{Damping, Problem, SimulationSettings};
use stickslip::robust::robustness::{Case, summary};
use stickslip::robust::sample::{Draw, latin_hypercube};
use stickslip::robust::{percentile, robustness, sensitivity};
use stickslip::simulate::simulate;

/// The shipped quad built to tolerances.
fn tolerant_quad() -> Problem {
    shipped("pzt5a_brass_quad_tolerances")
}

/// The simulation model's optimum of `pzt5a_brass_quad` (`optimize --json`, default
/// settings): 52.07 mm/s at damping 0.01, slip fraction 0.97.
fn quad_optimum(p: &Problem) -> Design<f64> {
    let mut d = p.design.expect("a [design]");
    d.piezo_thickness = 6.515886396338418e-05;
    d.leg_length = 0.007625982266026067;
    d.leg_width = 0.002660197360003101;
    d.voltage = 32.579399404188635;
    d.frequency = 988.7969833178736;
    d
}

#[test]
fn every_listed_case_rerun_with_simulate_gives_its_speed() {
    let mut p = tolerant_quad();
    let mut tol = p.tolerances.clone().expect("[tolerances]");
    tol.samples = 8;
    p.tolerances = None;
    let design = quad_optimum(&p);
    let r = robustness(&p, &design, &p.simulation, &tol).expect("positive samples");
    let json = serde_json::to_value(&r).expect("json");
    let cases = json["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 8);
    for (c, case) in cases.iter().zip(&r.cases) {
        // re-run from the JSON's values alone, as a user would with `simulate --design`
        let mut q = p.clone();
        q.model.thickness_rule = match c["thickness_rule"].as_str() {
            Some("free") => ThicknessRule::Free,
            _ => ThicknessRule::Wang,
        };
        let text = serde_json::json!({"design": c["design"]}).to_string();
        let d = q.design_from_json(&text).expect("a case's design");
        let s = SimulationSettings {
            static_friction: c["static_friction"].as_f64().expect("static"),
            kinetic_friction: c["kinetic_friction"].as_f64().expect("kinetic"),
            damping_ratio: Damping::Ratio(c["damping_ratio"].as_f64().expect("one ratio")),
            ..p.simulation
        };
        let again = simulate(&q, &d, &s, None).expect("runs").simulated.speed;
        let listed = c["simulated_speed"].as_f64().expect("a speed");
        assert!((again - listed).abs() <= 1e-12, "{again} vs {listed}");
        assert!(case.breaks.is_empty() || case.speed == 0.0);
    }
}

#[test]
fn a_thickness_tolerance_under_wangs_rule_moves_the_piezo_alone() {
    let p = tolerant_quad();
    let tol = p.tolerances.clone().expect("[tolerances]");
    let design = quad_optimum(&p);
    let draws = stickslip::robust::robustness::draws(&p, &design, &p.simulation, &tol)
        .expect("positive samples");
    let ratio = p.model.piezo.youngs_modulus / p.model.metal.youngs_modulus;
    let metal = design.piezo_thickness * ratio.sqrt();
    assert_eq!(draws.len(), 64);
    for d in &draws {
        assert_eq!(d.thickness_rule, ThicknessRule::Free);
        assert_eq!(d.design.metal_thickness, metal);
        let relative = d.design.piezo_thickness / design.piezo_thickness - 1.0;
        assert!(
            relative.abs() <= 0.05 + 1e-15,
            "piezo within 5%: {relative}"
        );
        assert!((0.25..=0.35).contains(&d.static_friction));
        // both coefficients are the substrate's 0.3 in the file: they move as one
        assert_eq!(d.kinetic_friction, d.static_friction);
        let Damping::Ratio(xi) = d.damping_ratio else {
            panic!("one ratio a sample")
        };
        assert!((0.005..=0.02).contains(&xi));
        assert_eq!(d.design.voltage, design.voltage);
    }
}

#[test]
fn the_sample_is_a_latin_hypercube_whatever_the_design() {
    let u = latin_hypercube(3, 16, 7);
    for j in 0..3 {
        let mut cells: Vec<usize> = u.iter().map(|p| (p[j] * 16.0).floor() as usize).collect();
        cells.sort_unstable();
        assert_eq!(cells, (0..16).collect::<Vec<_>>(), "one point a cell");
    }
    assert_eq!(u, latin_hypercube(3, 16, 7), "seeded");
    assert_ne!(u, latin_hypercube(3, 16, 8));
}

/// A case of speed `speed` that walks or not, its other figures irrelevant here.
fn case(speed: f64, walks: bool) -> Case {
    let design = Design::from_array([1e-4, 1e-4, 1e-2, 1e-3, 10.0, 1e3, 1e-3]);
    Case {
        draw: Draw {
            design,
            thickness_rule: ThicknessRule::Wang,
            static_friction: 0.3,
            kinetic_friction: 0.3,
            damping_ratio: Damping::Ratio(0.01),
            description: String::new(),
        },
        speed,
        simulated_speed: Some(speed),
        settled: walks,
        slip_fraction: 0.5,
        walks,
        breaks: Vec::new(),
    }
}

#[test]
fn quantiles_and_yield_follow_the_rule_of_ceil_k_n_over_100() {
    // seven speeds, mm/s, out of order; the one at 0 is a failed leg
    let speeds = [0.030, 0.010, 0.0, 0.050, 0.020, 0.040, 0.025];
    let walks = [true, true, false, true, true, true, false];
    let cases: Vec<Case> = speeds.iter().zip(walks).map(|(&v, w)| case(v, w)).collect();
    let r = summary(cases, 1, 0.022);
    // sorted: 0, 10, 20, 25, 30, 40, 50 mm/s; n = 7
    // p10: ceil(0.7) = 1st = 0; p50: ceil(3.5) = 4th = 25; p90: ceil(6.3) = 7th = 50
    assert_eq!(r.speed.min, 0.0);
    assert_eq!(r.speed.p10, 0.0);
    assert_eq!(r.speed.p50, 0.025);
    assert_eq!(r.speed.p90, 0.050);
    // five walk; of them 30, 40 and 50 mm/s reach 22 mm/s (25 does not walk)
    assert_eq!(r.walks_fraction, 5.0 / 7.0);
    assert_eq!(r.yield_fraction, 3.0 / 7.0);
    assert_eq!(r.worst.map(|c| c.speed), Some(0.0));
    // n = 20: p10 is the 2nd smallest, p90 the 18th
    let sorted: Vec<f64> = (1..=20).map(f64::from).collect();
    assert_eq!(percentile(&sorted, 10), 2.0);
    assert_eq!(percentile(&sorted, 50), 10.0);
    assert_eq!(percentile(&sorted, 90), 18.0);
    assert!(percentile(&[], 10).is_nan());
}

/// The quad's file with `[tolerances]` replaced by `table` (its header on line `line`).
fn with_tolerances(table: &str) -> (String, usize) {
    let text = common::shipped_text("pzt5a_brass_quad");
    let line = text.lines().count() + 2;
    (format!("{text}\n[tolerances]\n{table}\n"), line)
}

#[test]
fn a_bad_tolerance_is_refused_naming_its_key_and_line() {
    let bad = [
        (
            "leg_length = \"150%\"",
            "tolerances.leg_length",
            "below 100%",
        ),
        ("leg_width = \"-2%\"", "tolerances.leg_width", "above 0%"),
        // the lower bound of leg_length is 3 mm
        (
            "leg_length = \"3 mm\"",
            "tolerances.leg_length",
            "stay positive",
        ),
        ("leg_length = \"2 V\"", "tolerances.leg_length", "length"),
        (
            "friction = [0.35, 0.25]",
            "tolerances.friction",
            "below the high end",
        ),
        ("friction = 0.3", "tolerances.friction", "[low, high]"),
        (
            "damping_ratio = [0.02, 0.005]",
            "tolerances.damping_ratio",
            "0 < low < high < 1",
        ),
        ("leg_width = \"2%\"\nsamples = 0", "tolerances.samples", "0"),
        (
            "leg_width = \"2%\"\nmin_speed = \"-1 mm/s\"",
            "tolerances.min_speed",
            "zero or more",
        ),
    ];
    for (table, key, says) in bad {
        let (text, header) = with_tolerances(table);
        let e = Problem::from_toml(&text, "t").expect_err(table);
        assert_eq!(e.key, key, "{table}: {e}");
        assert!(e.message.contains(says), "{table}: {}", e.message);
        let line = e.location.map(|l| l.line).expect("a line");
        // the offending key is on the header's line + 1, or + 2 after a first key
        let expected = header + table.lines().count();
        assert_eq!(line, expected, "{table}: {e}");
    }
    let (text, header) = with_tolerances("samples = 8");
    let e = Problem::from_toml(&text, "t").expect_err("no spread");
    assert_eq!(e.key, "tolerances");
    assert_eq!(e.location.map(|l| l.line), Some(header));
}

#[test]
fn the_shipped_tolerances_are_read_as_written() {
    use stickslip::robust::{FloorSpread, Spread};
    let t = tolerant_quad().tolerances.expect("[tolerances]");
    assert_eq!(
        t.variables,
        vec![
            (Variable::PiezoThickness, Spread::Relative(0.05)),
            (Variable::LegLength, Spread::Relative(0.02)),
            (Variable::LegWidth, Spread::Relative(0.02)),
        ]
    );
    assert_eq!(t.friction, Some(FloorSpread::Range([0.25, 0.35])));
    assert_eq!(t.damping_ratio, Some([0.005, 0.02]));
    assert!((t.min_speed - 0.02).abs() < 1e-15);
    assert_eq!((t.samples, t.dimensions()), (64, 5));
}

#[test]
fn the_quad_optimum_is_fragile_in_its_damping() {
    let p = shipped("pzt5a_brass_quad");
    let design = quad_optimum(&p);
    let speed = simulate(&p, &design, &p.simulation, None)
        .expect("runs")
        .simulated
        .speed;
    let s = sensitivity(&p, &design, &p.simulation, speed).expect("runs");
    let names: Vec<(&str, usize)> = s.variations.iter().map(|v| (v.change, v.modes)).collect();
    assert_eq!(
        names,
        [("half", 3), ("twice", 3), ("one fewer", 2), ("one more", 4)]
    );
    for v in &s.variations {
        let settings = SimulationSettings {
            damping_ratio: v.damping_ratio,
            modes: v.modes,
            ..p.simulation
        };
        let again = simulate(&p, &design, &settings, None).expect("runs");
        assert_eq!(again.simulated.speed, v.speed, "{}", v.change);
        assert!((v.loss - (1.0 - v.speed / speed)).abs() < 1e-15);
    }
    // measured: 52.07 mm/s at 0.01 is 32.06 at 0.005, a loss of 38% (above 25%)
    assert!(
        (s.variations[0].loss - 0.384).abs() < 0.01,
        "{}",
        s.variations[0].loss
    );
    assert!(s.fragile);
    assert!(s.variations[1..].iter().all(|v| v.loss.abs() < 0.02));
}

/// `evaluate --json` of the tolerant quad with `args`.
fn evaluate_json(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stickslip"))
        .args([
            "evaluate",
            "problems/pzt5a_brass_quad_tolerances.toml",
            "--json",
        ])
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn robustness_json_is_the_same_for_one_thread_and_two() {
    let (code, one) = evaluate_json(&["--samples", "6", "--threads", "1"]);
    assert_eq!(code, Some(0));
    let (_, two) = evaluate_json(&["--samples", "6", "--threads", "2"]);
    assert_eq!(one, two);
    let v: serde_json::Value = serde_json::from_str(&one).expect("json");
    assert_eq!(v["robustness"]["samples"], 6);
    assert_eq!(v["robustness"]["cases"].as_array().map(Vec::len), Some(6));
}

#[test]
fn samples_without_tolerances_is_bad_input() {
    let out = Command::new(env!("CARGO_BIN_EXE_stickslip"))
        .args([
            "evaluate",
            "problems/pzt5a_brass_quad.toml",
            "--samples",
            "4",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--samples 4") && err.contains("[tolerances]"),
        "{err}"
    );
}

#[test]
fn a_robust_objective_needs_tolerances_and_a_known_name() {
    let text = common::shipped_text("pzt5a_brass_quad");
    let line = text.lines().count() + 3;
    let e = Problem::from_toml(&format!("{text}\n[optimize]\nobjective = \"p10\"\n"), "t")
        .expect_err("no [tolerances]");
    assert_eq!(e.key, "optimize.objective");
    assert!(e.message.contains("[tolerances]"), "{}", e.message);
    assert_eq!(e.location.map(|l| l.line), Some(line));
    let e = Problem::from_toml(&format!("{text}\n[optimize]\nobjective = \"p50\"\n"), "t")
        .expect_err("no such objective");
    assert!(e.message.contains("\"p50\""), "{}", e.message);
    let (tolerant, _) = with_tolerances("leg_width = \"2%\"");
    let p = Problem::from_toml(
        &format!("{tolerant}\n[optimize]\nobjective = \"yield\"\n"),
        "t",
    )
    .expect("a robust objective with [tolerances]");
    assert_eq!(p.objective, Some(stickslip::robust::Goal::Yield));
    let out = Command::new(env!("CARGO_BIN_EXE_stickslip"))
        .args([
            "optimize",
            "problems/pzt5a_brass_quad.toml",
            "--objective",
            "p10",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--objective p10") && err.contains("[tolerances]"),
        "{err}"
    );
}
