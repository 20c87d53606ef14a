//! A newcomer's first day: one command's answer taken into the next, a template
//! to start from, the command line accepting what files accept, errors that say what to do.

mod support;

use support::{arg, json_of, run, temp_dir, text, write};

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

fn number(v: &serde_json::Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(serde_json::Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} in {v}"))
}

/// `optimize --out o.toml` then `evaluate o.toml` and `simulate o.toml` give the optimum's
/// formula and simulated speeds: the design is written at full precision, so to rounding
/// (1e-12) they are the same numbers. The JSON hand-off (`--design o.json`) likewise.
#[test]
fn the_formula_optimum_is_handed_to_evaluate_and_simulate() {
    let dir = temp_dir();
    let (toml, json) = (dir.path().join("o.toml"), dir.path().join("o.json"));
    let problem = "problems/pzt5a_brass_quad.toml";
    let opt = |out: &std::path::Path| {
        let o = run(&["optimize", "--model", "formula", problem, "--json"]
            .into_iter()
            .chain(["--quiet", "--out", arg(out)])
            .collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        json_of(&o)
    };
    let v = opt(&toml);
    opt(&json);
    assert_eq!(v["problem"]["file"], problem);
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
    let head = std::fs::read_to_string(&toml).expect("o.toml");
    assert!(head.starts_with("# Written by stickslip"), "{head}");
    assert!(head.contains("formula model") && head.contains("simulated speed"));
    let speed = number(&v, "/performance/speed");
    let simulated = number(&v, "/validation/simulated_speed");
    for e in [
        run(&["evaluate", arg(&toml), "--json"]),
        run(&["evaluate", problem, "--design", arg(&json), "--json"]),
    ] {
        assert_eq!(e.status.code(), Some(0), "{}", text(&e));
        let e = json_of(&e);
        assert!(rel(number(&e, "/performance/speed"), speed) <= 1e-12);
        assert!(rel(number(&e, "/validation/simulated_speed"), simulated) <= 1e-12);
    }
    for s in [
        run(&["simulate", arg(&toml), "--json"]),
        run(&["simulate", problem, "--design", arg(&json), "--json"]),
    ] {
        assert_eq!(s.status.code(), Some(0), "{}", text(&s));
        let s = json_of(&s);
        assert!(rel(number(&s, "/simulated/speed"), simulated) <= 1e-12);
        assert!(rel(number(&s, "/analytic/speed"), speed) <= 1e-12);
    }
}

/// The simulation model's optimum: `simulate o.toml` repeats the run from rest its JSON
/// reports (`simulated` is documented as identical to `simulate` of the design).
#[test]
fn the_simulated_optimum_is_handed_to_simulate() {
    let dir = temp_dir();
    let toml = dir.path().join("o.toml");
    let problem = "problems/pzt4_aluminium_biped.toml";
    let o = run(&[
        "optimize",
        problem,
        "--starts",
        "4",
        "--quiet",
        "--json",
        "--out",
        arg(&toml),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let v = json_of(&o);
    let s = run(&["simulate", arg(&toml), "--json"]);
    assert_eq!(s.status.code(), Some(0), "{}", text(&s));
    let s = json_of(&s);
    assert!(
        rel(
            number(&s, "/simulated/speed"),
            number(&v, "/simulated/speed")
        ) <= 1e-12
    );
    assert!(
        rel(
            number(&s, "/analytic/speed"),
            number(&v, "/performance/speed")
        ) <= 1e-12
    );
}

/// A JSON design that does not fit the problem is refused with the key named.
#[test]
fn a_design_json_missing_a_variable_is_refused() {
    let dir = temp_dir();
    let bad = write(
        dir.path(),
        "d.json",
        br#"{"design": {"piezo_thickness": 1e-4}}"#,
    );
    let o = run(&[
        "evaluate",
        "problems/pzt5a_brass_quad.toml",
        "--design",
        arg(&bad),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("design.leg_length"), "{}", text(&o));
}

/// `init` writes a template that evaluates and optimises, and refuses to overwrite a file
/// unless told to.
#[test]
fn init_writes_a_template_that_evaluates_and_optimises() {
    let dir = temp_dir();
    let file = dir.path().join("mine.toml");
    let o = run(&["init", arg(&file)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let e = run(&["evaluate", arg(&file), "--json"]);
    assert_eq!(e.status.code(), Some(0), "{}", text(&e));
    let e = json_of(&e);
    assert!(number(&e, "/performance/speed") > 0.0);
    // a newcomer's first design walks in simulation as the formula says
    assert_eq!(e["validation"]["verdict"], "walks");
    let opt = run(&[
        "optimize",
        "--model",
        "formula",
        arg(&file),
        "--json",
        "--quiet",
    ]);
    assert_eq!(opt.status.code(), Some(0), "{}", text(&opt));
    assert_eq!(json_of(&opt)["status"], "optimal");
    std::fs::write(&file, "mine").expect("edit");
    let again = run(&["init", arg(&file)]);
    assert_eq!(again.status.code(), Some(2));
    assert!(text(&again).contains("--force"), "{}", text(&again));
    assert_eq!(std::fs::read_to_string(&file).expect("kept"), "mine");
    let forced = run(&["init", arg(&file), "--force"]);
    assert_eq!(forced.status.code(), Some(0));
    assert!(
        std::fs::read_to_string(&file)
            .expect("new")
            .contains("[bounds]")
    );
}

/// An infeasible problem's table shows the violation in enough digits to see it, and no
/// shadow prices: a voltage of at least 50.0001 V on a fixed 100 um piezo
/// exceeds 0.5 V/um by 2e-6 of the limit.
#[test]
fn an_infeasible_table_shows_the_violation_and_no_prices() {
    let dir = temp_dir();
    let p = write(
        dir.path(),
        "tight.toml",
        br#"[materials]
piezo = "PZT-5A"
metal = "brass"
[robot]
body_mass = "2 g"
[substrate]
friction = 0.3
[bounds]
piezo_thickness = "100 um"
leg_length = "10 mm"
leg_width = ["1 mm", "3 mm"]
voltage = ["50.0001 V", "100 V"]
frequency = ["10 Hz", "2 kHz"]
[constraints]
max_field = "0.5 V/um"
"#,
    );
    let o = run(&["optimize", "--model", "formula", arg(&p), "--starts", "4"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    let out = text(&o);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("max_field"))
        .expect("max_field row");
    assert!(
        line.contains("500.00100 kV/m") && line.contains("500.00000 kV/m"),
        "{line}"
    );
    assert!(line.contains("VIOLATED by 2.00e-6"), "{line}");
    assert!(
        out.contains("no shadow prices") && !out.contains("per V/um"),
        "{out}"
    );
    let j = run(&[
        "optimize",
        "--model",
        "formula",
        arg(&p),
        "--starts",
        "4",
        "--json",
    ]);
    let j = json_of(&j);
    assert!(j["constraints"][0]["shadow_price"].is_null(), "{j}");
}

/// The command line accepts what files accept: plain SI numbers, parameters and
/// models in any case, a table's prefix on a parameter; and a thickness rule in any case.
#[test]
fn the_command_line_takes_plain_si_numbers() {
    let p = "problems/pzt5a_brass_quad.toml";
    let values = |from: &str, to: &str, param: &str| {
        let o = run(&[
            "sweep",
            p,
            "--param",
            param,
            "--from",
            from,
            "--to",
            to,
            "--steps",
            "3",
            "--json",
            "--no-validate",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let v = json_of(&o);
        v["points"]
            .as_array()
            .expect("points")
            .iter()
            .map(|p| number(p, "/value"))
            .collect::<Vec<_>>()
    };
    let si = values("0.008", "0.012", "leg_length");
    assert_eq!(si, values("8 mm", "12 mm", "design.Leg_Length"));
    assert!(rel(si[1], 0.010) <= 1e-15, "{si:?}");
    let scan = run(&[
        "simulate",
        p,
        "--frequency-scan",
        "100",
        "200",
        "2",
        "--json",
    ]);
    assert_eq!(scan.status.code(), Some(0), "{}", text(&scan));
    let scan = json_of(&scan);
    assert_eq!(number(&scan, "/points/1/frequency"), 200.0);
    let upper = run(&[
        "optimize",
        p,
        "--model",
        "FORMULA",
        "--no-validate",
        "--quiet",
    ]);
    assert_eq!(upper.status.code(), Some(0), "{}", text(&upper));
    let dir = temp_dir();
    let source = std::fs::read_to_string(p).expect("problem");
    let wang = write(
        dir.path(),
        "wang.toml",
        source
            .replace("thickness_rule = \"wang\"", "thickness_rule = \"Wang\"")
            .as_bytes(),
    );
    let e = run(&["evaluate", arg(&wang), "--no-validate"]);
    assert_eq!(e.status.code(), Some(0), "{}", text(&e));
}

/// A sweep's errors blame what caused them: a friction of 0 blames `--from`, not the file;
/// a sweep of a file without `[design]` suggests `--optimize`.
#[test]
fn sweep_errors_name_the_flag_and_the_way_out() {
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&[
        "sweep",
        p,
        "--param",
        "friction",
        "--from",
        "0",
        "--to",
        "0.5",
        "--steps",
        "3",
        "--no-validate",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).starts_with("stickslip: --from: friction = 0"),
        "{}",
        text(&o)
    );
    let dir = temp_dir();
    let source = std::fs::read_to_string(p).expect("problem");
    let cut = source.find("\n[design]").expect("[design]");
    let no_design = write(dir.path(), "nd.toml", &source.as_bytes()[..cut]);
    let o = run(&[
        "sweep",
        arg(&no_design),
        "--param",
        "friction",
        "--from",
        "0.1",
        "--to",
        "0.5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--optimize"), "{}", text(&o));
}

/// `rank` ranks the file's own pair with the library's, marked: an inline
/// PMN-PT-like piezo on an Invar-like metal is not in the library, and its row must be the
/// file's own optimum (the same as `optimize`'s, to 1e-12: the same solver on the same
/// problem); a shipped problem's own pair equals its library pair and is listed twice.
#[test]
fn rank_includes_the_files_own_pair() {
    let dir = temp_dir();
    let source = std::fs::read_to_string("problems/pzt5a_brass_quad.toml").expect("problem");
    let inline = source
        .replace(
            "piezo = \"PZT-5A\"",
            "piezo = { name = \"PMN-PT\", youngs_modulus = \"20 GPa\", density = \"8100 kg/m^3\", d31 = \"-900 pm/V\", max_field = \"0.5 V/um\" }",
        )
        .replace(
            "metal = \"brass\"",
            "metal = { name = \"Invar\", youngs_modulus = \"141 GPa\", density = \"8050 kg/m^3\" }",
        );
    let p = write(dir.path(), "inline.toml", inline.as_bytes());
    let flags = ["--model", "formula", "--no-validate", "--json", "--quiet"];
    let ranked = |file: &str| {
        let o = run(&[
            ["rank", file, "--piezo", "PZT-5A", "--metal", "brass"].as_slice(),
            &flags,
        ]
        .concat());
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        json_of(&o)["ranking"].as_array().expect("ranking").clone()
    };
    let rows = ranked(arg(&p));
    assert_eq!(rows.len(), 2);
    let own = rows.iter().find(|r| r["own"] == true).expect("own row");
    assert_eq!(own["piezo"], "PMN-PT");
    assert_eq!(own["metal"], "Invar");
    let o = run(&[["optimize", arg(&p)].as_slice(), &flags].concat());
    let direct = number(&json_of(&o), "/performance/speed");
    assert!(rel(number(own, "/speed"), direct) <= 1e-12);
    let shipped = ranked("problems/pzt5a_brass_quad.toml");
    assert_eq!(shipped.len(), 2);
    assert_eq!(shipped.iter().filter(|r| r["own"] == true).count(), 1);
    assert!(rel(number(&shipped[0], "/speed"), number(&shipped[1], "/speed")) <= 1e-12);
}

/// `--csv` on `optimize` and `evaluate` writes one row whose every quantity's header names
/// its unit, and whose speed is the JSON's; `paper` takes its format from `--out`'s
/// extension.
#[test]
fn optimize_and_evaluate_write_csv_and_paper_takes_the_extension() {
    let dir = temp_dir();
    let csv = dir.path().join("o.csv");
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&[
        "optimize",
        "--model",
        "formula",
        p,
        "--no-validate",
        "--json",
        "--csv",
        arg(&csv),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let speed = number(&json_of(&o), "/performance/speed");
    let body = std::fs::read_to_string(&csv).expect("csv");
    let (header, row) = body.split_once('\n').expect("two lines");
    let header: Vec<&str> = header.split(',').collect();
    let row: Vec<&str> = row.trim_end().split(',').collect();
    assert_eq!(header.len(), row.len());
    let at = header
        .iter()
        .position(|h| *h == "speed [m/s]")
        .expect("speed column");
    assert_eq!(row[at].parse::<f64>().expect("number"), speed);
    for (h, cell) in header.iter().zip(&row) {
        let numeric = cell.parse::<f64>().is_ok();
        assert!(!numeric || h.ends_with(']'), "{h} has no unit");
    }
    let e = run(&[
        "evaluate",
        p,
        "--csv",
        arg(&dir.path().join("e.csv")),
        "--no-validate",
    ]);
    assert_eq!(e.status.code(), Some(0), "{}", text(&e));
    let paper = run(&[
        "paper",
        "--out",
        arg(&dir.path().join("figs/p.png")),
        "--points",
        "5",
    ]);
    assert_eq!(paper.status.code(), Some(0), "{}", text(&paper));
    let png = std::fs::read(dir.path().join("figs/p-fig4.png")).expect("png");
    assert_eq!(&png[1..4], b"PNG");
    let fig3 = std::fs::read_to_string(dir.path().join("figs/p-fig3.csv")).expect("csv");
    assert!(fig3.starts_with("zeta [1],alpha_f_mu_max [1]\n"), "{fig3}");
}

/// A file that is not TOML says so, with line and column: a JSON file (with a
/// hint where its design goes) and the README.
#[test]
fn a_file_that_is_not_toml_says_so() {
    let dir = temp_dir();
    let json = write(dir.path(), "o.json", b"{\n  \"design\": {}\n}\n");
    let o = run(&["evaluate", arg(&json)]);
    assert_eq!(o.status.code(), Some(2));
    let t = text(&o);
    assert!(t.contains("line 1, column 1: not valid TOML"), "{t}");
    assert!(t.contains("--design"), "{t}");
    let o = run(&["evaluate", "README.md"]);
    assert_eq!(o.status.code(), Some(2));
    let t = text(&o);
    assert!(
        t.contains("README.md: line ") && t.contains("not valid TOML"),
        "{t}"
    );
    assert!(!t.contains("(file)"), "{t}");
}

/// `check --bless` rewrites only what changed and says so, `--bless NAME` only that problem;
/// a missing expected file suggests the exact command; `check --json` gives old and new
/// values as numbers.
#[test]
fn check_bless_rewrites_only_what_changed() {
    let dir = temp_dir();
    let folder = dir.path().join("mine");
    std::fs::create_dir_all(&folder).expect("mkdir");
    for name in ["pzt5a_brass_quad", "pzt4_aluminium_biped"] {
        std::fs::copy(
            format!("problems/{name}.toml"),
            folder.join(format!("{name}.toml")),
        )
        .expect("copy");
    }
    let check = |extra: &[&str]| {
        run(&[
            ["check", arg(&folder), "--model", "formula"].as_slice(),
            extra,
        ]
        .concat())
    };
    let o = check(&[]);
    assert_eq!(o.status.code(), Some(1));
    let suggestion = format!(
        "stickslip check {} --bless pzt4_aluminium_biped",
        arg(&folder)
    );
    assert!(text(&o).contains(&suggestion), "{}", text(&o));
    let one = check(&["--bless", "pzt5a_brass_quad"]);
    assert_eq!(one.status.code(), Some(0), "{}", text(&one));
    let expected = folder.join("expected");
    assert!(expected.join("pzt5a_brass_quad.json").exists());
    assert!(!expected.join("pzt4_aluminium_biped.json").exists());
    let all = check(&["--bless"]);
    assert_eq!(all.status.code(), Some(0));
    let t = text(&all);
    assert!(t.contains("pzt5a_brass_quad: unchanged"), "{t}");
    assert!(
        t.contains("blessed") && t.contains("pzt4_aluminium_biped.json"),
        "{t}"
    );
    // an expected speed edited by hand: the JSON gives both as numbers
    let file = expected.join("pzt5a_brass_quad.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("read")).expect("json");
    let speed = number(&v, "/formula/speed");
    v["formula"]["speed"] = serde_json::json!(speed * 1.01);
    std::fs::write(&file, v.to_string()).expect("write");
    let moved = check(&["--json"]);
    assert_eq!(moved.status.code(), Some(1));
    let j = json_of(&moved);
    let change = &j["problems"][1]["changes"][0];
    assert_eq!(change["quantity"], "formula: speed");
    assert_eq!(number(change, "/old"), speed * 1.01);
    assert_eq!(number(change, "/new"), speed);
}

/// What a command changes it says on stderr: a tolerance range below the
/// fastest design's `mu_max` (1.05 for `pzt5a_brass_quad`, its friction margin 3.5 times
/// mu 0.3), and whole-number steps of a legs sweep (1 to 8 in 5 steps: 1, 2.75, 4.5, 6.25,
/// 8 round to 1, 3, 5, 6, 8, half away from zero).
#[test]
fn changed_requests_are_named_on_stderr() {
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&[
        "pareto",
        p,
        "--tolerance-range",
        "0.5",
        "3",
        "--points",
        "3",
        "--no-validate",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--tolerance-range 0.5 3 ran from 1.05000 to 3.00000"),
        "{err}"
    );
    let o = run(&[
        "sweep",
        p,
        "--param",
        "legs",
        "--from",
        "1",
        "--to",
        "8",
        "--steps",
        "5",
        "--no-validate",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("ran at 1, 3, 5, 6, 8"), "{err}");
}

/// Magnitudes no microrobot has are warned about (a bare `leg_length = 10` is 10 m), and
/// `evaluate` reports the design against `[bounds]`: the shipped PZT-5A design's 60 V lies
/// above its 40 V bound.
#[test]
fn implausible_magnitudes_and_out_of_bounds_designs_are_named() {
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&["evaluate", p, "--json", "--no-validate"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stderr.is_empty(), "{}", text(&o));
    let v = json_of(&o);
    let bounds = v["bounds"].as_array().expect("bounds");
    let voltage = bounds
        .iter()
        .find(|b| b["variable"] == "voltage")
        .expect("voltage");
    assert_eq!(voltage["within"], false);
    assert_eq!(number(voltage, "/high"), 40.0);
    assert!(
        bounds.iter().filter(|b| b["within"] == false).count() == 1,
        "{bounds:?}"
    );
    let dir = temp_dir();
    let source = std::fs::read_to_string(p).expect("problem");
    let metres = write(
        dir.path(),
        "m.toml",
        source
            .replace("leg_length = \"10 mm\"", "leg_length = 10")
            .as_bytes(),
    );
    let o = run(&["evaluate", arg(&metres), "--no-validate"]);
    assert_eq!(o.status.code(), Some(0));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "warning: design.leg_length (line 38): 10 m is an unusual leg length: \
             1 mm to 50 mm is typical; a plain number is SI: did you mean \"10 mm\"?"
        ),
        "{err}"
    );
}

/// A fixed-design sweep flags the constraints each step violates: on the
/// shipped 127 um piezo, 80 V is 630 kV/m against the 500 kV/m `max_field`, 40 V is 315;
/// an optimising sweep of `max_voltage` marks where the active set changes.
#[test]
fn sweeps_flag_violations_and_active_set_changes() {
    let dir = temp_dir();
    let csv = dir.path().join("s.csv");
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&[
        "sweep",
        p,
        "--param",
        "voltage",
        "--from",
        "40",
        "--to",
        "80",
        "--steps",
        "2",
        "--no-validate",
        "--csv",
        arg(&csv),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let body = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = body.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let at = header
        .iter()
        .position(|h| *h == "violated")
        .expect("violated column");
    let cells: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(cells[0][at], "");
    assert_eq!(cells[1][at], "max_field");
    let optimising = [
        "sweep",
        p,
        "--param",
        "max_voltage",
        "--from",
        "20",
        "--to",
        "60",
        "--steps",
        "3",
        "--optimize",
        "--model",
        "formula",
        "--no-validate",
    ];
    let o = run(&[optimising.as_slice(), &["--json"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let t = run(&optimising);
    let marked = text(&t).lines().filter(|l| l.contains("* optimal")).count();
    // each step's active set from the JSON: a change at every step but the first here
    let v = json_of(&o);
    let active: Vec<&serde_json::Value> = v["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| &p["active"])
        .collect();
    let changes = active.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(marked, changes);
    assert!(changes >= 1);
}

/// `simulate --csv --last N` keeps the last N periods only (the shipped design drives at
/// 1 kHz: two periods span 2 ms), every number reading back as a float.
#[test]
fn simulate_csv_keeps_the_last_periods() {
    let dir = temp_dir();
    let csv = dir.path().join("s.csv");
    let p = "problems/pzt5a_brass_quad.toml";
    let o = run(&[
        "simulate",
        p,
        "--cycles",
        "50",
        "--csv",
        arg(&csv),
        "--last",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let body = std::fs::read_to_string(&csv).expect("csv");
    let times: Vec<f64> = body
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().expect("time").parse().expect("number"))
        .collect();
    assert!(times.len() > 10);
    let span = times[times.len() - 1] - times[0];
    assert!(span <= 2e-3 * (1.0 + 1e-9) && span > 1.9e-3, "{span}");
    assert!(
        (times[times.len() - 1] - 0.05).abs() < 1e-9,
        "ends at 50 periods"
    );
}

/// `--size WxH` sets a PNG's pixels (the IHDR chunk's width and height, bytes 16-23).
#[test]
fn plot_size_sets_the_png_pixels() {
    let dir = temp_dir();
    let png = dir.path().join("f.png");
    let o = run(&[
        "simulate",
        "problems/pzt5a_brass_quad.toml",
        "--frequency-scan",
        "100",
        "300",
        "3",
        "--plot",
        arg(&png),
        "--size",
        "640x400",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let bytes = std::fs::read(&png).expect("png");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    assert_eq!((be(16), be(20)), (640, 400));
    let bad = run(&[
        "simulate",
        "problems/pzt5a_brass_quad.toml",
        "--plot",
        "x.png",
        "--size",
        "9x9",
    ]);
    assert_eq!(bad.status.code(), Some(2));
}
