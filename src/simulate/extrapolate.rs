//! A run's periodic orbit reached in fewer periods: reduced rank extrapolation (RRE) of the
//! states at the starts of successive periods.
//!
//! Near a stable period-1 orbit the period map is close to linear, `x' = A x + b`, and its
//! transient decays by the eigenvalues of `A`: with light damping, about `exp(-2 pi xi f0 /
//! f)` a period, so hundreds of periods. From `d + 2` successive start states (`d` the
//! dimension of the modal coordinates, their rates and the tip's velocity) RRE solves for
//! the fixed point of that linear map, `-(A - I)^-1 b`, without forming `A`; a few rounds
//! land on the orbit to rounding. The run then goes on as any run does, and its steady state
//! is judged by the same test over periods run after the last jump. A round whose start
//! states are not all in the same phase (stick, or slip one way) is not extrapolated, and a
//! jump whose first period moves the state by more than the last period before it did (or
//! that fails to run) is undone: the run goes on from where it
//! jumped. RRE finds the fixed point whether it is stable or not; beside a stable period-2
//! orbit it can land on the unstable period-1 one, whose steps then drift away again: the
//! run's values only steer a search, and every figure reported is a run from rest.
//!
//! # References
//! - K. Skelboe, "Computation of the periodic steady-state response of nonlinear networks by
//!   extrapolation methods", IEEE Trans. Circuits and Systems 27 (1980) 161-175.
//! - A. Sidi, "Vector extrapolation methods with applications", SIAM (2017), chapter 1.

use nalgebra::{DMatrix, DVector};

use super::dynamics::Phase;
use super::{PeriodRecord, SimulationError, Simulator, State};

/// Jumps a run keeps at most.
pub const MAX_JUMPS: usize = 8;

/// The largest share of a run's periods spent on jumps that were undone.
pub const MAX_UNDONE: f64 = 0.125;

/// The most a kept jump's first period may move the state, as a fraction of what the last
/// period before the jump moved it: no more than that period did. A jump onto the orbit of
/// a nearly linear map cuts it by orders of magnitude (a stricter test is in the user
/// guide's design decisions, docs/src/decisions.md).
pub const KEEP: f64 = 1.0;

/// The smallest scale of a component, as a fraction of the largest in its block.
const FLOOR: f64 = 1e-6;

/// Singular values below this fraction of the largest are dropped in the least squares: the
/// directions the round's differences do not resolve (the stuck tip's velocity, always 0).
const RANK_CUT: f64 = 1e-13;

/// The continuous part of a state: `psi`, `psi_dot` and `p_dot`.
pub(super) fn continuous(s: &State) -> DVector<f64> {
    let n = s.psi.len();
    DVector::from_fn(2 * n + 1, |i, _| match i {
        i if i < n => s.psi[i],
        i if i < 2 * n => s.psi_dot[i - n],
        _ => s.p_dot,
    })
}

/// `s` with its continuous part set to `x` (its tip position, time and phase kept).
pub(super) fn with_continuous(s: &State, x: &DVector<f64>) -> State {
    let n = s.psi.len();
    State {
        psi: x.rows(0, n).into_owned(),
        psi_dot: x.rows(n, n).into_owned(),
        p_dot: if s.phase == Phase::Stick {
            0.0
        } else {
            x[2 * n]
        },
        ..s.clone()
    }
}

/// Whether two phases are the same linear system: both stick, or both slip the same way.
fn same_phase(a: Phase, b: Phase) -> bool {
    match (a, b) {
        (Phase::Stick, Phase::Stick) => true,
        (Phase::Slip(f), Phase::Slip(g)) => f.signum() == g.signum(),
        _ => false,
    }
}

/// The scale of each component over a round's states `xs`: its largest size over the round,
/// but at least [`FLOOR`] of the largest in its block (the `n` modal coordinates, or their
/// rates and the tip's velocity), so that rounding in a component near 0 does not count as
/// change.
fn scale_of(xs: &[DVector<f64>], n: usize) -> DVector<f64> {
    let each = xs
        .iter()
        .fold(DVector::zeros(2 * n + 1), |m: DVector<f64>, x| {
            m.sup(&x.abs())
        });
    let q = each.rows(0, n).max();
    let v = each.rows(n, n + 1).max();
    DVector::from_fn(2 * n + 1, |i, _| {
        each[i].max(FLOOR * if i < n { q } else { v })
    })
}

/// The largest change `u` of a component between successive states, relative to its
/// `scale` (0 where the scale is 0).
fn residual(u: &DVector<f64>, scale: &DVector<f64>) -> f64 {
    u.iter()
        .zip(scale.iter())
        .map(|(d, s)| if *s > 0.0 { d.abs() / s } else { 0.0 })
        .fold(0.0, f64::max)
}

