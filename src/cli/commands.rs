//! The subcommands' bodies.

use std::path::Path;

use anyhow::Context;
use serde_json::json;

use stickslip::evaluate::Evaluation;
use stickslip::materials;
use stickslip::paper;
use stickslip::problem::Problem;
use stickslip::report::{self, plot};

use stickslip::optimize::{self, OptimizeSettings, Status};

use super::{
    EXIT_CHECK_FAILED, EXIT_INFEASIBLE, EXIT_NOT_CONVERGED, EXIT_OK, Failure, RunArgs, SimArgs,
    emit,
};

fn json_text(v: &serde_json::Value) -> String {
    let mut s =
        serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

pub fn materials(as_json: bool) -> Result<u8, Failure> {
    let piezos = materials::piezos();
    let metals = materials::metals();
    if as_json {
        emit(&json_text(&json!({ "piezos": piezos, "metals": metals })));
        return Ok(EXIT_OK);
    }
    let mut s = String::from("piezo ceramics\n");
    s.push_str(&format!(
        "  {:<10} {:>10} {:>8} {:>12} {:>10}  {}\n",
        "name", "Y11E GPa", "kg/m^3", "d31 pm/V", "max V/um", "source"
    ));
    for p in &piezos {
        s.push_str(&format!(
            "  {:<10} {:>10.1} {:>8.0} {:>12.0} {:>10.2}  {}\n",
            p.name,
            p.youngs_modulus / 1e9,
            p.density,
            p.d31 / 1e-12,
            p.max_field / 1e6,
            p.source
        ));
    }
    s.push_str("\nleg metals\n");
    s.push_str(&format!(
        "  {:<18} {:>8} {:>8}  {}\n",
        "name", "E GPa", "kg/m^3", "source"
    ));
    for m in &metals {
        s.push_str(&format!(
            "  {:<18} {:>8.1} {:>8.0}  {}\n",
            m.name,
            m.youngs_modulus / 1e9,
            m.density,
            m.source
        ));
    }
    emit(&s);
    Ok(EXIT_OK)
}

pub fn load(path: &Path) -> Result<Problem, Failure> {
    Problem::from_file(path).map_err(Failure::input)
}

pub fn evaluate(path: &Path, as_json: bool, strict: bool) -> Result<u8, Failure> {
    let problem = load(path)?;
    let design = problem
        .require_design()
        .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))?;
    let e = Evaluation::new(&problem, design);
    if as_json {
        emit(&json_text(&report::evaluation_json(&e)));
    } else {
        emit(&report::evaluation_table(
            &e,
            &format!("{} ({})", problem.name, path.display()),
        ));
    }
    Ok(if strict && !e.feasible() {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    })
}

pub fn paper(out: &Path, format: &str, points: usize) -> Result<u8, Failure> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut csv3 = csv::Writer::from_writer(Vec::new());
    csv3.write_record(["zeta", "alpha_f_mu_max"])?;
    for (z, y) in paper::figure3(points) {
        csv3.write_record([z.to_string(), y.to_string()])?;
    }
    let fig4 = paper::figure4(points);
    let mut csv4 = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["zeta".to_string()];
    header.extend(
        fig4.iter()
            .map(|(am, _)| format!("v_over_theta_at_alpha_f_mu_{am:.4}")),
    );
    csv4.write_record(&header)?;
    for i in 0..points {
        let mut row = vec![fig4[0].1[i].0.to_string()];
        row.extend(fig4.iter().map(|(_, pts)| pts[i].1.to_string()));
        csv4.write_record(&row)?;
    }
    let files = [
        ("fig3.csv", csv3.into_inner().context("csv")?),
        ("fig4.csv", csv4.into_inner().context("csv")?),
    ];
    for (name, bytes) in files {
        let p = out.join(name);
        report::write_atomic(&p, &bytes)
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    plot::save(
        &out.join(format!("fig3.{format}")),
        &[paper::figure3_chart(points)],
    )?;
    plot::save(
        &out.join(format!("fig4.{format}")),
        &[paper::figure4_chart(points)],
    )?;
    emit(&format!(
        "wrote {0}/fig3.csv, {0}/fig4.csv, {0}/fig3.{1}, {0}/fig4.{1}\n",
        out.display(),
        format
    ));
    Ok(EXIT_OK)
}

