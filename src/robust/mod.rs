//! How far a simulated answer holds: its speed when the model's least known inputs change
//! ([`sensitivity`]).

pub mod sensitivity;

pub use sensitivity::{FRAGILE_LOSS, Sensitivity, Variation, sensitivity};
