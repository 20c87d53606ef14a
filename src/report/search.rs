//! Reports of the simulation model's optimum and of the simulation's verdict on a formula
//! answer.

use schemars::JsonSchema;
use serde::Serialize;

use super::optimum::InfeasibilityDocument;
use super::robust_optimum::ObjectiveDocument;
use super::{ConstraintRow, si, simulated_evaluation_table};
use crate::direct_search::{NoDesign, SearchError, SearchOptimum, SearchReport, end_name};
use crate::evaluate::{DesignReport, PerformanceReport};
use crate::robust::{Robustness, Sensitivity};
use crate::simulate::report::{Case, GaitFigures, SimulationReport, VerticalFigures};
use crate::verdict::{Validation, Verdict};

/// The vertical figures in words: `Lambda 0.94; least N 0.00 m g, 2.0 lift-offs a period,
/// flight 0.120 of it`.
pub fn vertical_line(v: &VerticalFigures) -> String {
    let mut s = format!("Lambda {:.3}", v.lambda);
    match (v.min_normal_force_ratio, v.lift_offs, v.flight_fraction) {
        (Some(n), Some(l), Some(f)) => s.push_str(&format!(
            "; least normal force {n:.3} m g, {l:.2} lift-offs a period, in flight {f:.3} of it"
        )),
        _ => s.push_str(" (vertical motion not simulated; `vertical = true` in [simulation])"),
    }
    s
}

/// The simulation's verdict on a formula answer: the verdict, the simulated speed, its ratio
/// to the formula's (`null` where the formula's is 0), whether it settled, the slip fraction
/// and the vertical figures (`null` where not simulated).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ValidationDocument {
    /// `walks`, `slower`, `does_not_walk` ...
    pub verdict: &'static str,
    /// The simulated speed, m/s.
    pub simulated_speed: f64,
    /// Simulated speed over the formula's.
    pub ratio: Option<f64>,
    /// Whether the run settled.
    pub settled: bool,
    /// The run's slip fraction.
    pub slip_fraction: f64,
    /// The vertical figures.
    pub vertical: Option<VerticalFigures>,
}

impl ValidationDocument {
    /// The document of `v`.
    pub fn of(v: &Validation) -> Self {
        Self {
            verdict: v.verdict.name(),
            simulated_speed: v.simulated_speed,
            ratio: v.ratio,
            settled: v.settled,
            slip_fraction: v.slip_fraction,
            vertical: v.vertical,
        }
    }
}

/// One line: the verdict and the two speeds.
pub fn validation_line(v: &Validation, formula_speed: f64) -> String {
    let ratio = v.ratio.map_or_else(
        || "formula speed 0".to_string(),
        |r| format!("{:.3} of the formula", r),
    );
    let vertical = v
        .vertical
        .as_ref()
        .map_or(String::new(), |x| format!("; {}", vertical_line(x)));
    format!(
        "simulation verdict: {} (simulated {}, formula {}, {ratio}, slip fraction {:.3}, {}{vertical})",
        v.verdict.name(),
        si(v.simulated_speed, "m/s"),
        si(formula_speed, "m/s"),
        v.slip_fraction,
        if v.settled { "settled" } else { "not settled" }
    )
}

/// A warning for stderr when the verdict is not `walks`.
pub fn validation_warning(v: &Validation, what: &str) -> Option<String> {
    (v.verdict != Verdict::Walks).then(|| {
        format!(
            "warning: {what}: the simulation says `{}`: the formula's speed is not what this leg does",
            v.verdict.name()
        )
    })
}

/// One damping case of a simulated answer.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CaseDocument {
    /// The case's modal damping ratio.
    pub damping_ratio: f64,
    /// Its simulated speed, m/s.
    pub speed: f64,
    /// Whether it settled.
    pub settled: bool,
    /// Its slip fraction.
    pub slip_fraction: f64,
    /// Its steady gait, where found.
    pub gait: Option<GaitFigures>,
}

