//! Subcommands, argument parsing and exit codes.

mod common;
mod evaluate;
mod init;
mod optimize;
mod rank;
mod simulate;
mod simulate_plots;
mod studies;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use stickslip::problem::limits;

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: a check failed (`evaluate --strict` with a violated constraint, `check`).
pub const EXIT_CHECK_FAILED: u8 = 1;
/// Exit code: bad input or usage.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: the problem is infeasible.
pub const EXIT_INFEASIBLE: u8 = 3;
/// Exit code: no start converged.
pub const EXIT_NOT_CONVERGED: u8 = 4;

/// Designs the piezoelectric legs of stick-slip microrobots (Kamali Eigoli & Vossoughi 2010).
///
/// Exit codes: 0 ok, 1 a check failed, 2 bad input or usage, 3 infeasible problem,
/// 4 no start converged.
#[derive(Parser)]
#[command(name = "stickslip", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bar (shown only on a terminal, for runs that can last over a second).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Write a commented template problem file to start from.
    Init {
        /// The file to write (TOML).
        file: PathBuf,
        /// Overwrite the file if it exists.
        #[arg(long)]
        force: bool,
    },
    /// List the built-in piezo ceramics and leg metals.
    Materials {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Evaluate the fixed [design] of a problem file: performance and constraints.
    Evaluate {
        /// The problem file (TOML).
        problem: PathBuf,
        /// Print one JSON object instead of tables.
        #[arg(long)]
        json: bool,
        /// Exit 1 when a constraint is violated or the simulation's verdict is not `walks`.
        #[arg(long)]
        strict: bool,
        /// Do not simulate the design for the simulation's verdict.
        #[arg(long)]
        no_validate: bool,
        /// Evaluate the design of this JSON (`optimize --json` or `--out x.json`) instead of
        /// the file's [design].
        #[arg(long, value_name = "FILE.json")]
        design: Option<PathBuf>,
        /// Write the design, its figures and constraints as one CSV row (SI, units in the
        /// header).
        #[arg(long)]
        csv: Option<PathBuf>,
        #[command(flatten)]
        sim: SimArgs,
    },
    /// Find the fastest leg under every constraint, with its KKT certificate.
    Optimize {
        /// The problem file (TOML).
        problem: PathBuf,
        #[command(flatten)]
        run: RunArgs,
        /// Print one JSON object instead of tables.
        #[arg(long)]
        json: bool,
        /// Also write the answer to this file (atomically): FILE.toml is the input problem
        /// with [design] set to the optimum (for `evaluate` and `simulate`); any other name
        /// gets the JSON.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the optimum, its figures and constraints as one CSV row (SI, units in the
        /// header).
        #[arg(long)]
        csv: Option<PathBuf>,
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        sim: SimArgs,
    },
    /// Pareto front of speed against roughness tolerance mu_max (epsilon-constraint sweep).
    Pareto {
        /// The problem file (TOML).
        problem: PathBuf,
        /// Number of tolerance targets between the two anchors.
        #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u64).range(2..=stickslip::pareto::MAX_POINTS as u64))]
        points: u64,
        /// Only sweep mu_max targets from A to B.
        #[arg(long, num_args = 2, value_names = ["A", "B"])]
        tolerance_range: Option<Vec<f64>>,
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        sim: SimArgs,
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        out: Outputs,
    },
    /// Optimise the problem for every piezo-and-metal pair of the library, ranked by speed.
    Rank {
        /// The problem file (TOML).
        problem: PathBuf,
        /// Only these piezos (repeat the flag).
        #[arg(long)]
        piezo: Vec<String>,
        /// Only these metals (repeat the flag).
        #[arg(long)]
        metal: Vec<String>,
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        sim: SimArgs,
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        out: Outputs,
    },
    /// Simulate the [design] in the time domain beside the formula; or scan frequencies.
    ///
    /// --csv writes the trajectory (time, voltage, tip, body, centre of mass, friction,
    /// phase), or the scan; --plot draws the staircase of the last periods over the friction
    /// force, or the scan beside the formula's line.
    Simulate {
        /// The problem file (TOML).
        problem: PathBuf,
        /// Simulate the design of this JSON (`optimize --json` or `--out x.json`) instead of
        /// the file's [design].
        #[arg(long, value_name = "FILE.json")]
        design: Option<PathBuf>,
        #[command(flatten)]
        sim: SimArgs,
        /// Scan N drive frequencies from A to B ("200 Hz", or plain numbers in Hz) instead
        /// of one run.
        #[arg(long, num_args = 3, value_names = ["A", "B", "N"])]
        frequency_scan: Option<Vec<String>>,
        /// --csv and --plot: only the last N periods of the run.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        last: Option<u64>,
        /// Worker threads for a scan (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
        #[command(flatten)]
        out: Outputs,
    },
    /// One-parameter study of the fixed design, or with --optimize of the optimum.
    ///
    /// Parameters: friction, body_mass, legs, any design variable; with --optimize also
    /// max_voltage, max_frequency and max_leg_length (the upper ends of those bounds).
    Sweep {
        /// The problem file (TOML).
        problem: PathBuf,
        /// The parameter to move.
        #[arg(long)]
        param: String,
        /// First value: with units as in problem files ("1 g"), or a plain SI number.
        #[arg(long, allow_hyphen_values = true)]
        from: String,
        /// Last value.
        #[arg(long, allow_hyphen_values = true)]
        to: String,
        /// Number of values.
        #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        steps: u64,
        /// Re-optimise at each value instead of evaluating the fixed design.
        #[arg(long)]
        optimize: bool,
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        sim: SimArgs,
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        out: Outputs,
    },
    /// Re-optimise every problem in a folder and compare with its expected result.
    ///
    /// Expected results live in DIR/expected/NAME.json, written by `--bless`. Exits 1 when
    /// anything moved beyond the tolerance, a problem has no expected file, or a problem
    /// that used to solve no longer does.
    Check {
        /// The folder of problem files.
        #[arg(default_value = "problems")]
        dir: PathBuf,
        /// Rewrite the expected files that changed (only for problems that solved); with
        /// NAME (a file stem), only that problem's.
        #[arg(long, num_args = 0..=1, value_name = "NAME")]
        bless: Option<Option<String>>,
        /// Relative tolerance for speed, mu_max and each design variable.
        #[arg(long, default_value_t = 1e-6)]
        rtol: f64,
        #[command(flatten)]
        run: RunArgs,
        /// Check only this model's optimum (default: both).
        #[arg(long, value_parser = ["simulation", "formula"], ignore_case = true)]
        model: Option<String>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Write the paper's Fig. 3 and Fig. 4 as CSV and plots into a folder.
    Paper {
        /// Output folder (created if missing), or a plot file `DIR/NAME.svg|png` whose
        /// extension sets the format: `DIR/NAME-fig3.png`, `DIR/NAME-fig3.csv`, ...
        #[arg(long, default_value = "paper")]
        out: PathBuf,
        /// Plot format when --out is a folder: svg or png.
        #[arg(long, default_value = "svg", value_parser = ["svg", "png"], ignore_case = true)]
        format: String,
        /// Points along zeta.
        #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=100_000))]
        points: u32,
        /// Each plot's size in pixels, WIDTHxHEIGHT (default 900x560).
        #[arg(long, value_name = "WxH", value_parser = stickslip::report::plot::parse_size)]
        size: Option<(u32, u32)>,
    },
}

/// Options shared by the commands that optimise.
#[derive(clap::Args, Clone)]
pub struct RunArgs {
    /// Number of multistart points.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_STARTS as u64))]
    pub starts: u64,
    /// Seed of the Latin-hypercube starts.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    pub threads: Option<u64>,
    /// `--quiet`, the global flag: no progress bar.
    #[arg(skip)]
    pub quiet: bool,
}

/// Which speed is maximised, and the simulation's verdict on formula answers.
#[derive(clap::Args, Clone, Default)]
pub struct ModelArgs {
    /// The speed maximised: the time-domain simulation's, or the closed-form formula's
    /// (default: the file's `[optimize] model`, else simulation; pareto: formula).
    #[arg(long, value_parser = ["simulation", "formula"], ignore_case = true)]
    pub model: Option<String>,
    /// Do not simulate formula answers for their verdict (faster).
    #[arg(long)]
    pub no_validate: bool,
    /// Exit 1 when a formula answer's verdict is not `walks`.
    #[arg(long)]
    pub strict: bool,
}

/// Simulation options; each overrides the problem file's `[simulation]`.
#[derive(clap::Args, Clone, Default)]
pub struct SimArgs {
    /// Cantilever modes (1 to 10).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_MODES as u64))]
    pub modes: Option<u64>,
    /// Modal damping ratio in [0, 1), or a range LOW,HIGH (its ends and geometric middle
    /// are simulated; the worst counts).
    #[arg(long, alias = "damping", value_name = "XI|LOW,HIGH")]
    pub damping_ratio: Option<String>,
    /// Static friction coefficient.
    #[arg(long)]
    pub static_friction: Option<f64>,
    /// Kinetic friction coefficient.
    #[arg(long)]
    pub kinetic_friction: Option<f64>,
    /// A fixed number of periods (default: until settled, at most --max-cycles).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_CYCLES as u64))]
    pub cycles: Option<u64>,
    /// The most periods of a run until settled (default 2000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_CYCLES as u64))]
    pub max_cycles: Option<u64>,
    /// Relative spread of the last steps below which the motion counts as settled.
    #[arg(long)]
    pub settle: Option<f64>,
    /// In the simulation model, refuse designs whose motion does not settle.
    #[arg(long)]
    pub require_settled: bool,
    /// Simulate the tip's vertical motion: the normal force of the bending leg, lift-off,
    /// flight and touchdown.
    #[arg(long)]
    pub vertical: bool,
}

/// Where a study's results go: a table on stdout (or JSON), and optionally CSV and a plot.
#[derive(clap::Args, Clone, Default)]
pub struct Outputs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the results as CSV (SI units, the unit in each column's header).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Plot the results (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The plot's size in pixels, WIDTHxHEIGHT (default 900x560 a panel).
    #[arg(long, value_name = "WxH", value_parser = stickslip::report::plot::parse_size)]
    pub size: Option<(u32, u32)>,
}

/// What went wrong, with its exit code.
pub struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl Failure {
    /// Bad input (exit 2).
    pub fn input(error: impl Into<anyhow::Error>) -> Self {
        Failure {
            code: EXIT_BAD_INPUT,
            error: error.into(),
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.error)
    }
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::input(e)
    }
}

