//! Each command's result as the document the command line prints with `--json`: the
//! crate's own document types (`stickslip::document`), built by the crate's report builders.

use stickslip::direct_search::{self, SearchError, SearchSettings};
use stickslip::document::{
    CheckDocument, EvaluateDocument, FormulaOptimumDocument, MaterialsDocument, OptimizeDocument,
};
use stickslip::evaluate::Evaluation;
use stickslip::model::Design;
use stickslip::optimize::{self, OptimizeSettings, Status};
use stickslip::pareto::{self, ParetoError, ParetoSettings};
use stickslip::problem::{Problem, SimulationSettings, SpeedModel, Tolerances};
use stickslip::report::front::FrontDocument;
use stickslip::report::optimum::OptimumDocument;
use stickslip::report::rank::RankingDocument;
use stickslip::report::robust_optimum::robust_document;
use stickslip::report::search::{NoDesignDocument, SearchDocument, ValidationDocument};
use stickslip::report::sweep::SweepDocument;
use stickslip::robust::{self, Goal, RobustOptimizeError};
use stickslip::study::Optimiser;
use stickslip::{check, rank, sweep, verdict};

use crate::failure::Failure;

/// The options of the commands that optimise (the command line's `--starts`, `--seed`,
/// `--model`, `--no-verdict`).
#[derive(Debug, Clone, Copy)]
pub struct Run {
    /// Multistart points.
    pub starts: usize,
    /// Seed of the starts.
    pub seed: u64,
    /// The model asked for; `None`: the file's `[optimize] model`, else the command's own.
    pub model: Option<SpeedModel>,
    /// Whether formula answers are simulated for their verdict.
    pub validate: bool,
}

impl Run {
    /// The model asked for, else the file's `[optimize] model`, else `default`.
    pub fn model(&self, problem: &Problem, default: SpeedModel) -> SpeedModel {
        self.model.or(problem.speed_model).unwrap_or(default)
    }

    fn formula(&self) -> OptimizeSettings {
        // `starts` is checked when the keyword arrives; each optimiser validates its settings
        OptimizeSettings {
            starts: self.starts,
            seed: self.seed,
            ..OptimizeSettings::default()
        }
    }

    fn walk(&self) -> SearchSettings {
        SearchSettings {
            starts: self.starts,
            seed: self.seed,
            ..Default::default()
        }
    }

    fn optimiser(&self, problem: &Problem, default: SpeedModel) -> Optimiser {
        match self.model(problem, default) {
            SpeedModel::Formula => Optimiser::Formula(self.formula()),
            SpeedModel::Simulation => Optimiser::Simulation(self.walk()),
        }
    }
}

/// `materials --json`.
pub fn materials() -> MaterialsDocument {
    MaterialsDocument::new()
}

/// `evaluate --json` of `design`; with `settings`, the simulation's verdict too, and the
/// `robustness` over the problem's `tolerances` (the file's, or those of the call).
pub fn evaluate(
    problem: &Problem,
    design: &Design<f64>,
    settings: Option<&SimulationSettings>,
) -> Result<EvaluateDocument, Failure> {
    let mut out = EvaluateDocument::new(problem, &Evaluation::new(problem, design));
    if let Some(s) = settings {
        let (v, _) = verdict::judge(problem, design, s).map_err(Failure::simulation)?;
        out.validation = Some(ValidationDocument::of(&v));
        if let Some(tol) = &problem.tolerances {
            out.robustness = Some(robustness(problem, design, s, tol)?);
        }
    }
    Ok(out)
}

/// The `robustness` of `design` over `tol`, as `evaluate` and `optimize` report it.
fn robustness(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    tol: &stickslip::robust::Tolerances,
) -> Result<stickslip::robust::Robustness, Failure> {
    stickslip::robust::robustness(problem, design, settings, tol)
        .map_err(|e| Failure::input(None, e))
}

