//! Subcommands, argument parsing and exit codes.

mod args;
mod check;
mod common;
mod evaluate;
mod init;
mod interrupt;
mod optimize;
mod pareto;
mod paths;
mod rank;
mod schema;
mod simulate;
mod sweep;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command};
pub use args::{ModelArgs, RunArgs, SimArgs};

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
/// Exit code: interrupted by Ctrl-C (SIGINT), as shells report a process it ended.
pub const EXIT_INTERRUPTED: u8 = 130;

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
    if let Some(run) = cli.command.run_args() {
        run.quiet = cli.quiet;
    }
    interrupt::install();
    let result = interrupt::run(|| run(&cli));
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("stickslip: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}

/// Runs the command `cli` names.
fn run(cli: &Cli) -> Result<u8, Failure> {
    match &cli.command {
        Command::Init(a) => init::init(a),
        Command::Materials(a) => evaluate::materials(a),
        Command::Evaluate(a) => evaluate::evaluate(a),
        Command::Optimize(a) => optimize::optimize(a),
        Command::Pareto(a) => pareto::pareto(a),
        Command::Rank(a) => rank::rank(a),
        Command::Simulate(a) => simulate::simulate(a, cli.quiet),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Check(a) => check::check(a),
        Command::Schema(a) => schema::schema(a),
        Command::Paper(a) => evaluate::paper(a),
    }
}
