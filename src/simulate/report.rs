//! The simulation's figures beside the formula's.

use serde::Serialize;

use super::{Sample, SimulationError, SimulationSettings, Simulator, steady};
use crate::model::Design;
use crate::problem::Problem;

/// The figures of the tip's vertical motion over the averaged periods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerticalFigures {
    /// `Lambda = 2 omega_c^2 delta_s / g` of the design ([`super::vertical::lambda`]), a
    /// validity figure of the horizontal model: reported with or without the vertical model.
    pub lambda: f64,
    /// Whether the vertical motion was simulated (the figures below are `None` if not).
    pub simulated: bool,
    /// The least `N/(m g)`, clipped at 0 (0 while the tip flies).
    pub min_normal_force_ratio: Option<f64>,
    /// Lift-offs per period.
    pub lift_offs: Option<f64>,
    /// Fraction of the period in flight.
    pub flight_fraction: Option<f64>,
}

impl VerticalFigures {
    /// The figures of the records `last` of a run with the vertical model or without.
    fn of(
        records: &[super::PeriodRecord],
        lambda: f64,
        simulated: bool,
        weight: f64,
        period: f64,
    ) -> Self {
        let count = records.len().max(1) as f64;
        let figure = |x: f64| simulated.then_some(x);
        VerticalFigures {
            lambda,
            simulated,
            min_normal_force_ratio: figure(
                records
                    .iter()
                    .map(|r| r.min_normal_force / weight)
                    .fold(f64::INFINITY, f64::min)
                    .max(0.0),
            ),
            lift_offs: figure(records.iter().map(|r| r.lift_offs as f64).sum::<f64>() / count),
            flight_fraction: figure(
                records.iter().map(|r| r.flight_time).sum::<f64>() / (count * period),
            ),
        }
    }
}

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
    /// Whether the steps settled to an orbit.
    pub settled: bool,
    /// 1 for a period-1 orbit, k for period-k, 0 if none found.
    pub orbit_period: usize,
    /// The vertical motion.
    pub vertical: VerticalFigures,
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

/// One damping ratio's run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Case {
    /// The modal damping ratio.
    pub damping_ratio: f64,
    /// Average speed, m/s.
    pub speed: f64,
    /// Whether it settled.
    pub settled: bool,
    /// Mean fraction of the period spent slipping.
    pub slip_fraction: f64,
    /// 1 for a period-1 orbit, k for period-k, 0 if none found.
    pub orbit_period: usize,
    /// Periods run.
    pub periods: usize,
    /// The vertical motion.
    pub vertical: VerticalFigures,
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
    /// 1 for a period-1 orbit, k for period-k, 0 if none found.
    pub orbit_period: usize,
    /// Modes.
    pub modes: usize,
    /// The damping ratio of the reported (worst) case.
    pub damping_ratio: f64,
    /// Simulated figures of the worst case (the lowest speed).
    pub simulated: Simulated,
    /// Analytic figures.
    pub analytic: Analytic,
    /// `(simulated - analytic)/analytic` speed; `None` when the formula's speed is 0.
    pub relative_difference: Option<f64>,
    /// Every damping ratio's run, in the order of [`super::Damping::cases`].
    pub cases: Vec<Case>,
}

