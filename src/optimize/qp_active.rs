//! The SQP sub-step solved on a predicted active set. Near a solution the QP's active set
//! stops changing from one iteration to the next, and on a known active set the QP is one
//! linear KKT solve. The solution is accepted only where it satisfies every KKT condition of
//! the whole QP (primal feasibility, signs of the multipliers); the QP being strictly convex,
//! that makes it the QP's unique solution, the same one Clarabel would approach. Otherwise
//! the caller solves the QP by [`QpStep::solve`] (the dual active-set method, then
//! Clarabel).

use nalgebra::{DMatrix, DVector};

use super::active::{self, ActiveSet};
use super::qp::{QpSolution, QpStep};

/// Relative tolerance of the KKT conditions checked on a predicted active set.
const ACCEPT: f64 = 1e-12;

/// Most active-set corrections before the QP goes to [`QpStep::solve`].
const CORRECTIONS: usize = 6;

impl ActiveSet {
    /// The constraints and step limits a QP solution holds with a clear multiplier (above
    /// [`QP_MULTIPLIER`](active::QP_MULTIPLIER) of `1 +` the largest).
    pub fn of_solution(qp: &QpSolution) -> Self {
        let (ml, mu) = &qp.bound_multipliers;
        let level = active::clear_level(active::QP_MULTIPLIER, &[&qp.multipliers, ml, mu]);
        ActiveSet {
            constraints: active::above(&qp.multipliers, level),
            at_lower: active::above(ml, level),
            at_upper: active::above(mu, level),
        }
    }
}

impl QpStep<'_> {
    /// The QP's solution from a predicted active set, corrected by a few primal-dual
    /// active-set steps (rows that the step violates join, rows with a negative multiplier
    /// leave); `None` if that does not reach a point meeting every KKT condition.
    pub fn solve_near(&self, guess: &ActiveSet) -> Option<QpSolution> {
        let mut working = guess.clone();
        for _ in 0..CORRECTIONS {
            let s = self.solve_on(&working)?;
            if self.satisfies_kkt(&s) {
                return Some(s);
            }
            let next = self.corrected(&working, &s);
            if next == working {
                return None;
            }
            working = next;
        }
        None
    }

    /// The active set after one primal-dual step from `s`, the solution on `working`.
    fn corrected(&self, working: &ActiveSet, s: &QpSolution) -> ActiveSet {
        let (ml, mu) = &s.bound_multipliers;
        let (primal, dual) = self.tolerances(s);
        let linearised = self.slacks + self.jacobian * &s.step;
        let keep = |set: &[usize], mult: &DVector<f64>| -> Vec<usize> {
            set.iter().copied().filter(|&i| mult[i] >= -dual).collect()
        };
        let mut next = ActiveSet {
            constraints: keep(&working.constraints, &s.multipliers),
            at_lower: keep(&working.at_lower, ml),
            at_upper: keep(&working.at_upper, mu),
        };
        for i in 0..linearised.len() {
            if linearised[i] < -primal && !next.constraints.contains(&i) {
                next.constraints.push(i);
            }
        }
        next.constraints.sort_unstable();
        for j in 0..s.step.len() {
            if s.step[j] < self.step_lower[j] - primal && !next.at_lower.contains(&j) {
                next.at_lower.push(j);
            } else if s.step[j] > self.step_upper[j] + primal && !next.at_upper.contains(&j) {
                next.at_upper.push(j);
            }
        }
        next.at_lower.sort_unstable();
        next.at_upper.sort_unstable();
        next
    }

    /// The solution on the active set `guess`, whether or not it is the QP's; `None` where
    /// the KKT system on it is singular.
    fn solve_on(&self, guess: &ActiveSet) -> Option<QpSolution> {
        let n = self.gradient.len();
        let mut d = DVector::zeros(n);
        let mut fixed = vec![false; n];
        for (set, ends) in [
            (&guess.at_lower, &self.step_lower),
            (&guess.at_upper, &self.step_upper),
        ] {
            for &j in set {
                if fixed[j] {
                    return None;
                }
                d[j] = ends[j];
                fixed[j] = true;
            }
        }
        let free: Vec<usize> = (0..n).filter(|&j| !fixed[j]).collect();
        let lambda_w = self.solve_equalities(&free, &guess.constraints, &mut d)?;
        let mut multipliers = DVector::zeros(self.slacks.len());
        for (k, &i) in guess.constraints.iter().enumerate() {
            multipliers[i] = lambda_w[k];
        }
        // The bound multipliers from stationarity B d + c - J' lambda - ml + mu = 0.
        let r = self.hessian * &d + self.gradient - self.jacobian.transpose() * &multipliers;
        let mut ml = DVector::zeros(n);
        let mut mu = DVector::zeros(n);
        guess.at_lower.iter().for_each(|&j| ml[j] = r[j]);
        guess.at_upper.iter().for_each(|&j| mu[j] = -r[j]);
        let solution = QpSolution {
            step: d,
            multipliers,
            bound_multipliers: (ml, mu),
            elastic: false,
            qps: 1,
        };
        Some(solution)
    }

    /// Solves `B_FF d_F - J_WF' l = -c_F - B_Fx d_x`, `-J_WF d_F = g_W + J_Wx d_x` for the
    /// free components of `d` (written into it) and returns the multipliers `l`.
    fn solve_equalities(
        &self,
        free: &[usize],
        working: &[usize],
        d: &mut DVector<f64>,
    ) -> Option<DVector<f64>> {
        let (k, a) = (free.len(), working.len());
        if a > k {
            return None;
        }
        if k == 0 {
            return Some(DVector::zeros(0));
        }
        let bd = self.hessian * &*d;
        let jd = self.jacobian * &*d;
        let mut kkt = DMatrix::zeros(k + a, k + a);
        let mut rhs = DVector::zeros(k + a);
        for (r, &i) in free.iter().enumerate() {
            for (c, &j) in free.iter().enumerate() {
                kkt[(r, c)] = self.hessian[(i, j)];
            }
            for (c, &w) in working.iter().enumerate() {
                kkt[(r, k + c)] = -self.jacobian[(w, i)];
                kkt[(k + c, r)] = -self.jacobian[(w, i)];
            }
            rhs[r] = -self.gradient[i] - bd[i];
        }
        for (c, &w) in working.iter().enumerate() {
            rhs[k + c] = self.slacks[w] + jd[w];
        }
        // One step of iterative refinement: partial pivoting on a Hessian much larger than
        // the constraint rows leaves those rows' residuals far above the acceptance test.
        let lu = kkt.clone().lu();
        let mut z = lu.solve(&rhs)?;
        z += lu.solve(&(&rhs - &kkt * &z))?;
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
        for (r, &i) in free.iter().enumerate() {
            d[i] = z[r];
        }
        Some(z.rows(k, a).into_owned())
    }

    /// Whether a candidate meets the whole QP's KKT conditions: every linearised constraint
    /// and step limit holds, every multiplier is non-negative (to [`ACCEPT`], relative).
    fn satisfies_kkt(&self, s: &QpSolution) -> bool {
        let (ml, mu) = &s.bound_multipliers;
        let (primal, dual) = self.tolerances(s);
        let linearised = self.slacks + self.jacobian * &s.step;
        let signs = s.multipliers.iter().chain(ml.iter()).chain(mu.iter());
        let within = (0..s.step.len()).all(|j| {
            s.step[j] >= self.step_lower[j] - primal && s.step[j] <= self.step_upper[j] + primal
        });
        within
            && linearised.iter().all(|&v| v >= -primal)
            && signs.clone().all(|&v| v >= -dual)
            && signs.into_iter().all(|v| v.is_finite())
    }

    /// The primal and dual tolerances of the KKT test at `s`: [`ACCEPT`] relative.
    fn tolerances(&self, s: &QpSolution) -> (f64, f64) {
        let primal = ACCEPT * (1.0 + self.slacks.amax());
        let dual = ACCEPT * (1.0 + self.gradient.amax().max(s.multipliers.amax()));
        (primal, dual)
    }
}

