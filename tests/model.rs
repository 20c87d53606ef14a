//! The model against the paper's printed numbers, a design worked by hand, and invariants
//! on random designs.

use proptest::prelude::*;
use stickslip::materials;
use stickslip::model::performance::{normalised_mu_max, normalised_speed, zeta_independent_point};
use stickslip::model::{Design, LegModel, ThicknessRule};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn pzt5a_brass(legs: u32, rule: ThicknessRule) -> LegModel {
    LegModel {
        piezo: materials::piezo("PZT-5A").expect("PZT-5A"),
        metal: materials::metal("brass").expect("brass"),
        legs,
        thickness_rule: rule,
    }
}

#[test]
fn paper_fig3_end_points() {
    // docs/src/model.md / the paper's Fig. 3: alpha_F*mu_max = a1/a3 = 0.5 at zeta = 0 and
    // a2/a4 = 0.6515 at zeta = 1, to four digits.
    assert!((normalised_mu_max(0.0) - 0.5).abs() < 5e-5);
    assert!(
        (normalised_mu_max(1.0) - 0.6515).abs() < 5e-5,
        "{}",
        normalised_mu_max(1.0)
    );
}

#[test]
fn paper_eqs_45_46_common_point() {
    // eqs. 45-46: at alpha_F*mu = 0.3673 the speed does not depend on zeta and
    // v/theta = 0.5309.
    let (alpha_mu, v) = zeta_independent_point();
    assert!((alpha_mu - 0.3673).abs() < 5e-5, "{alpha_mu}");
    assert!((v - 0.5309).abs() < 5e-5, "{v}");
    for zeta in [0.0, 0.25, 0.5, 0.75, 1.0] {
        assert!((normalised_speed(zeta, alpha_mu) - v).abs() < 1e-12);
    }
    // Fig. 4: below the common point the speed falls as zeta grows, above it rises.
    assert!(normalised_speed(1.0, 0.1) < normalised_speed(0.0, 0.1));
    assert!(normalised_speed(1.0, 0.45) > normalised_speed(0.0, 0.45));
}

/// The design worked by hand below (its metal thickness is set by Wang's rule).
fn hand_design() -> Design<f64> {
    Design {
        piezo_thickness: 127e-6,
        metal_thickness: 0.0,
        leg_length: 10e-3,
        leg_width: 2e-3,
        voltage: 100.0,
        frequency: 1000.0,
        body_mass: 1e-3,
    }
}

/// PZT-5A (61 GPa, 7750 kg/m^3, |d31| 171 pm/V) on brass (100 GPa, 8500 kg/m^3), Wang rule,
/// h_p = 127 um, L = 10 mm, b = 2 mm, one leg, m_b = 1 g, V0 = 100 V, f = 1 kHz, mu = 0.2.
///
/// By hand (beta = 1.8751040687, s = 0.7340955138, a2 = 2 - 2s/k = 1.2170082440,
/// a4 = 5 - 8s/k = 1.8680329758, Phi'(1) = 2.7530109693):
/// - h_m = 127 um * sqrt(61/100) = 99.1901708840 um
/// - rhoA = b(rho_p h_p + rho_m h_m) = 2e-3 (0.984250 + 0.843116) = 3.65473290503e-3 kg/m
/// - m_leg = rhoA L = 36.5473290503 mg; m = 1.0365473290503 g; zeta = 0.0352587171140
/// - EI = E_p h_p^3 b (A B^3 + 1)/3 = 1.48360998158e-4 N m^2
/// - K = EI beta^4 / L^3 = 1834.09256892 N/m; M = m(4(1 - zeta) + a4 zeta) = 4.06827161584e-3 kg
/// - f0 = sqrt(K/M)/(2 pi) = 106.862612416 Hz
/// - Q = Phi'(1)/L |e31| b h_p V0 = 0.0729403098499 N; theta = Q f/K = 0.0397691540143 m/s
/// - alpha_F = 2 m g/Q = 0.278722612650; mu_max = 1.80301932601
/// - v = theta (a1(1 - zeta) + a2 zeta - mu alpha_F (a3(1 - zeta) + a4 zeta)) = 0.0697393859073 m/s
/// - tip deflection Q/K = 39.7691540143 um
#[test]
fn design_worked_by_hand() {
    let model = pzt5a_brass(1, ThicknessRule::Wang);
    let design = hand_design();
    let p = model.evaluate(&design, 0.2);
    let expect = [
        (p.metal_thickness, 9.91901708840145e-05),
        (p.mass_per_length, 0.0036547329050282463),
        (p.leg_mass, 3.6547329050282465e-05),
        (p.total_mass, 0.0010365473290502825),
        (p.zeta, 0.035258717114025354),
        (p.bending_stiffness, 0.00014836099815832297),
        (p.modal_stiffness, 1834.0925689207616),
        (p.modal_mass, 0.004068271615844858),
        (p.natural_frequency, 106.86261241611956),
        (p.piezo_force, 0.07294030984994562),
        (p.theta, 0.03976915401432874),
        (p.alpha_f, 0.2787226126497879),
        (p.mu_max, 1.8030193260144527),
        (p.speed(), 0.0697393859073412),
        (p.step_length(), 6.97393859073412e-05),
        (p.tip_deflection, 3.976915401432874e-05),
        (p.electric_field, 100.0 / 127e-6),
    ];
    for (i, (got, want)) in expect.iter().enumerate() {
        assert!(rel(*got, *want) < 1e-9, "quantity {i}: {got} vs {want}");
    }
    // psi(T/2) of docs/src/model.md: the deflection at T/2 is (Q/K)(1 - mu/mu_max).
    assert!(
        rel(
            p.tip_deflection_half_period,
            3.976915401432874e-05 * (1.0 - 0.2 / 1.8030193260144527)
        ) < 1e-9
    );
}

