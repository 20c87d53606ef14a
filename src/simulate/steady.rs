//! The steady state of a run: whether the body's step per period has settled, to a period-1
//! orbit (every step the same) or a period-k one (every k-th step the same, k <= 4).

use serde::Serialize;

/// Periods averaged by a run until settled: a multiple of every orbit period 1 to 4, so the
/// mean covers whole orbits.
pub const WINDOW: usize = 24;
/// The longest orbit recognised.
pub const MAX_ORBIT: usize = 4;

/// The steady state of the last steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Steady {
    /// Whether the steps settled to an orbit.
    pub settled: bool,
    /// Periods of the orbit: 1 for a period-1 orbit, k for period-k, 0 if none found.
    pub orbit_period: usize,
    /// Periods averaged (whole orbits when settled).
    pub averaged: usize,
    /// Mean step over the averaged periods, m.
    pub mean_step: f64,
    /// Largest minus smallest step over the averaged periods, m.
    pub spread: f64,
}

fn spread<'a>(steps: impl Iterator<Item = &'a f64> + Clone) -> f64 {
    let max = steps.clone().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let min = steps.fold(f64::INFINITY, |a, &b| a.min(b));
    max - min
}

fn mean(steps: &[f64]) -> f64 {
    steps.iter().sum::<f64>() / steps.len() as f64
}

/// The steady state of the last `window` of `steps` (`1 <= window <= steps.len()`): settled
/// with period `k` when, for the smallest such `k`, the steps `k` apart agree within `settle`
/// of the mean step size (each residue class mod `k` has a spread at most that), judged over
/// the last whole orbits that fit in the window, at least two of them; a `k > 1` counts only
/// where the steps within an orbit differ by more than that tolerance.
pub fn steady(steps: &[f64], window: usize, settle: f64) -> Steady {
    let window = window.clamp(1, steps.len().max(1));
    let last = &steps[steps.len() - window..];
    let scale = last.iter().map(|s| s.abs()).sum::<f64>() / window as f64;
    for k in 1..=MAX_ORBIT {
        let whole = window / k * k;
        if whole / k < 2 {
            break;
        }
        let tail = &steps[steps.len() - whole..];
        let class = |r: usize| tail[r..].iter().step_by(k);
        let agrees = (0..k).all(|r| spread(class(r)) <= settle * scale);
        // a longer orbit must differ from a period-1 one not yet settled: its steps in a
        // period differ by more than the tolerance
        let means: Vec<f64> = (0..k)
            .map(|r| class(r).sum::<f64>() / class(r).count() as f64)
            .collect();
        let distinct = k == 1 || spread(means.iter()) > settle * scale;
        if agrees && distinct {
            return Steady {
                settled: true,
                orbit_period: k,
                averaged: whole,
                mean_step: mean(tail),
                spread: spread(tail.iter()),
            };
        }
    }
    Steady {
        settled: false,
        orbit_period: 0,
        averaged: window,
        mean_step: mean(last),
        spread: spread(last.iter()),
    }
}

/// The window a run of a fixed number of periods averages: a quarter of it, at most
/// [`WINDOW`].
pub fn fixed_window(cycles: usize) -> usize {
    (cycles / 4).clamp(1, WINDOW)
}
