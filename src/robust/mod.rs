//! How far a simulated answer holds: its speed when the model's least known inputs change
//! ([`mod@sensitivity`]), and the spread of its speed over a batch of legs built to the
//! problem's `[tolerances]` ([`mod@robustness`]): a sample of the tolerance box
//! ([`sample`]), each sample one run from rest as `simulate` runs it; and the design that
//! maximises a robust [`Goal`] ([`mod@optimum`], searched by [`search`]).

pub mod goal;
pub mod optimum;
pub mod robustness;
pub mod sample;
pub mod search;
pub mod sensitivity;
pub mod tolerances;

pub use goal::Goal;
pub use optimum::{RobustOptimizeError, RobustOptimum, optimize_robust};
pub use robustness::{Case, Quantiles, RobustError, Robustness, percentile, robustness};
pub use sensitivity::{FRAGILE_LOSS, Sensitivity, Variation, sensitivity};
pub use tolerances::{FloorSpread, Spread, Tolerances};
