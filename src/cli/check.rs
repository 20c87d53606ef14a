//! `check`: every problem of a folder re-optimised against its expected result (the work
//! is `stickslip::check`'s).

use stickslip::check;
use stickslip::problem::SpeedModel;

use super::args::CheckArgs;
use super::common::*;
use super::paths;
use super::{EXIT_CHECK_FAILED, EXIT_OK, Failure, emit};

pub fn check(a: &CheckArgs) -> Result<u8, Failure> {
    let (dir, run) = (&a.dir, &a.run);
    let bless = a.bless.as_ref();
    if bless.is_some() && dir.is_dir() {
        paths::folder("--bless", &dir.join("expected"))?;
    }
    let settings = check::CheckSettings {
        rtol: a.rtol,
        models: match a.model {
            Some(m) => vec![m.into()],
            None => vec![SpeedModel::Formula, SpeedModel::Simulation],
        },
        optimize: settings_of(run)?,
        walk: walk_settings(run)?,
        bless: bless.is_some(),
    };
    let only = bless.and_then(|b| b.as_deref());
    let files = check::problem_files(dir, only, &settings).map_err(check_failure)?;
    let problems = files
        .iter()
        .map(|f| load(f))
        .collect::<Result<Vec<_>, _>>()?;
    let bar = progress_bar(problems.len() as u64, run.quiet, 1);
    let tick = || bar.inc(1);
    let report = with_threads(run.threads, || {
        check::check(dir, &files, &problems, &settings, &tick)
    })?
    .map_err(check_failure)?;
    bar.finish_and_clear();
    emit(&if a.json {
        json_text(&report.json)
    } else {
        report.text
    });
    Ok(if report.failed {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    })
}

/// A check that could not run, its flags named as on the command line.
fn check_failure(e: check::CheckError) -> Failure {
    use check::CheckError;
    let text = match &e {
        CheckError::Rtol(_) => format!("--{e}"),
        CheckError::NoSuchProblem { .. } => format!("--bless {e}"),
        _ => e.to_string(),
    };
    Failure::input(anyhow::anyhow!(text))
}
