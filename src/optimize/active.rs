//! Which constraints and bounds count as active: the one [`ActiveSet`] and every rule that
//! fills it, each threshold named and documented here once.
//!
//! A constraint or bound is active when it has a *clear multiplier* (above a fraction of
//! `1 + the largest multiplier`, since an interior-point QP's duals of inactive rows are
//! small but not zero) or when it is *near* (its slack, or the variable's distance to the
//! bound, is below a threshold). Three places ask, for different purposes, and so keep
//! different thresholds:
//!
//! - a QP's solution ([`ActiveSet::of_solution`], the SQP's second-order correction):
//!   multipliers only, at [`QP_MULTIPLIER`];
//! - the SQP's model Hessian ([`HESSIAN`]) and the polish's equations ([`POLISH`]):
//!   multipliers or nearness, by an [`ActiveRule`] (the polish looser, since it holds its
//!   set as equalities and a near constraint left out would be overshot);
//! - the certificate's reported active constraints ([`CERTIFICATE_SLACK`]): nearness
//!   alone, recomputed from the model, so the report depends on the design only.

use nalgebra::DVector;

/// Which constraints and bounds are held as equalities.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveSet {
    /// Constraint indices.
    pub constraints: Vec<usize>,
    /// Variables held at their lower bound.
    pub at_lower: Vec<usize>,
    /// Variables held at their upper bound.
    pub at_upper: Vec<usize>,
}

/// A QP multiplier is clear above this fraction of `1 +` the largest.
pub const QP_MULTIPLIER: f64 = 1e-8;

/// The certificate's rule: a constraint whose scaled slack, or a bound whose relative
/// distance (`x/lower - 1`, `1 - x/upper`), is below this is active.
pub const CERTIFICATE_SLACK: f64 = 1e-7;

/// A rule by multipliers or nearness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveRule {
    /// A multiplier is clear above this fraction of `1 +` the largest multiplier.
    pub multiplier: f64,
    /// A constraint is near when its scaled slack's magnitude is below this.
    pub slack: f64,
    /// A bound is near when the log variable is closer to it than this.
    pub bound_distance: f64,
}

/// The SQP's model Hessian: where the curvature along a constraint's or bound's normal is
/// added (a wrong guess costs a slower step, not a wrong answer).
pub const HESSIAN: ActiveRule = ActiveRule {
    multiplier: QP_MULTIPLIER,
    slack: 1e-6,
    bound_distance: 1e-9,
};

/// The polish: the set held as equalities by Newton's method after the SQP.
pub const POLISH: ActiveRule = ActiveRule {
    multiplier: 1e-7,
    slack: 1e-6,
    bound_distance: 1e-7,
};

/// The multipliers of one point: the constraints' and the lower and upper bounds'.
pub struct Multipliers<'a> {
    /// Of the constraints `g >= 0`.
    pub constraints: &'a DVector<f64>,
    /// Of the lower bounds.
    pub lower: &'a DVector<f64>,
    /// Of the upper bounds.
    pub upper: &'a DVector<f64>,
}

/// `relative * (1 + the largest entry of any of `vectors`)`: the level a multiplier must
/// pass to count as clear.
pub fn clear_level(relative: f64, vectors: &[&DVector<f64>]) -> f64 {
    let largest = vectors.iter().map(|v| v.amax()).fold(0.0, f64::max);
    relative * (1.0 + largest)
}

/// The indices of `v` above `level`.
pub fn above(v: &DVector<f64>, level: f64) -> Vec<usize> {
    (0..v.len()).filter(|&i| v[i] > level).collect()
}

impl ActiveSet {
    /// Nothing held.
    pub const EMPTY: ActiveSet = ActiveSet {
        constraints: Vec::new(),
        at_lower: Vec::new(),
        at_upper: Vec::new(),
    };

    /// The set at point `x` (log variables in `[lower, upper]`, constraint slacks `slacks`)
    /// by `rule`: a clear multiplier or a near constraint or bound.
    pub fn by_rule(
        rule: &ActiveRule,
        x: &DVector<f64>,
        (lower, upper): (&DVector<f64>, &DVector<f64>),
        slacks: &DVector<f64>,
        m: &Multipliers,
    ) -> ActiveSet {
        let level = clear_level(rule.multiplier, &[m.constraints, m.lower, m.upper]);
        ActiveSet {
            constraints: (0..slacks.len())
                .filter(|&i| slacks[i].abs() < rule.slack || m.constraints[i] > level)
                .collect(),
            at_lower: (0..x.len())
                .filter(|&j| x[j] - lower[j] < rule.bound_distance || m.lower[j] > level)
                .collect(),
            at_upper: (0..x.len())
                .filter(|&j| upper[j] - x[j] < rule.bound_distance || m.upper[j] > level)
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_takes_clear_multipliers_and_near_rows() {
        // constraint 0 is near (slack 1e-8 < 1e-6), 1 has a clear multiplier (0.5 above
        // 1e-7 * (1 + 0.5)), 2 neither (a dual of 1e-9 is interior-point noise);
        // variable 0 sits 1e-9 from its lower bound, 1 presses its upper bound.
        let x = DVector::from_vec(vec![1e-9, 0.5]);
        let (lower, upper) = (DVector::zeros(2), DVector::from_element(2, 1.0));
        let slacks = DVector::from_vec(vec![1e-8, 0.3, 0.2]);
        let lambda = DVector::from_vec(vec![0.0, 0.5, 1e-9]);
        let (low, high) = (DVector::zeros(2), DVector::from_vec(vec![0.0, 0.1]));
        let m = Multipliers {
            constraints: &lambda,
            lower: &low,
            upper: &high,
        };
        let set = ActiveSet::by_rule(&POLISH, &x, (&lower, &upper), &slacks, &m);
        assert_eq!(set.constraints, vec![0, 1]);
        assert_eq!(set.at_lower, vec![0]);
        assert_eq!(set.at_upper, vec![1]);
    }
}
