//! # stickslip
//!
//! Designs the piezoelectric unimorph legs of stick-slip microrobots with the model of
//! Kamali Eigoli and Vossoughi (2010).
//!
//! The user guide (getting started, problem files, the commands, the models and when to
//! trust which, the damping to give, the methods and the limits) is an mdBook in the
//! repository's `docs/` folder: read it at
//! <https://github.com/stickslip/stickslip/tree/main/docs/src>, or build it with
//! `mdbook build docs` and open `docs/book/index.html`. This page is the library's API.
//!
//! By task, every public module:
//! - **Read a problem** file or text: [`problem::Problem::from_file`],
//!   [`problem::Problem::from_toml`]; the ranges of every setting in [`problem::limits`],
//!   errors with key, line and column in [`problem::ProblemError`]. **Units** of problem
//!   files: [`units`]; the **material library** with sources: [`materials`].
//! - **Evaluate a design**: [`evaluate::Evaluation::new`]; the model itself is
//!   [`model::LegModel::evaluate`], generic in its number type so that dual numbers
//!   differentiate it exactly, over the design variables of [`model::Design`] and the
//!   cantilever modes of [`model::modes`]. Its **constraints** (values, slacks, which are
//!   imposed): [`constraints`].
//! - **Optimise the formula's speed**: [`optimize::optimize`] returns the design, its status
//!   and its KKT [`optimize::Certificate`] with shadow prices.
//! - **Simulate** in the time domain: [`simulate::simulate`] from rest, or
//!   [`simulate::frequency_scan`]; the steady gait and its Floquet multipliers in
//!   [`simulate::gait`] and [`simulate::damping_path`]; the vertical model in
//!   [`simulate::vertical`].
//! - **The simulation's verdict** on a formula answer: [`verdict::judge`].
//! - **Optimise the simulated speed**, the fastest leg that walks: [`direct_search::optimize`].
//! - **Studies**: the optimiser of one problem in either model, [`study::Optimise`], one
//!   point type, [`study::Point`], and one driver that continues a study along its
//!   problems, [`study::continue_along`]; **Pareto fronts** [`pareto::pareto`] (and
//!   [`pareto::studied_front`]); **sweeps** [`sweep::sweep`]; **rankings** of material
//!   pairs [`rank::rank`].
//! - **Reports** (tables, JSON, CSV columns, plots, atomic files): [`report`]; the rules the
//!   command line and the Python module share (simulation overrides, trajectory limits,
//!   stamped JSON): [`front_end`]; each command's **JSON document** and its schema:
//!   [`document`].
//! - **Regression checks** of optimal designs against expected files: [`check::check`].
//! - **The paper's figures** (Fig. 3 and Fig. 4): [`paper`].
//! - **How far an answer holds**: its fragility (damping and modes varied) and the spread
//!   of a batch of legs built to tolerances, and the robust objectives: [`robust`].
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
pub mod direct_search;
pub mod document;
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
pub mod robust;
pub mod simulate;
pub mod study;
pub mod sweep;
pub mod units;
pub mod verdict;
