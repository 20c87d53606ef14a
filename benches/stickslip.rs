//! Criterion benches: model evaluation, exact gradient and Hessian, one SQP run, `optimize`
//! with 32 starts and 25-point fronts (every shipped problem and the five-variable fixture),
//! the formula model's sweep and ranking, simulations, the simulation model's optimiser and
//! a sweep of it. Run with `cargo bench`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use stickslip::optimize::nlp::Nlp;
use stickslip::optimize::{self, OptimizeSettings, multistart};
use stickslip::problem::Problem;

fn problem(name: &str) -> Problem {
    let path = match name {
        "five_variables" => "tests/fixtures/five_variables.toml".to_string(),
        shipped => format!("problems/{shipped}.toml"),
    };
    Problem::from_file(Path::new(&path)).unwrap_or_else(|e| panic!("{e}"))
}

/// The shipped problems and the five-variable one with an active friction margin.
const FORMULA_PROBLEMS: [&str; 5] = [
    "pzt4_aluminium_biped",
    "pzt5a_brass_quad",
    "pzt5h_steel_payload",
    "pzt5h_titanium_hexapod",
    "five_variables",
];

fn model(c: &mut Criterion) {
    let p = problem("pzt5a_brass_quad");
    let design = *p.design.as_ref().expect("design");
    c.bench_function("model evaluation", |b| {
        b.iter(|| p.model.evaluate(black_box(&design), black_box(p.friction)))
    });
    let nlp = Nlp::new(&p, p.bounds.as_ref().expect("bounds"));
    let x = nlp.point(&design);
    c.bench_function("gradient (dual numbers)", |b| {
        b.iter(|| nlp.first_order(black_box(&x)))
    });
    c.bench_function("hessian (second-order dual numbers)", |b| {
        b.iter(|| nlp.second_order(black_box(&x)))
    });
}

fn solver(c: &mut Criterion) {
    for name in ["pzt5a_brass_quad", "pzt4_aluminium_biped"] {
        let p = problem(name);
        let nlp = Nlp::new(&p, p.bounds.as_ref().expect("bounds"));
        let settings = OptimizeSettings::default();
        let start = multistart::latin_hypercube(&nlp, 32, 0).remove(0);
        let r = optimize::run_start(&nlp, start.clone(), 0, &settings);
        eprintln!(
            "{name}: one SQP run takes {} iterations and {} QPs",
            r.iterations, r.qps
        );
        c.bench_function(&format!("one SQP run ({name})"), |b| {
            b.iter(|| optimize::run_start(&nlp, black_box(start.clone()), 0, &settings))
        });
    }
    for name in FORMULA_PROBLEMS {
        let p = problem(name);
        let settings = OptimizeSettings::default();
        c.bench_function(&format!("optimize, 32 starts ({name})"), |b| {
            b.iter(|| optimize::optimize(&p, &settings, &|| {}))
        });
    }
}

fn front(c: &mut Criterion) {
    use stickslip::pareto::{ParetoSettings, pareto};
    let settings = ParetoSettings {
        points: 25,
        tolerance_range: None,
        optimize: OptimizeSettings::default(),
    };
    let mut group = c.benchmark_group("pareto");
    group.sample_size(10);
    for name in FORMULA_PROBLEMS {
        let p = problem(name);
        group.bench_function(format!("25-point front ({name})"), |b| {
            b.iter(|| pareto(&p, &settings))
        });
    }
    group.finish();
}

/// The formula model's studies besides the front: a 21-step optimising sweep and the
/// 28-pair ranking, without simulations (the CLI's `--no-validate`).
fn studies(c: &mut Criterion) {
    use stickslip::study::Optimiser;
    use stickslip::sweep::{SweepParameter, sweep, values};
    let p = problem("pzt5a_brass_quad");
    let optimiser = Optimiser::Formula(OptimizeSettings::default());
    let param = SweepParameter::from_name("friction").expect("parameter");
    let steps = values(param, 0.1, 0.5, 21);
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function(
        "sweep --optimize, 21 friction steps (pzt5a_brass_quad)",
        |b| b.iter(|| sweep(&p, param, &steps, Some(&optimiser), false, &|| {})),
    );
    group.bench_function("rank, 28 pairs (pzt5a_brass_quad)", |b| {
        b.iter(|| {
            stickslip::rank::rank(
                &p,
                &stickslip::rank::RankRequest {
                    piezos: &[],
                    metals: &[],
                    optimiser: &optimiser,
                    validate: false,
                },
                &|| {},
            )
        })
    });
    group.finish();
}

