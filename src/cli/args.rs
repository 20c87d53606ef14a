//! The command line: every subcommand's options, each in its own `Args` struct.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use stickslip::problem::{SpeedModel, limits};
use stickslip::report::plot;
use stickslip::sweep::SweepParameter;

/// Designs the piezoelectric legs of stick-slip microrobots (Kamali Eigoli & Vossoughi 2010).
///
/// Exit codes: 0 ok, 1 a check failed, 2 bad input or usage, 3 infeasible problem,
/// 4 no start converged, 130 interrupted (Ctrl-C).
#[derive(Parser)]
#[command(name = "stickslip", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// No progress bar (shown only on a terminal, for runs that can last over a second).
    #[arg(long, global = true)]
    pub quiet: bool,
}

#[derive(Subcommand)]
pub enum Command {
    /// Write a commented template problem file to start from.
    Init(InitArgs),
    /// List the built-in piezo ceramics and leg metals.
    Materials(MaterialsArgs),
    /// Evaluate the fixed [design] of a problem file: performance and constraints.
    Evaluate(EvaluateArgs),
    /// Find the fastest leg under every constraint, with its KKT certificate.
    Optimize(OptimizeArgs),
    /// Pareto front of speed against roughness tolerance mu_max (epsilon-constraint sweep).
    Pareto(ParetoArgs),
    /// Optimise the problem for every piezo-and-metal pair of the library, ranked by speed.
    Rank(RankArgs),
    /// Simulate the [design] in the time domain beside the formula; or scan frequencies.
    ///
    /// --csv writes the trajectory (time, voltage, tip, body, centre of mass, friction,
    /// phase), or the scan; --plot draws the staircase of the last periods over the friction
    /// force, or the scan beside the formula's line.
    Simulate(SimulateArgs),
    /// One-parameter study of the fixed design, or with --optimize of the optimum.
    ///
    /// Parameters: friction, body_mass, legs, any design variable; with --optimize also
    /// max_voltage, max_frequency and max_leg_length (the upper ends of those bounds).
    Sweep(SweepArgs),
    /// Re-optimise every problem in a folder and compare with its expected result.
    ///
    /// Expected results live in DIR/expected/NAME.json, written by `--bless`. Exits 1 when
    /// anything moved beyond the tolerance, a problem has no expected file, or a problem
    /// that used to solve no longer does.
    Check(CheckArgs),
    /// Print the JSON Schema of a command's --json document (of every command's without one).
    Schema(SchemaArgs),
    /// Write the paper's Fig. 3 and Fig. 4 as CSV and plots into a folder.
    Paper(PaperArgs),
}

impl Command {
    /// The run options of a command that optimises.
    pub fn run_args(&mut self) -> Option<&mut RunArgs> {
        match self {
            Command::Optimize(a) => Some(&mut a.run),
            Command::Pareto(a) => Some(&mut a.run),
            Command::Rank(a) => Some(&mut a.run),
            Command::Sweep(a) => Some(&mut a.run),
            Command::Check(a) => Some(&mut a.run),
            _ => None,
        }
    }
}

/// The options of `init`.
#[derive(clap::Args)]
pub struct InitArgs {
    /// The file to write (TOML).
    pub file: PathBuf,
    /// Overwrite the file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// The options of `materials`.
#[derive(clap::Args)]
pub struct MaterialsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The options of `schema`.
#[derive(clap::Args)]
pub struct SchemaArgs {
    /// The command whose document's schema to print.
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(
        stickslip::document::schema::Command::ALL.map(|c| c.name())
    ))]
    pub command: Option<String>,
}

