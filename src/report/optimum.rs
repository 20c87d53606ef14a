//! Reports of an optimisation: the design, its certificate and the solver's evidence.

use schemars::JsonSchema;
use serde::Serialize;

use super::{ConstraintRow, evaluation_table, si};
use crate::evaluate::{DesignReport, PerformanceReport};
use crate::optimize::kkt::{BoundCertificate, End};
use crate::optimize::{Infeasibility, Optimum, Status};

/// A constraint of the formula's optimum with its certificate; no prices (`null`) at an
/// infeasible point, which they would price though it is not one.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct PricedConstraint {
    /// The constraint's value against its limit.
    #[serde(flatten)]
    pub constraint: ConstraintRow,
    /// Whether its slack is below the certificate's active slack.
    pub active: bool,
    /// Multiplier in speed units (m/s per unit of scaled slack).
    pub multiplier: f64,
    /// Speed gained per unit the limit is relaxed, m/s per SI unit of the limit.
    pub shadow_price: Option<f64>,
    /// Speed gained per unit the file's key is relaxed.
    pub shadow_price_per_key_unit: Option<f64>,
}

/// A free variable's range with its certificate.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CertifiedBound {
    /// The variable's key.
    pub variable: &'static str,
    /// Lower end, SI.
    pub low: f64,
    /// Upper end, SI.
    pub high: f64,
    /// The value, SI.
    pub value: f64,
    /// Whether it sits on an end.
    pub active: bool,
    /// The end it sits on, if any.
    pub end: Option<End>,
    /// Multiplier in speed units.
    pub multiplier: f64,
    /// Speed gained per unit the active end is relaxed, m/s per SI unit of the variable.
    pub shadow_price: f64,
}

/// The multistart's evidence and the certificate's residuals.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SolverDocument {
    /// Multistart points.
    pub starts: usize,
    /// Starts that converged.
    pub converged_starts: usize,
    /// Starts stopped on joining an earlier start's basin.
    pub merged_starts: usize,
    /// The start of the answer, if any.
    pub best_start: Option<usize>,
    /// How the best start ended.
    pub best_ending: String,
    /// SQP iterations in all.
    pub iterations: u64,
    /// QPs in all.
    pub qps: usize,
    /// SQP iterations of the best start.
    pub best_iterations: u64,
    /// QPs of the best start.
    pub best_qps: usize,
    /// KKT residual of the answer.
    pub kkt_residual: f64,
    /// Its stationarity residual.
    pub stationarity: f64,
    /// Its constraint violation.
    pub violation: f64,
    /// Its complementarity residual.
    pub complementarity: f64,
    /// Wall time, s.
    pub wall_time: f64,
}

/// What an infeasible answer violates: the constraint, and the smallest scaled violation.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct InfeasibilityDocument {
    /// The constraint (or bound) no start satisfied.
    pub constraint: &'static str,
    /// The least violating point's largest scaled violation.
    pub smallest_violation: f64,
}

impl InfeasibilityDocument {
    /// The document of `i`.
    pub fn of(i: &Infeasibility) -> Self {
        Self {
            constraint: i.violated.name(),
            smallest_violation: i.smallest_violation,
        }
    }
}

/// The formula model's optimum: status, design, figures, constraints and bounds with their
/// certificate, the solver's evidence, and what an infeasible answer violates.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct OptimumDocument {
    /// `optimal`, `infeasible` or `not_converged`.
    pub status: &'static str,
    /// The design's values.
    pub design: DesignReport,
    /// The formula's figures.
    pub performance: PerformanceReport,
    /// Every constraint, with its certificate.
    pub constraints: Vec<PricedConstraint>,
    /// Every free variable's range, with its certificate.
    pub bounds: Vec<CertifiedBound>,
    /// The solver's evidence.
    pub solver: SolverDocument,
    /// Present where the answer is infeasible.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasibility: Option<InfeasibilityDocument>,
}

impl OptimumDocument {
    /// The document of `o`.
    pub fn of(o: &Optimum) -> Self {
        let constraints = o
            .evaluation
            .constraints
            .iter()
            .zip(&o.certificate.constraints)
            .map(|(c, cert)| {
                let price = |x: f64| (o.status != Status::Infeasible).then_some(x);
                PricedConstraint {
                    constraint: ConstraintRow::of(c),
                    active: cert.active,
                    multiplier: cert.multiplier,
                    shadow_price: price(cert.shadow_price),
                    shadow_price_per_key_unit: price(cert.shadow_price * c.limit_per_key),
                }
            })
            .collect();
        let bounds = o
            .certificate
            .bounds
            .iter()
            .map(CertifiedBound::of)
            .collect();
        Self {
            status: o.status.name(),
            design: o.evaluation.design,
            performance: o.evaluation.performance,
            constraints,
            bounds,
            solver: SolverDocument::of(o),
            infeasibility: o.infeasibility.as_ref().map(InfeasibilityDocument::of),
        }
    }
}

