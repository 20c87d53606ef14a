//! The time-domain simulation: the paper's single-mode solution, energy and momentum
//! balances, convergence in modes and in step size, and the figures an independent
//! implementation measured.

mod common;
use common::{biped, quad};
use stickslip::model::modes::{GAUSS_NODES, GAUSS_WEIGHTS, constants};
use stickslip::model::{Design, GRAVITY};
use stickslip::problem::Problem;
use stickslip::simulate::simulate;
use stickslip::simulate::{Damping, Phase, SimulationSettings, Simulator, State};

/// PZT-5A (61 GPa, -171 pm/V, 7750 kg/m^3) on brass (100 GPa, 8500 kg/m^3), Wang rule,
/// h_p 127 um, L 10 mm, b 2 mm, one leg, 1 g body, 100 V, mu 0.2: design A
/// (docs/src/vertical-derivation.md), the hand-worked design of tests/model.rs.
const DESIGN_A: &str = r#"
[materials]
piezo = { youngs_modulus = "61 GPa", density = "7750 kg/m^3", d31 = "-171 pm/V", max_field = "1 V/um" }
metal = { youngs_modulus = "100 GPa", density = "8500 kg/m^3" }
[robot]
legs = 1
body_mass = "1 g"
[substrate]
friction = 0.2
[design]
piezo_thickness = "127 um"
leg_length = "10 mm"
leg_width = "2 mm"
voltage = "100 V"
frequency = "1 kHz"
"#;

fn design_a(ratio: f64) -> (Problem, Design<f64>) {
    let p = Problem::from_toml(DESIGN_A, "design A").expect("valid");
    let mut d = p.design.expect("design");
    d.frequency = ratio * p.model.evaluate(&d, 0.2).natural_frequency;
    (p, d)
}

fn settings(modes: usize, xi: f64, mu_s: f64, mu_k: f64) -> SimulationSettings {
    SimulationSettings {
        modes,
        damping_ratio: Damping::Ratio(xi),
        static_friction: mu_s,
        kinetic_friction: mu_k,
        cycles: Some(200),
        ..SimulationSettings::default()
    }
}

#[test]
fn one_mode_is_the_papers_model() {
    // N = 1: D_1 = m(a1(1 - zeta) + a2 zeta), M_11 = M of eq. 28, K_1 = K of eq. 29.
    let (p, d) = design_a(2.0);
    let perf = p.model.evaluate(&d, 0.2);
    let c = constants();
    let sim = Simulator::new(&p.model, &d, &settings(1, 0.0, 0.2, 0.2), 0.0).expect("sim");
    let dy = &sim.dynamics;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(
            dy.coupling[0],
            perf.total_mass * (c.a1 * (1.0 - perf.zeta) + c.a2 * perf.zeta)
        ) < 1e-12
    );
    assert!(rel(dy.modal_mass[(0, 0)], perf.modal_mass) < 1e-12);
    assert!(rel(dy.stiffness[0], perf.modal_stiffness) < 1e-12);
    assert!(rel(dy.forcing[0].abs(), perf.piezo_force / 2.0) < 1e-12);
    assert!(rel(dy.stick_fundamental(), perf.natural_frequency) < 1e-12);
}

#[test]
fn first_half_period_from_the_papers_initial_state() {
    // eqs. 31-34: psi = -(Q/(K T)) t + b sin(w t) with b = mu m g/(D w^2 sin(w T/2)) makes the
    // friction mu m g sin(w t)/sin(w T/2), reaching mu m g exactly at T/2, where
    // psi(T/2) = mu g M/(K c1) - Q/(2K) (docs/src/model.md).
    let mu = 0.2;
    let (p, d) = design_a(2.5);
    let perf = p.model.evaluate(&d, mu);
    let mut sim =
        Simulator::new(&p.model, &d, &settings(1, 0.0, mu * (1.0 + 1e-9), mu), 0.0).expect("sim");
    let (k, m_modal, q) = (perf.modal_stiffness, perf.modal_mass, perf.piezo_force);
    let w = (k / m_modal).sqrt();
    let t_period = 1.0 / d.frequency;
    let big_d = sim.dynamics.coupling[0];
    let mg = perf.total_mass * GRAVITY;
    let b = mu * mg / (big_d * w * w * (w * t_period / 2.0).sin());
    let mut state = State {
        psi: nalgebra::DVector::from_element(1, 0.0),
        psi_dot: nalgebra::DVector::from_element(1, -q / (k * t_period) + b * w),
        p: 0.0,
        p_dot: 0.0,
        time: 0.0,
        phase: Phase::Stick,
    };
    let end = t_period / 2.0 * (1.0 - 1e-12);
    sim.advance(&mut state, end, &mut |_, _| {})
        .expect("advance");
    assert_eq!(state.phase, Phase::Stick);
    let psi_exact = -q / (k * t_period) * end + b * (w * end).sin();
    assert!(
        (state.psi[0] - psi_exact).abs() < 1e-9 * psi_exact.abs(),
        "{} vs {psi_exact}",
        state.psi[0]
    );
    let c1 = big_d / perf.total_mass;
    let psi_half = mu * GRAVITY * m_modal / (k * c1) - q / (2.0 * k);
    assert!(
        (state.psi[0] - psi_half).abs() < 1e-9 * psi_half.abs(),
        "{} vs {psi_half}",
        state.psi[0]
    );
    let f = sim.holding_force(&state);
    assert!((f - mu * mg).abs() < 1e-9 * mu * mg, "{f} vs {}", mu * mg);
}

