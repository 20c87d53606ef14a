//! Continuation keeps studies exact: on random problems every point of a front and of an
//! optimising sweep equals the optimum of its own problem found by a full multistart
//! (`optimize` with 32 starts), within 1e-7 relative (both are certified KKT points: they
//! agree to rounding when they are the same point, and differ by far more when not).

mod common;
use common::{Drawn, drawn_problem, run_counted, with_min_mu_max};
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

/// Points a run checks at the least, and the largest share it may skip (a point not optimal
/// in the study or in its own `optimize`). Six runs skipped 0-4% of front points and 13-28%
/// of sweep steps (the leg-count and friction sweeps run past what the bounds allow).
const MIN_CHECKED: usize = 20;
const MAX_SKIPPED: f64 = 0.5;

/// The full multistart's speed for `problem` with `mu_max >= tau`, if it solves.
fn single(problem: &Problem, tau: f64) -> Option<f64> {
    let p = with_min_mu_max(problem, tau);
    let o = optimize::optimize(&p, &OptimizeSettings::default(), &|| {}).ok()?;
    (o.status == Status::Optimal).then_some(o.evaluation.performance.speed)
}

#[test]
fn every_front_point_is_its_own_optimum() {
    let tally = run_counted(cases(), drawn_problem(), |drawn, tally| {
        let Drawn { text, .. } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let optimize = OptimizeSettings::default();
        let settings = ParetoSettings {
            points: 9,
            tolerance_range: None,
            optimize,
        };
        let Ok(front) = pareto(&p, &settings) else {
            tally.skipped();
            return Ok(());
        };
        for pt in &front.points {
            let own = (pt.status == Some(Status::Optimal))
                .then(|| single(&p, pt.at))
                .flatten();
            let Some(v) = own else {
                tally.skipped();
                continue;
            };
            let here = pt.evaluation.performance.speed;
            let tau = pt.at;
            prop_assert!(
                (here - v).abs() <= 1e-7 * v.abs(),
                "tau {tau}: front {here} vs optimize {v}\n{text}"
            );
            tally.checked();
        }
        Ok(())
    });
    tally.assert_enough("front points", MIN_CHECKED, MAX_SKIPPED);
}

#[test]
fn every_sweep_step_is_its_own_optimum() {
    let strategy = (drawn_problem(), 0usize..3);
    let tally = run_counted(cases(), strategy, |(drawn, param), tally| {
        let Drawn {
            text, mu, v_max, ..
        } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let (name, values) = swept(param, mu, v_max);
        let param = SweepParameter::from_name(name).expect("known");
        let settings = OptimizeSettings::default();
        let optimiser = Optimiser::Formula(settings);
        let steps = sweep(&p, param, &values, Some(&optimiser), false, &|| {}).expect("sweep");
        for s in &steps {
            let own = param.apply(&p, s.at, true).expect("value");
            let o = optimize::optimize(&own, &settings, &|| {}).expect("bounds");
            if s.status != Some(Status::Optimal) || o.status != Status::Optimal {
                tally.skipped();
                continue;
            }
            let (here, v) = (
                s.evaluation.performance.speed,
                o.evaluation.performance.speed,
            );
            prop_assert!(
                (here - v).abs() <= 1e-7 * v.abs(),
                "{name} {}: sweep {here} vs optimize {v}\n{text}",
                s.at
            );
            tally.checked();
        }
        Ok(())
    });
    tally.assert_enough("sweep steps", MIN_CHECKED, MAX_SKIPPED);
}

/// The swept parameter (friction, the voltage bound or the leg count) and its nine values.
fn swept(param: usize, mu: f64, v_max: f64) -> (&'static str, Vec<f64>) {
    match param {
        0 => (
            "friction",
            (0..9)
                .map(|k| mu * (0.5 + 0.25 * k as f64))
                .filter(|&m| m < 10.0)
                .collect(),
        ),
        1 => (
            "max_voltage",
            (0..9)
                .map(|k| 5.0 + (v_max - 5.0) * (k + 1) as f64 / 9.0)
                .collect(),
        ),
        _ => ("legs", (1..=9).map(f64::from).collect()),
    }
}
