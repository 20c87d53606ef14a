//! Pareto fronts: monotone, feasible, each point the optimum of its own
//! epsilon-constrained problem, and not beaten by a grid.

mod common;
use common::{best_on_grid, optimum, quad, with_min_mu_max};
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::pareto::{ParetoSettings, pareto};
use stickslip::problem::Problem;
use stickslip::study::Optimiser;

#[test]
fn front_is_monotone_feasible_and_matches_single_runs() {
    let p = quad();
    let settings = ParetoSettings {
        points: 9,
        tolerance_range: None,
        optimize: OptimizeSettings::default()
            .with_starts(16)
            .expect("in range"),
    };
    let front = pareto(&p, &settings).expect("front");
    assert!(front.points.len() >= 5);
    for w in front.points.windows(2) {
        let (a, b) = (&w[0].evaluation.performance, &w[1].evaluation.performance);
        assert!(
            b.speed <= a.speed * (1.0 + 1e-9),
            "speed rose with tolerance: {} -> {}",
            a.speed,
            b.speed
        );
        assert!(b.mu_max >= a.mu_max * (1.0 - 1e-9));
    }
    for pt in &front.points {
        assert_eq!(pt.status, Some(Status::Optimal));
        let kkt = pt.kkt_residual.expect("a formula optimum");
        assert!(kkt < 1e-8, "KKT {kkt}");
        assert!(pt.evaluation.constraints.iter().all(|c| c.slack >= -1e-9));
        assert!(pt.evaluation.performance.mu_max >= pt.at * (1.0 - 1e-9));
        // the same tolerance as an extra constraint of a single optimize run
        let o = optimum(&with_min_mu_max(&p, pt.at));
        let (v1, v2) = (
            o.evaluation.performance.speed,
            pt.evaluation.performance.speed,
        );
        assert!(
            (v1 - v2).abs() <= 1e-7 * v1,
            "tau {}: front {v2} vs optimize {v1}",
            pt.at
        );
    }
    // anchors: the fastest design's mu_max is the front's low end
    assert!(
        (front.fastest.evaluation.performance.mu_max
            - front.points[0].evaluation.performance.mu_max)
            .abs()
            < 1e-9
    );
    assert!(
        front.most_tolerant.evaluation.performance.mu_max
            >= front
                .points
                .last()
                .expect("points")
                .evaluation
                .performance
                .mu_max
                * (1.0 - 1e-9)
    );
}

#[test]
fn tolerance_range_limits_the_sweep() {
    let p = quad();
    let settings = ParetoSettings {
        points: 4,
        tolerance_range: Some((2.0, 3.0)),
        optimize: OptimizeSettings::default()
            .with_starts(8)
            .expect("in range"),
    };
    let front = pareto(&p, &settings).expect("front");
    for pt in &front.points {
        assert!(pt.at >= 2.0 - 1e-12 && pt.at <= 3.0 + 1e-12);
    }
}

/// A formula-model ranking of these materials, without verdicts.
fn request<'a>(
    piezos: &'a [String],
    metals: &'a [String],
    optimiser: &'a Optimiser,
) -> stickslip::rank::RankRequest<'a> {
    stickslip::rank::RankRequest {
        piezos,
        metals,
        optimiser,
        validate: false,
    }
}

#[test]
fn rank_orders_pairs_by_speed_and_matches_optimize() {
    use stickslip::rank::rank;
    let p = quad();
    let settings = OptimizeSettings::default()
        .with_starts(8)
        .expect("in range");
    let formula = Optimiser::Formula(settings);
    let (piezos, metals) = (
        ["PZT-5A".into(), "PZT-5H".into()],
        ["brass".into(), "aluminium".into()],
    );
    let ranked = rank(&p, &request(&piezos, &metals, &formula), &|| {}).expect("rank");
    assert_eq!(ranked.len(), 4);
    for w in ranked.windows(2) {
        assert!(w[0].evaluation.performance.speed >= w[1].evaluation.performance.speed);
    }
    // The problem's own pair gives the problem's own optimum.
    let own = ranked
        .iter()
        .find(|r| r.at.piezo.name == "PZT-5A" && r.at.metal.name == "brass")
        .expect("pair");
    let direct = optimize::optimize(&p, &settings, &|| {}).expect("bounds");
    let (a, b) = (
        own.evaluation.performance.speed,
        direct.evaluation.performance.speed,
    );
    assert!((a - b).abs() <= 1e-9 * b);
    assert!(rank(&p, &request(&["PZT-99".into()], &[], &formula), &|| {}).is_err());
}

