//! The conditions of the vertical model's phases and where they fail. In every phase the
//! conditions for it to go on are functions `g >= 0` of the augmented state with known
//! rates: stick `mu_s N -+ F_hold`, slip `-sign(F) p'` and `N`, flight the tip height. A
//! step tests them at its end and at every interior minimum its end rates bracket (placed
//! by the cubic through the end values and rates), and the first failure is located on
//! the phase's own solution.

use nalgebra::DVector;

use super::Simulator;
use super::contact::Mode;

/// The two conditions of a mode, `g >= 0` while it goes on, and their rates.
pub(super) type Conditions = ([f64; 2], [f64; 2]);

/// Relative precision to which an event in slip is located.
const SLIP_EVENT_PRECISION: f64 = 1e-13;

/// The conditions of a mode at `w` in `half`, and their rates.
pub(super) fn conditions(sim: &Simulator, mode: Mode, w: &DVector<f64>, half: usize) -> Conditions {
    let v = sim.vertical.as_ref().expect("vertical model");
    let n = sim.dynamics.modes;
    match mode {
        Mode::Stick => {
            if !sim.floor.static_friction.is_finite() {
                return ([f64::INFINITY; 2], [0.0; 2]);
            }
            let w_dot = v.stick_system(half) * w;
            let row = &sim.hold_rows[half % 2];
            let (hold, hold_rate) = (row.dot(w), row.dot(&w_dot));
            let normal = sim.floor.static_limit(v.stick_normal(w, half));
            let rate = sim.floor.static_limit(v.stick_normal_rate(w, &w_dot, half));
            (
                [normal - hold, normal + hold],
                [rate - hold_rate, rate + hold_rate],
            )
        }
        Mode::Slip(fhat) => {
            let (w_dot, normal, rate) = v.slip_normal_rate(w, half, fhat);
            let s = -fhat.signum();
            ([s * w[2 * n + 1], normal], [s * w_dot[2 * n + 1], rate])
        }
        Mode::Flight(f) => {
            let t = sim.drive.half_start(half) + w[2 * n + 3];
            let (low, low_rate) = v.lowering(w);
            let height = f.height_at(t) + low;
            ([height, f64::INFINITY], [f.rate_at(t) + low_rate, 0.0])
        }
    }
}

/// Where an interior minimum of a condition between two ends of a step may lie, from
/// the cubic through the end values' rates: the root of its quadratic rate in (0, h).
fn interior_minimum(r0: f64, r1: f64, g0: f64, g1: f64, h: f64) -> Option<f64> {
    if !(g0 > 0.0 && r0 < 0.0 && r1 > 0.0) {
        return None;
    }
    // Hermite cubic g(s) on s in [0, 1]: g' = a s^2 + b s + c (times 1/h)
    let (d0, d1, dg) = (r0 * h, r1 * h, g1 - g0);
    let a = 3.0 * (d0 + d1 - 2.0 * dg);
    let b = 2.0 * (3.0 * dg - 2.0 * d0 - d1);
    let c = d0;
    let s = if a.abs() < 1e-12 * (b.abs() + c.abs()) {
        -c / b
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        // the root where g' turns from negative to positive
        let (s1, s2) = ((-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a));
        if a > 0.0 { s2 } else { s1 }
    };
    (s > 0.0 && s < 1.0).then_some(s * h)
}

/// The earliest time in `(t0, t1]` at which a condition is found violated, from the
/// conditions and rates at the interval's ends: the end, or a bracketed interior
/// minimum (tested on `at`).
pub(super) fn violation(
    sim: &Simulator,
    (mode, half): (Mode, usize),
    (t0, start): (f64, Conditions),
    (t1, end): (f64, Conditions),
    at: &dyn Fn(f64) -> DVector<f64>,
) -> Option<f64> {
    let ((g0, r0), (g1, r1)) = (start, end);
    let mut bound = (g1[0] < 0.0 || g1[1] < 0.0).then_some(t1);
    for j in 0..2 {
        let Some(s) = interior_minimum(r0[j], r1[j], g0[j], g1[j], t1 - t0) else {
            continue;
        };
        let s = t0 + s;
        if bound.is_none_or(|b| s < b) && condition_values(sim, mode, &at(s), half)[j] < 0.0 {
            bound = Some(s);
        }
    }
    bound
}

/// The conditions of a mode at `w` in `half`, without their rates.
pub(super) fn condition_values(
    sim: &Simulator,
    mode: Mode,
    w: &DVector<f64>,
    half: usize,
) -> [f64; 2] {
    let v = sim.vertical.as_ref().expect("vertical model");
    let n = sim.dynamics.modes;
    match mode {
        Mode::Stick => {
            if !sim.floor.static_friction.is_finite() {
                return [f64::INFINITY; 2];
            }
            let hold = sim.hold_rows[half % 2].dot(w);
            let normal = sim.floor.static_limit(v.stick_normal(w, half));
            [normal - hold, normal + hold]
        }
        Mode::Slip(fhat) => {
            let (x, tau) = (&w.as_slice()[..2 * n], w[2 * n + 3]);
            let normal = v.slip_normal_reduced(x, tau, half, fhat);
            [-fhat.signum() * w[2 * n + 1], normal]
        }
        Mode::Flight(f) => {
            let t = sim.drive.half_start(half) + w[2 * n + 3];
            [f.height_at(t) + v.lowering_only(w), f64::INFINITY]
        }
    }
}

/// The least of the conditions of a mode at `w` in `half`.
pub(super) fn margin(sim: &Simulator, mode: Mode, w: &DVector<f64>, half: usize) -> f64 {
    let g = condition_values(sim, mode, w, half);
    g[0].min(g[1])
}

/// The failing condition just after the event at `w`.
pub(super) fn failing(sim: &Simulator, mode: Mode, w_after: &DVector<f64>, half: usize) -> usize {
    let g = condition_values(sim, mode, w_after, half);
    if g[1] < g[0] { 1 } else { 0 }
}

/// The last time in `[from, bound]` at which every condition holds along `at`, by the
/// Illinois variant of regula falsi, its state, and the state just after.
pub(super) fn last_holding_along(
    sim: &Simulator,
    mode: Mode,
    half: usize,
    (from, bound): (f64, f64),
    at: &dyn Fn(f64) -> DVector<f64>,
) -> (f64, DVector<f64>, DVector<f64>) {
    let (mut lo, mut hi) = (from, bound);
    let (mut w_lo, mut w_hi) = (at(from), at(bound));
    let (mut g_lo, mut g_hi) = (
        margin(sim, mode, &w_lo, half).max(0.0),
        margin(sim, mode, &w_hi, half),
    );
    let mut side = 0i8;
    for _ in 0..200 {
        if hi - lo <= SLIP_EVENT_PRECISION * bound {
            break;
        }
        let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
        let mid = if secant > lo && secant < hi {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let w = at(mid);
        let g = margin(sim, mode, &w, half);
        if g >= 0.0 {
            (lo, w_lo, g_lo) = (mid, w, g);
            if side == 1 {
                g_hi *= 0.5;
            }
            side = 1;
        } else {
            (hi, w_hi, g_hi) = (mid, w, g);
            if side == -1 {
                g_lo *= 0.5;
            }
            side = -1;
        }
    }
    (lo, w_lo, w_hi)
}
