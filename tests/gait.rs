//! The steady-gait solver: its monodromy matrix against finite differences of the period
//! map, its orbits against long runs from rest, and its largest Floquet multiplier against
//! the decay of a long run's tail.

use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

mod common;
use common::{biped, every_shipped, quad};
use stickslip::direct_search::objective::Objective;
use stickslip::model::Design;
use stickslip::problem::Problem;
use stickslip::simulate::damping_path::gait_from_rest;
use stickslip::simulate::gait::GaitError;
use stickslip::simulate::{Simulator, State, simulate};

/// `problem`'s design with `h_p`, `L`, `b`, `V0` and `f` (SI), the rest at the lower bounds.
fn design_of(problem: &Problem, [hp, l, b, v, f]: [f64; 5]) -> Design<f64> {
    let mut d = lowest(problem);
    (d.piezo_thickness, d.leg_length, d.leg_width) = (hp, l, b);
    (d.voltage, d.frequency) = (v, f);
    d
}

/// The quad's short-leg design that an independent global search found (57.56 mm/s, settled
/// after about 1900 periods from rest).
fn quad_short_leg() -> Design<f64> {
    let values = [
        7.758313190898293e-05,
        0.00579235448380062,
        0.0014183963797971034,
    ];
    design_of(
        &quad(),
        [values[0], values[1], values[2], 38.78639396829377, 2e3],
    )
}

/// The quad's simulated optimum before its search rated designs by their gaits (50.47
/// mm/s): a long leg whose tip slips 99.6% of the period.
fn quad_today() -> Design<f64> {
    let values = [9.236883765083938e-05, 0.013100681323292543, 0.003];
    design_of(
        &quad(),
        [values[0], values[1], values[2], 40.0, 465.1845294107864],
    )
}

/// The design at every lower bound of `problem`.
fn lowest(problem: &Problem) -> Design<f64> {
    let bounds = problem.require_bounds().expect("bounds");
    let nlp = Objective::new(problem, bounds, problem.simulation).nlp;
    nlp.design(&nlp.lower)
}

/// A simulator of `design` and its state after `periods` periods from rest.
fn after(problem: &Problem, design: &Design<f64>, periods: usize) -> (Simulator, State) {
    let s = problem.simulation;
    let xi = s.damping_cases()[0];
    let mut sim = Simulator::new(&problem.model, design, &s, xi).expect("simulates");
    let (end, _) = sim
        .run(sim.rest(), periods, design.voltage, None)
        .expect("runs");
    let end = State {
        time: 0.0,
        p: 0.0,
        ..end
    };
    (sim, end)
}

/// The monodromy by central differences of the period map, each component moved by `h`
/// of its size (or of the largest in its block where it is near 0).
fn finite_differences(sim: &mut Simulator, s: &State, h: f64) -> DMatrix<f64> {
    let x = Simulator::continuous_part(s);
    let d = x.len();
    let n = (d - 1) / 2;
    let block = |i: usize| {
        let r = if i < n { 0..n } else { n..d };
        x.rows(r.start, r.len()).amax()
    };
    let mut m = DMatrix::zeros(d, d);
    for j in 0..d {
        let dx = h * x[j].abs().max(block(j));
        let mut e = DVector::zeros(d);
        e[j] = dx;
        let plus = sim
            .period_map(&sim.state_at(s, &(&x + &e)), false)
            .expect("runs");
        let minus = sim
            .period_map(&sim.state_at(s, &(&x - &e)), false)
            .expect("runs");
        let diff = (Simulator::continuous_part(&plus.end) - Simulator::continuous_part(&minus.end))
            / (2.0 * dx);
        m.set_column(j, &diff);
    }
    m
}

#[test]
fn the_monodromy_matrix_is_the_period_maps_derivative() {
    // Two designs whose periods hold both stick and slip: the shipped quad's formula optimum
    // (slips at f/f0 30) and the short-leg design. Central differences of step 1e-6 agree
    // with the exact matrix to about 1e-6 of its largest entry where no event grazes.
    let q = quad();
    let designs = [quad_short_leg(), quad_today()];
    for design in designs {
        let (mut sim, s) = after(&q, &design, 200);
        let exact = sim.period_map(&s, true).expect("runs");
        let m = exact.monodromy.expect("asked for");
        let fd = finite_differences(&mut sim, &s, 1e-6);
        let err = (&m - &fd).amax() / m.amax();
        assert!(
            err < 1e-5,
            "monodromy vs finite differences: {err:.2e}\n{m}\n{fd}"
        );
    }
}

/// Random feasible designs of the shipped problems' boxes (the simulation model's
/// constraints), seeded, without quasi-static legs below `f = 0.5 f0` (whose periods cost
/// 30-90 ms).
fn random_designs(count: usize, seed: u64) -> Vec<(String, Problem, Design<f64>)> {
    let problems = every_shipped();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < count && tries < 1000 * count {
        tries += 1;
        let (name, p) = &problems[out.len() % problems.len()];
        let bounds = p.require_bounds().expect("bounds");
        let objective = Objective::new(p, bounds, p.simulation);
        let nlp = &objective.nlp;
        let x = DVector::from_fn(nlp.dim(), |j, _| {
            rng.random_range(nlp.lower[j]..=nlp.upper[j])
        });
        let d = nlp.design(&x);
        let f0 = p.model.evaluate(&d, p.friction).natural_frequency;
        if objective.feasible(&x) && d.frequency >= 0.5 * f0 {
            out.push((name.clone(), p.clone(), d));
        }
    }
    out
}