/// A rayon pool of the requested size, so results can be compared across thread counts.
pub fn with_threads<T: Send>(
    threads: Option<u64>,
    job: impl FnOnce() -> T + Send,
) -> Result<T, Failure> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        builder = builder.num_threads(t as usize);
    }
    let pool = builder.build().context("cannot start worker threads")?;
    Ok(pool.install(job))
}

/// A progress bar on stderr when it is a terminal and the run is long enough to need one.
pub fn progress_bar(total: u64, quiet: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if quiet || !std::io::stderr().is_terminal() || total < 64 {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} starts {elapsed}")
    {
        bar.set_style(style);
    }
    bar
}

pub fn settings(run: &RunArgs) -> OptimizeSettings {
    OptimizeSettings::default()
        .with_starts(run.starts as usize)
        .with_seed(run.seed)
}

pub fn optimize(
    path: &Path,
    run: &RunArgs,
    as_json: bool,
    out: Option<&Path>,
    validate: Option<&SimArgs>,
) -> Result<u8, Failure> {
    let problem = load(path)?;
    let bar = progress_bar(run.starts, run.quiet);
    let tick = || bar.inc(1);
    let optimum = with_threads(run.threads, || {
        optimize::optimize(&problem, &settings(run), &tick)
    })?
    .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))?;
    bar.finish_and_clear();
    let mut json = report::optimum::optimum_json(&optimum);
    let mut validation_text = String::new();
    if let (Some(sim), Status::Optimal | Status::NotConverged) = (validate, optimum.status) {
        let settings = simulation_settings(&problem, sim)?;
        let design = design_of(&optimum.evaluation.design);
        let r = stickslip::simulate::report::simulate(&problem, &design, &settings, None)
            .map_err(|e| Failure::input(anyhow::anyhow!("simulation of the optimum: {e}")))?;
        json["validation"] = serde_json::to_value(&r).context("json")?;
        validation_text = simulation_table(&r);
    }
    if let Some(out) = out {
        report::write_atomic(out, json_text(&json).as_bytes())
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if as_json {
        emit(&json_text(&json));
    } else {
        emit(&report::optimum::optimum_table(
            &optimum,
            &format!("{} ({})", problem.name, path.display()),
        ));
        if !validation_text.is_empty() {
            emit(&format!(
                "\ntime-domain check of the optimum\n{validation_text}"
            ));
        }
    }
    Ok(match optimum.status {
        Status::Optimal => EXIT_OK,
        Status::Infeasible => EXIT_INFEASIBLE,
        Status::NotConverged => EXIT_NOT_CONVERGED,
    })
}

pub fn check(
    dir: &Path,
    bless: bool,
    rtol: f64,
    run: &RunArgs,
    as_json: bool,
) -> Result<u8, Failure> {
    use rayon::prelude::*;
    use stickslip::check::{self, Expected};
    if !(rtol.is_finite() && rtol >= 0.0) {
        return Err(Failure::input(anyhow::anyhow!(
            "--rtol must be a non-negative number, got {rtol}"
        )));
    }
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Failure::input(anyhow::anyhow!(
            "no problem files (*.toml) in {}",
            dir.display()
        )));
    }
    let problems = files
        .iter()
        .map(|f| load(f))
        .collect::<Result<Vec<_>, _>>()?;
    let settings = settings(run);
    let optima = with_threads(run.threads, || {
        problems
            .par_iter()
            .map(|p| optimize::optimize(p, &settings, &|| {}))
            .collect::<Vec<_>>()
    })?;
    let expected_dir = dir.join("expected");
    let mut failed = false;
    let mut rows = Vec::new();
    let mut text = String::new();
    for ((file, problem), optimum) in files.iter().zip(&problems).zip(optima) {
        let optimum =
            optimum.map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", file.display())))?;
        let stem = file
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let now = Expected::of(&problem.name, &optimum);
        let path = expected_dir.join(format!("{stem}.json"));
        if bless {
            if Expected::solved(&optimum) {
                std::fs::create_dir_all(&expected_dir)
                    .with_context(|| format!("cannot create {}", expected_dir.display()))?;
                let body = serde_json::to_string_pretty(&now).context("json")? + "\n";
                report::write_atomic(&path, body.as_bytes())
                    .with_context(|| format!("cannot write {}", path.display()))?;
                text.push_str(&format!("blessed {}\n", path.display()));
                rows.push(json!({"problem": stem, "result": "blessed"}));
            } else {
                failed = true;
                text.push_str(&format!("NOT blessed {stem}: status {}\n", now.status));
                rows.push(json!({"problem": stem, "result": "not_blessed", "status": now.status}));
            }
            continue;
        }
        let old: Option<Expected> = std::fs::read_to_string(&path)
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok());
        match old {
            None => {
                failed = true;
                text.push_str(&format!(
                    "{stem}: no expected result ({}); run `stickslip check --bless` on purpose\n",
                    path.display()
                ));
                rows.push(json!({"problem": stem, "result": "missing_expected"}));
            }
            Some(old) => {
                let changes = check::compare(&old, &now, rtol);
                if changes.is_empty() {
                    text.push_str(&format!(
                        "{stem}: ok (speed {}, within rtol {rtol:e})\n",
                        report::si(now.speed, "m/s")
                    ));
                    rows.push(json!({"problem": stem, "result": "ok"}));
                } else {
                    failed = true;
                    text.push_str(&format!(
                        "{stem}: MOVED\n  {:<18} {:>20} {:>20} {:>12}\n",
                        "quantity", "old", "new", "rel. change"
                    ));
                    for c in &changes {
                        let r = c
                            .relative_change
                            .map_or("-".to_string(), |r| format!("{r:.3e}"));
                        text.push_str(&format!(
                            "  {:<18} {:>20} {:>20} {:>12}\n",
                            c.quantity, c.old, c.new, r
                        ));
                    }
                    rows.push(json!({"problem": stem, "result": "moved", "changes": changes}));
                }
            }
        }
    }
    if as_json {
        emit(&json_text(
            &json!({"passed": !failed, "rtol": rtol, "problems": rows}),
        ));
    } else {
        emit(&text);
    }
    Ok(if failed { EXIT_CHECK_FAILED } else { EXIT_OK })
}