/// How far the simulated optimum `o` holds, as `optimize` reports it: its `robustness` over
/// the problem's `tolerances`, else its fragility (`sensitivity`), set in `out`.
fn how_far_it_holds(
    problem: &Problem,
    settings: &SimulationSettings,
    o: &direct_search::SearchOptimum,
    out: &mut SearchDocument,
) -> Result<(), Failure> {
    let design = o.evaluation.design.to_design();
    if let Some(tol) = &problem.tolerances {
        out.robustness = Some(robustness(problem, &design, settings, tol)?);
        return Ok(());
    }
    let speed = o.simulation.simulated.speed;
    let s = stickslip::robust::sensitivity(problem, &design, settings, speed)
        .map_err(Failure::simulation)?;
    out.sensitivity = Some(s);
    Ok(())
}

/// `optimize --json` in the run's model (default: simulation); with a robust objective
/// over its tolerances (`robust`), `optimize --objective GOAL --json`.
pub fn optimize(
    problem: &Problem,
    settings: &SimulationSettings,
    run: &Run,
    robust: Option<(Goal, &Tolerances)>,
) -> Result<OptimizeDocument, Failure> {
    if run.model(problem, SpeedModel::Simulation) == SpeedModel::Formula {
        let out = formula_optimum(problem, settings, run)?;
        return Ok(OptimizeDocument::Formula(Box::new(out)));
    }
    if let Some((goal, tol)) = robust {
        return robust_optimum(problem, settings, run, (goal, tol));
    }
    match direct_search::optimize(problem, settings, &run.walk(), &|| {}) {
        Ok(o) => {
            let mut out = SearchDocument::of(&o);
            how_far_it_holds(problem, settings, &o, &mut out)?;
            Ok(OptimizeDocument::Simulation(Box::new(out)))
        }
        Err(SearchError::Problem(e)) => Err(Failure::Problem(e)),
        Err(SearchError::Settings(e)) => Err(Failure::input(Some(e.key), e)),
        Err(SearchError::Infeasible(e)) => Ok(OptimizeDocument::NoDesign(NoDesignDocument::of(&e))),
    }
}

/// The simulation model's optimum of a robust `goal` over `tol`, as `optimize --objective
/// GOAL --json` reports it.
fn robust_optimum(
    problem: &Problem,
    settings: &SimulationSettings,
    run: &Run,
    (goal, tol): (Goal, &Tolerances),
) -> Result<OptimizeDocument, Failure> {
    match robust::optimize_robust(problem, settings, (&run.walk(), tol, goal), &|| {}) {
        Ok(o) => Ok(OptimizeDocument::Simulation(Box::new(robust_document(&o)))),
        Err(RobustOptimizeError::Search(SearchError::Problem(e))) => Err(Failure::Problem(e)),
        Err(RobustOptimizeError::Search(SearchError::Settings(e))) => {
            Err(Failure::input(Some(e.key), e))
        }
        Err(RobustOptimizeError::Search(e @ SearchError::Infeasible(_))) => Ok(
            OptimizeDocument::NoDesign(NoDesignDocument::new(e.to_string())),
        ),
        Err(e) => Err(Failure::input(None, e)),
    }
}

fn formula_optimum(
    problem: &Problem,
    settings: &SimulationSettings,
    run: &Run,
) -> Result<FormulaOptimumDocument, Failure> {
    let o = optimize::optimize(problem, &run.formula(), &|| {})?;
    let mut out = FormulaOptimumDocument::new(OptimumDocument::of(&o));
    if run.validate && o.status != Status::Infeasible {
        let design = o.evaluation.design.to_design();
        let (v, _) = verdict::judge(problem, &design, settings).map_err(Failure::simulation)?;
        out.validation = Some(ValidationDocument::of(&v));
    }
    Ok(out)
}