/// How the gait found along the damping path compares with a long run from rest.
#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    /// The same orbit: the mean steps agree to 1e-8.
    Agrees,
    /// The long run did not settle to 1e-12 in 20,000 periods: nothing to compare.
    RunUnsettled,
    /// A stable orbit of another step: another attractor.
    AnotherAttractor(f64, f64),
    /// The solver ended on an unstable orbit.
    Unstable(f64),
    /// The solver did not converge.
    NotConverged(String),
}

fn outcome(p: &Problem, d: &Design<f64>) -> Outcome {
    let mut long = p.simulation;
    long.settle = 1e-12;
    long.max_cycles = 20_000;
    let run = simulate(p, d, &long, None).expect("simulates");
    if !run.settled {
        return Outcome::RunUnsettled;
    }
    let xi = long.damping_cases()[0];
    let mut sim = Simulator::new(&p.model, d, &p.simulation, xi).expect("simulates");
    let (orbit, _) = gait_from_rest(&mut sim, &p.model, d, xi);
    let step = run.simulated.step_length;
    match orbit {
        Ok(o) if !o.stable() => Outcome::Unstable(o.largest_multiplier()),
        Ok(o) if (o.mean_step() - step).abs() <= 1e-8 * step.abs().max(1e-12) => Outcome::Agrees,
        Ok(o) => Outcome::AnotherAttractor(o.mean_step(), step),
        Err(e @ GaitError::NotConverged { .. }) => Outcome::NotConverged(e.to_string()),
        Err(e) => Outcome::NotConverged(e.to_string()),
    }
}

#[test]
#[ignore = "exhaustive: random designs, each run from rest for up to 20000 periods; .ci/run runs it with --ignored"]
fn the_gait_is_the_orbit_a_long_run_from_rest_reaches() {
    // STICKSLIP_GAIT_DESIGNS=300 runs the full count (several minutes); by default 12.
    let count = std::env::var("STICKSLIP_GAIT_DESIGNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12);
    let designs = random_designs(count, 25);
    let outcomes: Vec<Outcome> = designs.par_iter().map(|(_, p, d)| outcome(p, d)).collect();
    let compared: Vec<_> = outcomes
        .iter()
        .filter(|o| **o != Outcome::RunUnsettled)
        .collect();
    let agree = compared.iter().filter(|o| ***o == Outcome::Agrees).count();
    for ((name, _, d), o) in designs.iter().zip(&outcomes) {
        if *o != Outcome::Agrees {
            eprintln!("{name}: {o:?} at {d:?}");
        }
    }
    eprintln!(
        "{agree} of {} compared agree ({} designs)",
        compared.len(),
        designs.len()
    );
    assert!(compared.len() * 2 >= designs.len(), "most long runs settle");
    assert!(
        agree as f64 >= 0.97 * compared.len() as f64 - 1e-9,
        "{agree} of {}",
        compared.len()
    );
}

/// The distance of `s` from the orbit's start, each component relative to the largest in
/// its block of the orbit.
fn distance(s: &State, orbit: &State) -> f64 {
    let x = Simulator::continuous_part(s);
    let o = Simulator::continuous_part(orbit);
    let n = (x.len() - 1) / 2;
    let (q, v) = (o.rows(0, n).amax(), o.rows(n, n + 1).amax());
    (0..x.len())
        .map(|i| (x[i] - o[i]).abs() / if i < n { q } else { v })
        .fold(0.0, f64::max)
}

#[test]
fn the_largest_multiplier_is_the_decay_of_a_long_runs_tail() {
    // On the tail of a run from rest, where the state is within 1e-4 of the orbit but still
    // above 1e-10 (the linear regime, above rounding), the distance shrinks per period by
    // the largest multiplier: 1 - |lambda| agrees within 5% with the decay measured over
    // that stretch, on three designs (two of the quad's, one of the biped's: multipliers
    // from about 0.8 to 0.99).
    let b = biped();
    // the biped's simulated optimum, 54.05 mm/s
    let values = [
        0.00012000013507612721,
        0.011996407038884698,
        0.002447334014525277,
    ];
    let biped_today = design_of(
        &b,
        [values[0], values[1], values[2], 120.0, 470.5888660079978],
    );
    let cases = [
        (quad(), quad_short_leg()),
        (quad(), quad_today()),
        (b, biped_today),
    ];
    for (q, design) in cases {
        let xi = q.simulation.damping_cases()[0];
        let mut sim = Simulator::new(&q.model, &design, &q.simulation, xi).expect("simulates");
        let (orbit, _) = gait_from_rest(&mut sim, &q.model, &design, xi);
        let orbit = orbit.expect("a gait");
        let mut s = sim.rest();
        let mut tail: Vec<f64> = Vec::new();
        for _ in 0..20_000 {
            s = sim.period_map(&s, false).expect("runs").end;
            let dist = distance(&s, &orbit.start);
            if dist < 1e-4 {
                tail.push(dist);
            }
            if dist < 1e-10 {
                break;
            }
        }
        let periods = tail.len() - 1;
        assert!(periods > 20, "a tail of {periods} periods");
        let measured = 1.0 - (tail[periods] / tail[0]).powf(1.0 / periods as f64);
        let predicted = 1.0 - orbit.largest_multiplier();
        let err = (measured - predicted).abs() / predicted;
        assert!(
            err < 0.05,
            "1 - |lambda|: measured {measured:.5}, predicted {predicted:.5}"
        );
    }
}
