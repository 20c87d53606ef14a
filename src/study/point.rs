//! One point of a study in either model, placed by what the study moves: a tolerance target
//! or a parameter's value (`Point<f64>`), a material pair (`Point<Pair>`), or nothing (a lone
//! problem's, `Point`).

use crate::direct_search::SearchOptimum;
use crate::evaluate::Evaluation;
use crate::materials::{Metal, Piezo};
use crate::model::Design;
use crate::optimize::{Optimum, Status};
use crate::problem::{Problem, SpeedModel};
use crate::simulate::report::SimulationReport;
use crate::verdict::Validation;

/// One point of a study: where it lies (`at`), and its answer there.
#[derive(Debug, Clone)]
pub struct Point<K = ()> {
    /// Where the point lies in its study: its tolerance target or parameter value, or its
    /// material pair.
    pub at: K,
    /// The model that chose the design (the formula for a fixed design).
    pub model: SpeedModel,
    /// The design, its formula figures and constraints.
    pub evaluation: Evaluation,
    /// How the optimisation ended (`None` for a fixed design).
    pub status: Option<Status>,
    /// The active constraints and bounds by name.
    pub active: Vec<String>,
    /// The run from rest of the design, where simulated.
    pub simulation: Option<SimulationReport>,
    /// The formula optimum's KKT residual (none in the simulation model or for a fixed
    /// design).
    pub kkt_residual: Option<f64>,
}

/// A ranking's place: a material pair, and whether it is the problem's own.
#[derive(Debug, Clone)]
pub struct Pair {
    /// The piezo ceramic.
    pub piezo: Piezo,
    /// The leg metal.
    pub metal: Metal,
    /// Whether it is the problem's own pair rather than a library one.
    pub own: bool,
}

impl Point {
    /// The formula model's optimum (not simulated yet).
    pub fn of_optimum(o: Optimum) -> Self {
        Point {
            at: (),
            model: SpeedModel::Formula,
            active: o.certificate.active_names(),
            kkt_residual: Some(o.certificate.kkt_residual),
            evaluation: o.evaluation,
            status: Some(o.status),
            simulation: None,
        }
    }

    /// The simulation model's optimum.
    pub fn of_search(o: SearchOptimum) -> Self {
        Point {
            at: (),
            model: SpeedModel::Simulation,
            active: o.active_names(),
            status: Some(o.status),
            simulation: Some(o.simulation),
            evaluation: o.evaluation,
            kkt_residual: None,
        }
    }

    /// A fixed design.
    pub fn of_design(problem: &Problem, design: &Design<f64>) -> Self {
        Point {
            at: (),
            model: SpeedModel::Formula,
            evaluation: Evaluation::new(problem, design),
            status: None,
            active: Vec::new(),
            simulation: None,
            kkt_residual: None,
        }
    }
}

impl<K> Point<K> {
    /// The same answer placed at `at`.
    pub fn at<L>(self, at: L) -> Point<L> {
        Point {
            at,
            model: self.model,
            evaluation: self.evaluation,
            status: self.status,
            active: self.active,
            simulation: self.simulation,
            kkt_residual: self.kkt_residual,
        }
    }

    /// The speed the model maximised: simulated or the formula's, m/s.
    pub fn speed(&self) -> f64 {
        match (self.model, &self.simulation) {
            (SpeedModel::Simulation, Some(r)) => r.simulated.speed,
            _ => self.evaluation.performance.speed,
        }
    }

    /// The simulation's verdict on the formula's speed of the design, where simulated.
    pub fn validation(&self) -> Option<Validation> {
        self.simulation.as_ref().map(Validation::of_report)
    }

    /// Whether the point has a design (an infeasible optimisation has none worth showing).
    pub fn solved(&self) -> bool {
        self.status != Some(Status::Infeasible)
    }
}