/// `pareto --json` (default model: formula); the problem's `[simulation]` is the study's.
pub fn pareto(
    problem: &Problem,
    points: usize,
    tolerance_range: Option<(f64, f64)>,
    run: &Run,
) -> Result<FrontDocument, Failure> {
    let settings = ParetoSettings {
        points,
        tolerance_range,
        optimize: run.formula(),
    };
    let model = run.model(problem, SpeedModel::Formula);
    let how = (model, &run.walk(), run.validate);
    let front = pareto::studied_front(problem, &settings, how, &|| {}).map_err(pareto_failure)?;
    Ok(FrontDocument::of(&front))
}

fn pareto_failure(e: ParetoError) -> Failure {
    match e {
        ParetoError::Problem(e) => Failure::Problem(e),
        e @ ParetoError::Infeasible(_) => Failure::Infeasible(e.to_string()),
        e => Failure::input(Some("tolerance_range"), e),
    }
}

/// `rank --json` (default model: simulation), the problem's own pair among the library's; the problem's `[simulation]` is the study's.
pub fn rank(
    problem: &Problem,
    piezos: &[String],
    metals: &[String],
    run: &Run,
) -> Result<RankingDocument, Failure> {
    let optimiser = run.optimiser(problem, SpeedModel::Simulation);
    let request = rank::RankRequest {
        piezos,
        metals,
        optimiser: &optimiser,
        validate: run.validate,
    };
    let ranked = rank::rank_with_own(problem, &request, &|| {}).map_err(|e| match e {
        rank::RankError::Problem(e) => Failure::Problem(e),
        rank::RankError::Settings(e) => Failure::input(Some(e.key), e),
        e @ rank::RankError::Unknown { kind, .. } => Failure::input(Some(kind), e),
    })?;
    Ok(RankingDocument::of(optimiser.model(), &ranked))
}

/// What `sweep` moves: the parameter, its values in SI, and whether it re-optimises.
pub struct SweepRequest {
    /// The parameter.
    pub param: sweep::SweepParameter,
    /// First value, SI.
    pub from: f64,
    /// Last value, SI.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
    /// Re-optimise at each value.
    pub optimize: bool,
}

/// `sweep --json` (optimising default model: simulation).
pub fn sweep(problem: &Problem, req: &SweepRequest, run: &Run) -> Result<SweepDocument, Failure> {
    let values = sweep::values(req.param, req.from, req.to, req.steps);
    let optimiser = run.optimiser(problem, SpeedModel::Simulation);
    let points = sweep::sweep(
        problem,
        req.param,
        &values,
        req.optimize.then_some(&optimiser),
        run.validate,
        &|| {},
    )
    .map_err(|e| match e {
        sweep::SweepError::Problem(e) => Failure::Problem(e),
        e => Failure::input(Some("param"), e),
    })?;
    Ok(SweepDocument::of(req.param, req.optimize, &points))
}

/// What `check` compares: the run's starts and seed, its model (default: both), `rtol`.
pub fn check_settings(run: &Run, rtol: f64, bless: bool) -> check::CheckSettings {
    check::CheckSettings {
        rtol,
        models: match run.model {
            Some(m) => vec![m],
            None => vec![SpeedModel::Formula, SpeedModel::Simulation],
        },
        optimize: run.formula(),
        walk: run.walk(),
        bless,
    }
}

/// `check --json` of `files` (read as `problems`) in `dir`.
pub fn check(
    dir: &std::path::Path,
    files: &[std::path::PathBuf],
    problems: &[Problem],
    settings: &check::CheckSettings,
) -> Result<CheckDocument, Failure> {
    check::check(dir, files, problems, settings, &|| {})
        .map(|r| r.json)
        .map_err(check_failure)
}

/// A check that could not run, naming the argument to blame.
pub fn check_failure(e: check::CheckError) -> Failure {
    let key = match e {
        check::CheckError::Rtol(_) => Some("rtol"),
        check::CheckError::NoSuchProblem { .. } => Some("bless"),
        _ => None,
    };
    Failure::input(key, e)
}
