//! The robustness of a design: each sample of its tolerance box ([`super::sample`]) one run
//! from rest as `simulate` runs it, and the spread of their speeds.
//!
//! A sample *walks* when its run goes forward, settles and sticks (slip fraction at most
//! [`SLIP_LIMIT`]); a sample that breaks a hard limit of the problem (`max_field`,
//! `max_tip_deflection`, a frequency ratio) is a failed leg, speed 0 in every figure. The
//! roughness rule `mu_max >= margin mu` is a design rule, judged at the nominal floor only.

use rayon::prelude::*;
use serde::Serialize;

use super::sample::{Draw, draw, latin_hypercube};
use super::tolerances::Tolerances;
use crate::constraints::{self, ConstraintKind};
use crate::model::{Design, Variable};
use crate::problem::{Problem, SimulationSettings};
use crate::simulate::simulate;
use crate::verdict::SLIP_LIMIT;

/// One sampled robot and how it walks.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Case {
    /// The robot: its design, section rule, floor and damping.
    #[serde(flatten)]
    pub draw: Draw,
    /// The speed that counts: the run's where the leg breaks no hard limit, else 0; m/s.
    pub speed: f64,
    /// The simulated speed (the worst damping case), m/s; `None` where it cannot run.
    pub simulated_speed: Option<f64>,
    /// Whether the run settled.
    pub settled: bool,
    /// The run's slip fraction.
    pub slip_fraction: f64,
    /// Whether the leg walks: forward, settled, sticking, and within every hard limit.
    pub walks: bool,
    /// The hard limits it breaks, by name (and `simulation` where it cannot run).
    pub breaks: Vec<String>,
}

/// The lowest speed and the 10th, 50th and 90th percentiles, m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Quantiles {
    /// The lowest.
    pub min: f64,
    /// The `ceil(n/10)`-th smallest.
    pub p10: f64,
    /// The `ceil(n/2)`-th smallest.
    pub p50: f64,
    /// The `ceil(9n/10)`-th smallest.
    pub p90: f64,
}

/// The spread of a design's speed over its tolerance box.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Robustness {
    /// The samples.
    pub samples: usize,
    /// The seed of the sample.
    pub seed: u64,
    /// The speed the yield asks for, m/s.
    pub min_speed: f64,
    /// The quantiles of the counted speeds.
    pub speed: Quantiles,
    /// The share of the samples that walk.
    pub walks_fraction: f64,
    /// The share that walk at `min_speed` or faster.
    #[serde(rename = "yield")]
    pub yield_fraction: f64,
    /// The slowest case (the first of equals); `None` without cases.
    pub worst: Option<Case>,
    /// Every case, in the sample's order.
    pub cases: Vec<Case>,
}

/// The `ceil(k n / 100)`-th smallest of `sorted` (at least the first), `k` in 0 to 100;
/// NaN where `sorted` is empty.
pub fn percentile(sorted: &[f64], k: usize) -> f64 {
    let n = sorted.len();
    let rank = (k * n).div_ceil(100).clamp(1, n.max(1));
    sorted.get(rank - 1).copied().unwrap_or(f64::NAN)
}

/// The hard limits of `problem` the design breaks: every constraint the simulation model
/// applies but the roughness rules.
pub(crate) fn broken(problem: &Problem, design: &Design<f64>) -> Vec<String> {
    let perf = problem.model.evaluate(design, problem.friction);
    constraints::evaluate(problem, design, &perf)
        .into_iter()
        .filter(|c| match c.kind {
            ConstraintKind::FrictionMargin | ConstraintKind::MinMuMax => false,
            ConstraintKind::MinFrequencyRatio => problem.constraints.min_frequency_ratio_given,
            _ => true,
        })
        .filter(|c| !c.satisfied)
        .map(|c| c.kind.name().to_string())
        .collect()
}

/// The case of the robot `d`: its run from rest as `simulate` runs it.
pub fn run(problem: &Problem, settings: &SimulationSettings, d: Draw) -> Case {
    let (p, s) = d.problem_and_settings(problem, settings);
    let mut breaks = broken(&p, &d.design);
    let (simulated_speed, settled, slip_fraction) = match simulate(&p, &d.design, &s, None) {
        Ok(r) => (
            Some(r.simulated.speed),
            r.settled,
            r.simulated.slip_fraction,
        ),
        Err(_) => {
            breaks.push("simulation".to_string());
            (None, false, f64::NAN)
        }
    };
    let speed = simulated_speed.filter(|_| breaks.is_empty()).unwrap_or(0.0);
    let walks = breaks.is_empty() && speed > 0.0 && settled && slip_fraction <= SLIP_LIMIT;
    Case {
        draw: d,
        speed,
        simulated_speed,
        settled,
        slip_fraction,
        walks,
        breaks,
    }
}

/// Why a design has no robustness figure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobustError {
    /// A sample would make a dimension zero or negative.
    #[error(
        "tolerances.{key}: a sample would make {key} {low} at the design's {nominal}: \
         give a smaller half-width"
    )]
    Nonpositive {
        /// The variable's key.
        key: &'static str,
        /// Its nominal value, SI.
        nominal: f64,
        /// The lowest sample, SI.
        low: f64,
    },
}

/// The robots of the tolerance box about `design`: the same unit offsets for every design.
pub fn draws(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    tol: &Tolerances,
) -> Result<Vec<Draw>, RobustError> {
    if let Some((v, nominal, low)) = tol.nonpositive(&problem.model, design) {
        return Err(RobustError::Nonpositive {
            key: Variable::key(v),
            nominal,
            low,
        });
    }
    let unit = latin_hypercube(tol.dimensions(), tol.samples, tol.seed);
    Ok(unit
        .iter()
        .map(|u| draw(tol, problem, design, settings, u))
        .collect())
}

/// The robustness of `design`: each robot of [`draws`] run in parallel (the same figures
/// for any thread count).
pub fn robustness(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    tol: &Tolerances,
) -> Result<Robustness, RobustError> {
    let cases: Vec<Case> = draws(problem, design, settings, tol)?
        .into_par_iter()
        .map(|d| run(problem, settings, d))
        .collect();
    Ok(summary(cases, tol.seed, tol.min_speed))
}

/// The figures of `cases`: quantiles, shares and the slowest.
pub fn summary(cases: Vec<Case>, seed: u64, min_speed: f64) -> Robustness {
    let n = cases.len();
    let mut sorted: Vec<f64> = cases.iter().map(|c| c.speed).collect();
    sorted.sort_by(f64::total_cmp);
    let share = |k: usize| k as f64 / n.max(1) as f64;
    let walking = cases.iter().filter(|c| c.walks).count();
    let fast = cases
        .iter()
        .filter(|c| c.walks && c.speed >= min_speed)
        .count();
    let worst = (0..n)
        .min_by(|&a, &b| cases[a].speed.total_cmp(&cases[b].speed).then(a.cmp(&b)))
        .map(|i| cases[i].clone());
    Robustness {
        samples: n,
        seed,
        min_speed,
        speed: Quantiles {
            min: percentile(&sorted, 0),
            p10: percentile(&sorted, 10),
            p50: percentile(&sorted, 50),
            p90: percentile(&sorted, 90),
        },
        walks_fraction: share(walking),
        yield_fraction: share(fast),
        worst,
        cases,
    }
}
