//! The simulation model's optimiser: its answer walks, beats the formula's optima under the
//! cap ladder in simulation, and no seeded random search of feasible designs beats it.

use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

mod common;
use common::{hexapod, quad};
use stickslip::direct_search::objective::Objective;
use stickslip::direct_search::{self, SearchSettings, starts};
use stickslip::optimize::Status;
use stickslip::problem::{Damping, Problem};
use stickslip::verdict::Verdict;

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
#[ignore = "exhaustive: the hexapod's full search and a random search; .ci/run runs it with --ignored"]
fn the_simulated_optimum_walks_and_is_not_beaten() {
    // STICKSLIP_RANDOM_PROBLEM=FILE checks another problem whose formula optimum fails
    let p = match std::env::var("STICKSLIP_RANDOM_PROBLEM") {
        Ok(f) => Problem::from_file(std::path::Path::new(&f)).expect("valid"),
        Err(_) => hexapod(),
    };
    let settings = p.simulation;
    let o = direct_search::optimize(&p, &settings, &SearchSettings::default(), &|| {})
        .expect("feasible");
    assert_eq!(o.status, Status::Optimal);
    assert!(o.simulation.settled && o.simulation.simulated.speed > 0.0);
    // it walks by stick-slip: the tip sticks for part of each period
    assert!(
        matches!(o.validation.verdict, Verdict::Walks | Verdict::WalksSlower),
        "{:?}",
        o.validation
    );
    let best = o.simulation.simulated.speed;
    // the reported figure is a run from rest identical to `simulate`
    let direct =
        stickslip::simulate::simulate(&p, &o.evaluation.design.to_design(), &settings, None)
            .expect("simulates");
    assert_eq!(direct.simulated.speed, best);
    // at least as fast as every formula optimum of the ladder, in simulation
    let exact = Objective::new(&p, p.bounds.as_ref().expect("bounds"), settings);
    let ladder = starts::ladder(&exact, &SearchSettings::default().formula);
    assert!(!ladder.is_empty());
    for s in &ladder {
        let v = exact.value(&s.point);
        assert!(v <= best * (1.0 + 1e-9), "{}: {v} beats {best}", s.origin);
    }
    // the formula's own optimum does not walk here (the reason this problem ships)
    let f = stickslip::optimize::optimize(&p, &Default::default(), &|| {}).expect("bounds");
    let (v, _) = stickslip::verdict::judge(&p, &f.evaluation.design.to_design(), &settings)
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

#[test]
fn each_verdict_class_from_its_first_rule() {
    use Verdict::*;
    // (simulated, slip fraction, settled, formula) -> the first class that applies
    let cases = [
        ((-1e-3, 0.5, true, 0.05), Backwards),
        ((0.0, 0.2, true, 0.05), Backwards),
        ((0.01, 0.9995, true, 0.05), Slips),
        ((0.01, 0.5, false, 0.05), Unsettled),
        ((0.01, 0.5, true, 0.05), WalksSlower),
        ((0.01, 0.5, true, 0.0), WalksSlower),
        ((0.046, 0.5, true, 0.05), Walks),
        ((0.08, 0.5, true, 0.05), Walks),
    ];
    for ((v, s, settled, f), want) in cases {
        assert_eq!(
            Verdict::classify(v, s, settled, f),
            want,
            "{v} {s} {settled} {f}"
        );
    }
}

#[test]
fn simulated_verdicts_of_real_designs() {
    // The hexapod's formula optimum (f = 4 f0 on a slippery floor) goes backwards with light
    // damping; heavy damping brings it forward but the tip still never sticks; the file's own
    // design, at 3.4 f0 and a lower field, walks faster than the formula says.
    let p = hexapod();
    let f = stickslip::optimize::optimize(&p, &Default::default(), &|| {}).expect("bounds");
    let d = f.evaluation.design.to_design();
    let mut s = p.simulation;
    s.modes = 1;
    let (light, _) = stickslip::verdict::judge(&p, &d, &s).expect("simulates");
    assert_eq!(light.verdict, Verdict::Backwards, "{light:?}");
    s.damping_ratio = Damping::Ratio(0.3);
    let (heavy, _) = stickslip::verdict::judge(&p, &d, &s).expect("simulates");
    assert_eq!(heavy.verdict, Verdict::Slips, "{heavy:?}");
    // a design that slips does not count as walking for the simulation model's optimiser,
    // however fast it moves
    let objective = Objective::new(&p, p.bounds.as_ref().expect("bounds"), s);
    let x = objective.nlp.point(&d);
    assert!(objective.feasible(&x));
    assert_eq!(objective.value(&x), f64::NEG_INFINITY);
    let own = p.design.expect("a [design]");
    let (walks, _) = stickslip::verdict::judge(&p, &own, &p.simulation).expect("simulates");
    assert_eq!(walks.verdict, Verdict::Walks, "{walks:?}");
}

#[test]
fn the_damping_range_objective_is_the_worst_of_three_runs() {
    let p = hexapod();
    let bounds = p.bounds.as_ref().expect("bounds");
    let mut s = p.simulation;
    s.modes = 1;
    s.damping_ratio = Damping::Range([0.01, 0.09]);
    let o = Objective::new(&p, bounds, s);
    // the file's own design, which walks in all three runs (a design that slips in any of
    // them does not count: minus infinity)
    let x = o.nlp.point(&p.design.expect("a [design]"));
    let d = o.nlp.design(&x);
    let runs: Vec<f64> = [0.01, 0.03, 0.09]
        .iter()
        .map(|&xi| {
            let mut one = s;
            one.damping_ratio = Damping::Ratio(xi);
            stickslip::simulate::simulate(&p, &d, &one, None)
                .expect("simulates")
                .simulated
                .speed
        })
        .collect();
    let worst = runs.iter().copied().fold(f64::INFINITY, f64::min);
    // the geometric middle of [0.01, 0.09] is 0.03 (to rounding, hence 1e-9)
    assert!(
        (o.value(&x) - worst).abs() <= 1e-9 * worst.abs(),
        "{} vs {runs:?}",
        o.value(&x)
    );
}

fn quad_one_mode() -> Problem {
    let mut p = quad();
    p.simulation.modes = 1;
    p
}

/// A simulated ranking of two metals under one piezo: the second pair is screened from the
/// first's optimum, and the leader is searched again in full, the faster answer kept, so its
/// row is at least what `direct_search::optimize` gives for its pair (the same search on the same
/// problem: no tolerance); the other row is a polled optimum of its own (`optimal`). The
/// leader's screening alone is below its `optimize` here (57.04 against 57.11 mm/s).
/// `progress` is called as often as the ranking says it will be, less the own pair's step.
#[test]
#[ignore = "exhaustive: a simulated ranking and a full search of its leader; .ci/run runs it with --ignored"]
fn a_simulation_model_rankings_leader_is_at_least_its_direct_optimum() {
    use stickslip::study::Optimiser;
    let p = quad_one_mode();
    let w = SearchSettings::default();
    // the file sets max_field, so every pair is held to it: the leader's problem is the file's
    // with the leader's metal
    let optimiser = Optimiser::Simulation(w);
    let request = stickslip::rank::RankRequest {
        piezos: &["PZT-5A".into()],
        metals: &["brass".into(), "copper".into()],
        optimiser: &optimiser,
        validate: true,
    };
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let ranked = stickslip::rank::rank(&p, &request, &tick).expect("rank");
    assert_eq!(ranked.len(), 2);
    // the bar's length counts the own pair too, which `rank` does not search
    let steps = stickslip::rank::Ranking::new(&request)
        .expect("library names")
        .steps();
    assert_eq!(calls.into_inner() + 1, steps);
    let mut leader = p.clone();
    leader.model.metal = ranked[0].at.metal.clone();
    let direct =
        direct_search::optimize(&leader, &leader.simulation, &w, &|| {}).expect("feasible");
    let r = &ranked[0];
    assert!(r.speed() >= direct.simulation.simulated.speed);
    assert_eq!(r.status, Some(Status::Optimal));
    assert_eq!(ranked[1].status, Some(Status::Optimal));
}

#[test]
fn sweep_steps_carry_the_verdict_of_their_own_simulation() {
    use stickslip::sweep::{SweepParameter, sweep, values};
    let p = quad_one_mode();
    let param = SweepParameter::from_name("modes").expect("param");
    let pts = sweep(&p, param, &values(param, 1.0, 3.0, 3), None, true, &|| {}).expect("sweep");
    assert_eq!(
        pts.iter().map(|s| s.at).collect::<Vec<_>>(),
        [1.0, 2.0, 3.0]
    );
    let design = p.design.expect("design");
    for s in &pts {
        let mut settings = p.simulation;
        settings.modes = s.at as usize;
        let (direct, _) = stickslip::verdict::judge(&p, &design, &settings).expect("simulates");
        assert_eq!(s.validation(), Some(direct), "modes {}", s.at);
    }
    // the formula does not see the modes: every step's formula speed is the same
    let speeds: Vec<f64> = pts.iter().map(|s| s.speed()).collect();
    assert!(speeds.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn shared_runs_change_no_value_and_run_each_design_once() {
    use stickslip::direct_search::objective::SharedRuns;
    let p = common::biped();
    let bounds = p.bounds.as_ref().expect("bounds");
    let alone = Objective::new(&p, bounds, p.simulation);
    let points: Vec<DVector<f64>> = starts::spread(&alone, 6, 3, true)
        .into_iter()
        .map(|s| s.point)
        .collect();
    let values: Vec<f64> = points.iter().map(|x| alone.value(x)).collect();
    assert!(
        values.iter().filter(|v| v.is_finite()).count() >= 4,
        "{values:?}"
    );
    // a tolerance target between the points' mu_max: the tighter problem differs only in
    // that constraint, so it finds every run in the store the first filled, and rejects
    // the points that miss it before it looks there
    let mu_max = |x: &DVector<f64>| p.model.evaluate(&alone.nlp.design(x), p.friction).mu_max;
    let mut mu: Vec<f64> = points.iter().map(mu_max).collect();
    mu.sort_by(f64::total_cmp);
    let tau = 0.5 * (mu[2] + mu[3]);
    let tighter = common::with_min_mu_max(&p, tau);
    let runs = SharedRuns::default();
    let first = Objective::new(&p, bounds, p.simulation).sharing(Some(&runs));
    let second = Objective::new(&tighter, bounds, p.simulation).sharing(Some(&runs));
    for (x, &v) in points.iter().zip(&values) {
        assert_eq!(first.value(x).to_bits(), v.to_bits());
        let meets = mu_max(x) >= tau;
        let expected = if meets { v } else { f64::NEG_INFINITY };
        assert_eq!(second.value(x).to_bits(), expected.to_bits());
    }
    assert_eq!(first.simulations(), points.len());
    assert_eq!(second.simulations(), 0);
    // another friction simulates differently: its own store
    let mut rougher = p.clone();
    rougher.friction *= 1.1;
    let third = Objective::new(&rougher, bounds, p.simulation).sharing(Some(&runs));
    third.value(&points[0]);
    assert_eq!(third.simulations(), 1);
    // a warm-started objective keeps its own runs, whichever builder comes first
    let ends = alone.end_states(&points[0]).expect("it ran");
    let builds = [
        Objective::new(&p, bounds, p.simulation)
            .sharing(Some(&runs))
            .warm_started(ends.clone()),
        Objective::new(&p, bounds, p.simulation)
            .warm_started(ends.clone())
            .sharing(Some(&runs)),
    ];
    for warm in builds {
        warm.value(&points[1]);
        assert_eq!(warm.simulations(), 1);
    }
}

/// A simulated front is the same on one thread as on several (each point's certificate
/// runs beside the next point's search). That each point is at least its own `optimize` is
/// `tests/front_points.rs`.
#[test]
#[ignore = "exhaustive: a simulated front on one thread and on several; .ci/run runs it with --ignored"]
fn a_simulated_front_is_the_same_on_one_thread_as_on_several() {
    use stickslip::pareto::{ParetoSettings, studied_front};
    use stickslip::problem::SpeedModel;
    let p = common::biped();
    let w = SearchSettings::default();
    let settings = ParetoSettings {
        points: 3,
        tolerance_range: None,
        optimize: Default::default(),
    };
    let run = || {
        studied_front(&p, &settings, (SpeedModel::Simulation, &w, false), &|| {}).expect("front")
    };
    let front = run();
    // each point's certificate runs beside the next point's search: on one thread, in turn,
    // the same front to the bit
    let alone = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool")
        .install(run);
    let bits = |f: &stickslip::pareto::StudiedFront| -> Vec<(u64, u64)> {
        f.rows
            .iter()
            .map(|r| {
                (
                    r.speed().to_bits(),
                    r.evaluation.design.leg_length.to_bits(),
                )
            })
            .collect()
    };
    assert_eq!(bits(&front), bits(&alone));
}

/// A continuation's backward pass searches from the carried design alone: without the ladder
/// and the spread (a neighbourhood with `ladder: false`, `starts: 0`) the design near is the only start, no
/// compass search runs from it (a neighbour's optimum goes straight to the refinement), and
/// with no design near there is no start at all.
#[test]
fn without_ladder_or_spread_the_design_near_is_the_only_start() {
    use stickslip::direct_search::{Neighbourhood, SearchError};
    let p = common::biped();
    let w = SearchSettings {
        starts: 0,
        ..SearchSettings::default()
    };
    let alone = Neighbourhood {
        ladder: false,
        ..Neighbourhood::default()
    };
    let none = direct_search::optimize_near(&p, &p.simulation, &w, alone, &|| {});
    assert!(matches!(none, Err(SearchError::Infeasible(_))), "{none:?}");
    let near = [p.design.expect("the file's design")];
    let hood = Neighbourhood {
        ladder: false,
        ..Neighbourhood::of(&near)
    };
    let o = direct_search::optimize_near(&p, &p.simulation, &w, hood, &|| {})
        .expect("the file's design walks");
    assert_eq!((o.solver.starts, o.solver.ladder_starts), (1, 0));
    assert_eq!(o.solver.local_searches, 0);
    // the design near, or a basin hop from it
    assert!(
        o.solver.best_origin.starts_with("design near 0"),
        "{}",
        o.solver.best_origin
    );
}

/// The screening judges a design near (a study's neighbouring optimum) that the search's
/// settings reject by its run with the problem's own settings: on the hexapod at the
/// tolerance target 30, a restored spread design whose motion takes longer than the search's
/// 64 periods to settle is rejected by those settings (minus infinity) and walks with the
/// file's own. As a spread start it keeps the search's verdict; as a design near it gets the
/// run from rest's speed.
#[test]
fn a_design_near_that_the_search_rejects_is_screened_by_its_own_run() {
    let p = common::with_min_mu_max(&hexapod(), 30.0);
    let bounds = p.bounds.as_ref().expect("bounds");
    let search = Objective::new(&p, bounds, direct_search::search_settings(&p.simulation));
    let exact = Objective::new(&p, bounds, p.simulation);
    let slow = starts::spread(&search, 32, 0, true)
        .into_iter()
        .find(|s| search.value(&s.point) == f64::NEG_INFINITY && exact.value(&s.point) > 0.0)
        .expect("a spread design that settles only in the file's own periods");
    let all = [slow.clone(), slow];
    let values = starts::screen(&search, &exact, &all, 1..2, &|| {});
    assert_eq!(values[0], f64::NEG_INFINITY);
    assert_eq!(values[1].to_bits(), exact.value(&all[1].point).to_bits());
}

/// A simulated sweep's backward pass leaves no step slower than its right neighbour's
/// design as the simulation model rates it under the step's own problem (the objective:
/// minus infinity where a design slips or does not settle). On the quad from friction 0.3 to
/// 0.35 the step at 0.3 gives 57.40 mm/s, and the design found at 0.35 walks there at 56.71.
/// `progress` is called as often as the sweep's plan says: once a step, once for each
/// backward step.
#[test]
fn no_simulated_sweep_step_is_slower_than_its_neighbours_design() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use stickslip::study::Optimiser;
    use stickslip::sweep::{Sweep, SweepParameter, values};
    let p = quad();
    let optimiser = Optimiser::Simulation(SearchSettings::default());
    let param = SweepParameter::from_name("friction").expect("param");
    let vs = values(param, 0.3, 0.35, 2);
    let calls = AtomicUsize::new(0);
    let tick = || {
        calls.fetch_add(1, Ordering::Relaxed);
    };
    let study = Sweep::new(&p, param, &vs, Some(&optimiser), false).expect("sweep");
    let steps = study.steps();
    assert_eq!(steps, 2 * vs.len() - 1, "once a step, once a backward step");
    let pts = study.run(&tick).expect("sweep");
    assert_eq!(calls.into_inner(), steps);
    let here = param.apply(&p, vs[0], true).expect("applies");
    let exact = Objective::new(
        &here,
        here.bounds.as_ref().expect("bounds"),
        here.simulation,
    );
    let x = exact.nlp.point(&pts[1].evaluation.design.to_design());
    // a lower friction loosens the friction margin: the neighbour's design is feasible here
    assert!(exact.feasible(&x));
    let carried = exact.value(&x);
    assert!(carried.is_finite(), "it walks here");
    assert!(pts[0].speed() >= carried);
}

/// The secant predictor moves each variable geometrically: a step from 10 to 11 mm carried
/// one step on gives 11 * 1.1 = 12.1 mm, half a step 11 * sqrt(1.1); a variable both designs
/// share stays, and one that cannot be moved geometrically (a zero) keeps the last value.
#[test]
fn the_secant_prediction_moves_each_variable_geometrically() {
    use stickslip::model::Design;
    use stickslip::study::secant;
    let a = Design::from_array([100e-6, 0.0, 10e-3, 2e-3, 40.0, 400.0, 2e-3]);
    let b = Design::from_array([100e-6, 1e-6, 11e-3, 2e-3, 40.0, 500.0, 2e-3]);
    let one = secant(&a, &b, 1.0);
    // relative to rounding of three products: 1e-14
    let close = |x: f64, want: f64| (x - want).abs() <= 1e-14 * want;
    assert!(close(one.leg_length, 12.1e-3), "{}", one.leg_length);
    assert!(close(one.frequency, 625.0), "{}", one.frequency);
    assert_eq!(one.piezo_thickness, 100e-6);
    assert_eq!(
        (one.leg_width, one.voltage, one.body_mass),
        (2e-3, 40.0, 2e-3)
    );
    assert_eq!(one.metal_thickness, 1e-6);
    let half = secant(&a, &b, 0.5);
    assert!(close(half.leg_length, 11e-3 * 1.1f64.sqrt()));
}

/// Without restoring, the spread keeps only its designs that meet the constraints as they
/// are: the same points under the same names as the full spread's, which a front's later
/// points share with its first: the full spread's first designs, the rest of it restored.
/// At the hexapod's tolerance target 30 (twice its front's first point's) fewer than 32 of
/// the hypercubes' 2048 points meet it as they are.
#[test]
fn a_spread_without_restoring_is_the_full_spreads_designs_that_need_none() {
    let p = common::with_min_mu_max(&hexapod(), 30.0);
    let bounds = p.bounds.as_ref().expect("bounds");
    let search = Objective::new(&p, bounds, direct_search::search_settings(&p.simulation));
    let full = starts::spread(&search, 32, 0, true);
    let kept = starts::spread(&search, 32, 0, false);
    assert_eq!(full.len(), 32);
    assert!(
        !kept.is_empty() && kept.len() < full.len(),
        "{}",
        kept.len()
    );
    assert_eq!(&full[..kept.len()], &kept[..]);
    for s in &kept {
        assert!(full.contains(s), "{} is not in the full spread", s.origin);
        assert!(search.feasible(&s.point));
    }
}

/// The screening leaves a quasi-static spread start (driven below half the leg's natural
/// frequency) unsimulated while enough other starts walk, and simulates it where they do
/// not. On the hexapod, with the search's seed-0 spread of 32: a start with `f < f0/2` and
/// two driven above it; asking for one walking start gives the slow one minus infinity,
/// asking for three gives it its own screening speed, to the bit.
#[test]
fn a_quasi_static_start_is_screened_only_where_too_few_others_walk() {
    let p = hexapod();
    let bounds = p.bounds.as_ref().expect("bounds");
    let search = Objective::new(&p, bounds, direct_search::search_settings(&p.simulation));
    let exact = Objective::new(&p, bounds, p.simulation);
    let spread = starts::spread(&search, 32, 0, true);
    let (slow, quick): (Vec<_>, Vec<_>) = spread
        .into_iter()
        .partition(|s| starts::quasi_static(&search, &s.point));
    let slow = slow
        .into_iter()
        .next()
        .expect("a quasi-static spread start");
    let design = search.nlp.design(&slow.point);
    let f0 = p.model.evaluate(&design, p.friction).natural_frequency;
    assert!(design.frequency < starts::QUASI_STATIC * f0);
    let walking: Vec<_> = quick
        .into_iter()
        .filter(|s| search.value(&s.point).is_finite())
        .take(2)
        .collect();
    assert_eq!(walking.len(), 2, "two walking starts driven above f0/2");
    let all = [walking[0].clone(), slow.clone(), walking[1].clone()];
    let screen =
        |wanted| starts::screen_quick_first(&search, &exact, &all, (0..0, 0..3), wanted, &|| {});
    let enough = screen(1);
    assert_eq!(enough[1], f64::NEG_INFINITY);
    assert_eq!(enough[0].to_bits(), search.value(&all[0].point).to_bits());
    let too_few = screen(3);
    assert_eq!(too_few[1].to_bits(), search.value(&slow.point).to_bits());
}