#[test]
fn no_net_motion_above_mu_max() {
    let model = pzt5a_brass(1, ThicknessRule::Wang);
    let design = hand_design();
    let p = model.evaluate(&design, 2.0);
    assert!(!p.net_motion());
    assert_eq!(p.speed(), 0.0);
    assert!(p.speed_formula < 0.0);
}

fn design_strategy() -> impl Strategy<Value = (Design<f64>, f64)> {
    (
        (
            50e-6f64..500e-6,
            20e-6f64..500e-6,
            2e-3f64..20e-3,
            0.5e-3f64..5e-3,
        ),
        (
            10.0f64..200.0,
            10.0f64..5000.0,
            0.1e-3f64..20e-3,
            0.01f64..2.0,
        ),
    )
        .prop_map(|((hp, hm, l, b), (v, f, mb, mu))| {
            (
                Design {
                    piezo_thickness: hp,
                    metal_thickness: hm,
                    leg_length: l,
                    leg_width: b,
                    voltage: v,
                    frequency: f,
                    body_mass: mb,
                },
                mu,
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn speed_is_linear_in_frequency((d, mu) in design_strategy(), k in 0.1f64..10.0) {
        let model = pzt5a_brass(2, ThicknessRule::Free);
        let p1 = model.evaluate(&d, mu);
        let mut d2 = d;
        d2.frequency *= k;
        let p2 = model.evaluate(&d2, mu);
        prop_assert!((p2.speed_formula - k * p1.speed_formula).abs() <= 1e-12 * p1.theta.abs() * k);
        prop_assert!(rel(p2.step_formula, p1.step_formula) < 1e-12 || (p2.step_formula - p1.step_formula).abs() < 1e-18);
    }

    #[test]
    fn mu_max_does_not_depend_on_mu_or_f((d, mu) in design_strategy(), mu2 in 0.01f64..5.0, f2 in 10.0f64..5000.0) {
        let model = pzt5a_brass(3, ThicknessRule::Free);
        let p1 = model.evaluate(&d, mu);
        let mut d2 = d;
        d2.frequency = f2;
        let p2 = model.evaluate(&d2, mu2);
        prop_assert!(rel(p1.mu_max, p2.mu_max) < 1e-13);
    }

    #[test]
    fn speed_vanishes_at_mu_max((d, _mu) in design_strategy()) {
        let model = pzt5a_brass(1, ThicknessRule::Wang);
        let mu_max = model.evaluate(&d, 0.1).mu_max;
        let p = model.evaluate(&d, mu_max);
        prop_assert!(p.speed_formula.abs() <= 1e-12 * p.theta);
    }

    #[test]
    fn wang_puts_the_neutral_axis_on_the_interface((d, mu) in design_strategy()) {
        let wang = pzt5a_brass(1, ThicknessRule::Wang);
        let free = pzt5a_brass(1, ThicknessRule::Free);
        let pw = wang.evaluate(&d, mu);
        let mut df = d;
        df.metal_thickness = d.piezo_thickness * (61.0f64 / 100.0).sqrt();
        let pf = free.evaluate(&df, mu);
        prop_assert!(pf.neutral_axis.abs() < 1e-12 * d.piezo_thickness);
        for (a, b) in [(pw.bending_stiffness, pf.bending_stiffness), (pw.piezo_force, pf.piezo_force), (pw.speed_formula, pf.speed_formula), (pw.mu_max, pf.mu_max), (pw.natural_frequency, pf.natural_frequency)] {
            prop_assert!(rel(a, b) < 1e-10, "{} vs {}", a, b);
        }
    }

    #[test]
    fn n_legs_equal_one_leg_n_times_wider((d, mu) in design_strategy(), n in 1u32..8) {
        let many = pzt5a_brass(n, ThicknessRule::Free).evaluate(&d, mu);
        let mut wide = d;
        wide.leg_width *= f64::from(n);
        let one = pzt5a_brass(1, ThicknessRule::Free).evaluate(&wide, mu);
        for (a, b) in [(many.speed_formula, one.speed_formula), (many.mu_max, one.mu_max), (many.natural_frequency, one.natural_frequency), (many.leg_mass, one.leg_mass), (many.tip_deflection, one.tip_deflection)] {
            prop_assert!(rel(a, b) < 1e-12, "{} vs {}", a, b);
        }
    }
}
