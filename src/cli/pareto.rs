//! `pareto`: the front of speed against roughness tolerance.

use stickslip::pareto::{self, ParetoError, ParetoSettings, StudiedFront};
use stickslip::problem::SpeedModel;
use stickslip::report::{front, plot};

use super::args::ParetoArgs;
use super::common::*;
use super::paths;
use super::{EXIT_INFEASIBLE, Failure, emit};

pub fn pareto(a: &ParetoArgs) -> Result<u8, Failure> {
    let path = &a.problem;
    paths::outputs(&a.out)?;
    let problem = load_with(path, &a.sim)?;
    let settings = ParetoSettings {
        points: a.points as usize,
        tolerance_range: a.tolerance_range.as_deref().map(|r| (r[0], r[1])),
        optimize: settings_of(&a.run)?,
    };
    settings.validate().map_err(flag_error)?;
    let walk = walk_settings(&a.run)?;
    let model = speed_model(&problem, &a.model, SpeedModel::Formula);
    let validate = !a.model.no_verdict;
    let computed = with_threads(a.run.threads, || {
        let (bar, spin) = match model {
            SpeedModel::Simulation => (progress_bar(a.points, a.run.quiet, 1), None),
            SpeedModel::Formula => (
                indicatif::ProgressBar::hidden(),
                Some(spinner(a.run.quiet, "formula front")),
            ),
        };
        let tick = || bar.inc(1);
        let f = pareto::studied_front(&problem, &settings, (model, &walk, validate), &tick);
        bar.finish_and_clear();
        spin.inspect(|s| s.finish_and_clear());
        f
    })?;
    let f = match computed {
        Ok(f) => f,
        Err(e @ ParetoError::Infeasible(_)) => {
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(EXIT_INFEASIBLE);
        }
        Err(e) => return Err(in_file(path)(e)),
    };
    if let Some(note) = tolerance_note(settings.tolerance_range, &f) {
        eprintln!("{note}");
    }
    if let Some(csv) = a.out.csv.as_deref() {
        save_table(csv, &front::front_columns(), &f.rows)?;
    }
    if let Some(plot_out) = a.out.plot.as_deref() {
        plot::save_page(
            plot_out,
            &[front::front_chart(&problem, &f)],
            &a.out.look.page(),
        )?;
    }
    emit(&if a.out.json {
        json_text(&stamped(&problem, path, front::FrontDocument::of(&f)))
    } else {
        front::front_table(&format!("{} ({})", problem.name, path.display()), &f)
    });
    Ok(verdict_exit(f.rows.iter(), "front points", a.model.strict))
}

/// A note for stderr when `--tolerance-range` reaches past what the designs span, and so
/// was narrowed to it.
pub fn tolerance_note(range: Option<(f64, f64)>, f: &StudiedFront) -> Option<String> {
    let (a, b) = range?;
    let low = f.formula.fastest.evaluation.performance.mu_max;
    let high = f.formula.most_tolerant.evaluation.performance.mu_max;
    let mut why = Vec::new();
    if a < low {
        why.push(format!(
            "the fastest design already has mu_max {low:.5}, so a lower target changes nothing"
        ));
    }
    if b > high * (1.0 + 1e-6) {
        why.push(format!("no design reaches mu_max above {high:.5}"));
    }
    (!why.is_empty()).then(|| {
        format!(
            "note: --tolerance-range {a} {b} ran from {:.5} to {:.5}: {}",
            a.max(low),
            b.min(high),
            why.join("; ")
        )
    })
}
