//! The optimiser: feasibility and KKT on every shipped problem, exact gradients,
//! a closed-form optimum, a grid search for globality, the free rule against Wang's, and
//! shadow prices checked by re-optimising.

mod common;
use common::{best_on_grid, every_shipped, fixed_leg, optimum as solve, shipped_text};
use nalgebra::DVector;
use proptest::prelude::*;
use stickslip::constraints::ConstraintKind;
use stickslip::optimize::Status;
use stickslip::optimize::nlp::Nlp;
use stickslip::problem::Problem;

/// A small test problem: PZT-5A on brass, three free variables.
const SMALL: &str = r#"
[materials]
piezo = "PZT-5A"
metal = "brass"
[robot]
legs = 1
body_mass = "1 g"
[substrate]
friction = 0.2
[bounds]
piezo_thickness = ["60 um", "400 um"]
leg_length = ["4 mm", "12 mm"]
leg_width = "2 mm"
voltage = ["20 V", "100 V"]
frequency = "800 Hz"
[constraints]
friction_margin = 2.5
max_tip_deflection = 0.004
"#;

#[test]
fn every_shipped_optimum_is_feasible_and_certified() {
    for (name, p) in every_shipped() {
        let o = solve(&p);
        assert_eq!(o.status, Status::Optimal, "{name}");
        for c in &o.evaluation.constraints {
            assert!(c.slack >= -1e-9, "{name}: {:?} slack {}", c.kind, c.slack);
        }
        for b in &o.certificate.bounds {
            assert!(
                b.value >= b.low * (1.0 - 1e-9) && b.value <= b.high * (1.0 + 1e-9),
                "{name}: {:?}",
                b.variable
            );
        }
        assert!(
            o.certificate.kkt_residual < 1e-8,
            "{name}: KKT {}",
            o.certificate.kkt_residual
        );
        assert!(o.evaluation.performance.speed > 0.0);
    }
}

#[test]
fn shipped_problems_exercise_real_constraints() {
    // One optimum has the friction margin active with a nonzero shadow price; one has the
    // frequency ratio and the field fixing f and h_p strictly inside their bounds.
    let mut margin = false;
    let mut ratio_and_field = false;
    for (_, p) in every_shipped() {
        let o = solve(&p);
        let active = |k: ConstraintKind| {
            o.certificate
                .constraints
                .iter()
                .find(|c| c.kind == k)
                .filter(|c| c.active)
                .map(|c| c.shadow_price)
        };
        if active(ConstraintKind::FrictionMargin).is_some_and(|s| s > 0.0) {
            margin = true;
        }
        let inside = |v: stickslip::model::Variable| {
            o.certificate
                .bounds
                .iter()
                .any(|b| b.variable == v && b.active.is_none())
        };
        if active(ConstraintKind::MaxFrequencyRatio).is_some_and(|s| s > 0.0)
            && active(ConstraintKind::MaxField).is_some_and(|s| s > 0.0)
            && inside(stickslip::model::Variable::Frequency)
            && inside(stickslip::model::Variable::PiezoThickness)
        {
            ratio_and_field = true;
        }
    }
    assert!(
        margin && ratio_and_field,
        "margin {margin}, ratio and field {ratio_and_field}"
    );
}

fn nlp_points() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0f64..1.0, 7)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Every gradient (speed and each constraint) against central finite differences, and
    /// the dual-number Hessian against differences of the exact gradient.
    #[test]
    fn gradients_match_finite_differences(u in nlp_points(), which in 0usize..3) {
        let problems = every_shipped();
        let p = &problems[which % problems.len()].1;
        let nlp = Nlp::new(p, p.bounds.as_ref().expect("bounds"));
        let n = nlp.dim();
        let x = DVector::from_fn(n, |j, _| nlp.lower[j] + u[j] * (nlp.upper[j] - nlp.lower[j]));
        let so = nlp.second_order(&x);
        let fo = nlp.first_order(&x);
        let h = 1e-6;
        for j in 0..n {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h;
            xm[j] -= h;
            let (vp, vm) = (nlp.values(&xp), nlp.values(&xm));
            let fd = (vp.objective - vm.objective) / (2.0 * h);
            let scale = fo.objective_gradient.amax().max(fo.values.objective.abs());
            prop_assert!((fd - fo.objective_gradient[j]).abs() <= 1e-6 * scale, "dv/dx{}: {} vs {}", j, fd, fo.objective_gradient[j]);
            for i in 0..vp.slacks.len() {
                let fdg = (vp.slacks[i] - vm.slacks[i]) / (2.0 * h);
                let scale = fo.jacobian.row(i).amax().max(1.0);
                prop_assert!((fdg - fo.jacobian[(i, j)]).abs() <= 1e-6 * scale, "dg{}/dx{}", i, j);
            }
            let (gp, gm) = (nlp.first_order(&xp), nlp.first_order(&xm));
            for k in 0..n {
                let fdh = (gp.objective_gradient[k] - gm.objective_gradient[k]) / (2.0 * h);
                let scale = so.objective_hessian.amax().max(1e-300);
                prop_assert!((fdh - so.objective_hessian[(j, k)]).abs() <= 1e-5 * scale);
            }
            prop_assert!((so.first.objective_gradient[j] - fo.objective_gradient[j]).abs() <= 1e-12 * fo.objective_gradient.amax());
        }
    }
}

