//! Random problems (materials, leg counts, bounds, constraints, both thickness rules): the
//! optimiser never panics, and whatever it calls optimal is feasible and certified.

use proptest::prelude::*;
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::problem::Problem;

mod common;
use common::{Drawn, drawn_problem, run_counted};

/// Generated problems per run.
const CASES: u32 = 48;

#[test]
fn optimal_means_feasible_and_certified() {
    let tally = run_counted(CASES, drawn_problem(), |drawn, tally| {
        let Drawn { text, margin, .. } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let settings = OptimizeSettings::default()
            .with_starts(12)
            .expect("in range");
        let o = optimize::optimize(&p, &settings, &|| {}).expect("bounds");
        match o.status {
            Status::Optimal => {
                for c in &o.evaluation.constraints {
                    prop_assert!(c.slack >= -1e-9, "{:?} slack {}\n{}", c.kind, c.slack, text);
                }
                let kkt = o.certificate.kkt_residual;
                prop_assert!(kkt < 1e-8, "KKT {kkt}\n{text}");
                prop_assert!(o.evaluation.performance.speed > 0.0 || margin == 1.0);
                tally.checked();
            }
            Status::NotConverged => {
                prop_assert!(o.certificate.violation <= 1e-9);
                tally.skipped();
            }
            Status::Infeasible => {
                prop_assert!(o.infeasibility.is_some());
                tally.skipped();
            }
        }
        Ok(())
    });
    // About one drawn problem in six is infeasible or does not converge (15% over six runs, 4
    // to 9 of 48): a run skipping over 40% (five standard deviations) has stopped testing.
    tally.assert_enough("optimal problems", (CASES / 2) as usize, 0.4);
}
