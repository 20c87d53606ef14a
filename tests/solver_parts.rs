//! The optimiser's parts on a program whose optimum is known in closed form: the Newton
//! polish on a given active set, and the SQP solver itself (through argmin, as the
//! optimiser runs it), with its multipliers.
//!
//! The program is the fixed leg of `common::fixed_leg` with the voltage and the drive
//! frequency free (log variables `x = (ln V0, ln f)`). From eqs. 41-44,
//! `v = theta (c1 - mu alpha_F c2)` with `theta = Q f/K` and `alpha_F = 2 m g/Q`, `Q`
//! proportional to `V0`, and `f0`, `c1`, `c2` depending on neither: so
//! `dv/d ln f = v`, `dv/d ln V0 = theta c1 = v / (1 - mu/mu_max)`. The ceiling
//! `g_r = 1 - f/(3 f0)` and the field limit `g_E = 1 - V0/(h_p E_max)` have gradients
//! `-1` along their own variable at the limit, so at the optimum `f = 3 f0`,
//! `V0 = min(V_high, h_p E_max)`, the multipliers (for the objective `v/s`) are
//! `lambda_r = v/s` and, on the voltage's limit (the field's or the bound's),
//! `v / ((1 - mu/mu_max) s)`: their ratio is `1/(1 - mu/mu_max)` whatever the scale `s`.

mod common;

use argmin::core::{Executor, State};
use common::fixed_leg;
use nalgebra::DVector;
use stickslip::constraints::ConstraintKind;
use stickslip::evaluate::Evaluation;
use stickslip::model::Variable;
use stickslip::optimize::active::ActiveSet;
use stickslip::optimize::kkt;
use stickslip::optimize::nlp::Nlp;
use stickslip::optimize::polish::polish;
use stickslip::optimize::sqp::{Ending, Sqp, SqpSettings};
use stickslip::problem::Problem;

/// PZT-5H's drive-field limit (0.35 V/um) times `h_p` = 150 um: the field-limited voltage.
const FIELD_VOLTAGE: f64 = 0.35e6 * 150e-6;