pub fn pareto(
    path: &Path,
    points: usize,
    range: Option<&[f64]>,
    run: &RunArgs,
    as_json: bool,
    csv_out: Option<&Path>,
    plot_out: Option<&Path>,
) -> Result<u8, Failure> {
    use stickslip::pareto::{self, ParetoError, ParetoSettings};
    let problem = load(path)?;
    let tolerance_range = match range {
        Some([a, b]) if a.is_finite() && b.is_finite() && *a > 0.0 && a <= b => Some((*a, *b)),
        Some(r) => {
            return Err(Failure::input(anyhow::anyhow!(
                "--tolerance-range needs 0 < A <= B, got {r:?}"
            )));
        }
        None => None,
    };
    let settings = ParetoSettings {
        points,
        tolerance_range,
        optimize: settings(run),
    };
    let front = match with_threads(run.threads, || pareto::pareto(&problem, &settings))? {
        Ok(f) => f,
        Err(ParetoError::Problem(e)) => {
            return Err(Failure::input(anyhow::anyhow!("{}: {e}", path.display())));
        }
        Err(e @ ParetoError::Infeasible(_)) => {
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(EXIT_INFEASIBLE);
        }
        Err(e) => return Err(Failure::input(anyhow::anyhow!("{}: {e}", path.display()))),
    };
    if let Some(out) = csv_out {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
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
        ])?;
        for p in &front.points {
            let (d, q) = (&p.evaluation.design, &p.evaluation.performance);
            let row = [
                p.tau,
                q.speed,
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
            ];
            w.write_record(row.iter().map(|x| x.to_string()))?;
        }
        let bytes = w.into_inner().context("csv")?;
        report::write_atomic(out, &bytes)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if let Some(out) = plot_out {
        let series = plot::Series {
            name: "Pareto front".into(),
            points: front
                .points
                .iter()
                .map(|p| {
                    (
                        p.evaluation.performance.mu_max,
                        p.evaluation.performance.speed * 1e3,
                    )
                })
                .collect(),
            markers: true,
        };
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
        let chart = plot::Chart {
            title: format!("{}: speed against roughness tolerance", problem.name),
            x_label: "mu_max (roughness tolerance)".into(),
            y_label: "average speed (mm/s)".into(),
            series: vec![series],
            labels: vec![
                label(&front.fastest, "fastest"),
                label(&front.most_tolerant, "most tolerant"),
            ],
        };
        plot::save(out, &[chart])?;
    }
    if as_json {
        let v = json!({
            "points": front.points.iter().map(|p| p.report()).collect::<Vec<_>>(),
            "anchors": {"fastest": front.fastest.report(), "most_tolerant": front.most_tolerant.report()},
            "dropped": front.dropped,
        });
        emit(&json_text(&v));
    } else {
        let mut s = format!(
            "{} ({}): Pareto front, {} points ({} dropped as dominated or unsolved)\n",
            problem.name,
            path.display(),
            front.points.len(),
            front.dropped
        );
        s.push_str(&format!(
            "  {:>10} {:>14} {:>10} {:>12} {:>12} {:>12} {:>10}\n",
            "tau", "speed", "mu_max", "h_p", "L", "f", "KKT"
        ));
        for p in &front.points {
            let (d, q) = (&p.evaluation.design, &p.evaluation.performance);
            s.push_str(&format!(
                "  {:>10.5} {:>14} {:>10.5} {:>12} {:>12} {:>12} {:>10.1e}\n",
                p.tau,
                report::si(q.speed, "m/s"),
                q.mu_max,
                report::si(d.piezo_thickness, "m"),
                report::si(d.leg_length, "m"),
                report::si(d.frequency, "Hz"),
                p.kkt_residual
            ));
        }
        s.push_str(&format!(
            "anchors: fastest {} at mu_max {:.5}; most tolerant {} at mu_max {:.5}\n",
            report::si(front.fastest.evaluation.performance.speed, "m/s"),
            front.fastest.evaluation.performance.mu_max,
            report::si(front.most_tolerant.evaluation.performance.speed, "m/s"),
            front.most_tolerant.evaluation.performance.mu_max
        ));
        emit(&s);
    }
    Ok(EXIT_OK)
}