#[test]
fn pinned_undamped_leg_gains_exactly_the_piezo_work() {
    // Tip pinned (infinite static friction), no damping: E(t) - E(0) = Int f(t)' psi_dot dt.
    let (p, d) = design_a(2.0);
    let mut sim =
        Simulator::new(&p.model, &d, &settings(3, 0.0, f64::INFINITY, 0.2), 0.0).expect("sim");
    let period = 1.0 / d.frequency;
    let start = sim.rest();
    // 8-point Gauss-Legendre on 400 panels per half-period of the exact solution.
    let (nodes, weights) = (GAUSS_NODES, GAUSS_WEIGHTS);
    let mut work = 0.0;
    let panels = 800;
    let h = period / panels as f64;
    let mut state = start.clone();
    for i in 0..panels {
        let (a, mid) = (i as f64 * h, (i as f64 + 0.5) * h);
        for (x, wgt) in nodes.iter().zip(weights) {
            for t in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                let mut s = state.clone();
                sim.advance(&mut s, t, &mut |_, _| {}).expect("advance");
                work += 0.5 * h * wgt * sim.modal_forcing(t).dot(&s.psi_dot);
            }
        }
        let _ = a;
        sim.advance(&mut state, (i + 1) as f64 * h, &mut |_, _| {})
            .expect("advance");
    }
    let gained = sim.leg_energy(&state) - sim.leg_energy(&start);
    assert!(
        (gained - work).abs() < 1e-9 * work.abs().max(gained.abs()),
        "energy {gained} vs work {work}"
    );
    assert_eq!(state.phase, Phase::Stick);
}

#[test]
fn momentum_changes_only_by_the_friction_impulse() {
    let (p, d) = design_a(2.0);
    let mut sim = Simulator::new(&p.model, &d, &settings(3, 0.01, 0.2, 0.15), 0.01).expect("sim");
    let period = 1.0 / d.frequency;
    let mut states: Vec<State> = vec![sim.rest()];
    let mut s = sim.rest();
    sim.advance(&mut s, 3.0 * period, &mut |_, st| states.push(st.clone()))
        .expect("advance");
    let nodes = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856,
        0.339_981_043_584_856,
        0.861_136_311_594_052_6,
    ];
    let weights = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    let mut impulse = 0.0;
    let mut slips = 0;
    for pair in states.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.time - a.time;
        match a.phase {
            Phase::Slip(f) => {
                impulse += f * dt;
                slips += 1;
            }
            Phase::Stick => {
                for (x, w) in nodes.iter().zip(weights) {
                    let mut m = a.clone();
                    sim.advance(&mut m, a.time + 0.5 * dt * (1.0 + x), &mut |_, _| {})
                        .expect("advance");
                    impulse += 0.5 * dt * w * sim.holding_force(&m);
                }
            }
        }
    }
    assert!(slips > 0, "the run must slip");
    let change = sim.momentum(&s) - sim.momentum(&states[0]);
    let scale = sim.dynamics.weight * 0.2 * 3.0 * period;
    assert!(
        (change - impulse).abs() < 1e-9 * scale,
        "momentum {change} vs impulse {impulse}"
    );
}

#[test]
fn speed_converges_in_modes_and_step_size() {
    let p = quad();
    let d = p.design.expect("design");
    let v = |modes: usize, per_cycle: f64| {
        let mut s = settings(modes, 0.01, p.friction, p.friction);
        s.samples_per_cycle = per_cycle;
        simulate(&p, &d, &s, None)
            .expect("simulate")
            .simulated
            .speed
    };
    let speeds: Vec<f64> = (1..=5).map(|n| v(n, 12.0)).collect();
    assert!(
        (speeds[4] - speeds[3]).abs() < (speeds[1] - speeds[0]).abs(),
        "{speeds:?}"
    );
    // halving the step (the event sampling tolerance) changes the speed by < 1e-6
    let fine = v(3, 24.0);
    assert!(
        (fine - speeds[2]).abs() < 1e-6 * speeds[2].abs(),
        "{fine} vs {}",
        speeds[2]
    );
}

