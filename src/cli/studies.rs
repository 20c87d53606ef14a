//! `pareto`, `rank` and `sweep`.

use std::path::Path;

use serde_json::json;

use stickslip::problem::SpeedModel;
use stickslip::report::study::{
    ANSWER_COLUMNS, LEG_COLUMNS, answer_cells, answer_json, leg_cells, status_cell, verdict_cell,
};
use stickslip::report::{self, plot};
use stickslip::study::Answer;

use super::common::*;
use super::{EXIT_INFEASIBLE, Failure, ModelArgs, Outputs, RunArgs, SimArgs, emit};

/// The options every study shares: the runs, the model, the simulation.
pub struct Study {
    pub run: RunArgs,
    pub model: ModelArgs,
    pub sim: SimArgs,
}

/// One row of a front: the target, the answer, the KKT residual (formula model).
struct FrontRow {
    tau: f64,
    answer: Answer,
    kkt: Option<f64>,
}

fn formula_row(p: &stickslip::pareto::FrontPoint) -> FrontRow {
    FrontRow {
        tau: p.tau,
        answer: Answer {
            model: SpeedModel::Formula,
            evaluation: p.evaluation.clone(),
            status: Some(p.status),
            active: Vec::new(),
            simulation: p.simulation.clone(),
        },
        kkt: Some(p.kkt_residual),
    }
}

pub fn pareto(
    path: &Path,
    points: usize,
    range: Option<&[f64]>,
    study: &Study,
    out: &Outputs,
) -> Result<u8, Failure> {
    use stickslip::pareto::{self, ParetoError, ParetoSettings};
    let problem = load_with(path, &study.sim)?;
    let settings = ParetoSettings {
        points,
        tolerance_range: range.map(|r| (r[0], r[1])),
        optimize: settings_of(&study.run)?,
    };
    settings.validate().map_err(flag_error)?;
    let walk = walk_settings(&study.run)?;
    let tolerance_range = settings.tolerance_range;
    let model = speed_model(&problem, &study.model, SpeedModel::Formula);
    let computed = with_threads(study.run.threads, || -> Result<_, ParetoError> {
        let spin = spinner(study.run.quiet, "formula front");
        let mut front = pareto::pareto(&problem, &settings)?;
        spin.finish_and_clear();
        if model == SpeedModel::Simulation {
            let w = stickslip::study::continuation(&walk);
            let bar = progress_bar(front.points.len() as u64, study.run.quiet, 1);
            let tick = || bar.inc(1);
            let (points, dropped) = pareto::simulated_front(&problem, &front, &w, &tick)?;
            bar.finish_and_clear();
            let rows: Vec<FrontRow> = points
                .into_iter()
                .map(|p| FrontRow {
                    tau: p.tau,
                    answer: p.answer,
                    kkt: None,
                })
                .collect();
            return Ok((rows, dropped, front));
        }
        if !study.model.no_validate {
            let spin = spinner(study.run.quiet, "simulating the front's points");
            pareto::validate(&problem, &mut front);
            spin.finish_and_clear();
        }
        let rows: Vec<FrontRow> = front.points.iter().map(formula_row).collect();
        Ok((rows, front.dropped, front))
    })?;
    let (rows, dropped, front) = match computed {
        Ok(c) => c,
        Err(e @ ParetoError::Infeasible(_)) => {
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(EXIT_INFEASIBLE);
        }
        Err(e) => return Err(in_file(path)(e)),
    };
    if let Some(note) = tolerance_note(tolerance_range, &front) {
        eprintln!("{note}");
    }
    if let Some(out) = out.csv.as_deref() {
        let mut header: Vec<String> = FRONT_COLUMNS.map(String::from).to_vec();
        header.extend(ANSWER_COLUMNS.map(String::from));
        save_csv(out, header, rows.iter().map(front_csv_row).collect())?;
    }
    if let Some(plot_out) = out.plot.as_deref() {
        plot::save_sized(
            plot_out,
            &[front_chart(&problem, model, &rows, &front)],
            out.size,
        )?;
    }
    let anchors = [
        formula_row(&front.fastest),
        formula_row(&front.most_tolerant),
    ];
    if out.json {
        let v = json!({
            "model": model.name(),
            "points": rows.iter().map(front_json).collect::<Vec<_>>(),
            "anchors": {"fastest": front_json(&anchors[0]), "most_tolerant": front_json(&anchors[1])},
            "dropped": dropped,
        });
        emit(&json_text(&stamped(&problem, path, v)));
    } else {
        emit(&front_table(
            &problem.name,
            path,
            model,
            &rows,
            dropped,
            &anchors,
        ));
    }
    Ok(verdict_exit(
        rows.iter().map(|r| &r.answer),
        "front points",
        study.model.strict,
    ))
}