/// The options of `evaluate`.
#[derive(clap::Args)]
pub struct EvaluateArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Exit 1 when a constraint is violated or the simulation's verdict is not `walks`.
    #[arg(long)]
    pub strict: bool,
    /// Do not simulate the design for the simulation's verdict (`--no-validate`, its old
    /// name, works for one release).
    #[arg(long, alias = "no-validate")]
    pub no_verdict: bool,
    /// Evaluate the design of this JSON (`optimize --json` or `--out x.json`) instead of
    /// the file's [design].
    #[arg(long, value_name = "FILE.json")]
    pub design: Option<PathBuf>,
    /// Write the design, its figures and constraints as one CSV row (SI, units in the
    /// header).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Samples of the problem's [tolerances] (default: its `samples`, else 64).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=stickslip::robust::tolerances::MAX_SAMPLES as u64))]
    pub samples: Option<u64>,
    /// Worker threads for the [tolerances] samples (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_THREADS as u64))]
    pub threads: Option<u64>,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Taken only to say that `evaluate` has no `--model` (it reports both models).
    #[arg(long, hide = true, num_args = 0..=1, value_name = "MODEL")]
    pub model: Option<Option<String>>,
}

/// The options of `optimize`.
#[derive(clap::Args)]
pub struct OptimizeArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    #[command(flatten)]
    pub run: RunArgs,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write the answer to this file (atomically): FILE.toml is the input problem
    /// with [design] set to the optimum (for `evaluate` and `simulate`); FILE.json gets
    /// the JSON.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the optimum, its figures and constraints as one CSV row (SI, units in the
    /// header).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
    /// What the simulation model maximises: the nominal speed, or over [tolerances] the
    /// tenth-percentile speed or the yield (default: the file's `[optimize] objective`,
    /// else nominal).
    #[arg(long, value_enum, ignore_case = true)]
    pub objective: Option<ObjectiveName>,
    /// Samples of the problem's [tolerances] (default: its `samples`, else 64).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=stickslip::robust::tolerances::MAX_SAMPLES as u64))]
    pub samples: Option<u64>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// The options of `pareto`.
#[derive(clap::Args)]
pub struct ParetoArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Number of tolerance targets between the two anchors.
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u64).range(2..=stickslip::pareto::MAX_POINTS as u64))]
    pub points: u64,
    /// Only sweep mu_max targets from A to B.
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    pub tolerance_range: Option<Vec<f64>>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub out: Outputs,
}

/// The options of `rank`.
#[derive(clap::Args)]
pub struct RankArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Only these piezos (repeat the flag).
    #[arg(long)]
    pub piezo: Vec<String>,
    /// Only these metals (repeat the flag).
    #[arg(long)]
    pub metal: Vec<String>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub out: Outputs,
}

/// The options of `simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Simulate the design of this JSON (`optimize --json` or `--out x.json`) instead of
    /// the file's [design].
    #[arg(long, value_name = "FILE.json")]
    pub design: Option<PathBuf>,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Scan N drive frequencies from A to B ("200 Hz", or plain numbers in Hz) instead
    /// of one run.
    #[arg(long, num_args = 3, value_names = ["A", "B", "N"])]
    pub frequency_scan: Option<Vec<String>>,
    /// --csv and --plot: only the last N periods of the run.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub last: Option<u64>,
    /// Worker threads for a scan (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_THREADS as u64))]
    pub threads: Option<u64>,
    #[command(flatten)]
    pub out: Outputs,
}

/// The options of `sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// The parameter to move.
    #[arg(long, value_parser = sweep_parameter)]
    pub param: SweepParameter,
    /// First value: with units as in problem files ("1 g"), or a plain SI number.
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// Last value.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// Number of values.
    #[arg(long, default_value_t = 21, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_STEPS as u64))]
    pub steps: u64,
    /// Re-optimise at each value instead of evaluating the fixed design.
    #[arg(long)]
    pub optimize: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    #[command(flatten)]
    pub run: RunArgs,
    #[command(flatten)]
    pub out: Outputs,
}

/// The options of `check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// The folder of problem files.
    #[arg(default_value = "problems")]
    pub dir: PathBuf,
    /// Rewrite the expected files that changed (only for problems that solved); with
    /// NAME (a file stem), only that problem's.
    #[arg(long, num_args = 0..=1, value_name = "NAME")]
    pub bless: Option<Option<String>>,
    /// Relative tolerance for speed, mu_max and each design variable.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    #[command(flatten)]
    pub run: RunArgs,
    /// Check only this model's optimum (default: both).
    #[arg(long, value_enum, ignore_case = true)]
    pub model: Option<ModelName>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The options of `paper`.
