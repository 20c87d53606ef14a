//! Helpers shared by the subcommands.

use std::path::Path;

use anyhow::Context;

use stickslip::document::Stamped;
use stickslip::front_end::SimulationOverrides;
use stickslip::optimize::OptimizeSettings;
use stickslip::problem::{
    Damping, Problem, SettingsError, SimulationSettings, SpeedModel, Tolerances,
};
use stickslip::report::columns::{Column, csv_bytes};
use stickslip::report::{self};
use stickslip::units::{Dimension, parse_value};

use super::{Failure, ModelArgs, RunArgs, SimArgs};

/// A document as the command line prints it: pretty, with a final newline.
pub fn json_text(v: &impl serde::Serialize) -> String {
    let mut s =
        serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// A problem file, its implausible magnitudes warned about on stderr.
pub fn load(path: &Path) -> Result<Problem, Failure> {
    let problem = read(path)?;
    for w in &problem.warnings {
        eprintln!("{}: {w}", path.display());
    }
    Ok(problem)
}

fn read(path: &Path) -> Result<Problem, Failure> {
    Problem::from_file(path).map_err(|e| {
        let json = path
            .extension()
            .is_some_and(|x| x.eq_ignore_ascii_case("json"));
        if json {
            let hint = "a JSON `optimize` wrote goes with --design FILE.json, after a problem file";
            let e = anyhow::Error::from(e);
            Failure::input(anyhow::anyhow!("{e:#}\n({hint})"))
        } else {
            Failure::input(e)
        }
    })
}

/// A rayon pool of the requested size, so results can be compared across thread counts.
pub fn with_threads<T: Send>(
    threads: Option<u64>,
    job: impl FnOnce() -> T + Send,
) -> Result<T, Failure> {
    let mut builder = rayon::ThreadPoolBuilder::new().start_handler(|_| super::interrupt::watch());
    if let Some(t) = threads {
        builder = builder.num_threads(t as usize);
    }
    let pool = builder.build().context("cannot start worker threads")?;
    Ok(pool.install(job))
}

/// A progress bar on stderr when it is a terminal and the run is long enough to need one
/// (`total` at least `shown_from`).
pub fn progress_bar(total: u64, quiet: bool, shown_from: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() || total < shown_from {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed}") {
        bar.set_style(style);
    }
    bar
}