/// A note for stderr when `--tolerance-range` reaches past what the designs span, and so
/// was narrowed to it.
fn tolerance_note(range: Option<(f64, f64)>, front: &stickslip::pareto::Front) -> Option<String> {
    let (a, b) = range?;
    let low = front.fastest.evaluation.performance.mu_max;
    let high = front.most_tolerant.evaluation.performance.mu_max;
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

const FRONT_COLUMNS: [&str; 20] = [
    "tau [1]",
    "speed [m/s]",
    "mu_max [1]",
    "piezo_thickness [m]",
    "metal_thickness [m]",
    "leg_length [m]",
    "leg_width [m]",
    "body_mass [kg]",
    "voltage [V]",
    "frequency [Hz]",
    "step_length [m]",
    "natural_frequency [Hz]",
    "frequency_ratio [1]",
    "zeta [1]",
    "alpha_f [1]",
    "theta [m/s]",
    "tip_deflection [m]",
    "total_mass [kg]",
    "leg_mass [kg]",
    "electric_field [V/m]",
];

fn front_csv_row(r: &FrontRow) -> Vec<String> {
    let (d, q) = (
        &r.answer.evaluation.design,
        &r.answer.evaluation.performance,
    );
    let mut row = record([
        r.tau,
        r.answer.speed(),
        q.mu_max,
        d.piezo_thickness,
        d.metal_thickness,
        d.leg_length,
        d.leg_width,
        d.body_mass,
        d.voltage,
        d.frequency,
        q.step_length,
        q.natural_frequency,
        q.frequency_ratio,
        q.zeta,
        q.alpha_f,
        q.theta,
        q.tip_deflection,
        q.total_mass,
        q.leg_mass,
        q.electric_field,
    ]);
    row.extend(answer_cells(&r.answer));
    row
}

fn front_json(r: &FrontRow) -> serde_json::Value {
    let mut j = answer_json(json!({"tau": r.tau}), &r.answer);
    if let Some(k) = r.kkt {
        j["kkt_residual"] = json!(k);
    }
    j
}

fn front_chart(
    problem: &stickslip::problem::Problem,
    model: SpeedModel,
    rows: &[FrontRow],
    front: &stickslip::pareto::Front,
) -> plot::Chart {
    let at = |r: &FrontRow| {
        (
            r.answer.evaluation.performance.mu_max,
            r.answer.speed() * 1e3,
        )
    };
    let mut series = vec![plot::Series {
        name: format!("Pareto front ({} model)", model.name()),
        points: rows.iter().map(at).collect(),
        style: plot::Style::LineAndMarkers,
    }];
    let not_walking: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| {
            r.answer
                .validation()
                .is_some_and(|v| v.verdict != stickslip::verdict::Verdict::Walks)
        })
        .map(at)
        .collect();
    if model == SpeedModel::Formula && !not_walking.is_empty() {
        series.push(plot::Series {
            name: "does not walk as the formula says (simulation)".into(),
            points: not_walking,
            style: plot::Style::Rings,
        });
    }
    let label = |p: &stickslip::pareto::FrontPoint, what: &str| {
        let d = &p.evaluation.design;
        (
            p.evaluation.performance.mu_max,
            p.evaluation.performance.speed * 1e3,
            format!(
                "{what}: h_p {}, L {}, f {}",
                report::si(d.piezo_thickness, "m"),
                report::si(d.leg_length, "m"),
                report::si(d.frequency, "Hz")
            ),
        )
    };
    let labels = if model == SpeedModel::Formula {
        vec![
            label(&front.fastest, "fastest"),
            label(&front.most_tolerant, "most tolerant"),
        ]
    } else {
        vec![]
    };
    // the floor's own mu: below it no design moves
    let top = rows
        .iter()
        .map(|r| r.answer.speed() * 1e3)
        .fold(front.fastest.evaluation.performance.speed * 1e3, f64::max);
    series.push(plot::Series {
        name: format!(
            "the floor's mu = {} (no motion at mu_max below it)",
            problem.friction
        ),
        points: vec![(problem.friction, 0.0), (problem.friction, top)],
        style: plot::Style::Line,
    });
    plot::Chart {
        title: format!("{}: speed against roughness tolerance", problem.name),
        x_label: "mu_max (roughness tolerance)".into(),
        y_label: "average speed (mm/s)".into(),
        series,
        labels,
        legend: plot::Legend::UpperRight,
        ..Default::default()
    }
}