pub fn rank(
    path: &Path,
    piezos: &[String],
    metals: &[String],
    run: &RunArgs,
    as_json: bool,
    csv_out: Option<&Path>,
) -> Result<u8, Failure> {
    use stickslip::rank;
    let problem = load(path)?;
    let ranked = with_threads(run.threads, || {
        rank::rank(&problem, piezos, metals, &settings(run))
    })?
    .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))?;
    let active = |o: &stickslip::optimize::Optimum| {
        let mut a: Vec<String> = o
            .certificate
            .constraints
            .iter()
            .filter(|c| c.active)
            .map(|c| c.kind.name().to_string())
            .collect();
        a.extend(
            o.certificate
                .bounds
                .iter()
                .filter(|b| b.active.is_some())
                .map(|b| b.variable.key().to_string()),
        );
        a
    };
    let rows: Vec<serde_json::Value> = ranked
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let (d, q) = (
                &r.optimum.evaluation.design,
                &r.optimum.evaluation.performance,
            );
            json!({
                "rank": i + 1, "piezo": r.piezo.name, "metal": r.metal.name,
                "status": report::optimum::status_name(r.optimum.status),
                "speed": q.speed, "mu_max": q.mu_max, "design": d, "performance": q,
                "active": active(&r.optimum),
            })
        })
        .collect();
    if let Some(out) = csv_out {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "rank",
            "piezo",
            "metal",
            "status",
            "speed [m/s]",
            "mu_max [1]",
            "piezo_thickness [m]",
            "metal_thickness [m]",
            "leg_length [m]",
            "leg_width [m]",
            "voltage [V]",
            "frequency [Hz]",
            "active",
        ])?;
        for (i, r) in ranked.iter().enumerate() {
            let (d, q) = (
                &r.optimum.evaluation.design,
                &r.optimum.evaluation.performance,
            );
            w.write_record([
                (i + 1).to_string(),
                r.piezo.name.clone(),
                r.metal.name.clone(),
                report::optimum::status_name(r.optimum.status).to_string(),
                q.speed.to_string(),
                q.mu_max.to_string(),
                d.piezo_thickness.to_string(),
                d.metal_thickness.to_string(),
                d.leg_length.to_string(),
                d.leg_width.to_string(),
                d.voltage.to_string(),
                d.frequency.to_string(),
                active(&r.optimum).join(" "),
            ])?;
        }
        let bytes = w.into_inner().context("csv")?;
        report::write_atomic(out, &bytes)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if as_json {
        emit(&json_text(&json!({ "ranking": rows })));
    } else {
        let mut s = format!(
            "{} ({}): material pairs by optimal speed\n",
            problem.name,
            path.display()
        );
        s.push_str(&format!(
            "  {:>3} {:<8} {:<18} {:>13} {:>9} {:>10} {:>10} {:>10}  {}\n",
            "#", "piezo", "metal", "speed", "mu_max", "h_p", "L", "f", "active"
        ));
        for (i, r) in ranked.iter().enumerate() {
            let (d, q) = (
                &r.optimum.evaluation.design,
                &r.optimum.evaluation.performance,
            );
            let speed = if r.optimum.status == stickslip::optimize::Status::Infeasible {
                "infeasible".to_string()
            } else {
                report::si(q.speed, "m/s")
            };
            s.push_str(&format!(
                "  {:>3} {:<8} {:<18} {:>13} {:>9.4} {:>10} {:>10} {:>10}  {}\n",
                i + 1,
                r.piezo.name,
                r.metal.name,
                speed,
                q.mu_max,
                report::si(d.piezo_thickness, "m"),
                report::si(d.leg_length, "m"),
                report::si(d.frequency, "Hz"),
                active(&r.optimum).join(" ")
            ));
        }
        emit(&s);
    }
    Ok(EXIT_OK)
}

