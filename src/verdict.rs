//! The simulation's verdict on a formula answer: does the leg the formula recommends walk?
//!
//! The formula of eqs. 39-42 assumes that the tip sticks for the whole slow half of each
//! period; with light damping the free vibration that each sawtooth jump starts can break
//! that. Every formula answer (an optimum, a front point, a ranked pair, a sweep step, a fixed
//! design) is simulated and classified by the first class that applies.

use serde::{Deserialize, Serialize};

use crate::model::Design;
use crate::problem::Problem;
use crate::simulate::report::{Case, SimulationReport, VerticalFigures};
use crate::simulate::simulate;
use crate::simulate::{SimulationError, SimulationSettings};

/// A slip fraction above this means no stick phase to speak of.
pub const SLIP_LIMIT: f64 = 0.999;
/// Walking at this fraction of the formula's speed or more agrees with it.
pub const AGREEMENT: f64 = 0.9;

/// How the simulated motion compares with the formula's promise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The simulated speed is zero or negative.
    Backwards,
    /// The tip slips for more than [`SLIP_LIMIT`] of the period.
    Slips,
    /// Forward, but the motion did not settle.
    Unsettled,
    /// Settled, below [`AGREEMENT`] of the formula's speed (or the formula's speed is 0).
    WalksSlower,
    /// Settled, at least [`AGREEMENT`] of the formula's speed.
    Walks,
}

impl Verdict {
    /// The first class that applies to a run.
    pub fn classify(simulated: f64, slip_fraction: f64, settled: bool, formula: f64) -> Self {
        if simulated <= 0.0 {
            Verdict::Backwards
        } else if slip_fraction > SLIP_LIMIT {
            Verdict::Slips
        } else if !settled {
            Verdict::Unsettled
        } else if formula <= 0.0 || simulated < AGREEMENT * formula {
            Verdict::WalksSlower
        } else {
            Verdict::Walks
        }
    }

    /// The name in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Backwards => "backwards",
            Verdict::Slips => "slips",
            Verdict::Unsettled => "unsettled",
            Verdict::WalksSlower => "walks_slower",
            Verdict::Walks => "walks",
        }
    }
}

/// The verdict with the figures it rests on (the worst damping case's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Validation {
    /// The verdict.
    pub verdict: Verdict,
    /// Simulated average speed, m/s.
    pub simulated_speed: f64,
    /// Simulated over formula speed; `None` when the formula's speed is 0.
    pub ratio: Option<f64>,
    /// Whether the motion settled.
    pub settled: bool,
    /// Fraction of the period slipping.
    pub slip_fraction: f64,
    /// The vertical motion of the case.
    pub vertical: Option<VerticalFigures>,
}

impl Validation {
    /// The verdict of one case against the formula's speed.
    fn of_case(c: &Case, formula: f64) -> Self {
        Validation {
            verdict: Verdict::classify(c.speed, c.slip_fraction, c.settled, formula),
            simulated_speed: c.speed,
            ratio: (formula != 0.0).then(|| c.speed / formula),
            settled: c.settled,
            slip_fraction: c.slip_fraction,
            vertical: Some(c.vertical),
        }
    }

    /// The worst verdict over a report's damping cases (ties: the lower speed).
    pub fn of_report(r: &SimulationReport) -> Self {
        let formula = r.analytic.speed;
        r.cases
            .iter()
            .map(|c| Validation::of_case(c, formula))
            .min_by(|a, b| {
                a.verdict
                    .cmp(&b.verdict)
                    .then(a.simulated_speed.total_cmp(&b.simulated_speed))
            })
            .unwrap_or(Validation {
                verdict: Verdict::Backwards,
                simulated_speed: 0.0,
                ratio: None,
                settled: false,
                slip_fraction: 1.0,
                vertical: None,
            })
    }
}

/// Simulates `design` under `settings` and judges it.
pub fn judge(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
) -> Result<(Validation, SimulationReport), SimulationError> {
    let r = simulate(problem, design, settings, None)?;
    Ok((Validation::of_report(&r), r))
}
