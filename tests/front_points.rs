//! Each point of a simulated front is at least its own `optimize`: the search at that
//! point's tolerance target alone, to the polls' gain tolerance (a gap that small is one the
//! polls do not resolve). Checked on the first, middle and last points of 10-point fronts:
//! the biped and the payload by default, and with `STICKSLIP_FRONTS=all` every shipped
//! problem but the one built to tolerances (its front is the quad's) and the new user's
//! hexapod (`tests/fixtures/pzt5h_steel_hexapod.toml`).

use std::path::Path;

mod common;
use stickslip::direct_search::{self, SearchSettings};
use stickslip::pareto::{ParetoSettings, studied_front};
use stickslip::problem::{Problem, SpeedModel};

/// The problems whose fronts are checked.
fn problems() -> Vec<(&'static str, Problem)> {
    let all = std::env::var("STICKSLIP_FRONTS").is_ok_and(|v| v == "all");
    let mut out = vec![
        ("biped", common::biped()),
        ("payload", common::shipped("pzt5h_steel_payload")),
    ];
    if all {
        out.push(("quad", common::quad()));
        out.push(("hexapod", common::hexapod()));
        let fixture = Path::new("tests/fixtures/pzt5h_steel_hexapod.toml");
        let p = Problem::from_file(fixture).unwrap_or_else(|e| panic!("{e}"));
        out.push(("new user's hexapod", p));
    }
    out
}

#[test]
#[ignore = "exhaustive: 10-point simulated fronts and nine searches; .ci/run runs it with --ignored"]
fn a_simulated_front_point_is_at_least_its_own_optimize() {
    let w = SearchSettings::default();
    let settings = ParetoSettings {
        points: 10,
        tolerance_range: None,
        optimize: Default::default(),
    };
    let mut short = Vec::new();
    for (name, p) in problems() {
        let front = studied_front(&p, &settings, (SpeedModel::Simulation, &w, false), &|| {})
            .expect("a front");
        let rows = &front.rows;
        assert!(rows.len() >= 3, "{name}: {} points", rows.len());
        for row in [&rows[0], &rows[rows.len() / 2], &rows[rows.len() - 1]] {
            let own = direct_search::optimize(
                &common::with_min_mu_max(&p, row.at),
                &p.simulation,
                &w,
                &|| {},
            )
            .expect("feasible");
            let (speed, own_speed) = (row.speed(), own.simulation.simulated.speed);
            println!(
                "{name} tau {:.4}: front {speed:.6e}, own {own_speed:.6e}",
                row.at
            );
            if speed < own_speed * (1.0 - w.gain_tolerance) {
                short.push(format!("{name} at tau {}: {speed} < {own_speed}", row.at));
            }
        }
    }
    assert!(
        short.is_empty(),
        "points below their own optimize: {short:#?}"
    );
}
