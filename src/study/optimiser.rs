//! The optimiser of one problem of a study, in either model, and what a study offers it.

use super::{Point, StudyError};
use crate::direct_search::{self, Neighbourhood, SearchError, SearchSettings};
use crate::model::Design;
use crate::optimize::{self, OptimizeSettings, Optimum, Status, multistart};
use crate::problem::{Problem, ProblemError, SpeedModel};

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

/// The optimiser of one problem, in either model: a search, and the certificate that
/// turns what it found into the point's answer (apart, so that a study can run one point's
/// certificate beside the next point's search).
pub trait Optimise: Sync {
    /// A problem's search up to its certificate, or why it found no design.
    type Searched<'p>: Send
    where
        Self: 'p;

    /// The model whose speed it maximises.
    fn model(&self) -> SpeedModel;

    /// The search of `problem` from what the study offers, up to its certificate.
    fn search<'p>(&self, problem: &'p Problem, seeds: &Seeds) -> Self::Searched<'p>;

    /// The design `searched` found, before its certificate; none where it found none.
    fn found(&self, searched: &Self::Searched<'_>) -> Option<Design<f64>>;

    /// The distinct local optima `searched` found at `problem`, best first: the branches a
    /// study carries to its next point. By default the one design it found.
    fn local_optima(
        &self,
        _problem: &Problem,
        searched: &Self::Searched<'_>,
    ) -> Result<Vec<Design<f64>>, StudyError> {
        Ok(self.found(searched).into_iter().collect())
    }

    /// The answer of `problem` that `searched` certifies. A problem the simulation model
    /// finds infeasible answers with status `infeasible` and the formula's least-violating
    /// design.
    fn certify(&self, problem: &Problem, searched: Self::Searched<'_>)
    -> Result<Point, StudyError>;

    /// The optimum of `problem` from what the study offers: its search, certified.
    fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError> {
        self.certify(problem, self.search(problem, seeds))
    }
}

/// The formula's speed, by the certified SQP multistart (its certificate is part of its
/// search).
impl Optimise for OptimizeSettings {
    type Searched<'p> = Result<Optimum, ProblemError>;

    fn model(&self) -> SpeedModel {
        SpeedModel::Formula
    }

    fn search<'p>(&self, problem: &'p Problem, seeds: &Seeds) -> Self::Searched<'p> {
        multistart::optimize_near(problem, self, seeds.hood.near, seeds.guards)
    }

    fn found(&self, searched: &Self::Searched<'_>) -> Option<Design<f64>> {
        searched
            .as_ref()
            .ok()
            .filter(|o| o.status != Status::Infeasible)
            .map(|o| o.evaluation.design.to_design())
    }

    fn local_optima(
        &self,
        problem: &Problem,
        searched: &Self::Searched<'_>,
    ) -> Result<Vec<Design<f64>>, StudyError> {
        match searched {
            Ok(o) => Ok(multistart::distinct(problem, o)?),
            Err(e) => Err(e.clone().into()),
        }
    }

    fn certify(
        &self,
        _problem: &Problem,
        searched: Self::Searched<'_>,
    ) -> Result<Point, StudyError> {
        Ok(Point::of_optimum(searched?))
    }
}

/// The simulated speed, by [`direct_search::search_near`] and [`direct_search::Searched::certify`].
impl Optimise for SearchSettings {
    type Searched<'p> = Result<direct_search::Searched<'p>, SearchError>;

    fn model(&self) -> SpeedModel {
        SpeedModel::Simulation
    }

    fn search<'p>(&self, problem: &'p Problem, seeds: &Seeds) -> Self::Searched<'p> {
        direct_search::search_near(problem, &problem.simulation, self, seeds.hood, &|| {})
    }

    fn found(&self, searched: &Self::Searched<'_>) -> Option<Design<f64>> {
        searched.as_ref().ok().map(direct_search::Searched::design)
    }

    fn certify(
        &self,
        problem: &Problem,
        searched: Self::Searched<'_>,
    ) -> Result<Point, StudyError> {
        let found = searched.and_then(direct_search::Searched::certify);
        answer_of(problem, self, found.map(Point::of_search))
    }
}

/// The simulation model's answer of `found`: the formula's least-violating design, with
/// status `infeasible`, where no design walks.
pub(super) fn answer_of(
    problem: &Problem,
    w: &SearchSettings,
    found: Result<Point, SearchError>,
) -> Result<Point, StudyError> {
    match found {
        Ok(a) => Ok(a),
        Err(SearchError::Problem(e)) => Err(e.into()),
        Err(SearchError::Settings(e)) => Err(e.into()),
        Err(SearchError::Infeasible(_)) => {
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
    /// The simulated speed, by [`direct_search::optimize`].
    Simulation(SearchSettings),
}

impl Optimiser {
    /// The model it maximises.
    pub fn model(&self) -> SpeedModel {
        match self {
            Optimiser::Formula(s) => s.model(),
            Optimiser::Simulation(w) => w.model(),
        }
    }

    /// The optimum of `problem` from what the study offers ([`Optimise::solve`] of either
    /// model's optimiser).
    pub fn solve(&self, problem: &Problem, seeds: &Seeds) -> Result<Point, StudyError> {
        match self {
            Optimiser::Formula(s) => s.solve(problem, seeds),
            Optimiser::Simulation(w) => w.solve(problem, seeds),
        }
    }
}
