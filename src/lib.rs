//! # stickslip
//!
//! Designs the piezoelectric unimorph legs of stick-slip microrobots with the model of
//! Kamali Eigoli and Vossoughi (2010).
//!
//! By task:
//! - **Evaluate a design**: read a [`problem::Problem`], then [`evaluate::Evaluation::new`];
//!   the model itself is [`model::LegModel::evaluate`], generic in its number type so that
//!   dual numbers differentiate it exactly.
//! - **Constraints** of a design: [`constraints`].
//! - **The paper's figures**: [`paper`].
//! - **Reports** (tables, JSON, plots, atomic files): [`report`].
//! - **Units** of problem files: [`units`]; **materials**: [`materials`].
#![warn(missing_docs)]

pub mod check;
pub mod constraints;
pub mod evaluate;
pub mod materials;
pub mod model;
pub mod optimize;
pub mod paper;
pub mod pareto;
pub mod problem;
pub mod rank;
pub mod report;
pub mod simulate;
pub mod sweep;
pub mod units;