#[test]
fn closed_form_optimum_frequency_at_its_ceiling() {
    // Only f free, max_frequency_ratio = 3: v = d*f grows with f and f0 does not depend on
    // f, so the optimum is f = 3*f0 exactly, with f0 from eq. 30 at the fixed design.
    let p = fixed_leg("\"40 V\"");
    let o = solve(&p);
    assert_eq!(o.status, Status::Optimal);
    let f0 = o.evaluation.performance.natural_frequency;
    assert!(
        (o.evaluation.design.frequency - 3.0 * f0).abs() <= 1e-10 * 3.0 * f0,
        "{} vs {}",
        o.evaluation.design.frequency,
        3.0 * f0
    );
    // its shadow price: dv/d(ratio) = d*f0 exactly (v = d*ratio*f0).
    let c = o
        .certificate
        .constraints
        .iter()
        .find(|c| c.kind == ConstraintKind::MaxFrequencyRatio)
        .expect("ratio");
    let expect = o.evaluation.performance.step_length * f0;
    assert!(
        (c.shadow_price - expect).abs() <= 1e-8 * expect,
        "{} vs {expect}",
        c.shadow_price
    );
}

#[test]
fn optimum_is_global_on_a_grid() {
    let p = Problem::from_toml(SMALL, "small").expect("valid");
    let o = solve(&p);
    assert_eq!(o.status, Status::Optimal);
    let best = o.evaluation.performance.speed;
    let nlp = Nlp::new(&p, p.bounds.as_ref().expect("bounds"));
    let n = nlp.dim();
    assert_eq!(n, 3);
    let grid = |steps, lo: &DVector<f64>, hi: &DVector<f64>| best_on_grid(&nlp, steps, lo, hi);
    let (coarse, arg) = grid(60, &nlp.lower, &nlp.upper);
    assert!(
        coarse <= best * (1.0 + 1e-9),
        "grid {coarse} beats optimum {best}"
    );
    // Refining around the grid's best point approaches the optimum from below.
    let w = DVector::from_fn(n, |j, _| (nlp.upper[j] - nlp.lower[j]) / 59.0);
    let lo = DVector::from_fn(n, |j, _| (arg[j] - w[j]).max(nlp.lower[j]));
    let hi = DVector::from_fn(n, |j, _| (arg[j] + w[j]).min(nlp.upper[j]));
    let (fine, _) = grid(60, &lo, &hi);
    assert!(fine <= best * (1.0 + 1e-9));
    assert!(best - fine <= (best - coarse).max(0.0) + 1e-15 && fine >= coarse);
    // The optimum sits where curved constraints meet, which a grid only nears.
    assert!(
        (best - fine) / best < 5e-3,
        "refined grid {fine} far from optimum {best} (coarse {coarse})"
    );
}

