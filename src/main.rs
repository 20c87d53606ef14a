//! The `stickslip` command line: a thin layer over the library.
//!
//! Exit codes: 0 ok, 1 a check failed, 2 bad input or usage, 3 infeasible problem,
//! 4 no start converged, 130 interrupted (Ctrl-C).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::main()
}