/// The simulated figures of the simulation model's answer (the worst damping case's), and
/// each case.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SimulatedDocument {
    /// Simulated speed, m/s.
    pub speed: f64,
    /// Simulated step length, m.
    pub step_length: f64,
    /// Relative spread of the last steps.
    pub step_spread: f64,
    /// Slip fraction.
    pub slip_fraction: f64,
    /// Whether the run settled.
    pub settled: bool,
    /// The period of the settled orbit, in drive periods.
    pub orbit_period: usize,
    /// Periods simulated.
    pub periods: usize,
    /// The vertical figures.
    pub vertical: VerticalFigures,
    /// The steady gait, where found.
    pub gait: Option<GaitFigures>,
    /// Every damping case.
    pub cases: Vec<CaseDocument>,
}

impl SimulatedDocument {
    /// The document of `r`.
    pub fn of(r: &SimulationReport) -> Self {
        let s = &r.simulated;
        let case = |c: &Case| CaseDocument {
            damping_ratio: c.damping_ratio,
            speed: c.speed,
            settled: c.settled,
            slip_fraction: c.slip_fraction,
            gait: c.gait.clone(),
        };
        Self {
            speed: s.speed,
            step_length: s.step_length,
            step_spread: s.step_spread,
            slip_fraction: s.slip_fraction,
            settled: s.settled,
            orbit_period: s.orbit_period,
            periods: r.periods,
            vertical: s.vertical,
            gait: s.gait.clone(),
            cases: r.cases.iter().map(case).collect(),
        }
    }
}

/// The simulation model's answer when no design meets the constraints: the reason, and the
/// formula's `infeasibility` where it found one.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct NoDesignDocument {
    /// `simulation`.
    pub model: &'static str,
    /// `infeasible`.
    pub status: &'static str,
    /// Why there is no design.
    pub reason: String,
    /// What the formula's least violating point violates.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasibility: Option<InfeasibilityDocument>,
}

impl NoDesignDocument {
    /// No design, for `reason`.
    pub fn new(reason: String) -> Self {
        Self {
            model: "simulation",
            status: "infeasible",
            reason,
            infeasibility: None,
        }
    }

    /// The document of `e`.
    pub fn of(e: &NoDesign) -> Self {
        Self {
            infeasibility: e.infeasibility.as_ref().map(InfeasibilityDocument::of),
            ..Self::new(SearchError::Infeasible(e.clone()).to_string())
        }
    }
}

/// A constraint of the simulation model's answer: its value against its limit, and whether
/// it lies within one poll step of it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SearchedConstraint {
    /// The constraint's value against its limit.
    #[serde(flatten)]
    pub constraint: ConstraintRow,
    /// Whether it lies within one poll step of its limit.
    pub active: bool,
}

/// A free variable's range in the simulation model's answer.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SearchedBound {
    /// The variable's key.
    pub variable: &'static str,
    /// Lower end, SI.
    pub low: f64,
    /// Upper end, SI.
    pub high: f64,
    /// The value, SI.
    pub value: f64,
    /// Whether it lies within one poll step of an end.
    pub active: bool,
    /// That end (`lower` or `upper`), if any.
    pub end: Option<&'static str>,
}

/// The simulation model's optimum: status, design, the formula's and the simulated figures,
/// the verdict, constraints, bounds and the search's evidence; then how far it holds (its
/// `robustness` over `[tolerances]`, else its fragility, `sensitivity`) and, for a robust
/// goal, the `objective`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SearchDocument {
    /// `simulation`.
    pub model: &'static str,
    /// `optimal` or `not_converged`.
    pub status: &'static str,
    /// The design's values.
    pub design: DesignReport,
    /// The formula's figures.
    pub performance: PerformanceReport,
    /// The simulated figures.
    pub simulated: SimulatedDocument,
    /// The verdict against the formula.
    pub validation: ValidationDocument,
    /// Every constraint.
    pub constraints: Vec<SearchedConstraint>,
    /// Every free variable's range.
    pub bounds: Vec<SearchedBound>,
    /// The search's evidence.
    pub solver: SearchReport,
    /// The spread of the speed over `[tolerances]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robustness: Option<Robustness>,
    /// The speed with the damping and the modes varied.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<Sensitivity>,
    /// The robust goal and the nominal optimum it started from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveDocument>,
}

