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
//! - **Optimise**: [`optimize::optimize`] returns the design, its status and its KKT
//!   [`optimize::Certificate`] with shadow prices.
//! - **Pareto fronts, ranking and sweeps**: [`pareto`], [`rank`], [`sweep`].
//! - **Simulate** in the time domain: [`simulate`]; the simulation's verdict on a formula
//!   answer: [`verdict`]; the fastest leg that walks in simulation: [`walk::optimize`].
//! - **Regression checks** of optimal designs: [`check`].
//! - **Units** of problem files: [`units`]; **materials**: [`materials`].
//! - **Stopping a long run** from another thread (Ctrl-C in a notebook): [`cancel`].
//!
//! ```
//! use stickslip::evaluate::Evaluation;
//! use stickslip::optimize::{self, OptimizeSettings, Status};
//! use stickslip::problem::Problem;
//!
//! let text = r#"
//! [materials]
//! piezo = "PZT-5A"
//! metal = "brass"
//! [robot]
//! legs = 1
//! body_mass = "1 g"
//! [substrate]
//! friction = 0.2
//! [bounds]
//! piezo_thickness = ["60 um", "400 um"]
//! leg_length = "10 mm"
//! leg_width = "2 mm"
//! voltage = "100 V"
//! frequency = ["10 Hz", "5 kHz"]
//! [constraints]
//! max_frequency_ratio = 4
//! [design]
//! piezo_thickness = "127 um"
//! frequency = "1 kHz"
//! "#;
//! let problem = Problem::from_toml(text, "example").expect("a valid problem");
//!
//! // The fixed design: 69.7 mm/s (the hand-worked design of tests/model.rs).
//! let design = problem.design.as_ref().expect("a [design] table");
//! let e = Evaluation::new(&problem, design);
//! assert!((e.performance.speed - 0.0697393859073412).abs() < 1e-12);
//!
//! // The fastest design: f sits on its ceiling 4 f0, and h_p on the drive-field limit.
//! let o = optimize::optimize(&problem, &OptimizeSettings::default(), &|| {}).expect("bounds");
//! assert_eq!(o.status, Status::Optimal);
//! let f0 = o.evaluation.performance.natural_frequency;
//! assert!((o.evaluation.design.frequency - 4.0 * f0).abs() < 1e-9 * f0);
//! assert!(o.certificate.kkt_residual < 1e-8);
//! ```
#![warn(missing_docs)]

pub mod cancel;
pub mod check;
pub mod constraints;
pub mod continuation;
pub mod evaluate;
pub mod front_end;
pub mod materials;
pub mod model;
mod numbers;
pub mod optimize;
pub mod paper;
pub mod pareto;
pub mod problem;
pub mod rank;
pub mod report;
pub mod simulate;
pub mod study;
pub mod sweep;
pub mod units;
pub mod verdict;
pub mod walk;