fn design_of(d: &stickslip::evaluate::DesignReport) -> stickslip::model::Design<f64> {
    stickslip::model::Design {
        piezo_thickness: d.piezo_thickness,
        metal_thickness: d.metal_thickness,
        leg_length: d.leg_length,
        leg_width: d.leg_width,
        voltage: d.voltage,
        frequency: d.frequency,
        body_mass: d.body_mass,
    }
}

/// The problem's `[simulation]` with the command line's overrides, checked.
pub fn simulation_settings(
    problem: &Problem,
    a: &SimArgs,
) -> Result<stickslip::simulate::SimulationSettings, Failure> {
    let mut s = stickslip::simulate::SimulationSettings::from_problem(&problem.simulation);
    let bad = |flag: &str, v: f64, rule: &str| {
        Failure::input(anyhow::anyhow!("{flag} must be {rule}, got {v}"))
    };
    if let Some(m) = a.modes {
        s.modes = m as usize;
    }
    if let Some(x) = a.damping {
        if !(0.0..1.0).contains(&x) {
            return Err(bad("--damping", x, "in [0, 1)"));
        }
        s.damping_ratio = x;
    }
    if let Some(x) = a.static_friction {
        if !(x > 0.0 && x < 10.0) {
            return Err(bad("--static-friction", x, "in (0, 10)"));
        }
        s.static_friction = x;
        if a.kinetic_friction.is_none() {
            s.kinetic_friction = s.kinetic_friction.min(x);
        }
    }
    if let Some(x) = a.kinetic_friction {
        if !(x > 0.0 && x < 10.0) {
            return Err(bad("--kinetic-friction", x, "in (0, 10)"));
        }
        s.kinetic_friction = x;
    }
    if s.kinetic_friction > s.static_friction {
        return Err(bad(
            "--kinetic-friction",
            s.kinetic_friction,
            "at most the static friction",
        ));
    }
    if let Some(c) = a.cycles {
        s.cycles = c as usize;
    }
    if let Some(x) = a.settle {
        if !(x > 0.0 && x < 1.0) {
            return Err(bad("--settle", x, "in (0, 1)"));
        }
        s.settle = x;
    }
    Ok(s)
}

fn simulation_table(r: &stickslip::simulate::report::SimulationReport) -> String {
    let (s, a) = (&r.simulated, &r.analytic);
    let mut t = format!(
        "{} modes, {} periods from rest: {}\n",
        r.modes,
        r.periods,
        if r.settled {
            format!(
                "settled (spread of the last {} steps {:.1e} of the mean)",
                r.averaged_periods,
                s.step_spread / s.step_length.abs().max(1e-300)
            )
        } else {
            format!(
                "NOT settled: the last {} steps have mean {} and spread {}",
                r.averaged_periods,
                report::si(s.step_length, "m"),
                report::si(s.step_spread, "m")
            )
        }
    );
    t.push_str(&format!(
        "  {:<26} {:>14} {:>14}\n",
        "", "simulated", "formula"
    ));
    t.push_str(&format!(
        "  {:<26} {:>14} {:>14}\n",
        "average speed",
        report::si(s.speed, "m/s"),
        report::si(a.speed, "m/s")
    ));
    t.push_str(&format!(
        "  {:<26} {:>14} {:>14}\n",
        "step length",
        report::si(s.step_length, "m"),
        report::si(a.step_length, "m")
    ));
    t.push_str(&format!(
        "  {:<26} {:>14} {:>14}\n",
        "fundamental (stick) / f0",
        report::si(s.stick_fundamental, "Hz"),
        report::si(a.natural_frequency, "Hz")
    ));
    t.push_str(&format!(
        "  {:<26} {:>14}\n",
        "step spread",
        report::si(s.step_spread, "m")
    ));
    t.push_str(&format!(
        "  {:<26} {:>14.4}\n",
        "slip fraction", s.slip_fraction
    ));
    t.push_str(&format!(
        "  {:<26} {:>14}\n",
        "peak friction",
        report::si(s.peak_friction, "N")
    ));
    t.push_str(&format!(
        "  relative difference of speed (simulated - formula)/formula: {:+.2}%\n",
        100.0 * r.relative_difference
    ));
    t
}

