//! `simulate` and its frequency scan.

use std::path::Path;

use anyhow::Context;

use stickslip::report::plot;

use super::common::*;
use super::{EXIT_OK, Failure, Outputs, SimArgs, emit};

pub fn simulate(
    path: &Path,
    design_json: Option<&Path>,
    sim: &SimArgs,
    scan: Option<&[String]>,
    (threads, quiet): (Option<u64>, bool),
    (out, last): (&Outputs, Option<u64>),
) -> Result<u8, Failure> {
    let (as_json, csv_out, plot_out) = (out.json, out.csv.as_deref(), out.plot.as_deref());
    use stickslip::simulate::report;
    use stickslip::units::{Dimension, parse_value};
    let problem = load(path)?;
    let design = chosen_design(&problem, path, design_json)?;
    let settings = simulation_settings(&problem, sim)?;
    let sim_err = in_file::<stickslip::simulate::SimulationError>(path);
    if let Some(scan) = scan {
        let freq = |s: &str| -> Result<f64, Failure> {
            let f = parse_value(s, Dimension::FREQUENCY)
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
        let bar = progress_bar(count as u64, quiet, 1);
        let tick = || bar.inc(1);
        let result = with_threads(threads, || {
            report::frequency_scan_with(&problem, &design, &settings, (low, high, count), &tick)
        })?
        .map_err(&sim_err)?;
        bar.finish_and_clear();
        if let Some(out) = csv_out {
            let mut rows: Vec<Vec<String>> = Vec::new();
            let header = [
                "frequency [Hz]",
                "simulated_speed [m/s]",
                "analytic_speed [m/s]",
                "settled",
            ];
            for p in &result.points {
                rows.push(record([
                    p.frequency.to_string(),
                    p.simulated_speed.to_string(),
                    p.analytic_speed.to_string(),
                    p.settled.to_string(),
                ]));
            }
            save_csv(out, header, rows)?;
        }
        if let Some(plot_out) = plot_out {
            let chart = super::simulate_plots::scan_chart(&problem, &design, &settings, &result);
            plot::save_sized(plot_out, &[chart], out.size)?;
        }
        if as_json {
            let json = serde_json::to_value(&result).context("json")?;
            emit(&json_text(&stamped(&problem, path, json)));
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
        use stickslip::front_end::{TrajectoryError, trajectory_fits};
        trajectory_fits(&problem, &design, &settings).map_err(|e| match e {
            TrajectoryError::Simulation(e) => sim_err(e),
            e => Failure::input(anyhow::anyhow!(
                "--csv/--plot {e}: use fewer --cycles or --max-cycles"
            )),
        })?;
    }
    let spin = spinner(quiet, "simulating");
    let r = report::simulate(
        &problem,
        &design,
        &settings,
        want_samples.then_some(&mut samples),
    )
    .map_err(&sim_err)?;
    spin.finish_and_clear();
    if let Some(n) = last {
        // the last n periods of the run
        let t_end = samples.last().map_or(0.0, |s| s.time);
        let start = t_end - n as f64 / design.frequency;
        samples.retain(|s| s.time >= start);
    }
    if let Some(out) = csv_out {
        let mut rows: Vec<Vec<String>> = Vec::new();
        let header = [
            "time [s]",
            "voltage [V]",
            "tip_position [m]",
            "body_position [m]",
            "centre_of_mass [m]",
            "friction_force [N]",
            "normal_force [N]",
            "tip_height [m]",
            "phase",
        ];
        for s in &samples {
            // shortest round-trip form, with an exponent for small numbers
            let mut row: Vec<String> = [
                s.time,
                s.voltage,
                s.tip,
                s.body,
                s.centre_of_mass,
                s.friction,
                s.normal_force,
                s.tip_height,
            ]
            .iter()
            .map(|x| format!("{x:?}"))
            .collect();
            let phase = match (s.flying, s.slipping) {
                (true, _) => "flight",
                (false, true) => "slip",
                (false, false) => "stick",
            };
            row.push(phase.to_string());
            rows.push(row);
        }
        save_csv(out, header, rows)?;
    }
    if let Some(plot_out) = plot_out {
        let periods = last.map_or(5.0, |n| n as f64);
        let charts = super::simulate_plots::trajectory_charts(
            &problem, &design, &settings, &samples, periods,
        );
        plot::save_sized(plot_out, &charts, out.size)?;
    }
    if as_json {
        let json = serde_json::to_value(&r).context("json")?;
        emit(&json_text(&stamped(&problem, path, json)));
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