#[test]
fn modes_matter_as_measured_independently() {
    // The independent measurement at f = 2 f0, damping 0.01: one mode gives a step
    // about 7% above the formula, three modes about 20% above.
    let (p, d) = design_a(2.0);
    let ratio = |modes| {
        let r = simulate(&p, &d, &settings(modes, 0.01, 0.2, 0.2), None).expect("simulate");
        r.simulated.step_length / r.analytic.step_length
    };
    let (one, three) = (ratio(1), ratio(3));
    assert!((one - 1.07).abs() < 0.01, "one mode: {one}");
    assert!((three - 1.20).abs() < 0.01, "three modes: {three}");
}

#[test]
fn friction_never_exceeds_the_static_limit() {
    let (p, d) = design_a(3.0);
    let mut samples = Vec::new();
    let r = simulate(&p, &d, &settings(3, 0.01, 0.25, 0.2), Some(&mut samples)).expect("simulate");
    let weight = p.model.evaluate(&d, 0.2).total_mass * GRAVITY;
    assert!(
        samples
            .iter()
            .all(|s| s.friction.abs() <= 0.25 * weight * (1.0 + 1e-9))
    );
    assert!(r.simulated.peak_friction <= 0.25 * weight * (1.0 + 1e-9));
    assert!(r.simulated.slip_fraction > 0.0 && r.simulated.slip_fraction < 1.0);
}

