//! The simulation's figures beside the formula's.

use serde::Serialize;

use super::{Sample, SimulationError, SimulationSettings, Simulator};
use crate::model::Design;
use crate::problem::Problem;

/// The simulated figures (means over the last periods).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Simulated {
    /// Average speed, m/s.
    pub speed: f64,
    /// Mean body step per period over the last periods, m.
    pub step_length: f64,
    /// Largest minus smallest step over the last periods, m.
    pub step_spread: f64,
    /// Mean fraction of the period spent slipping.
    pub slip_fraction: f64,
    /// Largest |friction force| over the last periods, N.
    pub peak_friction: f64,
    /// Lowest natural frequency of the stuck leg, Hz.
    pub stick_fundamental: f64,
}

/// The formula's figures of the same design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Analytic {
    /// Average speed `v` (eqs. 39-42; 0 without net motion), m/s.
    pub speed: f64,
    /// Step per period, m.
    pub step_length: f64,
    /// `f0` of eq. 30, Hz.
    pub natural_frequency: f64,
}

/// A simulation report: `simulate --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// Whether the step per period settled to the `settle` tolerance.
    pub settled: bool,
    /// Periods simulated.
    pub periods: usize,
    /// Periods averaged at the end.
    pub averaged_periods: usize,
    /// Modes.
    pub modes: usize,
    /// Simulated figures.
    pub simulated: Simulated,
    /// Analytic figures.
    pub analytic: Analytic,
    /// `(simulated - analytic)/analytic` speed.
    pub relative_difference: f64,
}

/// Simulates `design` under `problem` from rest; `samples` collects the trajectory.
pub fn simulate(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    samples: Option<&mut Vec<Sample>>,
) -> Result<SimulationReport, SimulationError> {
    let mut sim = Simulator::new(&problem.model, design, settings)?;
    let cycles = settings.cycles.max(1);
    let start = sim.rest();
    let (_, records) = sim.run(start, cycles, design.voltage, samples)?;
    let window = (cycles / 4).clamp(1, 20);
    let last = &records[records.len() - window..];
    let steps: Vec<f64> = last.iter().map(|r| r.step).collect();
    let mean = steps.iter().sum::<f64>() / window as f64;
    let spread = steps.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - steps.iter().cloned().fold(f64::INFINITY, f64::min);
    let period = 1.0 / design.frequency;
    let perf = problem.model.evaluate(design, problem.friction);
    let analytic_speed = perf.speed();
    let simulated_speed = mean * design.frequency;
    Ok(SimulationReport {
        settled: window >= 2 && spread <= settings.settle * mean.abs(),
        periods: cycles,
        averaged_periods: window,
        modes: sim.dynamics.modes,
        simulated: Simulated {
            speed: simulated_speed,
            step_length: mean,
            step_spread: spread,
            slip_fraction: last.iter().map(|r| r.slip_time).sum::<f64>() / (window as f64 * period),
            peak_friction: last.iter().map(|r| r.peak_friction).fold(0.0, f64::max),
            stick_fundamental: sim.dynamics.stick_fundamental(),
        },
        analytic: Analytic {
            speed: analytic_speed,
            step_length: perf.step_length(),
            natural_frequency: perf.natural_frequency,
        },
        relative_difference: if analytic_speed != 0.0 {
            (simulated_speed - analytic_speed) / analytic_speed
        } else {
            f64::NAN
        },
    })
}

/// One frequency of a scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScanPoint {
    /// Drive frequency, Hz.
    pub frequency: f64,
    /// Simulated average speed, m/s.
    pub simulated_speed: f64,
    /// The formula's speed, m/s.
    pub analytic_speed: f64,
    /// Whether the simulation settled.
    pub settled: bool,
}

/// A frequency scan: `simulate --frequency-scan A B N`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyScan {
    /// The points, by increasing frequency.
    pub points: Vec<ScanPoint>,
    /// Where the simulated speed peaks, Hz.
    pub peak_frequency: f64,
    /// The highest scanned frequency below which every point agrees with the formula within
    /// 10%, Hz (`None` when the lowest already disagrees).
    pub agreement_ceiling: Option<f64>,
}

/// Simulates the design at `count` frequencies from `low` to `high` in parallel.
pub fn frequency_scan(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    low: f64,
    high: f64,
    count: usize,
) -> Result<FrequencyScan, SimulationError> {
    use rayon::prelude::*;
    let n = count.max(1);
    let freqs: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                low
            } else {
                low + (high - low) * i as f64 / (n - 1) as f64
            }
        })
        .collect();
    let points: Vec<ScanPoint> = freqs
        .par_iter()
        .map(|&f| {
            let mut d = *design;
            d.frequency = f;
            let r = simulate(problem, &d, settings, None)?;
            Ok(ScanPoint {
                frequency: f,
                simulated_speed: r.simulated.speed,
                analytic_speed: r.analytic.speed,
                settled: r.settled,
            })
        })
        .collect::<Result<_, SimulationError>>()?;
    let peak_frequency = points
        .iter()
        .fold((f64::NEG_INFINITY, f64::NAN), |(best, f), p| {
            if p.simulated_speed > best {
                (p.simulated_speed, p.frequency)
            } else {
                (best, f)
            }
        })
        .1;
    let mut agreement_ceiling = None;
    for p in &points {
        let agrees = p.analytic_speed != 0.0
            && ((p.simulated_speed - p.analytic_speed) / p.analytic_speed).abs() <= 0.1;
        if !agrees {
            break;
        }
        agreement_ceiling = Some(p.frequency);
    }
    Ok(FrequencyScan {
        points,
        peak_frequency,
        agreement_ceiling,
    })
}