fn front_table(
    name: &str,
    path: &Path,
    model: SpeedModel,
    rows: &[FrontRow],
    dropped: usize,
    anchors: &[FrontRow; 2],
) -> String {
    let mut s = format!(
        "{name} ({}): Pareto front ({} model), {} points ({dropped} dropped as dominated or unsolved)\n",
        path.display(),
        model.name(),
        rows.len(),
    );
    s.push_str(&format!(
        "  {:>10} {:>14} {:>14} {:>10} {:>12} {:>12} {:>12} {:>10}  {}\n",
        "tau", "speed", "formula", "mu_max", "h_p", "L", "f", "KKT", "verdict"
    ));
    for r in rows {
        let (d, q) = (
            &r.answer.evaluation.design,
            &r.answer.evaluation.performance,
        );
        s.push_str(&format!(
            "  {:>10.5} {:>14} {:>14} {:>10.5} {:>12} {:>12} {:>12} {:>10}  {}\n",
            r.tau,
            report::si(r.answer.speed(), "m/s"),
            report::si(q.speed, "m/s"),
            q.mu_max,
            report::si(d.piezo_thickness, "m"),
            report::si(d.leg_length, "m"),
            report::si(d.frequency, "Hz"),
            r.kkt.map_or("-".to_string(), |k| format!("{k:.1e}")),
            verdict_cell(&r.answer)
        ));
    }
    let [fast, tolerant] = anchors;
    s.push_str(&format!(
        "formula anchors: fastest {} at mu_max {:.5}; most tolerant {} at mu_max {:.5}\n",
        report::si(fast.answer.evaluation.performance.speed, "m/s"),
        fast.answer.evaluation.performance.mu_max,
        report::si(tolerant.answer.evaluation.performance.speed, "m/s"),
        tolerant.answer.evaluation.performance.mu_max
    ));
    s
}

/// A note for stderr when a whole-number parameter's steps are not the evenly spaced values
/// asked for (rounded, and repeats run once).
fn whole_number_note(
    name: &str,
    (from, to, steps): (f64, f64, usize),
    ran: &[f64],
) -> Option<String> {
    let whole = ran.iter().all(|v| v.fract() == 0.0);
    let spacing = if steps > 1 {
        (to - from) / (steps - 1) as f64
    } else {
        0.0
    };
    let even = ran.len() == steps && from.fract() == 0.0 && spacing.fract() == 0.0;
    (whole && !even).then(|| {
        let list: Vec<String> = ran.iter().map(|v| v.to_string()).collect();
        format!(
            "note: {name} takes whole numbers: {steps} steps from {from} to {to} ran at {} (rounded; repeats run once)",
            list.join(", ")
        )
    })
}

/// A sweep's error, blaming what caused it: a value out of range blames `--from` or `--to`;
/// a missing `[design]` suggests `--optimize`.
fn sweep_error(
    path: &Path,
    optimizing: bool,
    (from, to): (f64, f64),
    e: stickslip::sweep::SweepError,
) -> Failure {
    use stickslip::sweep::SweepError;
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
        SweepError::Problem(p) if p.key == "design" && !optimizing => in_file(path)(format!(
            "{p}: a sweep of the fixed design needs one; add --optimize to re-optimise at each value instead"
        )),
        e => in_file(path)(e),
    }
}

/// A parameter named as the file names it: any case, `-` for `_`, and a table's prefix
/// (`substrate.friction`, `design.voltage`) dropped.
fn param_key(name: &str) -> String {
    let key = name.trim().to_ascii_lowercase().replace('-', "_");
    match key.rsplit_once('.') {
        Some((_, k)) => k.to_string(),
        None => key,
    }
}

/// What `sweep` was asked for.
pub struct SweepRequest {
    pub param: String,
    pub from: String,
    pub to: String,
    pub steps: usize,
    pub optimize: bool,
}