#[test]
fn free_rule_is_never_slower_than_wang() {
    for (name, p) in every_shipped()
        .into_iter()
        .filter(|(_, p)| p.model.thickness_rule == stickslip::model::ThicknessRule::Wang)
    {
        let wang = solve(&p);
        let mut free = p.clone();
        free.model.thickness_rule = stickslip::model::ThicknessRule::Free;
        let mut b = p.bounds.clone().expect("bounds");
        let hp = b
            .get(stickslip::model::Variable::PiezoThickness)
            .expect("h_p");
        let ratio = (p.model.piezo.youngs_modulus / p.model.metal.youngs_modulus).sqrt();
        b.set(
            stickslip::model::Variable::MetalThickness,
            stickslip::problem::Range {
                low: hp.low * ratio * 0.5,
                high: hp.high * ratio * 2.0,
            },
        );
        free.bounds = Some(b);
        let free_opt = solve(&free);
        assert_eq!(free_opt.status, Status::Optimal, "{name}");
        let (vw, vf) = (
            wang.evaluation.performance.speed,
            free_opt.evaluation.performance.speed,
        );
        assert!(vf >= vw * (1.0 - 1e-9), "{name}: free {vf} < wang {vw}");
    }
}

#[test]
fn shadow_prices_predict_the_change_of_speed() {
    for (name, p) in every_shipped() {
        let o = solve(&p);
        let v0 = o.evaluation.performance.speed;
        for c in o
            .certificate
            .constraints
            .iter()
            .filter(|c| c.active && c.shadow_price > 0.0)
        {
            let mut relaxed = p.clone();
            let step = 1e-4; // relative relaxation of the limit
            let dlimit = match c.kind {
                ConstraintKind::FrictionMargin => {
                    relaxed.constraints.friction_margin *= 1.0 - step;
                    -c.limit * step
                }
                ConstraintKind::MaxField => {
                    relaxed.constraints.max_field *= 1.0 + step;
                    c.limit * step
                }
                ConstraintKind::MaxFrequencyRatio => {
                    let r = relaxed.constraints.max_frequency_ratio.expect("ratio");
                    relaxed.constraints.max_frequency_ratio = Some(r * (1.0 + step));
                    c.limit * step
                }
                ConstraintKind::MaxTipDeflection => {
                    let r = relaxed.constraints.max_tip_deflection.expect("tip");
                    relaxed.constraints.max_tip_deflection = Some(r * (1.0 + step));
                    c.limit * step
                }
                ConstraintKind::MinFrequencyRatio => continue,
                ConstraintKind::MinMuMax => continue,
            };
            let v1 = solve(&relaxed).evaluation.performance.speed;
            let predicted = c.shadow_price * dlimit.abs();
            let actual = v1 - v0;
            assert!(
                (actual - predicted).abs() <= 2e-3 * predicted.abs() + 1e-15,
                "{name} {:?}: predicted {predicted}, actual {actual}",
                c.kind
            );
        }
    }
}

/// The table's and JSON's price per unit of the key as written: lowering
/// `friction_margin` of `pzt5a_brass_quad` from 3.5 gains `shadow_price_per_key_unit` per
/// unit of margin, i.e. `mu` times the price per unit of `mu_max`. Checked by re-optimising
/// at 3.499 (a step small enough for the first-order prediction: 1%) and at
/// 3.4 (curvature over a 0.1 step: 5%).
#[test]
fn the_friction_margin_price_is_per_unit_of_the_margin() {
    let source = shipped_text("pzt5a_brass_quad");
    let at = |margin: &str| {
        let text = source.replacen(
            "friction_margin = 3.5",
            &format!("friction_margin = {margin}"),
            1,
        );
        solve(&Problem::from_toml(&text, "quad").expect("problem"))
    };
    let base = at("3.5");
    assert_eq!(base.status, Status::Optimal);
    let (c, cert) = base
        .evaluation
        .constraints
        .iter()
        .zip(&base.certificate.constraints)
        .find(|(c, _)| c.kind == ConstraintKind::FrictionMargin)
        .expect("friction_margin");
    assert!(cert.active);
    let per_margin = cert.shadow_price * c.limit_per_key;
    let friction = 0.3; // the file's mu
    assert!((per_margin - cert.shadow_price * friction).abs() <= 1e-15 * per_margin);
    for (margin, step, tolerance) in [("3.499", 1e-3, 0.01), ("3.4", 0.1, 0.05)] {
        let relaxed = at(margin);
        assert_eq!(relaxed.status, Status::Optimal);
        let gain = relaxed.evaluation.performance.speed - base.evaluation.performance.speed;
        let predicted = per_margin * step;
        assert!(
            (gain - predicted).abs() <= tolerance * predicted,
            "margin {margin}: gained {gain}, predicted {predicted}"
        );
    }
}
