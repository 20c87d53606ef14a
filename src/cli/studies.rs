//! `pareto`, `rank` and `sweep`.

use std::path::Path;

use serde_json::json;

use stickslip::report::{self, plot};

use super::common::*;
use super::{EXIT_INFEASIBLE, EXIT_OK, Failure, Outputs, RunArgs, emit};

pub fn pareto(
    path: &Path,
    points: usize,
    range: Option<&[f64]>,
    run: &RunArgs,
    out: &Outputs,
) -> Result<u8, Failure> {
    let (as_json, csv_out, plot_out) = (out.json, out.csv.as_deref(), out.plot.as_deref());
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
        optimize: settings_of(run),
    };
    let front = match with_threads(run.threads, || pareto::pareto(&problem, &settings))? {
        Ok(f) => f,
        Err(ParetoError::Problem(e)) => {
            return Err(in_file(path)(e));
        }
        Err(e @ ParetoError::Infeasible(_)) => {
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(EXIT_INFEASIBLE);
        }
        Err(e) => return Err(in_file(path)(e)),
    };
    if let Some(out) = csv_out {
        let mut rows: Vec<Vec<String>> = Vec::new();
        let header = [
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
            rows.push(record(row));
        }
        save_csv(out, header, rows)?;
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
        rank::rank(&problem, piezos, metals, &settings_of(run))
    })?
    .map_err(in_file(path))?;
    let active = |o: &stickslip::optimize::Optimum| o.certificate.active_names();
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
        let mut rows: Vec<Vec<String>> = Vec::new();
        let header = [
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
        ];
        for (i, r) in ranked.iter().enumerate() {
            let (d, q) = (
                &r.optimum.evaluation.design,
                &r.optimum.evaluation.performance,
            );
            rows.push(record([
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
            ]));
        }
        save_csv(out, header, rows)?;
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

/// What `sweep` was asked for.
pub struct SweepRequest {
    pub param: String,
    pub from: String,
    pub to: String,
    pub steps: usize,
    pub optimize: bool,
}

pub fn sweep(path: &Path, req: &SweepRequest, run: &RunArgs, out: &Outputs) -> Result<u8, Failure> {
    let (as_json, csv_out, plot_out) = (out.json, out.csv.as_deref(), out.plot.as_deref());
    use stickslip::sweep::{self, SweepParameter};
    let problem = load(path)?;
    let param = SweepParameter::from_name(&req.param).map_err(Failure::input)?;
    let parse = |flag: &str, s: &str| {
        stickslip::units::parse_quantity(s, param.dimension())
            .map_err(|e| Failure::input(anyhow::anyhow!("{flag}: {e}")))
    };
    let (from, to) = (parse("--from", &req.from)?, parse("--to", &req.to)?);
    let values = sweep::values(param, from, to, req.steps);
    let settings = settings_of(run);
    let points = with_threads(run.threads, || {
        sweep::sweep(&problem, param, &values, req.optimize.then_some(&settings))
    })?
    .map_err(in_file(path))?;
    let unit = param.dimension().si_unit();
    let status = |p: &sweep::SweepPoint| p.status.map_or("evaluated", report::optimum::status_name);
    if let Some(out) = csv_out {
        let mut rows: Vec<Vec<String>> = Vec::new();
        let header = [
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
        ];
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
            rows.push(record(&row));
        }
        save_csv(out, header, rows)?;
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