pub fn sweep(path: &Path, req: &SweepRequest, study: &Study, out: &Outputs) -> Result<u8, Failure> {
    use stickslip::sweep::{self, SweepParameter};
    let problem = load_with(path, &study.sim)?;
    let param = SweepParameter::from_name(&param_key(&req.param)).map_err(Failure::input)?;
    let parse = |flag: &str, s: &str| {
        stickslip::units::parse_value(s, param.dimension())
            .map_err(|e| Failure::input(anyhow::anyhow!("{flag}: {e}")))
    };
    let (from, to) = (parse("--from", &req.from)?, parse("--to", &req.to)?);
    let values = sweep::values(param, from, to, req.steps);
    if let Some(note) = whole_number_note(param.name(), (from, to, req.steps), &values) {
        eprintln!("{note}");
    }
    let optimiser = optimiser(&problem, &study.model, SpeedModel::Simulation, &study.run)?;
    let bar = progress_bar(values.len() as u64, study.run.quiet, 1);
    let tick = || bar.inc(1);
    let points = with_threads(study.run.threads, || {
        sweep::sweep(
            &problem,
            param,
            &values,
            req.optimize.then_some(&optimiser),
            !study.model.no_validate,
            &tick,
        )
    })?
    .map_err(|e| sweep_error(path, req.optimize, (from, to), e))?;
    bar.finish_and_clear();
    let unit = param.dimension().si_unit();
    if let Some(out) = out.csv.as_deref() {
        let mut header = vec![format!("{} [{unit}]", param.name())];
        header.extend(sweep_columns().map(String::from));
        header.extend(ANSWER_COLUMNS.map(String::from));
        let changed = active_set_changes(&points);
        let rows = points.iter().zip(changed).map(sweep_row).collect();
        save_csv(out, header, rows)?;
    }
    let label = if req.optimize {
        format!("optimum ({} model)", optimiser.model().name())
    } else {
        "fixed design, formula speed".to_string()
    };
    if let Some(plot_out) = out.plot.as_deref() {
        let chart = sweep_chart(&problem.name, param.name(), &label, &points);
        plot::save_sized(plot_out, &[chart], out.size)?;
    }
    if out.json {
        let rows: Vec<serde_json::Value> = points
            .iter()
            .map(|p| answer_json(json!({"value": p.value}), &p.answer))
            .collect();
        let v = json!({"parameter": param.name(), "unit": unit, "optimize": req.optimize, "points": rows});
        emit(&json_text(&stamped(&problem, path, v)));
    } else {
        let title = format!(
            "{} ({}): sweep of {}, {label}",
            problem.name,
            path.display(),
            param.name()
        );
        emit(&sweep_table(
            &title,
            param.name(),
            unit,
            req.optimize,
            &points,
        ));
    }
    Ok(verdict_exit(
        points.iter().map(|p| &p.answer),
        "sweep steps",
        study.model.strict,
    ))
}

/// A sweep step's CSV headers after the parameter's own (the columns of `sweep_row`).
fn sweep_columns() -> impl Iterator<Item = &'static str> {
    let lead = [
        "status",
        "speed [m/s]",
        "mu_max [1]",
        "natural_frequency [Hz]",
        "frequency_ratio [1]",
    ];
    let tail = [
        "body_mass [kg]",
        "tip_deflection [m]",
        "electric_field [V/m]",
        "active",
        "active_set_changed",
        "violated",
        "model",
    ];
    lead.into_iter().chain(LEG_COLUMNS).chain(tail)
}

/// The constraints a step's design violates, by name.
fn violated(a: &Answer) -> Vec<&'static str> {
    a.evaluation
        .constraints
        .iter()
        .filter(|c| !c.satisfied)
        .map(|c| c.kind.name())
        .collect()
}

/// For each step, whether its active set differs from the step before (never the first;
/// always false for a fixed design, which has none).
fn active_set_changes(points: &[stickslip::sweep::SweepPoint]) -> Vec<bool> {
    let mut out = vec![false; points.len()];
    for (i, pair) in points.windows(2).enumerate() {
        out[i + 1] =
            pair[0].answer.status.is_some() && pair[0].answer.active != pair[1].answer.active;
    }
    out
}

fn sweep_row((p, changed): (&stickslip::sweep::SweepPoint, bool)) -> Vec<String> {
    let a = &p.answer;
    let (d, q) = (&a.evaluation.design, &a.evaluation.performance);
    let mut row = vec![p.value.to_string(), status_cell(a).to_string()];
    let figures = [a.speed(), q.mu_max, q.natural_frequency, q.frequency_ratio]
        .into_iter()
        .chain(leg_cells(d))
        .chain([d.body_mass, q.tip_deflection, q.electric_field]);
    row.extend(figures.map(|x| x.to_string()));
    row.push(a.active.join(" "));
    row.push(changed.to_string());
    row.push(violated(a).join(" "));
    row.push(a.model.name().to_string());
    row.extend(answer_cells(a));
    row
}