/// Writes to stdout; a closed pipe (`| head`) ends the program quietly.
pub fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    let result = out.write_all(text.as_bytes()).and_then(|()| out.flush());
    if let Err(e) = result {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(i32::from(EXIT_OK));
        }
        eprintln!("stickslip: cannot write output: {e}");
        std::process::exit(i32::from(EXIT_BAD_INPUT));
    }
}

/// Runs the command line and returns its exit code.
pub fn main() -> ExitCode {
    let mut cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() {
                EXIT_BAD_INPUT
            } else {
                EXIT_OK
            };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let quiet = cli.quiet;
    match &mut cli.command {
        Command::Optimize { run, .. }
        | Command::Pareto { run, .. }
        | Command::Rank { run, .. }
        | Command::Sweep { run, .. }
        | Command::Check { run, .. } => run.quiet = quiet,
        _ => {}
    }
    let result = match cli.command {
        Command::Init { file, force } => init::init(&file, force),
        Command::Materials { json } => evaluate::materials(json),
        Command::Evaluate {
            problem,
            json,
            strict,
            no_validate,
            design,
            csv,
            sim,
        } => evaluate::evaluate(
            &problem,
            (design.as_deref(), csv.as_deref()),
            json,
            strict,
            (!no_validate).then_some(&sim),
        ),
        Command::Optimize {
            problem,
            run,
            json,
            out,
            csv,
            model,
            sim,
        } => optimize::optimize(
            &problem,
            &run,
            json,
            (out.as_deref(), csv.as_deref()),
            &model,
            &sim,
        ),
        Command::Pareto {
            problem,
            points,
            tolerance_range,
            model,
            sim,
            run,
            out,
        } => studies::pareto(
            &problem,
            points as usize,
            tolerance_range.as_deref(),
            &studies::Study { run, model, sim },
            &out,
        ),
        Command::Rank {
            problem,
            piezo,
            metal,
            model,
            sim,
            run,
            out,
        } => rank::rank(
            &problem,
            (&piezo, &metal),
            &studies::Study { run, model, sim },
            &out,
        ),
        Command::Simulate {
            problem,
            design,
            sim,
            frequency_scan,
            last,
            threads,
            out,
        } => simulate::simulate(
            &problem,
            design.as_deref(),
            &sim,
            frequency_scan.as_deref(),
            (threads, quiet),
            (&out, last),
        ),
        Command::Sweep {
            problem,
            param,
            from,
            to,
            steps,
            optimize,
            model,
            sim,
            run,
            out,
        } => studies::sweep(
            &problem,
            &studies::SweepRequest {
                param,
                from,
                to,
                steps: steps as usize,
                optimize,
            },
            &studies::Study { run, model, sim },
            &out,
        ),
        Command::Check {
            dir,
            bless,
            rtol,
            run,
            model,
            json,
        } => optimize::check(&dir, bless.as_ref(), rtol, &run, model.as_deref(), json),
        Command::Paper {
            out,
            format,
            points,
            size,
        } => evaluate::paper(&out, &format, points as usize, size),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("stickslip: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}
