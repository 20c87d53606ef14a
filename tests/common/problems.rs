//! Test problems: the shipped ones by name, a leg of fixed geometry whose optimum is known in
//! closed form, and the changes tests make to a problem.

use std::path::Path;

use stickslip::optimize::{self, OptimizeSettings, Optimum};
use stickslip::problem::Problem;

/// The text of `problems/NAME.toml`.
pub fn shipped_text(name: &str) -> String {
    let path = format!("problems/{name}.toml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The shipped problem `problems/NAME.toml`.
pub fn shipped(name: &str) -> Problem {
    Problem::from_file(Path::new(&format!("problems/{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Every shipped problem, with its path.
pub fn every_shipped() -> Vec<(String, Problem)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir("problems").expect("problems/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let p = Problem::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            out.push((path.display().to_string(), p));
        }
    }
    assert!(out.len() >= 3);
    out
}

/// `pzt5a_brass_quad`: four legs, the friction margin, the drive field and the voltage
/// decide its formula optimum.
pub fn quad() -> Problem {
    shipped("pzt5a_brass_quad")
}

/// `pzt5h_titanium_hexapod`: a slippery floor, whose formula optimum goes backwards in
/// simulation.
pub fn hexapod() -> Problem {
    shipped("pzt5h_titanium_hexapod")
}

/// `pzt4_aluminium_biped`.
pub fn biped() -> Problem {
    shipped("pzt4_aluminium_biped")
}

/// A PZT-5H on titanium leg of fixed geometry (`h_p` 150 um, `L` 9 mm, `b` 2 mm, three legs,
/// 3 g, `mu` 0.3) with the drive frequency free in 10 Hz to 100 kHz under
/// `max_frequency_ratio = 3`, and the voltage as `voltage` gives it (a TOML value: one
/// quantity that fixes it, or a range).
///
/// Its optimum is known in closed form: `f0` (eq. 30) depends on neither `V0` nor `f`, and
/// `v = d f` with `d` independent of `f` (eqs. 41-42) and growing with `V0`, so `f = 3 f0`;
/// with the voltage free, `V0` is the smaller of its upper bound and `max_field * h_p`
/// (PZT-5H's 0.35 V/um: 52.5 V).
pub fn fixed_leg(voltage: &str) -> Problem {
    let text = format!(
        r#"
[materials]
piezo = "PZT-5H"
metal = "titanium"
[robot]
legs = 3
body_mass = "3 g"
[substrate]
friction = 0.3
[bounds]
piezo_thickness = "150 um"
leg_length = "9 mm"
leg_width = "2 mm"
voltage = {voltage}
frequency = ["10 Hz", "100 kHz"]
[constraints]
max_frequency_ratio = 3
"#
    );
    Problem::from_toml(&text, "fixed_leg").expect("valid")
}

/// The optimum of `problem` at the default settings.
pub fn optimum(problem: &Problem) -> Optimum {
    optimize::optimize(problem, &OptimizeSettings::default(), &|| {}).expect("bounds")
}

/// `problem` with the roughness target `mu_max >= tau` (one point of a Pareto front as a
/// problem of its own).
pub fn with_min_mu_max(problem: &Problem, tau: f64) -> Problem {
    let mut p = problem.clone();
    p.constraints.min_mu_max = Some(tau);
    p
}
