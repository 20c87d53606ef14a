//! How far a simulated answer holds: its speed when the model's least known inputs change
//! ([`mod@sensitivity`]), and the spread of its speed over a batch of legs built to the
//! problem's `[tolerances]` ([`mod@robustness`]): a sample of the tolerance box
//! ([`sample`]), each sample one run from rest as `simulate` runs it.

pub mod robustness;
pub mod sample;
pub mod sensitivity;
pub mod tolerances;

pub use robustness::{Case, Quantiles, RobustError, Robustness, percentile, robustness};
pub use sensitivity::{FRAGILE_LOSS, Sensitivity, Variation, sensitivity};
pub use tolerances::{FloorSpread, Spread, Tolerances};
