//! `rank`: the problem optimised for every material pair of the library and for the file's
//! own, fastest first.

use std::path::Path;

use stickslip::problem::SpeedModel;
use stickslip::rank::RankRow;
use stickslip::report::study::{
    ANSWER_COLUMNS, LEG_COLUMNS, answer_cells, leg_cells, status_cell, verdict_cell,
};
use stickslip::report::{self, plot};

use super::common::*;
use super::studies::Study;
use super::{Failure, Outputs, emit};

pub fn rank(
    path: &Path,
    (piezos, metals): (&[String], &[String]),
    study: &Study,
    out: &Outputs,
) -> Result<u8, Failure> {
    use stickslip::rank;
    let problem = load_with(path, &study.sim)?;
    let optimiser = optimiser(&problem, &study.model, SpeedModel::Simulation, &study.run)?;
    let validate = !study.model.no_validate;
    let count = |given: usize, library: usize| if given == 0 { library } else { given };
    let pairs = count(piezos.len(), stickslip::materials::piezos().len())
        * count(metals.len(), stickslip::materials::metals().len());
    let bar = progress_bar(pairs as u64 + 1, study.run.quiet, 1);
    let tick = || bar.inc(1);
    let rows = with_threads(study.run.threads, || {
        let request = rank::RankRequest {
            piezos,
            metals,
            optimiser: &optimiser,
            validate,
        };
        rank::rank_with_own(&problem, &request, &tick)
    })?
    .map_err(in_file(path))?;
    bar.finish_and_clear();
    if let Some(csv) = out.csv.as_deref() {
        save_csv(
            csv,
            rank_header(),
            rows.iter().enumerate().map(rank_row).collect(),
        )?;
    }
    if let Some(plot_out) = out.plot.as_deref() {
        let chart = rank_chart(&problem.name, optimiser.model(), &rows);
        plot::save_sized(plot_out, &[chart], out.size)?;
    }
    if out.json {
        let v = report::study::ranking_json(optimiser.model(), &rows);
        emit(&json_text(&stamped(&problem, path, v)));
    } else {
        emit(&rank_table(&problem.name, path, optimiser.model(), &rows));
    }
    Ok(verdict_exit(
        rows.iter().map(|r| &r.ranked.answer),
        "ranked optima",
        study.model.strict,
    ))
}

/// A pair's name in tables and plots; the file's own marked.
fn pair_name(row: &RankRow) -> String {
    let r = &row.ranked;
    let mark = if row.own { " (this file)" } else { "" };
    format!("{} / {}{mark}", r.piezo.name, r.metal.name)
}

/// `rank --plot`: each pair's speed as a bar, fastest at the top.
fn rank_chart(name: &str, model: SpeedModel, rows: &[RankRow]) -> plot::Chart {
    let n = rows.len();
    let bars = |own: bool| plot::Series {
        name: String::new(),
        points: rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.ranked.answer.solved() && r.own == own)
            .map(|(i, r)| (r.ranked.answer.speed() * 1e3, (n - 1 - i) as f64))
            .collect(),
        style: plot::Style::Bars,
    };
    plot::Chart {
        title: format!(
            "{name}: optimal speed by material pair ({} model)",
            model.name()
        ),
        x_label: "average speed (mm/s)".into(),
        y_label: String::new(),
        series: vec![bars(false), bars(true)],
        y_names: rows.iter().rev().map(pair_name).collect(),
        ..Default::default()
    }
}

fn rank_header() -> Vec<String> {
    let lead = [
        "rank",
        "piezo",
        "metal",
        "own",
        "status",
        "speed [m/s]",
        "mu_max [1]",
    ];
    lead.into_iter()
        .chain(LEG_COLUMNS)
        .chain(["active"])
        .chain(ANSWER_COLUMNS)
        .map(String::from)
        .collect()
}

fn rank_row((i, row): (usize, &RankRow)) -> Vec<String> {
    let r = &row.ranked;
    let a = &r.answer;
    let (d, q) = (&a.evaluation.design, &a.evaluation.performance);
    let mut cells = vec![
        (i + 1).to_string(),
        r.piezo.name.clone(),
        r.metal.name.clone(),
        row.own.to_string(),
        status_cell(a).to_string(),
    ];
    let figures = [a.speed(), q.mu_max].into_iter().chain(leg_cells(d));
    cells.extend(figures.map(|x| x.to_string()));
    cells.push(a.active.join(" "));
    cells.extend(answer_cells(a));
    cells
}

fn rank_table(name: &str, path: &Path, model: SpeedModel, rows: &[RankRow]) -> String {
    let mut s = format!(
        "{name} ({}): material pairs by optimal speed ({} model; * the file's own materials)\n",
        path.display(),
        model.name()
    );
    s.push_str(&format!(
        "  {:>3} {:<9} {:<18} {:>13} {:>13} {:>9} {:>10} {:>10} {:>10}  {:<20} {}\n",
        "#", "piezo", "metal", "speed", "formula", "mu_max", "h_p", "L", "f", "verdict", "active"
    ));
    for (i, row) in rows.iter().enumerate() {
        let r = &row.ranked;
        let a = &r.answer;
        let (d, q) = (&a.evaluation.design, &a.evaluation.performance);
        let speed = if a.solved() {
            report::si(a.speed(), "m/s")
        } else {
            "infeasible".to_string()
        };
        let piezo = format!("{}{}", if row.own { "*" } else { "" }, r.piezo.name);
        s.push_str(&format!(
            "  {:>3} {:<9} {:<18} {:>13} {:>13} {:>9.4} {:>10} {:>10} {:>10}  {:<20} {}\n",
            i + 1,
            piezo,
            r.metal.name,
            speed,
            report::si(q.speed, "m/s"),
            q.mu_max,
            report::si(d.piezo_thickness, "m"),
            report::si(d.leg_length, "m"),
            report::si(d.frequency, "Hz"),
            verdict_cell(a),
            a.active.join(" ")
        ));
    }
    s
}