/// A sweep parameter in words, the unit its axis is drawn in, and that unit's size in SI.
fn param_words(param: &str) -> (&'static str, &'static str, f64) {
    match param {
        "friction" => ("floor friction coefficient mu", "", 1.0),
        "body_mass" => ("body mass", "g", 1e-3),
        "legs" => ("number of legs", "", 1.0),
        "modes" => ("cantilever modes simulated", "", 1.0),
        "damping_ratio" => ("modal damping ratio", "", 1.0),
        "max_voltage" => ("maximum voltage", "V", 1.0),
        "max_frequency" => ("maximum drive frequency", "Hz", 1.0),
        "max_leg_length" => ("maximum leg length", "mm", 1e-3),
        "piezo_thickness" => ("piezo thickness", "um", 1e-6),
        "metal_thickness" => ("metal thickness", "um", 1e-6),
        "leg_length" => ("leg length", "mm", 1e-3),
        "leg_width" => ("leg width", "mm", 1e-3),
        "voltage" => ("voltage amplitude", "V", 1.0),
        "frequency" => ("drive frequency", "Hz", 1.0),
        _ => ("", "", 1.0),
    }
}

fn sweep_chart(
    name: &str,
    param: &str,
    label: &str,
    points: &[stickslip::sweep::SweepPoint],
) -> plot::Chart {
    let (words, unit, size) = param_words(param);
    let words = if words.is_empty() { param } else { words };
    let x = |p: &stickslip::sweep::SweepPoint| p.value / size;
    let mut series = vec![plot::Series {
        name: label.to_string(),
        points: points
            .iter()
            .map(|p| (x(p), p.answer.speed() * 1e3))
            .collect(),
        style: plot::Style::LineAndMarkers,
    }];
    let simulated: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.answer.model == SpeedModel::Formula)
        .filter_map(|p| {
            p.answer
                .validation()
                .map(|v| (x(p), v.simulated_speed * 1e3))
        })
        .collect();
    if !simulated.is_empty() {
        series.push(plot::Series {
            name: "the same designs, simulated".into(),
            points: simulated,
            style: plot::Style::LineAndMarkers,
        });
    }
    let changes: Vec<(f64, f64)> = points
        .iter()
        .zip(active_set_changes(points))
        .filter(|(_, c)| *c)
        .map(|(p, _)| (x(p), p.answer.speed() * 1e3))
        .collect();
    if !changes.is_empty() {
        series.push(plot::Series {
            name: "the active set changes here".into(),
            points: changes,
            style: plot::Style::Rings,
        });
    }
    let violating: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| !violated(&p.answer).is_empty())
        .map(|p| (x(p), p.answer.speed() * 1e3))
        .collect();
    if !violating.is_empty() {
        series.push(plot::Series {
            name: "violates a constraint".into(),
            points: violating,
            style: plot::Style::Rings,
        });
    }
    let x_label = if unit.is_empty() {
        words.to_string()
    } else {
        format!("{words} ({unit})")
    };
    plot::Chart {
        title: format!("{name}: speed against {words}"),
        x_label,
        y_label: "average speed (mm/s)".into(),
        series,
        x_whole: matches!(param, "legs" | "modes"),
        ..Default::default()
    }
}

fn sweep_table(
    title: &str,
    param: &str,
    unit: &str,
    optimizing: bool,
    points: &[stickslip::sweep::SweepPoint],
) -> String {
    let mut s = format!("{title}\n");
    s.push_str(&format!(
        "  {:>14} {:>14} {:>14} {:>10} {:>12} {:>9}  {:<20} {}\n",
        param,
        "speed",
        "formula",
        "mu_max",
        "f0",
        "f/f0",
        "verdict",
        if optimizing {
            "status: active (* the active set changes)"
        } else {
            "violated constraints"
        }
    ));
    for (p, changed) in points.iter().zip(active_set_changes(points)) {
        let a = &p.answer;
        let q = &a.evaluation.performance;
        let v = if unit == "1" && p.value.fract() == 0.0 {
            format!("{}", p.value)
        } else if unit == "1" {
            format!("{:.5}", p.value)
        } else {
            report::si(p.value, unit)
        };
        let extra = match a.status {
            Some(st) => format!(
                "{}{}: {}",
                if changed { "* " } else { "" },
                report::optimum::status_name(st),
                a.active.join(" ")
            ),
            None => violated(a).join(" "),
        };
        let line = format!(
            "  {:>14} {:>14} {:>14} {:>10.5} {:>12} {:>9.3}  {:<20} {extra}",
            v,
            report::si(a.speed(), "m/s"),
            report::si(q.speed, "m/s"),
            q.mu_max,
            report::si(q.natural_frequency, "Hz"),
            q.frequency_ratio,
            verdict_cell(a),
        );
        s.push_str(line.trim_end());
        s.push('\n');
    }
    s
}