#[test]
fn sweeps_follow_the_model_and_relaxing_a_bound_never_slows_the_optimum() {
    use stickslip::sweep::{SweepParameter, sweep, values};
    let p = quad();
    // Fixed design: v is linear in mu (eq. 42) until mu_max, then 0.
    let param = SweepParameter::from_name("friction").expect("param");
    let pts = sweep(&p, param, &values(param, 0.1, 2.5, 9), None, false, &|| {}).expect("sweep");
    let (a, b) = (
        &pts[0].evaluation.performance,
        &pts[1].evaluation.performance,
    );
    let slope = (b.speed - a.speed) / (pts[1].at - pts[0].at);
    for w in &pts {
        let q = &w.evaluation.performance;
        let linear = a.speed + slope * (w.at - pts[0].at);
        let expect = if w.at < q.mu_max { linear } else { 0.0 };
        assert!(
            (q.speed - expect).abs() <= 1e-12 + 1e-9 * a.speed,
            "mu {}: {} vs {expect}",
            w.at,
            q.speed
        );
    }
    // Optimising: raising the voltage ceiling never lowers the optimal speed.
    let param = SweepParameter::from_name("max_voltage").expect("param");
    let s = Optimiser::Formula(
        OptimizeSettings::default()
            .with_starts(8)
            .expect("in range"),
    );
    let pts = sweep(
        &p,
        param,
        &values(param, 20.0, 150.0, 6),
        Some(&s),
        false,
        &|| {},
    )
    .expect("sweep");
    for w in pts.windows(2) {
        assert!(
            w[1].evaluation.performance.speed >= w[0].evaluation.performance.speed * (1.0 - 1e-9)
        );
    }
    assert!(
        sweep(&p, param, &[30.0], None, false, &|| {}).is_err(),
        "a bound moves only when optimising"
    );
}

#[test]
fn no_grid_design_beats_a_front_point_at_its_tolerance() {
    use stickslip::optimize::nlp::Nlp;
    let text = r#"
[materials]
piezo = "PZT-5H"
metal = "brass"
[robot]
legs = 2
body_mass = "2 g"
[substrate]
friction = 0.3
[bounds]
piezo_thickness = ["60 um", "400 um"]
leg_length = ["4 mm", "12 mm"]
leg_width = "2 mm"
voltage = ["20 V", "100 V"]
frequency = "1 kHz"
"#;
    let p = Problem::from_toml(text, "grid").expect("valid");
    let settings = ParetoSettings {
        points: 5,
        tolerance_range: None,
        optimize: OptimizeSettings::default()
            .with_starts(16)
            .expect("in range"),
    };
    let front = pareto(&p, &settings).expect("front");
    for pt in &front.points {
        let q = with_min_mu_max(&p, pt.at);
        let nlp = Nlp::new(&q, q.bounds.as_ref().expect("bounds"));
        let (best, _) = best_on_grid(&nlp, 40, &nlp.lower, &nlp.upper);
        let speed = pt.evaluation.performance.speed;
        assert!(
            best <= speed * (1.0 + 1e-9),
            "tau {}: grid {best} beats the front's {speed}",
            pt.at
        );
    }
}

/// Along the quad's front the binding constraints change (the friction margin lets go after
/// the fastest point; further on the field limit gives way to the leg-length bound). On both
/// sides of every such switch the continued point equals its own full multistart (1e-9
/// relative: the same certified KKT point).
#[test]
fn continuation_lands_on_the_global_point_on_both_sides_of_an_active_set_switch() {
    let p = quad();
    let settings = ParetoSettings {
        points: 25,
        tolerance_range: None,
        optimize: OptimizeSettings::default(),
    };
    let front = pareto(&p, &settings).expect("front");
    let binding = |pt: &stickslip::study::Point<f64>| -> Vec<String> {
        pt.evaluation
            .constraints
            .iter()
            .filter(|c| c.slack.abs() < 1e-7 && c.kind.name() != "min_mu_max")
            .map(|c| c.kind.name().to_string())
            .collect()
    };
    let mut switches = 0;
    for w in front.points.windows(2) {
        if binding(&w[0]) == binding(&w[1]) {
            continue;
        }
        switches += 1;
        for pt in w {
            let o = optimum(&with_min_mu_max(&p, pt.at));
            let (v1, v2) = (
                o.evaluation.performance.speed,
                pt.evaluation.performance.speed,
            );
            assert!(
                (v1 - v2).abs() <= 1e-9 * v1,
                "tau {}: front {v2} vs optimize {v1}",
                pt.at
            );
        }
    }
    assert!(
        switches >= 2,
        "the quad's front switches its binding constraints twice, saw {switches}"
    );
}