#[derive(clap::Args)]
pub struct PaperArgs {
    /// Output folder (created if missing), or a plot file `DIR/NAME.svg|png` whose
    /// extension sets the format: `DIR/NAME-fig3.png`, `DIR/NAME-fig3.csv`, ...
    #[arg(long, default_value = "paper")]
    pub out: PathBuf,
    /// Plot format when --out is a folder: svg or png.
    #[arg(long, value_enum, default_value_t = PlotFormat::Svg, ignore_case = true)]
    pub format: PlotFormat,
    /// Points along zeta.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub points: u32,
    #[command(flatten)]
    pub look: LookArgs,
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
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_THREADS as u64))]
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
    #[arg(long, value_enum, ignore_case = true)]
    pub model: Option<ModelName>,
    /// Do not simulate formula answers for their verdict (faster; `--no-validate`, its old
    /// name, works for one release).
    #[arg(long, alias = "no-validate")]
    pub no_verdict: bool,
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
    /// The most periods of a run until settled (default 8000).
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
    #[command(flatten)]
    pub look: LookArgs,
}

/// How a plot looks and how large it is.
#[derive(clap::Args, Clone, Default)]
pub struct LookArgs {
    /// For a screen (titles, default 900x560 pixels a panel) or for a paper (no titles,
    /// 7 pt text, the legend above the plot, default 85mmx60mm a panel).
    #[arg(long, value_enum, default_value_t = LookName::Screen, ignore_case = true)]
    pub style: LookName,
    /// The plot's size in all: WIDTHxHEIGHT in pixels (900x560) or millimetres (85mmx60mm).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<plot::Size>,
    /// A PNG's resolution in dots per inch: the pixels of a size in millimetres and of a
    /// point of paper text (SVG stays vector).
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u32).range(i64::from(*plot::DPI.start())..=i64::from(*plot::DPI.end())))]
    pub dpi: u32,
}

impl LookArgs {
    /// The page plots are drawn for.
    pub fn page(&self) -> plot::Page {
        plot::Page {
            look: match self.style {
                LookName::Screen => plot::Look::Screen,
                LookName::Paper => plot::Look::Paper,
            },
            size: self.size,
            dpi: self.dpi,
        }
    }
}

/// A plot's look on the command line.
#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum LookName {
    /// For a screen.
    #[default]
    Screen,
    /// For a paper, as it goes in.
    Paper,
}

/// An objective's name on the command line.
#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq, Debug)]
pub enum ObjectiveName {
    /// The nominal design's simulated speed.
    Nominal,
    /// The tenth-percentile speed over [tolerances].
    P10,
    /// The share of [tolerances]' samples walking at min_speed or faster.
    Yield,
}

impl From<ObjectiveName> for stickslip::robust::Goal {
    fn from(o: ObjectiveName) -> Self {
        use stickslip::robust::Goal;
        match o {
            ObjectiveName::Nominal => Goal::Nominal,
            ObjectiveName::P10 => Goal::P10,
            ObjectiveName::Yield => Goal::Yield,
        }
    }
}

/// A model's name on the command line.
#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq, Debug)]
pub enum ModelName {
    /// The time-domain simulation's speed.
    Simulation,
    /// The closed-form formula's speed.
    Formula,
}

impl From<ModelName> for SpeedModel {
    fn from(m: ModelName) -> Self {
        match m {
            ModelName::Simulation => SpeedModel::Simulation,
            ModelName::Formula => SpeedModel::Formula,
        }
    }
}

/// The image format of `paper`'s plots.
#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq, Debug)]
pub enum PlotFormat {
    /// Scalable vector graphics.
    Svg,
    /// A bitmap.
    Png,
}

impl PlotFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Svg => "svg",
            PlotFormat::Png => "png",
        }
    }
}

/// `--param`: a sweep parameter by name ([`SweepParameter::from_name`]).
fn sweep_parameter(name: &str) -> Result<SweepParameter, String> {
    SweepParameter::from_name(name).map_err(|e| e.to_string())
}

/// A `--size WxH` value: pixels (each 200 to 10000) or millimetres ([`plot::Size::parse`]).
pub fn parse_size(text: &str) -> Result<plot::Size, String> {
    plot::Size::parse(text)
}