/// A spinner with the elapsed time on stderr, for runs that report no steps of their own;
/// hidden as [`progress_bar`] is.
pub fn spinner(quiet: bool, message: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner().with_message(message.to_string());
    if let Ok(style) = indicatif::ProgressStyle::with_template("{spinner} {msg} {elapsed}") {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// A setting out of its range, named by its command-line flag.
pub fn flag_error(e: SettingsError) -> Failure {
    let flag = e.key.replace('_', "-");
    Failure::input(anyhow::anyhow!("--{flag} {}", e.message()))
}

/// The formula optimiser's settings from the run options.
pub fn settings_of(run: &RunArgs) -> Result<OptimizeSettings, Failure> {
    let s = OptimizeSettings::default().with_starts(run.starts as usize);
    Ok(s.map_err(flag_error)?.with_seed(run.seed))
}

/// A damping ratio or a range `LOW,HIGH` from the command line.
fn damping(text: &str) -> Result<Damping, Failure> {
    let number = |t: &str| {
        parse_value(t, Dimension::DIMENSIONLESS)
            .map_err(|e| Failure::input(anyhow::anyhow!("--damping-ratio: {e}")))
    };
    match text.split_once(',') {
        Some((a, b)) => Ok(Damping::Range([number(a)?, number(b)?])),
        None => Ok(Damping::Ratio(number(text)?)),
    }
}

/// The problem's `[simulation]` with the command line's overrides
/// ([`SimulationOverrides::apply`]).
pub fn simulation_settings(problem: &Problem, a: &SimArgs) -> Result<SimulationSettings, Failure> {
    let overrides = SimulationOverrides {
        modes: a.modes.map(|m| m as usize),
        damping_ratio: a.damping_ratio.as_deref().map(damping).transpose()?,
        damping_model: None,
        static_friction: a.static_friction,
        kinetic_friction: a.kinetic_friction,
        cycles: a.cycles.map(|c| c as usize),
        max_cycles: a.max_cycles.map(|c| c as usize),
        settle: a.settle,
        require_settled: a.require_settled,
        vertical: a.vertical,
    };
    overrides.apply(&problem.simulation).map_err(flag_error)
}

/// Writes `bytes` to `path` atomically, naming the file if it fails.
pub fn save(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    report::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Writes `rows` under `columns` as a CSV file, atomically.
pub fn save_table<'r, T: 'r>(
    path: &Path,
    columns: &[Column<'_, T>],
    rows: impl IntoIterator<Item = &'r T>,
) -> Result<(), Failure> {
    save(path, &csv_bytes(columns, rows).context("csv")?)
}

/// Bad input in a problem file, with its path.
pub fn in_file<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Failure + '_ {
    move |e| Failure::input(anyhow::anyhow!("{}: {e}", path.display()))
}

/// The model a command uses: the flag, else the file's `[optimize] model`, else `default`.
pub fn speed_model(problem: &Problem, args: &ModelArgs, default: SpeedModel) -> SpeedModel {
    args.model
        .map(SpeedModel::from)
        .or(problem.speed_model)
        .unwrap_or(default)
}

/// The simulation model's optimiser settings from the run options.
pub fn walk_settings(run: &RunArgs) -> Result<stickslip::direct_search::SearchSettings, Failure> {
    let w = stickslip::direct_search::SearchSettings {
        starts: run.starts as usize,
        seed: run.seed,
        ..Default::default()
    };
    w.validate().map_err(flag_error)?;
    Ok(w)
}

/// A problem file for a study, its `[simulation]` overridden by the command line.
pub fn load_with(path: &Path, sim: &SimArgs) -> Result<Problem, Failure> {
    let mut problem = load(path)?;
    problem.simulation = simulation_settings(&problem, sim)?;
    Ok(problem)
}

/// The optimiser of a study: the flag's model, else the file's, else `default`.
pub fn optimiser(
    problem: &Problem,
    model: &ModelArgs,
    default: SpeedModel,
    run: &RunArgs,
) -> Result<stickslip::study::Optimiser, Failure> {
    use stickslip::study::Optimiser;
    Ok(match speed_model(problem, model, default) {
        SpeedModel::Formula => Optimiser::Formula(settings_of(run)?),
        SpeedModel::Simulation => Optimiser::Simulation(walk_settings(run)?),
    })
}

/// Warns on stderr about answers that do not walk; the exit code `--strict` asks for.
pub fn verdict_exit<'a, K: 'a>(
    answers: impl Iterator<Item = &'a stickslip::study::Point<K>>,
    what: &str,
    strict: bool,
) -> u8 {
    match report::study::verdict_warning(answers, what) {
        Some(w) => {
            eprintln!("{w}");
            if strict {
                super::EXIT_CHECK_FAILED
            } else {
                super::EXIT_OK
            }
        }
        None => super::EXIT_OK,
    }
}

/// `document` after the problem it answers and the tool's version.
pub fn stamped<T>(problem: &Problem, path: &Path, document: T) -> Stamped<T> {
    Stamped::new(problem, Some(&path.display().to_string()), document)
}

/// The design a command evaluates: that of `--design FILE.json` (an `optimize` JSON), else
/// the problem file's `[design]`.
pub fn chosen_design(
    problem: &Problem,
    path: &Path,
    design: Option<&Path>,
) -> Result<stickslip::model::Design<f64>, Failure> {
    let Some(json_path) = design else {
        return problem.require_design().copied().map_err(|e| {
            in_file(path)(format!(
                "{e} (or take an optimum with --design FILE.json, from `optimize --json`)"
            ))
        });
    };
    let text = std::fs::read_to_string(json_path)
        .with_context(|| format!("cannot read {}", json_path.display()))?;
    let d = problem
        .design_from_json(&text)
        .map_err(in_file(json_path))?;
    let named = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v["problem"]["name"].as_str().map(String::from));
    if let Some(name) = named.filter(|n| *n != problem.name) {
        eprintln!(
            "warning: {} is an optimum of `{name}`, not of `{}`",
            json_path.display(),
            problem.name
        );
    }
    Ok(d)
}

/// The problem's `[tolerances]` with `--samples` applied; `--samples` without them is an
/// error.
pub fn tolerances(problem: &Problem, samples: Option<u64>) -> Result<Option<Tolerances>, Failure> {
    match (&problem.tolerances, samples) {
        (None, Some(n)) => Err(Failure::input(anyhow::anyhow!(
            "--samples {n}: the problem file has no [tolerances] table to sample"
        ))),
        (t, n) => Ok(t.clone().map(|mut t| {
            t.samples = n.map_or(t.samples, |n| n as usize);
            t
        })),
    }
}

/// The robustness of `design` over `tol` in the pool of `threads`, its error naming the
/// problem file.
pub fn robustness_of(
    path: &Path,
    problem: &Problem,
    design: &stickslip::model::Design<f64>,
    settings: &SimulationSettings,
    (tol, threads): (&Tolerances, Option<u64>),
) -> Result<stickslip::robust::Robustness, Failure> {
    with_threads(threads, || {
        stickslip::robust::robustness(problem, design, settings, tol)
    })?
    .map_err(in_file(path))
}
