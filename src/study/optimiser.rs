//! The optimiser of one problem of a study, in either model, and what a study offers it.

use super::{Point, StudyError};
use crate::optimize::{self, OptimizeSettings, Status, multistart};
use crate::problem::{Problem, SpeedModel};
use crate::walk::{self, Neighbourhood, WalkError, WalkSettings};

/// What a study offers the optimiser of one of its points: designs near and the runs its
/// problems share (the simulation model's [`Neighbourhood`], whose designs near the formula
/// model starts from too), and the Latin-hypercube starts the formula model adds to them.
/// [`Seeds::default`] offers nothing: the optimiser's own full search.
#[derive(Debug, Clone, Copy, Default)]
pub struct Seeds<'a> {
    /// The designs near, the shared runs, and which of its own starts the simulation
    /// model's search takes.
    pub hood: Neighbourhood<'a>,
    /// The formula model's Latin-hypercube starts besides the designs near, and the index of
    /// the point that seeds them (with no designs near and none of these, its own full
    /// multistart).
    pub guards: (usize, usize),
}

/// The optimiser of one problem, in either model.
pub trait Optimise: Sync {
    /// The model whose speed it maximises.
    fn model(&self) -> SpeedModel;

    /// The optimum of `problem` from what the study offers. A problem the simulation model
    /// finds infeasible answers with status `infeasible` and the formula's least-violating
    /// design.
    fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError>;
}

/// The formula's speed, by the certified SQP multistart.
impl Optimise for OptimizeSettings {
    fn model(&self) -> SpeedModel {
        SpeedModel::Formula
    }

    fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError> {
        let o = multistart::optimize_near(problem, self, seeds.hood.near, seeds.guards)?;
        Ok(Point::of_optimum(o))
    }
}

/// The simulated speed, by [`walk::optimize_near`].
impl Optimise for WalkSettings {
    fn model(&self) -> SpeedModel {
        SpeedModel::Simulation
    }

    fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError> {
        let found = walk::optimize_near(problem, &problem.simulation, self, seeds.hood, &|| {});
        answer_of(problem, self, found.map(Point::of_walk))
    }
}

/// The simulation model's answer of `found`: the formula's least-violating design, with
/// status `infeasible`, where no design walks.
pub(super) fn answer_of(
    problem: &Problem,
    w: &WalkSettings,
    found: Result<Point, WalkError>,
) -> Result<Point, StudyError> {
    match found {
        Ok(a) => Ok(a),
        Err(WalkError::Problem(e)) => Err(e.into()),
        Err(WalkError::Settings(e)) => Err(e.into()),
        Err(WalkError::Infeasible(_)) => {
            let o = optimize::optimize(problem, &w.formula, &|| {})?;
            let mut a = Point::of_optimum(o);
            a.model = SpeedModel::Simulation;
            a.status = Some(Status::Infeasible);
            Ok(a)
        }
    }
}

/// How a study optimises each of its problems: the optimiser of either model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optimiser {
    /// The formula's speed, by the certified SQP multistart.
    Formula(OptimizeSettings),
    /// The simulated speed, by [`walk::optimize`].
    Simulation(WalkSettings),
}

impl Optimiser {
    /// The model it maximises.
    pub fn model(&self) -> SpeedModel {
        self.of_one().model()
    }

    /// The optimiser itself.
    pub fn of_one(&self) -> &dyn Optimise {
        match self {
            Optimiser::Formula(s) => s,
            Optimiser::Simulation(w) => w,
        }
    }
}

impl Optimise for Optimiser {
    fn model(&self) -> SpeedModel {
        self.of_one().model()
    }

    fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError> {
        self.of_one().solve(problem, seeds)
    }
}