#[cfg(test)]
mod tests {
    use super::super::dual::{self, DualEnd};
    use super::*;
    use proptest::prelude::*;

    /// A QP's `B`, `c`, `g` and `J`.
    type Qp = (DMatrix<f64>, DVector<f64>, DVector<f64>, DMatrix<f64>);

    /// A strictly convex QP (`B = L L' + I/2`) with `m` random linear constraints.
    fn qp(n: usize, m: usize, data: &[f64]) -> Qp {
        let mut k = 0;
        let mut next = || {
            k += 1;
            data[k % data.len()] * (1.0 + (k % 7) as f64 / 7.0)
        };
        let l = DMatrix::from_fn(n, n, |_, _| next());
        let b = &l * l.transpose() + DMatrix::identity(n, n) * 0.5;
        let c = DVector::from_fn(n, |_, _| next());
        let g = DVector::from_fn(m, |_, _| next());
        let j = DMatrix::from_fn(m, n, |_, _| next());
        (b, c, g, j)
    }

    /// How far Clarabel's answer may be from the exact one. It stops at a duality gap of
    /// `1e-11` on these order-one QPs, and with `B >= I/2` the objective grows by at least
    /// `|d - d*|^2 / 4` away from the solution, so its step is within `sqrt(4e-11)`, 6.3e-6,
    /// of the QP's (degenerate QPs, rows with no slack, come near that bound).
    const CLARABEL: f64 = 1e-5;

    /// Whether a QP's multipliers at its solution `s` are unique (and so comparable): the
    /// active rows, constraint normals and bound directions, are linearly independent, with
    /// a smallest singular value above 1e-3. Where they are not (a row of zeros held at no
    /// slack, say) any split of the multipliers among them is a solution.
    fn unique_multipliers(step: &QpStep, s: &QpSolution) -> bool {
        let active = ActiveSet::of_solution(s);
        let n = step.gradient.len();
        let mut rows: Vec<DVector<f64>> = active
            .constraints
            .iter()
            .map(|&i| step.jacobian.row(i).transpose())
            .collect();
        for &j in active.at_lower.iter().chain(&active.at_upper) {
            rows.push(DVector::from_fn(n, |k, _| if k == j { 1.0 } else { 0.0 }));
        }
        match rows.len() {
            0 => true,
            k if k > n => false,
            _ => DMatrix::from_columns(&rows).singular_values().min() > 1e-3,
        }
    }

