//! Continuation keeps studies exact: on random problems every point of a front and of an
//! optimising sweep equals the optimum of its own problem found by a full multistart
//! (`optimize` with 32 starts), within 1e-7 relative (both are certified KKT points: they
//! agree to rounding when they are the same point, and differ by far more when not).

mod common;
use common::{Drawn, drawn_problem, with_min_mu_max};
use proptest::prelude::*;
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::pareto::{ParetoSettings, pareto};
use stickslip::problem::Problem;
use stickslip::study::Optimiser;
use stickslip::sweep::{SweepParameter, sweep};

/// Cases per run: a few by default, more with `STICKSLIP_CONTINUATION_CASES`.
fn cases() -> u32 {
    std::env::var("STICKSLIP_CONTINUATION_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12)
}

/// The full multistart's speed for `problem` with `mu_max >= tau`, if it solves.
fn single(problem: &Problem, tau: f64) -> Option<f64> {
    let p = with_min_mu_max(problem, tau);
    let o = optimize::optimize(&p, &OptimizeSettings::default(), &|| {}).ok()?;
    (o.status == Status::Optimal).then_some(o.evaluation.performance.speed)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]
    #[test]
    fn every_front_point_is_its_own_optimum(
        drawn in drawn_problem(),
    ) {
        let Drawn { text, .. } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let settings = ParetoSettings { points: 9, tolerance_range: None, optimize: OptimizeSettings::default() };
        let Ok(front) = pareto(&p, &settings) else { return Ok(()) };
        for pt in front.points.iter().filter(|pt| pt.status == Some(Status::Optimal)) {
            let Some(v) = single(&p, pt.at) else { continue };
            let here = pt.evaluation.performance.speed;
            prop_assert!((here - v).abs() <= 1e-7 * v.abs(), "tau {}: front {here} vs optimize {v}\n{text}", pt.at);
        }
    }

    #[test]
    fn every_sweep_step_is_its_own_optimum(
        drawn in drawn_problem(),
        param in 0usize..3,
    ) {
        let Drawn { text, mu, v_max, .. } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let (name, values): (&str, Vec<f64>) = match param {
            0 => ("friction", (0..9).map(|k| mu * (0.5 + 0.25 * k as f64)).filter(|&m| m < 10.0).collect()),
            1 => ("max_voltage", (0..9).map(|k| 5.0 + (v_max - 5.0) * (k + 1) as f64 / 9.0).collect()),
            _ => ("legs", (1..=9).map(f64::from).collect()),
        };
        let param = SweepParameter::from_name(name).expect("known");
        let settings = OptimizeSettings::default();
        let steps = sweep(&p, param, &values, Some(&Optimiser::Formula(settings)), false, &|| {}).expect("sweep");
        for s in steps.iter().filter(|s| s.status == Some(Status::Optimal)) {
            let own = param.apply(&p, s.at, true).expect("value");
            let o = optimize::optimize(&own, &settings, &|| {}).expect("bounds");
            if o.status != Status::Optimal { continue; }
            let (here, v) = (s.evaluation.performance.speed, o.evaluation.performance.speed);
            prop_assert!((here - v).abs() <= 1e-7 * v.abs(), "{name} {}: sweep {here} vs optimize {v}\n{text}", s.at);
        }
    }
}