impl CertifiedBound {
    fn of(b: &BoundCertificate) -> Self {
        Self {
            variable: b.variable.key(),
            low: b.low,
            high: b.high,
            value: b.value,
            active: b.active.is_some(),
            end: b.active,
            multiplier: b.multiplier,
            shadow_price: b.shadow_price,
        }
    }
}

impl SolverDocument {
    fn of(o: &Optimum) -> Self {
        let r = &o.solver;
        Self {
            starts: r.starts,
            converged_starts: r.converged_starts,
            merged_starts: r.merged_starts,
            best_start: r.best_start,
            best_ending: r.best_ending.clone(),
            iterations: r.iterations,
            qps: r.qps,
            best_iterations: r.best_iterations,
            best_qps: r.best_qps,
            kkt_residual: r.kkt_residual,
            stationarity: o.certificate.stationarity,
            violation: o.certificate.violation,
            complementarity: o.certificate.complementarity,
            wall_time: r.wall_time,
        }
    }
}

/// The text report of `optimize`.
pub fn optimum_table(o: &Optimum, title: &str) -> String {
    let mut s = format!("status: {}\n", o.status.name());
    if let Some(i) = &o.infeasibility {
        let (name, violation) = (i.violated.name(), i.smallest_violation);
        s.push_str(&format!(
            "infeasible: no start satisfied `{name}`; its smallest scaled violation was {violation:.3e}\n\
             (the design below is the least violating point found)\n"
        ));
    }
    s.push('\n');
    s.push_str(&evaluation_table(&o.evaluation, title));
    if o.status == Status::Infeasible {
        s.push_str(
            "\nno shadow prices: the point is infeasible (see the violated constraint above)\n",
        );
    } else {
        s.push_str(&shadow_prices(o));
    }
    s.push_str(&solver_lines(o));
    s
}

/// The active constraints and bounds with their shadow prices.
fn shadow_prices(o: &Optimum) -> String {
    let mut s = String::from(
        "\nactive constraints and bounds, with shadow prices (speed gained per unit the file's key is relaxed)\n",
    );
    let mut any = false;
    let constraints = o
        .evaluation
        .constraints
        .iter()
        .zip(&o.certificate.constraints);
    for (c, cert) in constraints.filter(|(_, cert)| cert.active) {
        any = true;
        let (unit, size) = c.kind.key_unit();
        s.push_str(&format!(
            "  {:<22} {} per {unit}\n",
            c.kind.name(),
            si(cert.shadow_price * c.limit_per_key * size, "m/s")
        ));
    }
    for b in o.certificate.bounds.iter().filter(|b| b.active.is_some()) {
        any = true;
        let end = if b.active == Some(End::Lower) {
            "lower"
        } else {
            "upper"
        };
        let unit = b.variable.dimension().si_unit();
        s.push_str(&format!(
            "  {:<22} {} per {unit} ({end} bound {})\n",
            b.variable.key(),
            si(b.shadow_price, "m/s"),
            si(
                if b.active == Some(End::Lower) {
                    b.low
                } else {
                    b.high
                },
                unit
            )
        ));
    }
    if !any {
        s.push_str("  none\n");
    }
    s
}

/// The solver's evidence.
fn solver_lines(o: &Optimum) -> String {
    let r = &o.solver;
    format!(
        "\nsolver: {} starts ({} stopped on joining an earlier start's basin), {} converged, best start {} ({}), {} SQP iterations and {} QPs in all ({} and {} for the best)\n\
         KKT residual {:.2e} (stationarity {:.2e}, violation {:.2e}, complementarity {:.2e}), wall time {:.1} ms\n",
        r.starts,
        r.merged_starts,
        r.converged_starts,
        r.best_start.map_or("-".to_string(), |b| b.to_string()),
        r.best_ending,
        r.iterations,
        r.qps,
        r.best_iterations,
        r.best_qps,
        r.kkt_residual,
        o.certificate.stationarity,
        o.certificate.violation,
        o.certificate.complementarity,
        r.wall_time * 1e3
    )
}
