//! The fragility of a simulated answer in words ([`crate::robust::sensitivity()`]).

use super::si;
use crate::robust::{FRAGILE_LOSS, Sensitivity, Variation};

/// The variation's name: `damping 0.005 (half)`, `2 modes (one fewer)`.
fn label(v: &Variation) -> String {
    match v.setting {
        "damping_ratio" => format!("damping {} ({})", v.damping_ratio, v.change),
        _ => format!("{} modes ({})", v.modes, v.change),
    }
}

/// The table's block: one line a variation, with its change of speed.
pub fn sensitivity_table(s: &Sensitivity) -> String {
    let mut out = format!(
        "\nfragility: this design from rest with the model's least known inputs changed \
         (nominal {})\n",
        si(s.speed, "m/s")
    );
    for v in &s.variations {
        let flag = if v.loss > FRAGILE_LOSS {
            "  LOSES MORE THAN 25%"
        } else {
            ""
        };
        // +0, not -0, for a change that rounds to nothing
        let change = (-100.0 * v.loss).round() + 0.0;
        out.push_str(&format!(
            "  {:<26} {:>14}  {:>+5.0}%  slip fraction {:.3}, {}{flag}\n",
            label(v),
            si(v.speed, "m/s"),
            change,
            v.slip_fraction,
            if v.settled { "settled" } else { "not settled" },
        ));
    }
    if s.variations.is_empty() {
        out.push_str("  none applies (Rayleigh damping and a single mode)\n");
    }
    out
}

/// A warning for stderr naming the variations that lose more than 25%.
pub fn sensitivity_warning(s: &Sensitivity, what: &str) -> Option<String> {
    let lost: Vec<String> = s
        .variations
        .iter()
        .filter(|v| v.loss > FRAGILE_LOSS)
        .map(|v| format!("{} {:.0}% slower", label(v), 100.0 * v.loss))
        .collect();
    (!lost.is_empty()).then(|| {
        format!(
            "warning: {what} is fragile: {}; give [tolerances] for its spread over a batch of legs",
            lost.join(", ")
        )
    })
}