/// The voltage free up to 150 V: the field limit decides it (52.5 V).
fn field_limited() -> Problem {
    fixed_leg(r#"["10 V", "150 V"]"#)
}

/// The voltage free up to 40 V, below the field limit: its bound decides it.
fn bound_limited() -> Problem {
    fixed_leg(r#"["10 V", "40 V"]"#)
}

fn program(p: &Problem) -> Nlp<'_> {
    Nlp::new(p, p.bounds.as_ref().expect("bounds"))
}

/// The index of a free variable, and of a constraint, in the program.
fn variable(nlp: &Nlp, v: Variable) -> usize {
    nlp.free.iter().position(|&f| f == v).expect("free")
}

fn constraint(nlp: &Nlp, kind: ConstraintKind) -> usize {
    nlp.constraints
        .iter()
        .position(|c| c.kind == kind)
        .expect("imposed")
}

/// The active set of the constraints `kinds`, no bound.
fn holding(nlp: &Nlp, kinds: &[ConstraintKind]) -> ActiveSet {
    let mut constraints: Vec<usize> = kinds.iter().map(|&k| constraint(nlp, k)).collect();
    constraints.sort_unstable();
    ActiveSet {
        constraints,
        ..ActiveSet::EMPTY
    }
}

/// The point `(V0, f)` in the program's log variables.
fn point(nlp: &Nlp, voltage: f64, frequency: f64) -> DVector<f64> {
    let mut x = DVector::zeros(nlp.dim());
    x[variable(nlp, Variable::Voltage)] = voltage.ln();
    x[variable(nlp, Variable::Frequency)] = frequency.ln();
    x
}

/// `f0` of the fixed leg (eq. 30), which no free variable changes.
fn natural_frequency(p: &Problem, nlp: &Nlp) -> f64 {
    let x = point(nlp, 20.0, 1000.0);
    Evaluation::new(p, &nlp.design(&x))
        .performance
        .natural_frequency
}

/// The design's voltage and frequency at a point.
fn voltage_and_frequency(nlp: &Nlp, x: &DVector<f64>) -> (f64, f64) {
    let d = nlp.design(x);
    (d.voltage, d.frequency)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_polish_lands_on_the_vertex_of_two_active_constraints() {
    let p = field_limited();
    let nlp = program(&p);
    let f0 = natural_frequency(&p, &nlp);
    // 1% and 2% off the vertex; the set holds the ceiling and the field limit.
    let x0 = point(&nlp, FIELD_VOLTAGE * 0.99, 3.0 * f0 * 1.02);
    let active = holding(
        &nlp,
        &[ConstraintKind::MaxFrequencyRatio, ConstraintKind::MaxField],
    );
    let x = polish(&nlp, &x0, &active).expect("a KKT point of this set");
    let (v, f) = voltage_and_frequency(&nlp, &x);
    // Newton on two equations linear in the log variables: exact to rounding.
    assert!(relative(v, FIELD_VOLTAGE) < 1e-13, "{v} vs {FIELD_VOLTAGE}");
    assert!(relative(f, 3.0 * f0) < 1e-13, "{f} vs {}", 3.0 * f0);
}

#[test]
fn the_polish_holds_a_bound_at_its_exact_end() {
    let p = bound_limited();
    let nlp = program(&p);
    let f0 = natural_frequency(&p, &nlp);
    let x0 = point(&nlp, 39.0, 3.0 * f0 * 0.97);
    let mut active = holding(&nlp, &[ConstraintKind::MaxFrequencyRatio]);
    active.at_upper.push(variable(&nlp, Variable::Voltage));
    let x = polish(&nlp, &x0, &active).expect("a KKT point of this set");
    let (v, f) = voltage_and_frequency(&nlp, &x);
    // The bound comes back as the file's value itself.
    assert_eq!(v, 40.0);
    assert!(relative(f, 3.0 * f0) < 1e-13, "{f} vs {}", 3.0 * f0);
}

#[test]
fn the_polish_refuses_a_set_whose_multiplier_has_the_wrong_sign() {
    // Holding f = 2 f0 (the stick condition) where v grows with f: the lower limit's
    // multiplier is -v/s < 0, so that point is no KKT point and the polish says so.
    let p = field_limited();
    let nlp = program(&p);
    let f0 = natural_frequency(&p, &nlp);
    let x0 = point(&nlp, FIELD_VOLTAGE * 0.99, 2.0 * f0 * 1.01);
    let active = holding(
        &nlp,
        &[ConstraintKind::MinFrequencyRatio, ConstraintKind::MaxField],
    );
    assert_eq!(polish(&nlp, &x0, &active), None);
}

/// Runs the optimiser's SQP solver from `x0` for up to 200 iterations.
fn sqp(nlp: &Nlp, x0: DVector<f64>) -> (DVector<f64>, Sqp) {
    let solver = Sqp::new(SqpSettings::default(), nlp.dim(), nlp.constraints.len());
    let r = Executor::new(nlp.clone(), solver)
        .configure(|s| s.param(x0).max_iters(200))
        .timer(false)
        .run()
        .expect("the run ends");
    let x = r.state().get_param().expect("a point").clone();
    (x, r.solver)
}

/// `1/(1 - mu/mu_max)` at a point: the ratio of the voltage limit's multiplier to the
/// ceiling's (see the file's head).
fn multiplier_ratio(p: &Problem, nlp: &Nlp, x: &DVector<f64>) -> f64 {
    let mu_max = Evaluation::new(p, &nlp.design(x)).performance.mu_max;
    1.0 / (1.0 - p.friction / mu_max)
}

#[test]
fn the_sqp_finds_the_closed_form_optimum_and_its_multipliers() {
    let p = field_limited();
    let nlp = program(&p);
    let f0 = natural_frequency(&p, &nlp);
    // From inside the box, far from the vertex: 20 V at 2.5 f0.
    let (x, solver) = sqp(&nlp, point(&nlp, 20.0, 2.5 * f0));
    assert_eq!(solver.ending(), Some(&Ending::Converged));
    let (v, f) = voltage_and_frequency(&nlp, &x);
    // The SQP stops on its KKT test at 1e-9 (steps in log variables).
    assert!(relative(v, FIELD_VOLTAGE) < 1e-8, "{v} vs {FIELD_VOLTAGE}");
    assert!(relative(f, 3.0 * f0) < 1e-8, "{f} vs {}", 3.0 * f0);
    let (lambda, (lower, upper)) = solver.multipliers();
    let (r, e) = (
        constraint(&nlp, ConstraintKind::MaxFrequencyRatio),
        constraint(&nlp, ConstraintKind::MaxField),
    );
    assert!(lambda[r] > 0.0, "{lambda}");
    // The QP's multipliers at the solution, to the QP's accuracy (1e-11 duality gap).
    let ratio = multiplier_ratio(&p, &nlp, &x);
    assert!(
        relative(lambda[e] / lambda[r], ratio) < 1e-6,
        "{lambda} vs {ratio}"
    );
    for (i, &l) in lambda.iter().enumerate() {
        if i != r && i != e {
            assert!(l.abs() < 1e-9 * lambda[r], "inactive {i}: {lambda}");
        }
    }
    assert!(lower.amax() < 1e-9 * lambda[r] && upper.amax() < 1e-9 * lambda[r]);
    // The certificate's multipliers, found independently by NNLS on the exact gradients
    // (in speed units: lambda_r = v, lambda_E = v/(1 - mu/mu_max)).
    let cert = kkt::certificate(&nlp, &x);
    let speed = cert.objective;
    let (cr, ce) = (&cert.constraints[r], &cert.constraints[e]);
    assert!(
        relative(cr.multiplier, speed) < 1e-6,
        "{} vs {speed}",
        cr.multiplier
    );
    assert!(relative(ce.multiplier, speed * ratio) < 1e-6);
}

#[test]
fn the_sqp_takes_a_bound_multiplier_where_a_bound_decides() {
    let p = bound_limited();
    let nlp = program(&p);
    let f0 = natural_frequency(&p, &nlp);
    let (x, solver) = sqp(&nlp, point(&nlp, 15.0, 2.2 * f0));
    assert_eq!(solver.ending(), Some(&Ending::Converged));
    let (v, f) = voltage_and_frequency(&nlp, &x);
    assert!(relative(v, 40.0) < 1e-8, "{v}");
    assert!(relative(f, 3.0 * f0) < 1e-8, "{f} vs {}", 3.0 * f0);
    let (lambda, (_, upper)) = solver.multipliers();
    let r = constraint(&nlp, ConstraintKind::MaxFrequencyRatio);
    let at = variable(&nlp, Variable::Voltage);
    let ratio = multiplier_ratio(&p, &nlp, &x);
    assert!(
        relative(upper[at] / lambda[r], ratio) < 1e-6,
        "{upper} / {lambda} vs {ratio}"
    );
    // the field limit is not reached: 40 V over 150 um is 0.27 V/um < 0.35
    assert!(lambda[constraint(&nlp, ConstraintKind::MaxField)].abs() < 1e-9 * lambda[r]);
}
