//! The vertical model of the simulation (docs/src/model.md, "Vertical motion"): the figures an
//! independent implementation measured (docs/src/vertical-derivation.md), convergence under the slip
//! integrator's tolerance, a design of small `Lambda`, a ballistic flight, the energy left
//! unbalanced by the leading-order terms, and Rayleigh damping.

use nalgebra::DVector;
use stickslip::model::modes::{CantileverMode, GAUSS_NODES, GAUSS_WEIGHTS, integrate};
use stickslip::model::{Design, GRAVITY};
use stickslip::problem::{DampingModel, Problem};
use stickslip::simulate::report::SimulationReport;
use stickslip::simulate::simulate;
use stickslip::simulate::{
    Damping, Flight, Phase, SimulationSettings, Simulator, State, VerticalState, vertical,
};

/// vertical-derivation.md's design A: PZT-5A on brass, Wang rule, h_p 127 um, L 10 mm, b 2 mm, one leg,
/// 1 g body, 100 V, mu 0.2 (f0 = 106.86 Hz).
const DESIGN_A: &str = include_str!("fixtures/design_a.toml");

fn design_a(ratio: f64) -> (Problem, Design<f64>) {
    let p = Problem::from_toml(DESIGN_A, "A").expect("valid");
    let mut d = p.design.expect("design");
    d.frequency = ratio * p.model.evaluate(&d, 0.2).natural_frequency;
    (p, d)
}

fn settings(modes: usize, xi: f64, vertical: bool) -> SimulationSettings {
    SimulationSettings {
        modes,
        damping_ratio: Damping::Ratio(xi),
        static_friction: 0.2,
        kinetic_friction: 0.2,
        cycles: Some(200),
        vertical,
        ..SimulationSettings::default()
    }
}

fn run(p: &Problem, d: &Design<f64>, s: &SimulationSettings) -> SimulationReport {
    simulate(p, d, s, None).expect("simulate")
}

#[test]
fn lambda_and_kernels_are_vertical_md_s() {
    // vertical-derivation.md: G11 = 4.6478, E11 = 3.0769; three modes G22 = 32.417, G33 = 77.299,
    // G12 = -7.380 (|Phi_n(1)| = 2); Lambda = 0.94 for A.
    let (g, e) = vertical::foreshortening_kernels(3);
    assert!((g[(0, 0)] - 4.6478).abs() < 1e-4, "{}", g[(0, 0)]);
    assert!((e[(0, 0)] - 3.0769).abs() < 1e-4, "{}", e[(0, 0)]);
    assert!((g[(1, 1)] - 32.417).abs() < 1e-3 && (g[(2, 2)] - 77.299).abs() < 1e-3);
    assert!((g[(0, 1)] + 7.380).abs() < 1e-3, "{}", g[(0, 1)]);
    let (p, d) = design_a(2.0);
    let lambda = vertical::lambda(&p.model, &d);
    assert!((lambda - 0.94).abs() < 0.005, "{lambda}");
}