fn simulation(c: &mut Criterion) {
    use stickslip::simulate::simulate;
    let p = problem("pzt5a_brass_quad");
    let design = *p.design.as_ref().expect("design");
    let mut settings = p.simulation;
    settings.cycles = Some(200);
    let mut group = c.benchmark_group("simulate");
    group.sample_size(20);
    group.bench_function("200 periods, 3 modes (pzt5a_brass_quad)", |b| {
        b.iter(|| simulate(&p, &design, &settings, None))
    });
    // One simulation as the simulation model's search runs it, against today's fixed
    // 200-period run, at the hexapod's simulated optimum.
    let hex = problem("pzt5h_titanium_hexapod");
    let w = stickslip::direct_search::SearchSettings::default();
    let o =
        stickslip::direct_search::optimize(&hex, &hex.simulation, &w, &|| {}).expect("feasible");
    let best = o.evaluation.design.to_design();
    let search = stickslip::direct_search::search_settings(&hex.simulation);
    group.bench_function("search settings (hexapod optimum)", |b| {
        b.iter(|| simulate(&hex, &best, &search, None))
    });
    let mut fixed = hex.simulation;
    fixed.cycles = Some(200);
    group.bench_function("200 periods (hexapod optimum)", |b| {
        b.iter(|| simulate(&hex, &best, &fixed, None))
    });
    group.finish();
}

/// The simulation model's optimiser, and beside it a 5-step optimising friction sweep and a
/// 10-point simulated front (the target: a study at most 3 optimizes per 10 points).
/// About 5, 6 and 11 s an iteration: the group takes about 4 minutes.
fn simulation_model(c: &mut Criterion) {
    use stickslip::pareto::{ParetoSettings, studied_front};
    use stickslip::problem::SpeedModel;
    use stickslip::study::Optimiser;
    use stickslip::sweep::{SweepParameter, sweep, values};
    let p = problem("pzt4_aluminium_biped");
    let w = stickslip::direct_search::SearchSettings::default();
    let mut group = c.benchmark_group("simulation model");
    group.sample_size(10);
    group.bench_function("optimize (pzt4_aluminium_biped)", |b| {
        b.iter(|| stickslip::direct_search::optimize(&p, &p.simulation, &w, &|| {}))
    });
    let param = SweepParameter::from_name("friction").expect("parameter");
    let steps = values(param, 0.25, 0.35, 5);
    let optimiser = Optimiser::Simulation(w);
    group.bench_function(
        "sweep --optimize, 5 friction steps (pzt4_aluminium_biped)",
        |b| b.iter(|| sweep(&p, param, &steps, Some(&optimiser), false, &|| {})),
    );
    let front = ParetoSettings {
        points: 10,
        tolerance_range: None,
        optimize: OptimizeSettings::default(),
    };
    let model = (SpeedModel::Simulation, &w, false);
    group.bench_function("pareto, 10 points (pzt4_aluminium_biped)", |b| {
        b.iter(|| studied_front(&p, &front, model, &|| {}))
    });
    group.finish();
}

/// The vertical model against the horizontal one: 3 modes, 200 periods, at each shipped
/// problem's simulation-model optimum (the target: at most twice the cost).
fn vertical(c: &mut Criterion) {
    use stickslip::simulate::simulate;
    let mut group = c.benchmark_group("vertical");
    group.sample_size(10);
    for name in [
        "pzt5a_brass_quad",
        "pzt4_aluminium_biped",
        "pzt5h_steel_payload",
        "pzt5h_titanium_hexapod",
    ] {
        let p = problem(name);
        let w = stickslip::direct_search::SearchSettings::default();
        let o =
            stickslip::direct_search::optimize(&p, &p.simulation, &w, &|| {}).expect("feasible");
        let best = o.evaluation.design.to_design();
        let mut horizontal = p.simulation;
        horizontal.modes = 3;
        horizontal.cycles = Some(200);
        let vertical = stickslip::simulate::SimulationSettings {
            vertical: true,
            ..horizontal
        };
        let r = simulate(&p, &best, &vertical, None).expect("simulate");
        eprintln!(
            "{name}: optimum f = {:.1} Hz, Lambda {:.3}, vertical {:?}",
            best.frequency, r.simulated.vertical.lambda, r.simulated.vertical
        );
        for (label, s) in [("horizontal", horizontal), ("vertical", vertical)] {
            group.bench_function(
                format!("200 periods, 3 modes, {label} ({name} optimum)"),
                |b| b.iter(|| simulate(&p, &best, &s, None)),
            );
        }
    }
    group.finish();
}

// Criterion's own charts would need system fonts (the plotters build here has none).
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = model, solver, front, studies, simulation, simulation_model, vertical
}
criterion_main!(benches);
