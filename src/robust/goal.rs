//! What the simulation model's `optimize` maximises: the nominal speed, the tenth
//! percentile of the speed over the tolerance box, or the yield (ties broken by p10).

use serde::Serialize;

/// `[optimize] objective`, `--objective`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Goal {
    /// The speed of the nominal design (the default).
    #[default]
    Nominal,
    /// The tenth-percentile speed over `[tolerances]`.
    P10,
    /// The share of `[tolerances]`' samples that walk at `min_speed` or faster, ties broken
    /// by p10.
    Yield,
}

impl Goal {
    /// The goal of a name (`"nominal"`, `"p10"`, `"yield"`, any case).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "nominal" => Some(Goal::Nominal),
            "p10" => Some(Goal::P10),
            "yield" => Some(Goal::Yield),
            _ => None,
        }
    }

    /// The name in files, flags and reports.
    pub fn name(self) -> &'static str {
        match self {
            Goal::Nominal => "nominal",
            Goal::P10 => "p10",
            Goal::Yield => "yield",
        }
    }

    /// The value this goal maximises, from a sample's p10, yield and mean speed (m/s): p10,
    /// or the yield plus a ten-thousandth of p10 clamped to +-1 m/s (below one sample's
    /// share, 1/4096, so that p10 only breaks ties); either plus a millionth of the mean
    /// speed clamped alike, which breaks the ties of a plateau (a p10 of 0 where a tenth of
    /// the samples fail) toward fewer failures. The nominal goal has none here: `None`.
    pub fn value(self, p10: f64, yield_fraction: f64, mean: f64) -> Option<f64> {
        let tie = 1e-6 * mean.clamp(-1.0, 1.0);
        match self {
            Goal::Nominal => None,
            Goal::P10 => Some(p10 + tie),
            Goal::Yield => Some(yield_fraction + 1e-4 * p10.clamp(-1.0, 1.0) + 1e-4 * tie),
        }
    }
}
