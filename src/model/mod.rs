//! The paper's model: mode constants, the composite leg, and its performance.

pub mod design;
pub mod modes;
pub mod performance;

pub use design::{Design, ThicknessRule, Variable};
pub use performance::{GRAVITY, LegModel, Performance};