/// The RRE of the sequence `xs` (at least three states): `x_0 + sum_i xi_i u_i` over the
/// first differences `u_i = x_(i+1) - x_i`, `xi` the least-squares solution of `W xi =
/// -u_0` with `W`'s columns the second differences, each component scaled by `scale`.
fn rre(xs: &[DVector<f64>], scale: &DVector<f64>) -> Option<DVector<f64>> {
    let d = xs[0].len();
    let k = xs.len() - 2;
    let inv = scale.map(|s| if s > 0.0 { 1.0 / s } else { 0.0 });
    let u: Vec<DVector<f64>> = xs
        .windows(2)
        .map(|w| (&w[1] - &w[0]).component_mul(&inv))
        .collect();
    let w = DMatrix::from_fn(d, k, |r, c| u[c + 1][r] - u[c][r]);
    let svd = w.svd(true, true);
    let cut = RANK_CUT * svd.singular_values.max();
    let xi = svd.solve(&(-&u[0]), cut).ok()?;
    let mut step = DVector::zeros(d);
    for (i, x) in xi.iter().enumerate() {
        step += &u[i] * *x;
    }
    let x = &xs[0] + step.component_mul(scale);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// A jump not yet known to have helped: the state it left, that state's residual and the
/// scale it was measured in, and where the judged periods began before it.
struct Trial {
    from: State,
    residual: f64,
    scale: DVector<f64>,
    judged_from: usize,
}

/// The start states of the periods since a round began, and whether they share a phase.
struct Round {
    xs: Vec<DVector<f64>>,
    phase: Phase,
    same: bool,
}

impl Round {
    fn at(s: &State) -> Self {
        Round {
            xs: vec![continuous(s)],
            phase: s.phase,
            same: true,
        }
    }

    fn push(&mut self, s: &State) {
        self.xs.push(continuous(s));
        self.same &= same_phase(s.phase, self.phase);
    }
}

/// The periods of a run: the records of the path it ended on (without the periods of undone
/// jumps), the first of them its steady state may be judged from (after its last jump),
/// every period it ran, and its end.
pub(super) struct RunRecords {
    pub records: Vec<PeriodRecord>,
    pub judged_from: usize,
    pub periods: usize,
    pub end: State,
}

/// A run of at most `cycles` periods from `start` until `done` (judged over the periods
/// since the last jump), in rounds of `d + 1` periods, each ended by a jump to the RRE of
/// its start states (see the module's doc) while the round's residual is above
/// `on_orbit` and at least `judged` periods remain after it. A jump whose first period
/// fails or moves the state by more than [`KEEP`] of what the period before the jump
/// did is undone: the run goes on from where it jumped. At most [`MAX_JUMPS`] jumps
/// stay, and the periods of undone ones are at most [`MAX_UNDONE`] of the run.
pub(super) fn run_extrapolated(
    sim: &mut Simulator,
    start: State,
    (cycles, judged, v0): (usize, usize, f64),
    on_orbit: f64,
    done: &mut dyn FnMut(&[PeriodRecord]) -> bool,
) -> Result<RunRecords, SimulationError> {
    let (n, d) = (sim.dynamics.modes, 2 * sim.dynamics.modes + 1);
    let mut records = Vec::with_capacity(cycles.min(4096));
    let (mut from, mut jumps, mut undone) = (0, 0, 0);
    let mut round = Round::at(&start);
    let mut trial: Option<Trial> = None;
    let mut x = start;
    while records.len() + undone < cycles {
        let ran = sim.run(x, 1, v0, None);
        if let Some(t) = trial.take() {
            let moved = |end: &State| residual(&(continuous(end) - &round.xs[0]), &t.scale);
            if !ran
                .as_ref()
                .is_ok_and(|(end, _)| moved(end) <= KEEP * t.residual)
            {
                (x, from, undone) = (t.from, t.judged_from, undone + 1);
                round = Round::at(&x);
                continue;
            }
            jumps += 1;
        }
        let (end, run) = ran?;
        records.extend(run);
        round.push(&end);
        x = end;
        if done(&records[from..]) {
            break;
        }
        if round.xs.len() < d + 2 {
            continue;
        }
        let scale = scale_of(&round.xs, n);
        let now = residual(&(&round.xs[d + 1] - &round.xs[d]), &scale);
        let room = records.len() + undone + judged <= cycles;
        let affordable = (undone + 1) as f64 <= MAX_UNDONE * records.len() as f64;
        let jump = round.same && room && affordable && now > on_orbit && jumps < MAX_JUMPS;
        if let Some(target) = jump.then(|| rre(&round.xs, &scale)).flatten() {
            let next = with_continuous(&x, &target);
            trial = Some(Trial {
                from: std::mem::replace(&mut x, next),
                residual: now,
                scale,
                judged_from: from,
            });
            from = records.len();
        }
        round = Round::at(&x);
    }
    Ok(RunRecords {
        periods: records.len() + undone,
        records,
        judged_from: from,
        end: x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On an exactly linear map `x' = A x + b` (here 3 components, contracting by 0.99,
    /// 0.9 and -0.5 a step in a rotated basis) RRE of `d + 2 = 5` iterates is the fixed point
    /// `(I - A)^-1 b`, to rounding (1e-9 of the map's size), though after 4 steps the slow
    /// component has barely moved toward it.
    #[test]
    fn rre_of_a_linear_map_is_its_fixed_point() {
        let r = DMatrix::from_row_slice(3, 3, &[0.6, -0.8, 0.0, 0.8, 0.6, 0.0, 0.0, 0.0, 1.0]);
        let a =
            &r * DMatrix::from_diagonal(&DVector::from_vec(vec![0.99, 0.9, -0.5])) * r.transpose();
        let b = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let fixed = (DMatrix::identity(3, 3) - &a)
            .lu()
            .solve(&b)
            .expect("regular");
        let mut xs = vec![DVector::zeros(3)];
        for _ in 0..4 {
            let next = &a * &xs[xs.len() - 1] + &b;
            xs.push(next);
        }
        assert!(
            (&xs[4] - &fixed).amax() > 0.5 * fixed.amax(),
            "far from it still"
        );
        let scale = DVector::from_element(3, fixed.amax());
        let x = rre(&xs, &scale).expect("finite");
        assert!((&x - &fixed).amax() < 1e-9 * fixed.amax(), "{x} vs {fixed}");
    }
}
