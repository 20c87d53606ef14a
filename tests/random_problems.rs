//! Random problems (materials, leg counts, bounds, constraints, both thickness rules): the
//! optimiser never panics, and whatever it calls optimal is feasible and certified.

use proptest::prelude::*;
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::problem::Problem;

mod common;
use common::problem_text;

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn optimal_means_feasible_and_certified(
        piezo in 0usize..4, metal in 0usize..7, legs in 1u32..7, body_g in 0.2f64..40.0, mu in 0.05f64..1.5,
        free in any::<bool>(), hp_lo in 30.0f64..150.0, hp_span in 1.5f64..8.0, l_lo in 2.0f64..8.0, l_span in 1.2f64..4.0,
        v_max in 20.0f64..300.0, f_max in 200.0f64..20000.0, margin in 1.0f64..3.0,
        ratio in proptest::option::of(2.5f64..8.0), tip in proptest::option::of(0.005f64..0.1),
    ) {
        let text = problem_text(piezo, metal, legs, body_g, mu, free, (hp_lo, hp_lo * hp_span), (l_lo, l_lo * l_span), v_max, f_max, margin, ratio, tip);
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