/// vertical-derivation.md's table (leading-order model, 200 periods from rest, steps in um given to
/// 0.01 um; the motion is periodic in each of these rows, the means over 20 or 24
/// periods the same): step, least N/(m g), lift-offs
/// and flight fraction per period (two decimals).
#[test]
fn agrees_with_the_independent_implementation() {
    #[rustfmt::skip]
    let rows: [(usize, f64, f64, f64, f64, f64, f64); 10] = [
        // modes, f/f0, xi, step, min N, lift-offs, flight
        (1, 2.0, 0.01, 67.84, 0.00, 2.0, 0.12),
        (1, 2.0, 0.05, 85.96, 0.03, 0.0, 0.00),
        (1, 3.0, 0.01, 65.15, 0.00, 2.0, 0.19),
        (1, 3.0, 0.05, 87.02, 0.11, 0.0, 0.00),
        (1, 4.0, 0.05, 87.29, 0.19, 0.0, 0.00),
        (3, 2.0, 0.01, 76.88, 0.00, 2.0, 0.17),
        (3, 2.0, 0.05, 94.65, 0.00, 2.0, 0.07),
        (3, 3.0, 0.01, 71.64, 0.00, 2.0, 0.27),
        (3, 3.0, 0.05, 95.58, 0.00, 1.0, 0.07),
        (3, 4.0, 0.01, 62.34, 0.00, 2.0, 0.38),
    ];
    for (modes, ratio, xi, step, min_n, lifts, flight) in rows {
        let (p, d) = design_a(ratio);
        let r = run(&p, &d, &settings(modes, xi, true));
        let s = &r.simulated;
        let v = &s.vertical;
        let what = format!("{modes} modes, f/f0 {ratio}, xi {xi}");
        // (3 modes, f/f0 4, xi 0.01 has not settled to 1e-6 after 200 periods: its steps
        // still spread by 1.3 nm, below the table's 0.01 um)
        assert!(
            (s.step_length * 1e6 - step).abs() <= 0.006,
            "{what}: step {}",
            s.step_length * 1e6
        );
        let n = v.min_normal_force_ratio.expect("simulated");
        assert!((n - min_n).abs() <= 0.006, "{what}: least N {n}");
        assert!(
            (v.lift_offs.expect("simulated") - lifts).abs() < 1e-9,
            "{what}: lift-offs"
        );
        let f = v.flight_fraction.expect("simulated");
        assert!((f - flight).abs() <= 0.006, "{what}: flight fraction {f}");
    }
}

/// Halving the slip integrator's tolerance moves the settled step by less than 1e-8 (the
/// criterion of convergence), with lift-offs (xi = 0.01) and without (xi = 0.05, one mode).
#[test]
fn converges_under_tolerance_halving() {
    for (modes, ratio, xi) in [(1, 2.0, 0.01), (1, 5.0, 0.05), (3, 4.0, 0.05)] {
        let (p, d) = design_a(ratio);
        let step = |tol: f64| {
            let mut s = settings(modes, xi, true);
            s.vertical_tolerance = tol;
            run(&p, &d, &s).simulated.step_length
        };
        let (a, b) = (step(1e-10), step(5e-11));
        assert!(
            (a - b).abs() < 1e-8 * a.abs(),
            "{modes} modes f/f0 {ratio}: {a} vs {b}"
        );
    }
}

/// With `Lambda` below 0.05 (design A at 20 V: Lambda scales with V0^2, 0.94 * 0.04 =
/// 0.038) and damping 0.05 the vertical terms move the step by less than 0.5% (vertical-derivation.md
/// measured +0.1 to +0.2% at 25 V).
#[test]
fn small_lambda_changes_little() {
    let (p, mut d) = design_a(3.0);
    d.voltage = 20.0;
    let lambda = vertical::lambda(&p.model, &d);
    assert!(lambda < 0.05, "{lambda}");
    for modes in [1, 3] {
        let h = run(&p, &d, &settings(modes, 0.05, false))
            .simulated
            .step_length;
        let v = run(&p, &d, &settings(modes, 0.05, true)).simulated;
        assert!(
            (v.step_length / h - 1.0).abs() < 0.005,
            "{modes} modes: {} vs {h}",
            v.step_length
        );
        assert!(v.vertical.lift_offs == Some(0.0));
    }
}

/// Without the vertical model the figures are the horizontal simulation's, and the vertical
/// ones are absent but for `Lambda`.
#[test]
fn vertical_off_is_horizontal() {
    let (p, d) = design_a(2.0);
    let off = run(&p, &d, &settings(1, 0.01, false)).simulated;
    assert!(!off.vertical.simulated && off.vertical.min_normal_force_ratio.is_none());
    assert!((off.vertical.lambda - vertical::lambda(&p.model, &d)).abs() == 0.0);
    // vertical-derivation.md's horizontal step at f/f0 = 2, xi = 0.01, one mode: 74.93 um.
    assert!(
        (off.step_length * 1e6 - 74.93).abs() <= 0.006,
        "{}",
        off.step_length
    );
}

