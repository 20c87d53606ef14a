//! `simulate` and its frequency scan.

use stickslip::model::Design;
use stickslip::problem::limits::MAX_SCAN_POINTS;
use stickslip::problem::{Problem, SimulationSettings};
use stickslip::report::{plot, simulation, simulation_plot};
use stickslip::simulate as run;
use stickslip::simulate::SimulationError;
use stickslip::units::{Dimension, parse_value};

use super::args::SimulateArgs;
use super::common::*;
use super::paths;
use super::{EXIT_OK, Failure, emit};

pub fn simulate(a: &SimulateArgs, quiet: bool) -> Result<u8, Failure> {
    paths::outputs(&a.out)?;
    let problem = load(&a.problem)?;
    let design = chosen_design(&problem, &a.problem, a.design.as_deref())?;
    let settings = simulation_settings(&problem, &a.sim)?;
    let job = Job {
        a,
        quiet,
        problem: &problem,
        design: &design,
        settings: &settings,
    };
    match a.frequency_scan.as_deref() {
        Some(scan) => job.scan(scan_request(scan)?),
        None => job.run(),
    }
}

/// What one `simulate` works on.
struct Job<'a> {
    a: &'a SimulateArgs,
    quiet: bool,
    problem: &'a Problem,
    design: &'a Design<f64>,
    settings: &'a SimulationSettings,
}

/// `--frequency-scan A B N`: two positive frequencies in order and a count.
fn scan_request(scan: &[String]) -> Result<(f64, f64, usize), Failure> {
    let bad = |why: String| Failure::input(anyhow::anyhow!("--frequency-scan: {why}"));
    let freq = |s: &str| -> Result<f64, Failure> {
        let f = parse_value(s, Dimension::FREQUENCY).map_err(|e| bad(e.to_string()))?;
        if f > 0.0 {
            Ok(f)
        } else {
            Err(bad(format!("frequencies must be positive, got {s}")))
        }
    };
    let (low, high) = (freq(&scan[0])?, freq(&scan[1])?);
    let count: usize = scan[2]
        .parse()
        .ok()
        .filter(|n| (1..=MAX_SCAN_POINTS).contains(n))
        .ok_or_else(|| {
            let rule = format!("N must be a whole number from 1 to {MAX_SCAN_POINTS}");
            bad(format!("{rule}, got {}", scan[2]))
        })?;
    if low > high {
        return Err(bad(format!("A = {low} Hz exceeds B = {high} Hz")));
    }
    Ok((low, high, count))
}

impl Job<'_> {
    fn title(&self) -> String {
        format!("{} ({})", self.problem.name, self.a.problem.display())
    }

    fn failure(&self, e: SimulationError) -> Failure {
        in_file(&self.a.problem)(e)
    }

    /// The frequency scan: its CSV, plot, and JSON or table.
    fn scan(&self, (low, high, count): (f64, f64, usize)) -> Result<u8, Failure> {
        let (p, d, s, out) = (self.problem, self.design, self.settings, &self.a.out);
        let bar = progress_bar(count as u64, self.quiet, 1);
        let tick = || bar.inc(1);
        let scan = with_threads(self.a.threads, || {
            run::frequency_scan_with(p, d, s, (low, high, count), &tick)
        })?
        .map_err(|e| self.failure(e))?;
        bar.finish_and_clear();
        if let Some(csv) = out.csv.as_deref() {
            save_table(csv, &simulation::scan_columns(), &scan.points)?;
        }
        if let Some(plot_out) = out.plot.as_deref() {
            let chart = simulation_plot::scan_chart(p, d, s, &scan);
            plot::save_page(plot_out, &[chart], &out.look.page())?;
        }
        emit(&if out.json {
            json_text(&stamped(p, &self.a.problem, &scan))
        } else {
            simulation::scan_table(&self.title(), s.modes, &scan)
        });
        Ok(EXIT_OK)
    }

    /// One run from rest: its samples' CSV and plot (the last periods), and JSON or table.
    fn run(&self) -> Result<u8, Failure> {
        let (p, d, s, out) = (self.problem, self.design, self.settings, &self.a.out);
        let mut samples = Vec::new();
        let want_samples = out.csv.is_some() || out.plot.is_some();
        if want_samples {
            use stickslip::front_end::{TrajectoryError, trajectory_fits};
            trajectory_fits(p, d, s).map_err(|e| match e {
                TrajectoryError::Simulation(e) => self.failure(e),
                e => Failure::input(anyhow::anyhow!(
                    "--csv/--plot {e}: use fewer --cycles or --max-cycles"
                )),
            })?;
        }
        let spin = spinner(self.quiet, "simulating");
        let r = run::simulate(p, d, s, want_samples.then_some(&mut samples))
            .map_err(|e| self.failure(e))?;
        spin.finish_and_clear();
        if let Some(n) = self.a.last {
            // the last n periods of the run
            let t_end = samples.last().map_or(0.0, |s| s.time);
            let start = t_end - n as f64 / d.frequency;
            samples.retain(|s| s.time >= start);
        }
        if let Some(csv) = out.csv.as_deref() {
            save_table(csv, &simulation::sample_columns(), &samples)?;
        }
        if let Some(plot_out) = out.plot.as_deref() {
            let periods = self.a.last.map_or(5.0, |n| n as f64);
            let charts = simulation_plot::trajectory_charts(p, d, s, &samples, periods);
            plot::save_page(plot_out, &charts, &out.look.page())?;
        }
        emit(&if out.json {
            json_text(&stamped(p, &self.a.problem, &r))
        } else {
            let table = simulation::simulation_table(&r);
            format!("{}: time-domain simulation\n{table}", self.title())
        });
        Ok(EXIT_OK)
    }
}