pub fn simulate(
    path: &Path,
    sim: &SimArgs,
    scan: Option<&[String]>,
    threads: Option<u64>,
    as_json: bool,
    csv_out: Option<&Path>,
    plot_out: Option<&Path>,
) -> Result<u8, Failure> {
    use stickslip::simulate::report;
    use stickslip::units::{Dimension, parse_quantity};
    let problem = load(path)?;
    let design = *problem
        .require_design()
        .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))?;
    let settings = simulation_settings(&problem, sim)?;
    let sim_err = |e: stickslip::simulate::SimulationError| {
        Failure::input(anyhow::anyhow!("{}: {e}", path.display()))
    };
    if let Some(scan) = scan {
        let freq = |s: &str| -> Result<f64, Failure> {
            let f = parse_quantity(s, Dimension::FREQUENCY)
                .map_err(|e| Failure::input(anyhow::anyhow!("--frequency-scan: {e}")))?;
            if f > 0.0 {
                Ok(f)
            } else {
                Err(Failure::input(anyhow::anyhow!(
                    "--frequency-scan: frequencies must be positive, got {s}"
                )))
            }
        };
        let (low, high) = (freq(&scan[0])?, freq(&scan[1])?);
        let count: usize = scan[2]
            .parse()
            .ok()
            .filter(|&n: &usize| (1..=10_000).contains(&n))
            .ok_or_else(|| {
                Failure::input(anyhow::anyhow!(
                    "--frequency-scan: N must be a whole number from 1 to 10000, got {}",
                    scan[2]
                ))
            })?;
        if low > high {
            return Err(Failure::input(anyhow::anyhow!(
                "--frequency-scan: A = {low} Hz exceeds B = {high} Hz"
            )));
        }
        let result = with_threads(threads, || {
            report::frequency_scan(&problem, &design, &settings, low, high, count)
        })?
        .map_err(sim_err)?;
        if let Some(out) = csv_out {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record([
                "frequency [Hz]",
                "simulated_speed [m/s]",
                "analytic_speed [m/s]",
                "settled",
            ])?;
            for p in &result.points {
                w.write_record([
                    p.frequency.to_string(),
                    p.simulated_speed.to_string(),
                    p.analytic_speed.to_string(),
                    p.settled.to_string(),
                ])?;
            }
            let bytes = w.into_inner().context("csv")?;
            stickslip::report::write_atomic(out, &bytes)
                .with_context(|| format!("cannot write {}", out.display()))?;
        }
        if let Some(out) = plot_out {
            let chart = plot::Chart {
                title: format!("{}: speed against drive frequency", problem.name),
                x_label: "drive frequency (Hz)".into(),
                y_label: "average speed (mm/s)".into(),
                series: vec![
                    plot::Series {
                        name: format!("simulated, {} modes", settings.modes),
                        points: result
                            .points
                            .iter()
                            .map(|p| (p.frequency, p.simulated_speed * 1e3))
                            .collect(),
                        markers: true,
                    },
                    plot::Series {
                        name: "formula (eqs. 39-42)".into(),
                        points: result
                            .points
                            .iter()
                            .map(|p| (p.frequency, p.analytic_speed * 1e3))
                            .collect(),
                        markers: false,
                    },
                ],
                labels: vec![],
            };
            plot::save(out, &[chart])?;
        }
        if as_json {
            emit(&json_text(&serde_json::to_value(&result).context("json")?));
        } else {
            let mut t = format!(
                "{} ({}): frequency scan, {} modes\n  {:>12} {:>14} {:>14} {:>9} {:>8}\n",
                problem.name,
                path.display(),
                settings.modes,
                "frequency",
                "simulated",
                "formula",
                "diff",
                "settled"
            );
            for p in &result.points {
                t.push_str(&format!(
                    "  {:>12} {:>14} {:>14} {:>+8.1}% {:>8}\n",
                    stickslip::report::si(p.frequency, "Hz"),
                    stickslip::report::si(p.simulated_speed, "m/s"),
                    stickslip::report::si(p.analytic_speed, "m/s"),
                    100.0 * (p.simulated_speed - p.analytic_speed) / p.analytic_speed,
                    p.settled
                ));
            }
            t.push_str(&format!(
                "simulated speed peaks at {}\n",
                stickslip::report::si(result.peak_frequency, "Hz")
            ));
            t.push_str(&match result.agreement_ceiling {
                Some(f) => format!(
                    "the formula agrees within 10% at every scanned frequency up to {}\n",
                    stickslip::report::si(f, "Hz")
                ),
                None => {
                    "the formula is off by more than 10% already at the lowest scanned frequency\n"
                        .to_string()
                }
            });
            emit(&t);
        }
        return Ok(EXIT_OK);
    }
    let mut samples = Vec::new();
    let want_samples = csv_out.is_some() || plot_out.is_some();
    if want_samples {
        // every exact step is a sample: refuse a trajectory that would not fit in memory
        const MAX_SAMPLES: f64 = 5e6;
        let sim = stickslip::simulate::Simulator::new(&problem.model, &design, &settings)
            .map_err(sim_err)?;
        let (stick, slip) = sim.steps_per_half();
        let estimate = settings.cycles as f64 * 2.0 * stick.max(slip);
        if estimate > MAX_SAMPLES {
            return Err(Failure::input(anyhow::anyhow!(
                "--csv/--plot would record about {estimate:.0} samples (at most {MAX_SAMPLES:.0}): use fewer --cycles"
            )));
        }
    }
    let r = report::simulate(
        &problem,
        &design,
        &settings,
        want_samples.then_some(&mut samples),
    )
    .map_err(sim_err)?;
    if let Some(out) = csv_out {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            "time [s]",
            "voltage [V]",
            "tip_position [m]",
            "body_position [m]",
            "centre_of_mass [m]",
            "friction_force [N]",
            "phase",
        ])?;
        for s in &samples {
            w.write_record([
                s.time.to_string(),
                s.voltage.to_string(),
                s.tip.to_string(),
                s.body.to_string(),
                s.centre_of_mass.to_string(),
                s.friction.to_string(),
                if s.slipping { "slip" } else { "stick" }.to_string(),
            ])?;
        }
        let bytes = w.into_inner().context("csv")?;
        stickslip::report::write_atomic(out, &bytes)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if let Some(out) = plot_out {
        let period = 1.0 / design.frequency;
        let t_end = samples.last().map_or(0.0, |s| s.time);
        let shown: Vec<_> = samples
            .iter()
            .filter(|s| s.time >= t_end - 5.0 * period)
            .collect();
        let staircase = plot::Chart {
            title: format!("{}: body position over the last periods", problem.name),
            x_label: "time (ms)".into(),
            y_label: "body position (um)".into(),
            series: vec![plot::Series {
                name: "body".into(),
                points: shown.iter().map(|s| (s.time * 1e3, s.body * 1e6)).collect(),
                markers: false,
            }],
            labels: vec![],
        };
        let friction = plot::Chart {
            title: "friction force on the tip".into(),
            x_label: "time (ms)".into(),
            y_label: "friction (mN)".into(),
            series: vec![plot::Series {
                name: "friction".into(),
                points: shown
                    .iter()
                    .map(|s| (s.time * 1e3, s.friction * 1e3))
                    .collect(),
                markers: false,
            }],
            labels: vec![],
        };
        plot::save(out, &[staircase, friction])?;
    }
    if as_json {
        emit(&json_text(&serde_json::to_value(&r).context("json")?));
    } else {
        emit(&format!(
            "{} ({}): time-domain simulation\n{}",
            problem.name,
            path.display(),
            simulation_table(&r)
        ));
    }
    Ok(EXIT_OK)
}

