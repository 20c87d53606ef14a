//! The cost of one simulation during the simulation model's search, against a fixed
//! 200-period run of the same design: medians over the 32 spread starts of each shipped
//! problem (the designs a search screens first). Run with `cargo bench --bench search_cost`.

use std::path::Path;
use std::time::Instant;

use stickslip::direct_search::objective::Objective;
use stickslip::direct_search::{search_settings, starts};
use stickslip::problem::Problem;
use stickslip::simulate::SimulationSettings;
use stickslip::simulate::simulate;

fn median_ms(
    problem: &Problem,
    designs: &[stickslip::model::Design<f64>],
    s: &SimulationSettings,
) -> f64 {
    let mut t: Vec<f64> = designs
        .iter()
        .map(|d| {
            let clock = Instant::now();
            let _ = simulate(problem, d, s, None);
            clock.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let names = [
        "pzt4_aluminium_biped",
        "pzt5a_brass_quad",
        "pzt5h_steel_payload",
        "pzt5h_titanium_hexapod",
    ];
    for name in names {
        let p = Problem::from_file(Path::new(&format!("problems/{name}.toml"))).expect("valid");
        let search = search_settings(&p.simulation);
        let mut fixed = p.simulation;
        fixed.cycles = Some(200);
        let objective = Objective::new(&p, p.bounds.as_ref().expect("bounds"), search);
        let designs: Vec<_> = starts::spread(&objective, 32, 0, true)
            .iter()
            .map(|s| objective.nlp.design(&s.point))
            .collect();
        let (a, b) = (
            median_ms(&p, &designs, &search),
            median_ms(&p, &designs, &fixed),
        );
        println!(
            "{name}: {} designs, median search simulation {a:.2} ms, fixed 200 periods {b:.2} ms ({:.1}x)",
            designs.len(),
            b / a
        );
    }
}