/// A constructed flight: no drive, the one-mode leg ringing freely, the centre of mass
/// thrown up at 2 mm/s. The tip lands when `z_cm(t) + H11 psi(t)^2/(2 m L) = 0` with
/// `z_cm` ballistic and `psi(t)` the free vibration of the flight (slip) mass
/// `M - D^2/m`, undamped: that root, found here by bisection, is the touchdown's time.
#[test]
fn flight_time_follows_the_ballistic_equation() {
    let (p, mut d) = design_a(2.0);
    d.voltage = 0.0;
    let mut sim = Simulator::new(&p.model, &d, &settings(1, 0.0, true), 0.0).expect("sim");
    let v = sim.vertical_dynamics().expect("vertical").clone();
    let (psi0, rate0, throw) = (1e-6, 0.05, 2e-3);
    let low = v.h[(0, 0)] * psi0 * psi0 / (2.0 * v.mass * v.length);
    let start = VerticalState {
        state: State {
            psi: DVector::from_element(1, psi0),
            psi_dot: DVector::from_element(1, rate0),
            p: 0.0,
            p_dot: 0.0,
            time: 0.0,
            phase: Phase::Slip(0.0),
        },
        flight: Some(Flight {
            since: 0.0,
            height: -low,
            rate: throw,
        }),
    };
    let mut landed = None;
    let mut vs = start;
    sim.advance_vertical(&mut vs, 0.9e-3, &mut |_, s| {
        if s.flight.is_none() && landed.is_none() {
            landed = Some(s.state.time);
        }
    })
    .expect("advance");
    let dy = &sim.dynamics;
    let omega = (dy.stiffness[0] / dy.effective_mass(Phase::Slip(1.0))[(0, 0)]).sqrt();
    let height = |t: f64| {
        let psi = psi0 * (omega * t).cos() + rate0 / omega * (omega * t).sin();
        -low + throw * t - 0.5 * GRAVITY * t * t
            + v.h[(0, 0)] * psi * psi / (2.0 * v.mass * v.length)
    };
    // the ballistic time 2 v/g brackets the root from above (the ringing adds height)
    let (mut lo, mut hi) = (0.5 * throw / GRAVITY, 4.0 * throw / GRAVITY);
    assert!(height(lo) > 0.0 && height(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if height(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let landed = landed.expect("the tip lands");
    assert!((landed - lo).abs() < 1e-9 * lo, "{landed} vs {lo}");
}

/// The energy of the terms of vertical-derivation.md's Lagrangian that the leading-order model drops,
/// in contact, one mode: `-(g/(2L)) H psi^2 + Hv (psi psi')^2/(2 L^2)`, `Hv = m_b G11^2 +
/// m_leg J`; and `G11`.
fn dropped_energy(
    sim: &Simulator,
    p: &Problem,
    d: &Design<f64>,
) -> (impl Fn(&State) -> f64 + use<>, f64) {
    let v = sim.vertical_dynamics().expect("vertical");
    let perf = p.model.evaluate(d, 0.2);
    let mode = CantileverMode::new(1);
    let g11 = integrate(|x| mode.slope(x).powi(2));
    // J = Int_0^1 G11(X)^2 dX with G11(X) = Int_X^1 Phi'^2 (vertical-derivation.md: 11.596)
    let j = integrate(|x| {
        let tail = (1.0 - x) * integrate(|t| mode.slope(x + (1.0 - x) * t).powi(2));
        tail * tail
    });
    assert!((j - 11.596).abs() < 2e-3, "J = {j}");
    let hv = d.body_mass * g11 * g11 + perf.leg_mass * j;
    let (h, l) = (v.h[(0, 0)], v.length);
    let energy = move |st: &State| {
        let (x, r) = (st.psi[0], st.psi_dot[0]);
        -GRAVITY / (2.0 * l) * h * x * x + hv * (x * r).powi(2) / (2.0 * l * l)
    };
    (energy, g11)
}

/// The tip pinned (infinite static friction), no damping, one mode, 10 periods: the
/// leading-order model keeps the horizontal equations, whose energy balances the piezo
/// work to 1e-9 (tests/simulate.rs), so the full Lagrangian's energy (vertical-derivation.md: plus
/// `-(g/(2L)) psi' H psi` and `Hv (psi psi')^2 / (2 L^2)`, `Hv = m_b G11^2 + m_leg J`) is
/// left unbalanced by exactly the change of those terms: of the order of
/// `gamma = m g G11/(K L)` (2.6e-3 for A) times the work, a few 1e-4 (vertical-derivation.md measured
/// 2.9e-4), not 0.
#[test]
fn pinned_energy_leaves_the_documented_residual() {
    let (p, d) = design_a(5.0);
    let mut s = settings(1, 0.0, true);
    s.static_friction = f64::INFINITY;
    let mut sim = Simulator::new(&p.model, &d, &s, 0.0).expect("sim");
    let perf = p.model.evaluate(&d, 0.2);
    let (vertical_energy, g11) = dropped_energy(&sim, &p, &d);
    let l = d.leg_length;
    let mut vs = sim.vertical_rest();
    let (e0, v0) = (sim.leg_energy(&vs.state), vertical_energy(&vs.state));
    let (mut work, mut residual) = (0.0f64, 0.0f64);
    sim.advance_vertical(&mut vs, 10.0 / d.frequency, &mut |sim, st| {
        work = work.max((sim.leg_energy(&st.state) - e0).abs());
        residual = residual.max((vertical_energy(&st.state) - v0).abs());
    })
    .expect("advance");
    let gamma = perf.total_mass * GRAVITY * g11 / (perf.modal_stiffness * l);
    let ratio = residual / work;
    eprintln!("pinned residual {ratio:.3e}, gamma {gamma:.3e}");
    assert!(
        ratio < gamma && ratio > 0.01 * gamma,
        "residual {ratio} against gamma {gamma}"
    );
    assert_eq!(vs.state.phase, Phase::Stick);
}

/// Rayleigh damping `C = alpha M + beta K` set at the stuck leg's first two frequencies
/// gives those two modes exactly the two ratios (`C` is diagonal in the modes of `M`, `K`).
#[test]
fn rayleigh_damping_holds_its_two_ratios() {
    let (p, d) = design_a(3.0);
    let modal = Simulator::new(&p.model, &d, &settings(2, 0.01, false), 0.01).expect("sim");
    let f = modal.dynamics.phase_modes(Phase::Stick);
    let mut s = settings(2, 0.01, false);
    s.damping_model = DampingModel::Rayleigh {
        ratios: [0.02, 0.05],
        frequencies: [f[0].0, f[1].0],
    };
    s.validate().expect("valid");
    let sim = Simulator::new(&p.model, &d, &s, f64::NAN).expect("sim");
    let modes = sim.dynamics.phase_modes(Phase::Stick);
    assert!(
        (modes[0].1 - 0.02).abs() < 1e-9 && (modes[1].1 - 0.05).abs() < 1e-9,
        "{modes:?}"
    );
    let r = run(&p, &d, &s);
    assert!((r.damping_ratio - 0.02).abs() < 1e-6, "{}", r.damping_ratio);
}

#[test]
fn rayleigh_keys_are_read_and_checked() {
    let with = |extra: &str| Problem::from_toml(&format!("{DESIGN_A}[simulation]\n{extra}"), "A");
    let ok = with("damping_model = \"rayleigh\"\nrayleigh_ratios = [0.01, 0.02]\nrayleigh_frequencies = [\"100 Hz\", \"1 kHz\"]\nvertical = true\n")
        .expect("valid");
    assert!(ok.simulation.vertical);
    assert_eq!(
        ok.simulation.damping_model,
        DampingModel::Rayleigh {
            ratios: [0.01, 0.02],
            frequencies: [100.0, 1000.0]
        }
    );
    let bad = with("damping_model = \"rayleigh\"\nrayleigh_ratios = [0.01, 0.02]\nrayleigh_frequencies = [\"1 kHz\", \"100 Hz\"]\n")
        .expect_err("frequencies out of order");
    let text = bad.to_string();
    assert!(
        text.contains("simulation.rayleigh_frequencies") && text.contains("first below"),
        "{text}"
    );
    let missing = with("damping_model = \"rayleigh\"\n").expect_err("no ratios");
    assert!(missing.to_string().contains("rayleigh_ratios"), "{missing}");
    let stray = with("rayleigh_ratios = [0.01, 0.02]\n").expect_err("not rayleigh");
    assert!(stray.to_string().contains("needs damping_model"), "{stray}");
}

/// The modal convention per phase: one mode, `C = 2 xi sqrt(K M)` damps the stuck leg at
/// `xi` and the free-tip leg (slip, flight), of mass `M_s = M - D^2/m`, at
/// `C/(2 sqrt(K M_s)) = xi sqrt(M/M_s)`, about `2 xi/sqrt(zeta)`: 0.11 for A at 0.01
/// (vertical-derivation.md).
#[test]
fn modal_damping_per_phase() {
    let (p, d) = design_a(3.0);
    let sim = Simulator::new(&p.model, &d, &settings(1, 0.01, false), 0.01).expect("sim");
    let dy = &sim.dynamics;
    let stick = dy.phase_modes(Phase::Stick);
    let slip = dy.phase_modes(Phase::Slip(1.0));
    let m = dy.modal_mass[(0, 0)];
    let m_s = dy.effective_mass(Phase::Slip(1.0))[(0, 0)];
    assert!((stick[0].1 - 0.01).abs() < 1e-12, "{stick:?}");
    assert!(
        (slip[0].1 - 0.01 * (m / m_s).sqrt()).abs() < 1e-12,
        "{slip:?}"
    );
    assert!((slip[0].1 - 0.11).abs() < 0.005, "{slip:?}");
    for modes in [1, 3] {
        let sim = Simulator::new(&p.model, &d, &settings(modes, 0.01, false), 0.01).expect("sim");
        let dy = &sim.dynamics;
        eprintln!("{modes} modes: stick {:?}", dy.phase_modes(Phase::Stick));
        eprintln!(
            "{modes} modes: slip  {:?}",
            dy.phase_modes(Phase::Slip(1.0))
        );
    }
}

/// What 10 periods of the frictionless tip (mu = 0), undamped, one mode, design A at
/// f/f0 = 5 and `voltage`, leave of the energies.
struct SlidingRun {
    /// The largest `|E_h - E_h0 - W|` over the largest `|W|`, `E_h` the horizontal energy
    /// and `W` the piezo work.
    horizontal: f64,
    /// The largest change of the vertical terms the leading-order model drops, over the
    /// largest `|W|`.
    vertical: f64,
    /// `g H11/(K L)` times the largest elastic energy over the largest `|W|`: the share
    /// of the weight term in `vertical`.
    weight_share: f64,
    /// `gamma = m g G11/(K L)`.
    gamma: f64,
    lift_offs: usize,
}

fn sliding_run(voltage: f64) -> SlidingRun {
    let (p, mut d) = design_a(5.0);
    d.voltage = voltage;
    let mut s = settings(1, 0.0, true);
    (s.static_friction, s.kinetic_friction) = (0.0, 0.0);
    let mut sim = Simulator::new(&p.model, &d, &s, 0.0).expect("sim");
    let perf = p.model.evaluate(&d, 0.2);
    let (vertical_energy, g11) = dropped_energy(&sim, &p, &d);
    let h = sim.vertical_dynamics().expect("vertical").h[(0, 0)];
    let (l, k) = (d.leg_length, perf.modal_stiffness);
    // T_h + V_h of docs/src/model.md: m p'^2/2 - p' D psi' + M psi'^2/2 + K psi^2/2
    let horizontal_energy = |sim: &Simulator, st: &State| {
        let dy = &sim.dynamics;
        sim.leg_energy(st) + 0.5 * dy.mass * st.p_dot * st.p_dot
            - st.p_dot * dy.coupling.dot(&st.psi_dot)
    };
    let mut vs = sim.vertical_rest();
    let (e0, v0) = (
        horizontal_energy(&sim, &vs.state),
        vertical_energy(&vs.state),
    );
    let panels = 800;
    let step = 1.0 / (d.frequency * panels as f64);
    let (mut work, mut largest_work, mut elastic) = (0.0f64, 0.0f64, 0.0f64);
    let (mut imbalance, mut residual, mut lift_offs) = (0.0f64, 0.0f64, 0);
    for i in 0..10 * panels {
        let mid = (i as f64 + 0.5) * step;
        for (x, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            for t in [mid - 0.5 * step * x, mid + 0.5 * step * x] {
                let mut at = vs.clone();
                sim.advance_vertical(&mut at, t, &mut |_, _| {})
                    .expect("advance");
                work += 0.5 * step * weight * sim.modal_forcing(t).dot(&at.state.psi_dot);
            }
        }
        let tally = sim
            .advance_vertical(&mut vs, (i + 1) as f64 * step, &mut |_, _| {})
            .expect("advance");
        lift_offs += tally.lift_offs;
        largest_work = largest_work.max(work.abs());
        elastic = elastic.max(0.5 * k * vs.state.psi[0].powi(2));
        residual = residual.max((vertical_energy(&vs.state) - v0).abs());
        imbalance = imbalance.max((horizontal_energy(&sim, &vs.state) - e0 - work).abs());
    }
    SlidingRun {
        horizontal: imbalance / largest_work,
        vertical: residual / largest_work,
        weight_share: GRAVITY * h / (k * l) * elastic / largest_work,
        gamma: perf.total_mass * GRAVITY * g11 / (k * l),
        lift_offs,
    }
}

/// The frictionless floor (mu = 0), no damping: the tip slides throughout (vertical-derivation.md's
/// energy check (b), "frictionless sliding tip").
///
/// * The leading-order model keeps the horizontal equations, and without friction neither
///   a lift-off nor a touchdown exerts a horizontal impulse: the horizontal energy
///   `E_h = m p'^2/2 - p' D psi' + M psi'^2/2 + K psi^2/2` gains exactly the piezo work
///   `Int Q(t) psi' dt` (8-point Gauss on 800 panels a period of the run's own solution,
///   as tests/simulate.rs for the pinned leg: 1e-9), at vertical-derivation.md's 100 V, where the tip
///   lifts off (mu = 0 removes the friction that keeps `Lambda (1 - mu/mu_max)` below
///   1/2). A friction leaking into the frictionless slip, a touchdown that stopped the tip
///   (tried: 0.93 of the work), or slip and flight equations not the free leg's would break it.
/// * The full Lagrangian's energy adds `E_v = -(g/(2L)) H psi^2 + Hv (psi psi')^2/(2 L^2)`
///   in contact, which the leading-order model drops: its change is the residual, of order
///   `gamma = m g G11/(K L)` (vertical-derivation.md: "the O(gamma) terms it drops"). At 20 V
///   (`Lambda` 0.038) the tip stays on the floor for the 10 periods. The weight term's
///   change is `g H/(K L)` of the elastic energy (`gamma H/(m G11)`, 0.99 gamma); the
///   inertial term's peaks where `psi psi'` does, not at the leg's turning points
///   (`psi' = 0`) where the weight term's do, so the largest residual is the weight term's
///   at the largest elastic energy: asserted to 5% (measured 2.545e-3 of the work against
///   2.545e-3). Without the weight term (tried) the residual falls to 6.3e-4, the inertial
///   term's alone, and the test fails.
#[test]
fn sliding_energy_leaves_the_documented_residual() {
    let lifting = sliding_run(100.0);
    assert!(lifting.lift_offs > 0, "the tip should lift off at 100 V");
    assert!(lifting.horizontal < 1e-9, "{}", lifting.horizontal);
    let low = sliding_run(20.0);
    eprintln!(
        "sliding residual {:.3e}, weight term {:.3e}, gamma {:.3e}",
        low.vertical, low.weight_share, low.gamma
    );
    assert_eq!(low.lift_offs, 0, "at 20 V the tip stays on the floor");
    assert!(low.horizontal < 1e-9, "{}", low.horizontal);
    assert!(
        (low.vertical / low.weight_share - 1.0).abs() < 0.05,
        "residual {} against the weight term's {}",
        low.vertical,
        low.weight_share
    );
    assert!(low.vertical < low.gamma && low.vertical > 0.5 * low.gamma);
}
