//! The robust objective: on the shipped quad built to tolerances, the optimum of p10 beats
//! the nominal optimum's p10 on the search's samples and on a fresh sample of another seed,
//! and the p10 of random feasible designs, half over the box and half within 15% of it
//! (`STICKSLIP_ROBUST_DESIGNS`, default 2; 200 for the full count). It takes about 40 s of
//! two cores, so it runs with the exhaustive tests (`cargo test --release -- --ignored`).

mod common;
use common::shipped;

use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use stickslip::direct_search::SearchSettings;
use stickslip::direct_search::objective::Objective;
use stickslip::robust::{Goal, optimize_robust, robustness};

/// Random feasible points: `count` over the box, then `count` within `ln 1.15` of `centre`
/// in every log variable, each restored onto the feasible set (left out where that fails).
fn random_points(o: &Objective, centre: &DVector<f64>, count: usize) -> Vec<DVector<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(26);
    let n = centre.len();
    let mut out = Vec::new();
    let radius = 1.15f64.ln();
    for k in 0..2 * count {
        let x = DVector::from_fn(n, |j, _| {
            let (lo, hi) = (o.nlp.lower[j], o.nlp.upper[j]);
            let u: f64 = rng.random();
            let y = if k < count {
                lo + (hi - lo) * u
            } else {
                centre[j] + radius * (2.0 * u - 1.0)
            };
            y.clamp(lo, hi)
        });
        let restored = if o.feasible(&x) {
            Some(x)
        } else {
            o.restore(&x)
        };
        out.extend(restored);
    }
    out
}

#[test]
#[ignore = "exhaustive: about 40 s; run with --ignored"]
fn the_p10_optimum_beats_the_nominal_one_and_random_designs() {
    let p = shipped("pzt5a_brass_quad_tolerances");
    let tol = p.tolerances.clone().expect("[tolerances]");
    let s = p.simulation;
    let w = SearchSettings::default();
    let o = optimize_robust(&p, &s, (&w, &tol, Goal::P10), &|| {}).expect("an optimum");
    let (robust, nominal) = (o.robustness.speed.p10, o.nominal_robustness.speed.p10);
    // measured: 38.26 mm/s against 0 (half the nominal optimum's samples break max_field)
    assert!(robust >= nominal, "{robust} vs {nominal}");
    assert!(robust > 0.03, "{robust}");
    let fresh = stickslip::problem::Tolerances {
        seed: 2,
        ..tol.clone()
    };
    let design = o.optimum.evaluation.design.to_design();
    let start = o.nominal.evaluation.design.to_design();
    let a = robustness(&p, &design, &s, &fresh)
        .expect("samples")
        .speed
        .p10;
    let b = robustness(&p, &start, &s, &fresh)
        .expect("samples")
        .speed
        .p10;
    assert!(a >= b, "a fresh sample: {a} vs {b}");
    println!("p10: robust {robust}, nominal {nominal}; fresh sample (seed 2): {a} vs {b}");
    let count = std::env::var("STICKSLIP_ROBUST_DESIGNS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .map_or(1, |n| n.div_ceil(2));
    let bounds = p.require_bounds().expect("bounds");
    let objective = Objective::new(&p, bounds, s);
    let centre = objective.nlp.point(&design);
    let mut best = f64::NEG_INFINITY;
    let points = random_points(&objective, &centre, count);
    for x in &points {
        let d = objective.nlp.design(x);
        let r = robustness(&p, &d, &s, &tol).expect("samples").speed.p10;
        best = best.max(r);
        assert!(
            robust >= r,
            "a random design's p10 {r} beats {robust}: {d:?}"
        );
    }
    println!("{} random designs: the best p10 {best}", points.len());
}