    /// The sub-step of the QP `q` within the box `[-limit, limit]`.
    fn boxed(q: &Qp, limit: f64) -> QpStep<'_> {
        let n = q.1.len();
        QpStep {
            hessian: &q.0,
            gradient: &q.1,
            slacks: &q.2,
            jacobian: &q.3,
            step_lower: DVector::from_element(n, -limit),
            step_upper: DVector::from_element(n, limit),
        }
    }

    proptest! {
        /// On the active set Clarabel's solution shows, and from the empty set when the
        /// corrections succeed, the linear solve gives Clarabel's solution: the QP being
        /// strictly convex, a point meeting its KKT conditions is its unique solution.
        /// Tolerance [`CLARABEL`].
        #[test]
        fn agrees_with_clarabel(n in 2usize..6, m in 1usize..7,
                                data in prop::collection::vec(-1.0f64..1.0, 16)) {
            let q = qp(n, m, &data);
            let step = boxed(&q, 1.0);
            let Ok(reference) = step.solve_by_clarabel(1e6) else { return Ok(()) };
            prop_assume!(!reference.elastic);
            let on_its_set = step.solve_near(&ActiveSet::of_solution(&reference));
            prop_assert!(on_its_set.is_some());
            let unique = unique_multipliers(&step, &reference);
            for s in on_its_set.iter().chain(step.solve_near(&ActiveSet::EMPTY).iter()) {
                prop_assert!((&s.step - &reference.step).amax() < CLARABEL);
                let dual_off = (&s.multipliers - &reference.multipliers).amax();
                prop_assert!(!unique || dual_off < CLARABEL);
            }
        }

        /// The dual active-set method (and the elastic form on its regularised form's active
        /// set, when the box makes the rows inconsistent) gives Clarabel's solution: each is
        /// the strictly convex QP's (or the elastic form's) unique step. Boxes from 0.05 to 1
        /// make some of the QPs inconsistent. Tolerance [`CLARABEL`], relative to the
        /// largest multiplier for the multipliers (the elastic rows carry the penalty, 10).
        #[test]
        fn the_dual_method_agrees_with_clarabel(n in 2usize..6, m in 1usize..7,
                                                 limit in 0.05f64..1.0,
                                                 data in prop::collection::vec(-1.0f64..1.0, 16)) {
            let q = qp(n, m, &data);
            let step = boxed(&q, limit);
            let Ok(reference) = step.solve_by_clarabel(10.0) else { return Ok(()) };
            let s = step.solve(10.0).expect("solves where Clarabel does");
            prop_assert_eq!(s.elastic, reference.elastic);
            let off = (&s.step - &reference.step).amax();
            prop_assert!(off < CLARABEL, "{} against {}", s.step, reference.step);
            // Multipliers are unique where the active rows are independent; in the elastic
            // form each row off its linearised limit has one too (the penalty where it is
            // violated, zero where it holds with slack), whatever the others do.
            let scale = 1.0 + reference.multipliers.amax();
            let linearised = &q.2 + &q.3 * &reference.step;
            let compared: Vec<usize> = (0..m)
                .filter(|&i| match reference.elastic {
                    true => linearised[i].abs() > CLARABEL,
                    false => unique_multipliers(&step, &reference),
                })
                .collect();
            for i in compared {
                let off = (s.multipliers[i] - reference.multipliers[i]).abs();
                prop_assert!(off < CLARABEL * scale, "row {}: {} against {}", i,
                             s.multipliers, reference.multipliers);
            }
        }
    }

    /// The dual method answers by itself (without the fallback to Clarabel) on at least 98%
    /// of 2000 seeded random QPs of the proptests' kind, half of them inconsistent: so the
    /// agreement above is the dual method's, not Clarabel's agreeing with itself.
    #[test]
    fn the_dual_method_rarely_falls_back() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut fell_back, total) = (0, 2000);
        for _ in 0..total {
            let n = 2 + (uniform() * 4.0) as usize;
            let m = 1 + (uniform() * 6.0) as usize;
            let limit = 0.05 + 0.95 * uniform();
            let data: Vec<f64> = (0..16).map(|_| 2.0 * uniform() - 1.0).collect();
            let q = qp(n, m, &data);
            let step = boxed(&q, limit);
            let (a, limits) = step.rows();
            let answered = match dual::solve(&q.0, &q.1, &a, &limits) {
                DualEnd::Solved(held) => step.solve_near(&step.held_set(&held)).is_some(),
                DualEnd::Infeasible => step.solve_elastic_by_dual(10.0).is_some(),
                DualEnd::Failed => false,
            };
            fell_back += usize::from(!answered);
        }
        eprintln!("fell back on {fell_back} of {total}");
        assert!(
            fell_back * 50 <= total,
            "fell back on {fell_back} of {total}"
        );
    }
}
