//! Reports: readable tables, JSON, CSV and plots, and files written atomically.

mod atomic;
pub mod bounds;
pub mod columns;
pub mod evaluation;
pub mod front;
pub mod handoff;
pub mod materials;
pub mod optimum;
pub mod plot;
pub mod rank;
pub mod robust_optimum;
pub mod robustness;
pub mod search;
pub mod sensitivity;
pub mod simulation;
pub mod simulation_plot;
pub mod study;
pub mod sweep;

pub use crate::numbers::{si, si_digits};
pub(crate) use atomic::Staged;
pub use atomic::{check_writable, write_atomic};
pub use evaluation::{
    ConstraintRow, EvaluationDocument, evaluation_table, simulated_evaluation_table,
};