impl SearchDocument {
    /// The document of `o`, without the figures of how far it holds.
    pub fn of(o: &SearchOptimum) -> Self {
        let constraints = o
            .constraints()
            .into_iter()
            .map(|(c, active)| SearchedConstraint {
                constraint: ConstraintRow::of(c),
                active,
            })
            .collect();
        let bounds = o
            .bounds()
            .into_iter()
            .map(|(var, low, high, end)| SearchedBound {
                variable: var.key(),
                low,
                high,
                value: o.evaluation.design.get(var),
                active: end.is_some(),
                end: end.map(end_name),
            })
            .collect();
        Self {
            model: "simulation",
            status: o.status.name(),
            design: o.evaluation.design,
            performance: o.evaluation.performance,
            simulated: SimulatedDocument::of(&o.simulation),
            validation: ValidationDocument::of(&o.validation),
            constraints,
            bounds,
            solver: o.solver.clone(),
            robustness: None,
            sensitivity: None,
            objective: None,
        }
    }
}

/// The simulation model's performance: the simulated speed, the verdict against the
/// formula, the simulated step and slip fraction.
fn simulated_rows(o: &SearchOptimum) -> Vec<(&'static str, String)> {
    let (s, v) = (&o.simulation.simulated, &o.validation);
    let verdict = match v.ratio {
        Some(r) => format!("{} ({r:.3} of the formula)", v.verdict.name()),
        None => format!("{} (formula speed 0)", v.verdict.name()),
    };
    vec![
        ("simulated speed v", si(s.speed, "m/s")),
        ("verdict", verdict),
        ("simulated step length d", si(s.step_length, "m")),
        ("slip fraction", format!("{:.3}", s.slip_fraction)),
    ]
}

/// The text report of `optimize --model simulation`.
pub fn search_table(o: &SearchOptimum, title: &str) -> String {
    let mut s = format!(
        "model: simulation (the time-domain simulation's average speed)\nstatus: {}\n\n",
        o.status.name()
    );
    let r = &o.simulation;
    s.push_str(&simulated_evaluation_table(
        &o.evaluation,
        title,
        &simulated_rows(o),
    ));
    let orbit = match (r.settled, r.orbit_period) {
        (true, 1) => "settled".to_string(),
        (true, k) => format!("settled to a period-{k} orbit"),
        _ => "NOT settled (mean of the last periods)".to_string(),
    };
    s.push_str(&format!(
        "\nsimulation: {} modes, {} periods from rest, {orbit}; slip fraction {:.3}\n{}\ngait: {}\n",
        r.modes,
        r.periods,
        r.simulated.slip_fraction,
        vertical_line(&r.simulated.vertical),
        super::simulation::gait_line(
            r.simulated.gait.as_ref(),
            o.evaluation.design.frequency,
            r.simulated.vertical.simulated
        )
    ));
    if r.cases.len() > 1 {
        for c in &r.cases {
            s.push_str(&format!(
                "  damping {:<8.4} {:>14}  {}\n",
                c.damping_ratio,
                si(c.speed, "m/s"),
                if c.settled { "settled" } else { "NOT settled" }
            ));
        }
    }
    s.push_str("\nwithin one poll step of their limits (no shadow prices in this model)\n");
    let active = o.active_names();
    for name in &active {
        match name.split_once(':') {
            Some((variable, end)) => s.push_str(&format!("  {variable} ({end} bound)\n")),
            None => s.push_str(&format!("  {name}\n")),
        }
    }
    if active.is_empty() {
        s.push_str("  none\n");
    }
    let w = &o.solver;
    s.push_str(&format!(
        "\nsolver: {} starts ({} formula optima under frequency caps), {} compass searches, best from {}\n\
         {} simulations ({} periods), final poll at step {} (log) gained {:.2e} (tolerance {:.0e}), wall time {:.2} s\n",
        w.starts, w.ladder_starts, w.local_searches, w.best_origin, w.simulations, w.periods, w.poll_step,
        w.poll_gain, w.gain_tolerance, w.wall_time
    ));
    s
}
