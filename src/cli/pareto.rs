//! `pareto`: the front of speed against roughness tolerance.

use stickslip::pareto::{self, ParetoError, ParetoSettings};
use stickslip::problem::SpeedModel;
use stickslip::report::{front, plot};

use super::args::ParetoArgs;
use super::common::*;
use super::{EXIT_INFEASIBLE, Failure, emit};

pub fn pareto(a: &ParetoArgs) -> Result<u8, Failure> {
    let path = &a.problem;
    let problem = load_with(path, &a.sim)?;
    let settings = ParetoSettings {
        points: a.points as usize,
        tolerance_range: a.tolerance_range.as_deref().map(|r| (r[0], r[1])),
        optimize: settings_of(&a.run)?,
    };
    settings.validate().map_err(flag_error)?;
    let walk = walk_settings(&a.run)?;
    let model = speed_model(&problem, &a.model, SpeedModel::Formula);
    let validate = !a.model.no_validate;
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
    if let Some(note) = front::tolerance_note(settings.tolerance_range, &f) {
        eprintln!("{note}");
    }
    if let Some(csv) = a.out.csv.as_deref() {
        save_table(csv, &front::front_columns(), &f.rows)?;
    }
    if let Some(plot_out) = a.out.plot.as_deref() {
        plot::save_sized(plot_out, &[front::front_chart(&problem, &f)], a.out.size)?;
    }
    emit(&if a.out.json {
        json_text(&stamped(&problem, path, front::front_json(&f)))
    } else {
        front::front_table(&format!("{} ({})", problem.name, path.display()), &f)
    });
    let answers = f.rows.iter().map(|r| &r.answer);
    Ok(verdict_exit(answers, "front points", a.model.strict))
}
