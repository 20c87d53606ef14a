//! The robustness of a design in words and JSON ([`crate::robust::robustness()`]).

use super::si;
use crate::robust::Robustness;
use crate::verdict::SLIP_LIMIT;

/// A share as a whole percentage.
fn percent(x: f64) -> String {
    format!("{:.0}%", 100.0 * x)
}

/// The headline: `p10 41.2 mm/s; 94% of legs walk at 20 mm/s or faster; worst: thin
/// piezo, mu 0.35, damping 0.005`.
pub fn robustness_line(r: &Robustness) -> String {
    let at = if r.min_speed > 0.0 {
        format!(" at {} or faster", si(r.min_speed, "m/s"))
    } else {
        String::new()
    };
    let worst = r.worst.as_ref().map_or_else(String::new, |c| {
        format!("; worst: {} ({})", c.draw.description, si(c.speed, "m/s"))
    });
    format!(
        "p10 {}; {} of legs walk{at}{worst}",
        si(r.speed.p10, "m/s"),
        percent(r.yield_fraction),
    )
}

/// The table's block.
pub fn robustness_table(r: &Robustness) -> String {
    let q = &r.speed;
    let broken = r.cases.iter().filter(|c| !c.breaks.is_empty()).count();
    let mut limits: Vec<&str> = r
        .cases
        .iter()
        .flat_map(|c| c.breaks.iter().map(String::as_str))
        .collect();
    limits.sort_unstable();
    limits.dedup();
    let broken = match broken {
        0 => "none breaks a hard limit".to_string(),
        n => format!("{n} break a hard limit ({}), speed 0", limits.join(", ")),
    };
    format!(
        "\nrobustness over [tolerances]: {} samples (Latin hypercube, seed {}), each a run from rest\n  \
         {}\n  speed min {}, p10 {}, p50 {}, p90 {}\n  \
         {} walk (forward, settled, slip fraction <= {SLIP_LIMIT}); {broken}\n",
        r.samples,
        r.seed,
        robustness_line(r),
        si(q.min, "m/s"),
        si(q.p10, "m/s"),
        si(q.p50, "m/s"),
        si(q.p90, "m/s"),
        percent(r.walks_fraction),
    )
}