/// One run from rest with damping ratio `xi`: until settled, or a fixed count.
fn run_case(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    xi: f64,
    samples: Option<&mut Vec<Sample>>,
) -> Result<CaseRun, SimulationError> {
    let mut sim = Simulator::new(&problem.model, design, settings, xi)?;
    let (cycles, window) = match settings.cycles {
        Some(c) => (c.max(1), steady::fixed_window(c)),
        None => (settings.max_cycles.max(1), steady::WINDOW),
    };
    let until_settled = settings.cycles.is_none();
    let mut done = |records: &[super::PeriodRecord]| {
        until_settled && records.len() >= window + steady::MAX_ORBIT && {
            let steps: Vec<f64> = records[records.len() - window - steady::MAX_ORBIT..]
                .iter()
                .map(|r| r.step)
                .collect();
            steady::steady(&steps, window, settings.settle).settled
        }
    };
    let start = sim.rest();
    let (_, records) = sim.run_until(start, cycles, design.voltage, samples, &mut done)?;
    let steps: Vec<f64> = records.iter().map(|r| r.step).collect();
    let st = steady::steady(&steps, window, settings.settle);
    let last = &records[records.len() - st.averaged..];
    let period = 1.0 / design.frequency;
    let slip_fraction =
        last.iter().map(|r| r.slip_time).sum::<f64>() / (last.len() as f64 * period);
    let speed = st.mean_step * design.frequency;
    let lambda = super::vertical::lambda(&problem.model, design);
    let weight = sim.dynamics.weight;
    let vertical = VerticalFigures::of(last, lambda, settings.vertical, weight, period);
    let xi = sim.damping_ratio(xi);
    let simulated = Simulated {
        speed,
        step_length: st.mean_step,
        step_spread: st.spread,
        slip_fraction,
        peak_friction: last.iter().map(|r| r.peak_friction).fold(0.0, f64::max),
        stick_fundamental: sim.dynamics.stick_fundamental(),
        settled: st.settled,
        orbit_period: st.orbit_period,
        vertical,
    };
    let case = Case {
        damping_ratio: xi,
        speed,
        settled: st.settled,
        slip_fraction,
        orbit_period: st.orbit_period,
        periods: records.len(),
        vertical,
    };
    Ok(CaseRun {
        simulated,
        case,
        modes: sim.dynamics.modes,
        averaged: st.averaged,
        trace: Vec::new(),
    })
}

/// One case's run and what the report needs of it.
struct CaseRun {
    simulated: Simulated,
    case: Case,
    modes: usize,
    averaged: usize,
    trace: Vec<Sample>,
}

/// Simulates `design` under `problem` from rest, once per damping case (the worst, the
/// lowest speed, is the headline); `samples` collects the worst case's trajectory.
pub fn simulate(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    samples: Option<&mut Vec<Sample>>,
) -> Result<SimulationReport, SimulationError> {
    let keep = samples.is_some();
    let mut worst: Option<CaseRun> = None;
    let mut cases = Vec::new();
    for xi in settings.damping_cases() {
        let mut trace = Vec::new();
        let mut run = run_case(problem, design, settings, xi, keep.then_some(&mut trace))?;
        run.trace = trace;
        cases.push(run.case);
        if worst
            .as_ref()
            .is_none_or(|w| run.simulated.speed < w.simulated.speed)
        {
            worst = Some(run);
        }
    }
    let Some(CaseRun {
        simulated,
        case,
        modes,
        averaged,
        trace,
    }) = worst
    else {
        return Err(SimulationError::NoCases);
    };
    if let Some(out) = samples {
        *out = trace;
    }
    let perf = problem.model.evaluate(design, problem.friction);
    let analytic_speed = perf.speed();
    Ok(SimulationReport {
        settled: simulated.settled,
        periods: case.periods,
        averaged_periods: averaged,
        orbit_period: simulated.orbit_period,
        modes,
        damping_ratio: case.damping_ratio,
        simulated,
        analytic: Analytic {
            speed: analytic_speed,
            step_length: perf.step_length(),
            natural_frequency: perf.natural_frequency,
        },
        relative_difference: (analytic_speed != 0.0)
            .then(|| (simulated.speed - analytic_speed) / analytic_speed),
        cases,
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
    frequency_scan_with(problem, design, settings, (low, high, count), &|| {})
}

/// [`frequency_scan`], calling `progress` as each frequency's run ends.
pub fn frequency_scan_with(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    (low, high, count): (f64, f64, usize),
    progress: &(dyn Fn() + Sync),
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
            progress();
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
