//! `sweep`: the fixed design, or the optimum, as one parameter moves.

use stickslip::problem::SpeedModel;
use stickslip::report::{plot, sweep as report};
use stickslip::sweep::{self, SweepError};
use stickslip::units::parse_value;

use super::args::SweepArgs;
use super::common::*;
use super::paths;
use super::{Failure, emit};

pub fn sweep(a: &SweepArgs) -> Result<u8, Failure> {
    let (path, param) = (&a.problem, a.param);
    paths::outputs(&a.out)?;
    let problem = load_with(path, &a.sim)?;
    let parse = |flag: &str, s: &str| {
        parse_value(s, param.dimension())
            .map_err(|e| Failure::input(anyhow::anyhow!("{flag}: {e}")))
    };
    let (from, to) = (parse("--from", &a.from)?, parse("--to", &a.to)?);
    let steps = a.steps as usize;
    let values = sweep::values(param, from, to, steps);
    if let Some(note) = report::whole_number_note(param, (from, to, steps), &values) {
        eprintln!("{note}");
    }
    let optimiser = optimiser(&problem, &a.model, SpeedModel::Simulation, &a.run)?;
    let optimising = a.optimize.then_some(&optimiser);
    let validate = !a.model.no_verdict;
    let study = sweep::Sweep::new(&problem, param, &values, optimising, validate)
        .map_err(|e| sweep_error(a, (from, to), e))?;
    let bar = progress_bar(study.steps() as u64, a.run.quiet, 1);
    let tick = || bar.inc(1);
    let points = with_threads(a.run.threads, || study.run(&tick))?
        .map_err(|e| sweep_error(a, (from, to), e))?;
    bar.finish_and_clear();
    let rows = report::sweep_rows(&points);
    if let Some(csv) = a.out.csv.as_deref() {
        save_table(csv, &report::sweep_columns(param), &rows)?;
    }
    let label = if a.optimize {
        format!("optimum ({} model)", optimiser.model().name())
    } else {
        "fixed design, formula speed".to_string()
    };
    if let Some(plot_out) = a.out.plot.as_deref() {
        let chart = report::sweep_chart(&problem.name, param, &label, &rows);
        plot::save_page(plot_out, &[chart], &a.out.look.page())?;
    }
    emit(&if a.out.json {
        let v = report::SweepDocument::of(param, a.optimize, &points);
        json_text(&stamped(&problem, path, v))
    } else {
        let title = format!(
            "{} ({}): sweep of {}, {label}",
            problem.name,
            path.display(),
            param.name()
        );
        report::sweep_table(&title, param, a.optimize, &rows)
    });
    Ok(verdict_exit(points.iter(), "sweep steps", a.model.strict))
}

/// A sweep's error, blaming what caused it: a value out of range blames `--from` or `--to`;
/// a missing `[design]` suggests `--optimize`.
fn sweep_error(a: &SweepArgs, (from, to): (f64, f64), e: SweepError) -> Failure {
    match e {
        SweepError::Value { value, .. } => {
            let flag = if value == from {
                "--from"
            } else if value == to {
                "--to"
            } else {
                "--from/--to"
            };
            Failure::input(anyhow::anyhow!("{flag}: {e}"))
        }
        SweepError::Problem(p) if p.key == "design" && !a.optimize => in_file(&a.problem)(format!(
            "{p}: a sweep of the fixed design needs one; add --optimize to re-optimise at each value instead"
        )),
        e => in_file(&a.problem)(e),
    }
}
