//! Random problems (materials, leg counts, bounds, constraints, both thickness rules): the
//! optimiser never panics, and whatever it calls optimal is feasible and certified.

use proptest::prelude::*;
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::problem::Problem;

mod common;
use common::{Drawn, drawn_problem};

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn optimal_means_feasible_and_certified(
        drawn in drawn_problem(),
    ) {
        let Drawn { text, margin, .. } = drawn;
        let p = Problem::from_toml(&text, "random").expect("valid");
        let o = optimize::optimize(&p, &OptimizeSettings::default().with_starts(12).expect("in range"), &|| {}).expect("bounds");
        match o.status {
            Status::Optimal => {
                for c in &o.evaluation.constraints {
                    prop_assert!(c.slack >= -1e-9, "{:?} slack {}\n{}", c.kind, c.slack, text);
                }
                prop_assert!(o.certificate.kkt_residual < 1e-8, "KKT {}\n{}", o.certificate.kkt_residual, text);
                prop_assert!(o.evaluation.performance.speed > 0.0 || margin == 1.0);
            }
            Status::NotConverged => prop_assert!(o.certificate.violation <= 1e-9),
            Status::Infeasible => prop_assert!(o.infeasibility.is_some()),
        }
    }
}
