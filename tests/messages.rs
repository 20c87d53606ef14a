//! What the binary says: a value in the unit it was written in, the value that makes a
//! simulation impossible, the constraint no design meets, and the simulation model's answer
//! leading its table.

mod support;

use support::{arg, json_of, run, temp_dir, text, write};

/// `init`'s template with its design's piezo thickness written `piezo`.
fn template_with_piezo(dir: &std::path::Path, piezo: &str) -> std::path::PathBuf {
    let t = dir.join("t.toml");
    let o = run(&["init", arg(&t)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let body = std::fs::read_to_string(&t).expect("template");
    let line = "piezo_thickness = \"127 um\"\n";
    assert!(body.contains(line), "{body}");
    write(
        dir,
        "slip.toml",
        body.replace(line, &format!("piezo_thickness = \"{piezo}\"\n"))
            .as_bytes(),
    )
}

/// A prefix slip in `[design]`: the warning shows the value as written, the typical range
/// and the value one prefix away that lands in it. The template drives its leg at 400 Hz;
/// a 127 mm piezo makes f0 813.1 kHz, so the simulation would need over 200000 exact steps
/// a half-period: `evaluate` still prints the formula's figures, then exits 2 naming the
/// drive frequency against f0 and the values that set f0 (not the number of modes).
#[test]
fn a_prefix_slip_is_named_as_written_and_the_formula_still_answers() {
    let dir = temp_dir();
    let p = template_with_piezo(dir.path(), "127 mm");
    for json in [false, true] {
        let mut args = vec!["evaluate", arg(&p)];
        if json {
            args.push("--json");
        }
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(
                "warning: design.piezo_thickness (line 39): 127 mm is an unusual piezo thickness: \
                 20 um to 2 mm is typical; did you mean 127 um?"
            ),
            "{err}"
        );
        assert!(
            err.contains(
                "the drive frequency 400.0 Hz is 4.919e-4 of the leg's natural frequency f0 = 813.1 kHz \
                 (piezo thickness 127.0 mm, leg length 10.00 mm)"
            ),
            "{err}"
        );
        assert!(!err.contains("fewer modes"), "{err}");
        assert_eq!(err.lines().count(), 2, "each said once: {err}");
        if json {
            let v = json_of(&o);
            assert!(v["performance"]["speed"].as_f64().is_some_and(|s| s > 0.0));
            assert!(v.get("validation").is_none(), "{v}");
        } else {
            let out = String::from_utf8_lossy(&o.stdout);
            assert!(
                out.contains("average speed v") && out.contains("constraints"),
                "{out}"
            );
        }
    }
}

/// The simulation model's infeasible answer names the constraint and its smallest scaled
/// violation, once, on stderr, as the formula model's answer does. With a friction margin of
/// 30 on the quad's 0.3 floor, `mu_max` must reach 9; the best any design reaches is 6.690,
/// short by 1 - 6.690/9 = 0.2567 of the limit.
#[test]
fn the_simulation_models_infeasible_answer_names_the_constraint_once() {
    let dir = temp_dir();
    let body = std::fs::read_to_string("problems/pzt5a_brass_quad.toml").expect("quad");
    let tight = body.replace("friction_margin = 3.5", "friction_margin = 30");
    assert_ne!(body, tight);
    let p = write(dir.path(), "tight.toml", tight.as_bytes());
    let o = run(&["optimize", arg(&p), "--quiet"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(o.stdout.is_empty(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(
            "no start satisfied `friction_margin`; its smallest scaled violation was 2.567e-1"
        ),
        "{err}"
    );
    let json = json_of(&run(&["optimize", arg(&p), "--quiet", "--json"]));
    assert_eq!(json["status"], "infeasible");
    assert_eq!(json["infeasibility"]["constraint"], "friction_margin");
    // the formula model's answer on the same constraints: the same violation, to its
    // multistart's convergence
    let formula = json_of(&run(&["optimize", arg(&p), "--model", "formula", "--json"]));
    let violation = |v: &serde_json::Value| {
        v["infeasibility"]["smallest_violation"]
            .as_f64()
            .expect("a violation")
    };
    assert!((violation(&json) - violation(&formula)).abs() <= 1e-6 * violation(&formula));
}

/// The simulation model's table leads its performance with the simulated speed and the
/// verdict; the formula's figures follow under their own heading. The friction margin's row
/// shows the key the file sets: `mu_max/mu` against the margin.
#[test]
fn the_simulation_models_table_leads_with_the_simulated_speed() {
    let dir = temp_dir();
    // every variable fixed: the search has one design to rate (it walks, at 16.7 mm/s)
    let body = "[materials]\npiezo = \"PZT-5A\"\nmetal = \"brass\"\n[robot]\nlegs = 2\n\
                body_mass = \"2 g\"\n[substrate]\nfriction = 0.3\n[bounds]\n\
                piezo_thickness = \"127 um\"\nleg_length = \"10 mm\"\nleg_width = \"2 mm\"\n\
                voltage = \"60 V\"\nfrequency = \"400 Hz\"\n[constraints]\nfriction_margin = 1.2\n";
    let p = write(dir.path(), "fixed.toml", body.as_bytes());
    let o = run(&["optimize", arg(&p), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let table = String::from_utf8_lossy(&o.stdout).into_owned();
    let at = |s: &str| table.find(s).unwrap_or_else(|| panic!("{s} in {table}"));
    let order = [
        "performance (simulated)",
        "simulated speed v",
        "verdict ",
        "the formula's figures",
        "formula speed v",
        "constraints",
    ];
    let places: Vec<usize> = order.iter().map(|s| at(s)).collect();
    assert!(places.windows(2).all(|w| w[0] < w[1]), "{table}");
    let v = json_of(&run(&["optimize", arg(&p), "--quiet", "--json"]));
    let speed = v["simulated"]["speed"].as_f64().expect("speed");
    let shown = format!("{:.2} mm/s", speed * 1e3);
    assert!(
        table[places[1]..places[2]].contains(&shown),
        "{shown} in {table}"
    );
    let verdict = v["validation"]["verdict"].as_str().expect("verdict");
    assert!(table[places[2]..places[3]].contains(verdict), "{table}");
    // mu_max / 0.3 to 3 digits, against the file's 1.2
    let mu_max = v["performance"]["mu_max"].as_f64().expect("mu_max");
    let row = format!("(mu_max/mu = {:.2} >= 1.2)", mu_max / 0.3);
    assert!(table.contains(&row), "{row} in {table}");
}
