//! Helpers shared by the subcommands.

use std::path::Path;

use anyhow::Context;

use stickslip::front_end::{self, SimulationOverrides};
use stickslip::optimize::OptimizeSettings;
use stickslip::problem::{Damping, Problem, SettingsError, SimulationSettings, SpeedModel};
use stickslip::report::{self};
use stickslip::units::{Dimension, parse_value};

use super::{Failure, ModelArgs, RunArgs, SimArgs};

pub fn json_text(v: &serde_json::Value) -> String {
    let mut s =
        serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// A problem file, its implausible magnitudes warned about on stderr.
pub fn load(path: &Path) -> Result<Problem, Failure> {
    let problem = read(path)?;
    for w in problem.magnitude_warnings() {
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
            Failure::input(anyhow::anyhow!("{e}\n({hint})"))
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
    let mut builder = rayon::ThreadPoolBuilder::new();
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

pub fn simulation_table(r: &stickslip::simulate::report::SimulationReport) -> String {
    let (s, a) = (&r.simulated, &r.analytic);
    let modes = if r.modes == 1 {
        "1 mode".to_string()
    } else {
        format!("{} modes", r.modes)
    };
    let mut t = format!(
        "{modes}, damping ratio {}, {} periods from rest: {}\n",
        r.damping_ratio,
        r.periods,
        if r.settled && r.orbit_period == 1 {
            format!("settled (the last {} steps agree)", r.averaged_periods)
        } else if r.settled {
            format!(
                "settled to a period-{} orbit (mean over the last {} steps)",
                r.orbit_period, r.averaged_periods
            )
        } else {
            format!(
                "NOT settled: the last {} steps have mean {} and spread {}\n  \
                 (ended at the period limit; try more --max-cycles, more damping, or a looser --settle)",
                r.averaged_periods,
                report::si(s.step_length, "m"),
                report::si(s.step_spread, "m")
            )
        }
    );
    if r.cases.len() > 1 {
        t.push_str("damping cases (the worst is reported below):\n");
        for c in &r.cases {
            t.push_str(&format!(
                "  xi = {:<8.4} {:>14}  slip fraction {:.4}  {}\n",
                c.damping_ratio,
                report::si(c.speed, "m/s"),
                c.slip_fraction,
                if c.settled { "settled" } else { "NOT settled" }
            ));
        }
    }
    let si = report::si;
    // a spread below the rounding of the step itself is none
    let spread = if s.step_spread <= 1e-12 * s.step_length.abs() {
        0.0
    } else {
        s.step_spread
    };
    let rows = [
        ("", "simulated".to_string(), "formula".to_string()),
        ("average speed", si(s.speed, "m/s"), si(a.speed, "m/s")),
        (
            "step length",
            si(s.step_length, "m"),
            si(a.step_length, "m"),
        ),
        ("step spread", si(spread, "m"), String::new()),
        (
            "slip fraction",
            format!("{:.4}", s.slip_fraction),
            String::new(),
        ),
        ("peak friction", si(s.peak_friction, "N"), String::new()),
    ];
    let vertical = report::walk::vertical_line(&s.vertical);
    for (name, simulated, formula) in rows {
        let line = format!("  {name:<26} {simulated:>14} {formula:>14}");
        t.push_str(line.trim_end());
        t.push('\n');
    }
    t.push_str(&format!(
        "  natural frequency f0 (free tip, eq. 30) {}; with the tip stuck the leg's lowest is {}\n",
        si(a.natural_frequency, "Hz"),
        si(s.stick_fundamental, "Hz")
    ));
    match r.relative_difference {
        Some(d) => t.push_str(&format!(
            "  relative difference of speed (simulated - formula)/formula: {:+.2}%\n",
            100.0 * d
        )),
        None => t.push_str("  the formula predicts no net motion (speed 0)\n"),
    }
    t.push_str(&format!("  vertical: {vertical}\n"));
    t
}

/// One CSV record from anything displayable.
pub fn record<T: ToString>(fields: impl IntoIterator<Item = T>) -> Vec<String> {
    fields.into_iter().map(|f| f.to_string()).collect()
}

/// Writes `bytes` to `path` atomically, naming the file if it fails.
pub fn save(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    report::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Writes a CSV file atomically: the header, then the rows.
pub fn save_csv<H: AsRef<[u8]>>(
    path: &Path,
    header: impl IntoIterator<Item = H>,
    rows: Vec<Vec<String>>,
) -> Result<(), Failure> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for row in rows {
        w.write_record(row)?;
    }
    save(path, &w.into_inner().context("csv")?)
}

/// Bad input in a problem file, with its path.
pub fn in_file<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Failure + '_ {
    move |e| Failure::input(anyhow::anyhow!("{}: {e}", path.display()))
}

/// The model a command uses: the flag, else the file's `[optimize] model`, else `default`.
pub fn speed_model(problem: &Problem, args: &ModelArgs, default: SpeedModel) -> SpeedModel {
    args.model
        .as_deref()
        .and_then(SpeedModel::from_name)
        .or(problem.speed_model)
        .unwrap_or(default)
}

/// The simulation model's optimiser settings from the run options.
pub fn walk_settings(run: &RunArgs) -> Result<stickslip::walk::WalkSettings, Failure> {
    let w = stickslip::walk::WalkSettings {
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
pub fn verdict_exit<'a>(
    answers: impl Iterator<Item = &'a stickslip::study::Answer>,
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

/// `json` after the problem it answers and the tool's version ([`front_end::stamped`]).
pub fn stamped(problem: &Problem, path: &Path, json: serde_json::Value) -> serde_json::Value {
    front_end::stamped(problem, Some(&path.display().to_string()), json)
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

/// The CSV columns of a simulation's verdict on a design ([`validation_cells`]).
pub const VALIDATION_COLUMNS: [&str; 3] = ["simulated_speed [m/s]", "verdict", "settled"];

/// A verdict's cells under [`VALIDATION_COLUMNS`] (empty where not simulated).
pub fn validation_cells(v: Option<&stickslip::verdict::Validation>) -> Vec<String> {
    match v {
        Some(v) => vec![
            v.simulated_speed.to_string(),
            v.verdict.name().to_string(),
            v.settled.to_string(),
        ],
        None => vec![String::new(); 3],
    }
}