mod random_designs {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
        /// Any design simulates to finite figures, or says clearly why it cannot; the
        /// friction never exceeds the static limit.
        #[test]
        fn simulation_is_finite_or_refused(
            hp in 50e-6f64..400e-6, l in 3e-3f64..20e-3, b in 0.5e-3f64..4e-3, body in 0.1e-3f64..50e-3,
            v in 10.0f64..200.0, ratio in 1.0f64..8.0, mu in 0.05f64..1.5, modes in 1usize..5, xi in 0.0f64..0.1,
        ) {
            let p = Problem::from_toml(DESIGN_A, "design A").expect("valid");
            let mut d = p.design.expect("design");
            d.piezo_thickness = hp;
            d.leg_length = l;
            d.leg_width = b;
            d.body_mass = body;
            d.voltage = v;
            d.frequency = ratio * p.model.evaluate(&d, mu).natural_frequency;
            let mut s = settings(modes, xi, mu, mu);
            s.cycles = Some(30);
            let mut samples = Vec::new();
            match simulate(&p, &d, &s, Some(&mut samples)) {
                Ok(r) => {
                    prop_assert!(r.simulated.speed.is_finite() && r.simulated.step_spread.is_finite());
                    let weight = p.model.evaluate(&d, mu).total_mass * GRAVITY;
                    prop_assert!(samples.iter().all(|x| x.friction.abs() <= mu * weight * (1.0 + 1e-9)));
                }
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
    }
}

/// No event between two samples is stepped over: each sample interval brackets every interior
/// minimum of each event function. With samples a third of the fastest mode's cycle apart
/// (steps long enough for the holding force to rise past the limit and fall back between
/// two samples), the run equals one sampled sixteen times as finely. (On this design, three
/// modes, sampling only the end points of each interval steps over excursions and moves the
/// speed by 1.2%.)
#[test]
fn coarse_event_sampling_misses_no_excursion() {
    let p = biped();
    let d = p.design.expect("design");
    let run = |per_cycle: f64| {
        let mut s = settings(3, 0.01, p.friction, p.friction);
        s.cycles = Some(40);
        s.steps_per_half = 1;
        s.samples_per_cycle = per_cycle;
        simulate(&p, &d, &s, None).expect("simulate").simulated
    };
    let (coarse, fine) = (run(3.0), run(48.0));
    assert!(
        (coarse.speed - fine.speed).abs() <= 1e-9 * fine.speed.abs(),
        "{} vs {}",
        coarse.speed,
        fine.speed
    );
    assert!((coarse.slip_fraction - fine.slip_fraction).abs() <= 1e-9);
}

/// A run started from the state another run ended in (a warm start) on a settled orbit is
/// on that orbit already: it settles in the fewest periods the steady test looks at
/// (`WINDOW + MAX_ORBIT`, 28) instead of the hundreds a run from rest takes, and its speed
/// is the same orbit's, to the settling tolerance (1e-6 of the step, here asserted to 1e-5).
#[test]
fn a_warm_start_on_the_settled_orbit_is_settled_at_once() {
    use stickslip::simulate::steady::{MAX_ORBIT, WINDOW};
    use stickslip::simulate::{Warmup, simulate_from};
    let (p, d) = design_a(4.0);
    let s = SimulationSettings {
        cycles: None,
        ..settings(3, 0.01, 0.2, 0.2)
    };
    let (cold, ends) = simulate_from(&p, &d, &s, None, &Warmup::default()).expect("simulates");
    assert!(
        cold.settled && cold.periods > 2 * (WINDOW + MAX_ORBIT),
        "{}",
        cold.periods
    );
    let (warm, _) = simulate_from(
        &p,
        &d,
        &s,
        None,
        &Warmup {
            states: ends,
            ..Warmup::default()
        },
    )
    .expect("simulates");
    assert!(warm.settled);
    assert_eq!(warm.periods, WINDOW + MAX_ORBIT);
    let relative = (warm.simulated.speed - cold.simulated.speed) / cold.simulated.speed;
    assert!(relative.abs() < 1e-5, "{relative:e}");
}

/// Runs from rest that jump toward their orbit.
fn extrapolated_from_rest() -> stickslip::simulate::Warmup {
    stickslip::simulate::Warmup {
        extrapolate: true,
        ..Default::default()
    }
}

/// An extrapolated run (reduced rank extrapolation of the period map, `extrapolate.rs`)
/// reaches the orbit of the run from rest in a fraction of its periods where the light
/// damping makes that run slow (here 480 to 1020 periods at `f = 5 f0` and `6 f0`), and
/// both land on the same orbit: each within 1e-5 of the orbit's speed, taken from a run from
/// rest settled to 1e-10. Why 1e-5: the steady test stops a run once 24 successive steps
/// agree to 1e-6 of their mean; a transient decaying by `rho` a period then leaves the
/// mean off the orbit by at most `1e-6 rho^12 / (1 - rho^24)`: with `rho = exp(-2 pi xi f0 /
/// f)`, 0.9875 at `5 f0` and 0.9896 at `6 f0`, that is 3.3e-6 and 4.0e-6.
#[test]
fn an_extrapolated_run_reaches_the_orbit_sooner() {
    use stickslip::simulate::simulate_from;
    let extrapolated = extrapolated_from_rest();
    for (ratio, modes) in [(5.0, 1), (5.0, 3), (6.0, 1), (6.0, 3)] {
        let (p, d) = design_a(ratio);
        let s = SimulationSettings {
            cycles: None,
            ..settings(modes, 0.01, 0.2, 0.2)
        };
        let tight = SimulationSettings {
            settle: 1e-10,
            max_cycles: 20_000,
            ..s
        };
        let orbit = simulate(&p, &d, &tight, None).expect("simulates");
        let cold = simulate(&p, &d, &s, None).expect("simulates");
        let (fast, _) = simulate_from(&p, &d, &s, None, &extrapolated).expect("simulates");
        assert!(orbit.settled && cold.settled && fast.settled);
        assert!(
            3 * fast.periods < cold.periods,
            "f = {ratio} f0, {modes} modes: {} periods against {}",
            fast.periods,
            cold.periods
        );
        for r in [&cold, &fast] {
            let off = (r.simulated.speed - orbit.simulated.speed) / orbit.simulated.speed;
            assert!(off.abs() < 1e-5, "f = {ratio} f0, {modes} modes: {off:e}");
        }
    }
}

/// Extrapolation applies to horizontal runs until settled without samples: a run of a
/// fixed count of periods, a sampled run and a vertical run are the runs from rest to the
/// last bit.
#[test]
fn only_runs_until_settled_are_extrapolated() {
    use stickslip::simulate::simulate_from;
    let extrapolated = extrapolated_from_rest();
    let (p, d) = design_a(6.0);
    let until = SimulationSettings {
        cycles: None,
        ..settings(2, 0.01, 0.2, 0.2)
    };
    let vertical = SimulationSettings {
        vertical: true,
        max_cycles: 300,
        ..until
    };
    for s in [settings(2, 0.01, 0.2, 0.2), vertical] {
        let plain = simulate(&p, &d, &s, None).expect("simulates");
        let (fast, _) = simulate_from(&p, &d, &s, None, &extrapolated).expect("simulates");
        assert_eq!(plain, fast);
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let plain = simulate(&p, &d, &until, Some(&mut a)).expect("simulates");
    let (fast, _) = simulate_from(&p, &d, &until, Some(&mut b), &extrapolated).expect("simulates");
    assert_eq!((plain, a), (fast, b));
}