/// What `sweep` was asked for.
pub struct SweepRequest {
    pub param: String,
    pub from: String,
    pub to: String,
    pub steps: usize,
    pub optimize: bool,
}

pub fn sweep(
    path: &Path,
    req: &SweepRequest,
    run: &RunArgs,
    as_json: bool,
    csv_out: Option<&Path>,
    plot_out: Option<&Path>,
) -> Result<u8, Failure> {
    use stickslip::sweep::{self, SweepParameter};
    let problem = load(path)?;
    let param = SweepParameter::from_name(&req.param).map_err(Failure::input)?;
    let parse = |flag: &str, s: &str| {
        stickslip::units::parse_quantity(s, param.dimension())
            .map_err(|e| Failure::input(anyhow::anyhow!("{flag}: {e}")))
    };
    let (from, to) = (parse("--from", &req.from)?, parse("--to", &req.to)?);
    let values = sweep::values(param, from, to, req.steps);
    let settings = settings(run);
    let points = with_threads(run.threads, || {
        sweep::sweep(&problem, param, &values, req.optimize.then_some(&settings))
    })?
    .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))?;
    let unit = param.dimension().si_unit();
    let status = |p: &sweep::SweepPoint| p.status.map_or("evaluated", report::optimum::status_name);
    if let Some(out) = csv_out {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record([
            format!("{} [{unit}]", param.name()),
            "status".into(),
            "speed [m/s]".into(),
            "mu_max [1]".into(),
            "natural_frequency [Hz]".into(),
            "frequency_ratio [1]".into(),
            "piezo_thickness [m]".into(),
            "metal_thickness [m]".into(),
            "leg_length [m]".into(),
            "leg_width [m]".into(),
            "voltage [V]".into(),
            "frequency [Hz]".into(),
            "body_mass [kg]".into(),
            "tip_deflection [m]".into(),
            "electric_field [V/m]".into(),
            "active".into(),
        ])?;
        for p in &points {
            let (d, q) = (&p.evaluation.design, &p.evaluation.performance);
            let nums = [
                q.speed,
                q.mu_max,
                q.natural_frequency,
                q.frequency_ratio,
                d.piezo_thickness,
                d.metal_thickness,
                d.leg_length,
                d.leg_width,
                d.voltage,
                d.frequency,
                d.body_mass,
                q.tip_deflection,
                q.electric_field,
            ];
            let mut row = vec![p.value.to_string(), status(p).to_string()];
            row.extend(nums.iter().map(|x| x.to_string()));
            row.push(p.active.join(" "));
            w.write_record(&row)?;
        }
        let bytes = w.into_inner().context("csv")?;
        report::write_atomic(out, &bytes)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if let Some(out) = plot_out {
        let chart = plot::Chart {
            title: format!("{}: speed against {}", problem.name, param.name()),
            x_label: format!("{} ({unit})", param.name()),
            y_label: "average speed (mm/s)".into(),
            series: vec![plot::Series {
                name: if req.optimize {
                    "optimum".into()
                } else {
                    "fixed design".into()
                },
                points: points
                    .iter()
                    .map(|p| (p.value, p.evaluation.performance.speed * 1e3))
                    .collect(),
                markers: true,
            }],
            labels: vec![],
        };
        plot::save(out, &[chart])?;
    }
    if as_json {
        let rows: Vec<serde_json::Value> = points
            .iter()
            .map(|p| json!({"value": p.value, "status": status(p), "speed": p.evaluation.performance.speed, "mu_max": p.evaluation.performance.mu_max, "design": p.evaluation.design, "performance": p.evaluation.performance, "active": p.active}))
            .collect();
        emit(&json_text(
            &json!({"parameter": param.name(), "unit": unit, "optimize": req.optimize, "points": rows}),
        ));
    } else {
        let mut s = format!(
            "{} ({}): sweep of {}{}\n",
            problem.name,
            path.display(),
            param.name(),
            if req.optimize {
                ", re-optimised"
            } else {
                ", fixed design"
            }
        );
        s.push_str(&format!(
            "  {:>14} {:>14} {:>10} {:>12} {:>9}  {}\n",
            param.name(),
            "speed",
            "mu_max",
            "f0",
            "f/f0",
            if req.optimize { "status, active" } else { "" }
        ));
        for p in &points {
            let q = &p.evaluation.performance;
            let v = if unit == "1" {
                format!("{:.5}", p.value)
            } else {
                report::si(p.value, unit)
            };
            let extra = if req.optimize {
                format!("{}: {}", status(p), p.active.join(" "))
            } else {
                String::new()
            };
            s.push_str(&format!(
                "  {:>14} {:>14} {:>10.5} {:>12} {:>9.3}  {extra}\n",
                v,
                report::si(q.speed, "m/s"),
                q.mu_max,
                report::si(q.natural_frequency, "Hz"),
                q.frequency_ratio
            ));
        }
        emit(&s);
    }
    Ok(EXIT_OK)
}
