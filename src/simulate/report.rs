//! The simulation's figures beside the formula's: what [`simulate`](super::simulate) and
//! [`frequency_scan`](super::frequency_scan) report.

use schemars::JsonSchema;
use serde::Serialize;

/// The figures of the tip's vertical motion over the averaged periods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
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
    pub(super) fn of(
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

/// The steady gait the solver finds from a run's end ([`super::gait`]), beside the run.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct GaitFigures {
    /// Moduli of the orbit's Floquet multipliers, largest first.
    pub floquet_multipliers: Vec<f64>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// Periods of the orbit.
    pub orbit_period: usize,
    /// The gait's speed, m/s.
    pub speed: f64,
    /// Whether the run from rest reached this gait (its mean step within 1e-4 of the
    /// gait's, or of the run's settling tolerance if looser).
    pub reached_from_rest: bool,
    /// Periods the run from rest took to come within 1% of the gait's speed and stay there
    /// (each orbit's mean step); `None` if it did not.
    pub startup_periods: Option<usize>,
    /// The same estimated from the largest multiplier alone, `k ln 0.01 / ln |lambda|`
    /// (a disturbance of the orbit's own size shrunk to 1%); `None` for an unstable gait.
    pub startup_estimate: Option<f64>,
}

/// The simulated figures (means over the last periods).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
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
    /// The steady gait solved for from the run's end; `None` where the solver found none
    /// or does not apply (the vertical model, a gait a search rated).
    pub gait: Option<GaitFigures>,
}

/// The formula's figures of the same design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct Analytic {
    /// Average speed `v` (eqs. 39-42; 0 without net motion), m/s.
    pub speed: f64,
    /// Step per period, m.
    pub step_length: f64,
    /// `f0` of eq. 30, Hz.
    pub natural_frequency: f64,
}

/// One damping ratio's run.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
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
    /// The steady gait solved for from the run's end.
    pub gait: Option<GaitFigures>,
}

/// A simulation report: `simulate --json`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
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

/// One frequency of a scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FrequencyScan {
    /// The points, by increasing frequency.
    pub points: Vec<ScanPoint>,
    /// Where the simulated speed peaks, Hz.
    pub peak_frequency: f64,
    /// The highest scanned frequency below which every point agrees with the formula within
    /// 10%, Hz (`None` when the lowest already disagrees).
    pub agreement_ceiling: Option<f64>,
}
