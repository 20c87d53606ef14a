//! The simulation model's optimiser: its answer walks, beats the formula's optima under the
//! cap ladder in simulation, and no seeded random search of feasible designs beats it.

use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use stickslip::optimize::Status;
use stickslip::problem::Problem;
use stickslip::verdict::Verdict;
use stickslip::walk::objective::Objective;
use stickslip::walk::{self, WalkSettings, starts};

fn hexapod() -> Problem {
    Problem::from_file(std::path::Path::new("problems/pzt5h_titanium_hexapod.toml")).expect("valid")
}

/// The best simulated speed of `count` seeded random feasible designs: half spread over the
/// box, half within 15% (in each variable) of `centre`.
fn random_search(
    objective: &Objective,
    centre: &DVector<f64>,
    count: usize,
    seed: u64,
) -> (f64, DVector<f64>) {
    let nlp = &objective.nlp;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut points = Vec::new();
    let mut tries = 0;
    while points.len() < count && tries < 200 * count {
        tries += 1;
        let local = points.len() % 2 == 1;
        let x = DVector::from_fn(centre.len(), |j, _| {
            let (lo, hi) = (nlp.lower[j], nlp.upper[j]);
            if local {
                (centre[j] + rng.random_range(-0.15..0.15)).clamp(lo, hi)
            } else {
                rng.random_range(lo..=hi)
            }
        });
        if objective.feasible(&x) {
            points.push(x);
        }
    }
    let values: Vec<f64> = points.par_iter().map(|x| objective.value(x)).collect();
    let best = (0..points.len())
        .max_by(|&a, &b| values[a].total_cmp(&values[b]))
        .expect("feasible designs");
    (values[best], points[best].clone())
}

#[test]
fn the_simulated_optimum_walks_and_is_not_beaten() {
    let p = hexapod();
    let settings = p.simulation;
    let o = walk::optimize(&p, &settings, &WalkSettings::default(), &|| {}).expect("feasible");
    assert_eq!(o.status, Status::Optimal);
    assert!(o.simulation.settled && o.simulation.simulated.speed > 0.0);
    let best = o.simulation.simulated.speed;
    // the reported figure is a run from rest identical to `simulate`
    let direct = stickslip::simulate::report::simulate(
        &p,
        &o.evaluation.design.to_design(),
        &settings,
        None,
    )
    .expect("simulates");
    assert_eq!(direct.simulated.speed, best);
    // at least as fast as every formula optimum of the ladder, in simulation
    let exact = Objective::new(&p, p.bounds.as_ref().expect("bounds"), settings);
    let ladder = starts::ladder(&exact, &WalkSettings::default().formula);
    assert!(!ladder.is_empty());
    for s in &ladder {
        let v = exact.value(&s.point);
        assert!(v <= best * (1.0 + 1e-9), "{}: {v} beats {best}", s.origin);
    }
    // the formula's own optimum does not walk here (the reason this problem ships)
    let f = stickslip::optimize::optimize(&p, &Default::default(), &|| {}).expect("bounds");
    let (v, _) = stickslip::verdict::validate(&p, &f.evaluation.design.to_design(), &settings)
        .expect("simulates");
    assert!(v.verdict < Verdict::Unsettled, "{v:?}");
    // a seeded random search (500 designs when STICKSLIP_RANDOM_SEARCH=500) finds nothing
    // faster than the optimum by more than the poll tolerance
    let count = std::env::var("STICKSLIP_RANDOM_SEARCH")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let x = exact.nlp.point(&o.evaluation.design.to_design());
    let (found, at) = random_search(&exact, &x, count, 7);
    assert!(
        found <= best * (1.0 + 1e-3),
        "random search found {found} > {best} at {:?} (optimum {:?})",
        exact.nlp.design(&at),
        o.evaluation.design
    );
}
