//! `rank`: the problem optimised for every material pair of the library and for the file's
//! own, fastest first.

use stickslip::problem::SpeedModel;
use stickslip::rank::{self, RankRequest};
use stickslip::report::{plot, rank as report};

use super::args::RankArgs;
use super::common::*;
use super::paths;
use super::{Failure, emit};

pub fn rank(a: &RankArgs) -> Result<u8, Failure> {
    let path = &a.problem;
    paths::outputs(&a.out)?;
    let problem = load_with(path, &a.sim)?;
    let optimiser = optimiser(&problem, &a.model, SpeedModel::Simulation, &a.run)?;
    let request = RankRequest {
        piezos: &a.piezo,
        metals: &a.metal,
        optimiser: &optimiser,
        validate: !a.model.no_verdict,
    };
    let ranking = rank::Ranking::new(&request).map_err(in_file(path))?;
    let bar = progress_bar(ranking.steps() as u64, a.run.quiet, 1);
    let tick = || bar.inc(1);
    let rows =
        with_threads(a.run.threads, || ranking.run(&problem, &tick))?.map_err(in_file(path))?;
    bar.finish_and_clear();
    let model = optimiser.model();
    if let Some(csv) = a.out.csv.as_deref() {
        save_table(csv, &report::rank_columns(), &report::placed(&rows))?;
    }
    if let Some(plot_out) = a.out.plot.as_deref() {
        let chart = report::rank_chart(&problem.name, model, &rows);
        plot::save_page(plot_out, &[chart], &a.out.look.page())?;
    }
    emit(&if a.out.json {
        json_text(&stamped(
            &problem,
            path,
            report::RankingDocument::of(model, &rows),
        ))
    } else {
        report::rank_table(
            &format!("{} ({})", problem.name, path.display()),
            model,
            &rows,
        )
    });
    Ok(verdict_exit(rows.iter(), "ranked optima", a.model.strict))
}
