//! `optimize`: the fastest leg in either model, with its certificate or its verdict.

use std::path::Path;

use anyhow::Context;

use stickslip::document::{FormulaOptimumDocument, OptimizeDocument};
use stickslip::evaluate::Evaluation;
use stickslip::optimize::{self, Status};
use stickslip::problem::{Problem, SimulationSettings, SpeedModel, Tolerances};
use stickslip::report::columns::Column;
use stickslip::report::evaluation::{Verdicted, verdicted_columns};
use stickslip::report::optimum::OptimumDocument;
use stickslip::report::search::{NoDesignDocument, SearchDocument, ValidationDocument};
use stickslip::report::{self};
use stickslip::robust::Goal;
use stickslip::verdict::Validation;
use stickslip::{direct_search, robust, verdict};

use super::args::OptimizeArgs;
use super::common::*;
use super::paths::{self, Ending};
use super::{
    EXIT_CHECK_FAILED, EXIT_INFEASIBLE, EXIT_NOT_CONVERGED, EXIT_OK, Failure, ModelArgs, RunArgs,
    emit,
};

/// An optimisation's report: the table, the JSON, the exit code, the status, and the
/// design (the least violating one of an infeasible formula problem) with the simulation's
/// verdict on it.
struct Answered {
    text: String,
    json: OptimizeDocument,
    code: u8,
    status: &'static str,
    design: Option<Evaluation>,
    validation: Option<Validation>,
}

pub fn optimize(args: &OptimizeArgs) -> Result<u8, Failure> {
    let (path, run, model) = (&args.problem, &args.run, &args.model);
    if let Some(out) = args.out.as_deref() {
        paths::output("--out", out, Ending::Answer)?;
    }
    if let Some(csv) = args.csv.as_deref() {
        paths::output("--csv", csv, Ending::Any)?;
    }
    let problem = load(path)?;
    let settings = simulation_settings(&problem, &args.sim)?;
    let title = format!("{} ({})", problem.name, path.display());
    let chosen = speed_model(&problem, model, SpeedModel::Simulation);
    let a = match chosen {
        SpeedModel::Simulation => {
            let tol = tolerances(&problem, args.samples)?;
            match (goal(&problem, args, chosen)?, tol.as_ref()) {
                (Goal::Nominal, tol) => simulated(path, &problem, (&settings, tol), run, &title)?,
                (g, Some(tol)) => robust_answer(path, &problem, (&settings, tol, g), run, &title)?,
                (g, None) => return Err(no_tolerances(g)),
            }
        }
        SpeedModel::Formula => {
            goal(&problem, args, chosen)?;
            formula(path, &problem, &settings, run, model, &title)?
        }
    };
    let json = stamped(&problem, path, &a.json);
    if let Some(out) = args.out.as_deref() {
        if is_toml(out) {
            hand_off(path, &problem, chosen, &a, out)?;
        } else {
            save(out, json_text(&json).as_bytes())?;
        }
    }
    if let Some(csv) = args.csv.as_deref() {
        save_optimum_csv(csv, chosen, &a)?;
    }
    emit(&if args.json { json_text(&json) } else { a.text });
    Ok(a.code)
}

/// The objective: the flag's, else the file's, else nominal; a robust one only in the
/// simulation model.
fn goal(problem: &Problem, args: &OptimizeArgs, model: SpeedModel) -> Result<Goal, Failure> {
    let g = args
        .objective
        .map(Goal::from)
        .or(problem.objective)
        .unwrap_or_default();
    if g != Goal::Nominal && model == SpeedModel::Formula {
        return Err(Failure::input(anyhow::anyhow!(
            "objective \"{}\" is the simulation model's: leave out --model formula",
            g.name()
        )));
    }
    Ok(g)
}

/// A robust objective asked for a problem without `[tolerances]`.
fn no_tolerances(g: Goal) -> Failure {
    Failure::input(anyhow::anyhow!(
        "--objective {}: a spread over [tolerances], which the problem file has not",
        g.name()
    ))
}

/// The progress bar of the simulation model's search: one tick a start screened.
fn search_bar(w: &direct_search::SearchSettings, run: &RunArgs) -> indicatif::ProgressBar {
    progress_bar(
        (w.starts + direct_search::starts::LADDER.len() + 1) as u64,
        run.quiet,
        1,
    )
}

/// The optimum of a robust goal: its table, JSON and exit code.
fn robust_answer(
    path: &Path,
    problem: &Problem,
    (settings, tol, g): (&SimulationSettings, &Tolerances, Goal),
    run: &RunArgs,
    title: &str,
) -> Result<Answered, Failure> {
    let w = walk_settings(run)?;
    let bar = search_bar(&w, run);
    let tick = || bar.inc(1);
    let result = with_threads(run.threads, || {
        robust::optimize_robust(problem, settings, (&w, tol, g), &tick)
    })?;
    bar.finish_and_clear();
    let o = match result {
        Ok(o) => o,
        Err(robust::RobustOptimizeError::Search(direct_search::SearchError::Settings(e))) => {
            return Err(flag_error(e));
        }
        Err(robust::RobustOptimizeError::Search(e @ direct_search::SearchError::Infeasible(_))) => {
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(infeasible(e.to_string()));
        }
        Err(e) => return Err(in_file(path)(e)),
    };
    if let Some(w) = report::search::validation_warning(&o.optimum.validation, "the robust optimum")
    {
        eprintln!("{w}");
    }
    Ok(Answered {
        text: report::robust_optimum::robust_table(&o, title),
        json: OptimizeDocument::Simulation(Box::new(report::robust_optimum::robust_document(&o))),
        code: exit_code(o.optimum.status),
        status: o.optimum.status.name(),
        design: Some(o.optimum.evaluation),
        validation: Some(o.optimum.validation),
    })
}

/// The answer of a problem with no feasible design.
fn infeasible(reason: String) -> Answered {
    Answered {
        text: format!("status: infeasible\n{reason}\n"),
        json: OptimizeDocument::NoDesign(NoDesignDocument::new(reason)),
        code: EXIT_INFEASIBLE,
        status: "infeasible",
        design: None,
        validation: None,
    }
}

/// `optimize --csv`: the model, the status, the design with its figures and constraints,
/// and the simulation's verdict, as one row.
fn save_optimum_csv(csv: &Path, model: SpeedModel, a: &Answered) -> Result<(), Failure> {
    let Some(e) = &a.design else {
        return Err(Failure::input(anyhow::anyhow!(
            "no design to write into {}: the problem has no feasible design",
            csv.display()
        )));
    };
    let mut columns = vec![
        Column::text("model", |_: &Verdicted| model.name().to_string()),
        Column::text("status", |_: &Verdicted| a.status.to_string()),
    ];
    columns.extend(verdicted_columns(e));
    save_table(csv, &columns, [&(e.clone(), a.validation)])
}

fn is_toml(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// `--out FILE.toml`: the input problem with `[design]` set to the optimum, under a header
/// naming the model, both speeds and the date.
fn hand_off(
    path: &Path,
    problem: &Problem,
    model: SpeedModel,
    a: &Answered,
    out: &Path,
) -> Result<(), Failure> {
    let Some(e) = a.design.as_ref().filter(|_| a.code != EXIT_INFEASIBLE) else {
        return Err(Failure::input(anyhow::anyhow!(
            "no optimum to write into {}: the problem has no feasible design",
            out.display()
        )));
    };
    let simulated = a.validation.as_ref().map_or_else(
        || "not simulated (--no-verdict)".to_string(),
        |v| report::si(v.simulated_speed, "m/s"),
    );
    let header = format!(
        "Written by stickslip {} `optimize` on {} from {}: the {} model's optimum.\n\
         Formula speed {}, simulated speed {}.",
        env!("CARGO_PKG_VERSION"),
        report::handoff::today(),
        path.display(),
        model.name(),
        report::si(e.performance.speed, "m/s"),
        simulated
    );
    let source =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = report::handoff::problem_with_design(&source, problem, &e.design, &header)
        .map_err(in_file(path))?;
    save(out, text.as_bytes())
}

/// The simulation model's optimum: its table, JSON and exit code.
fn simulated(
    path: &Path,
    problem: &Problem,
    (settings, tol): (&SimulationSettings, Option<&Tolerances>),
    run: &RunArgs,
    title: &str,
) -> Result<Answered, Failure> {
    let w = walk_settings(run)?;
    let bar = search_bar(&w, run);
    let tick = || bar.inc(1);
    let result = with_threads(run.threads, || {
        direct_search::optimize(problem, settings, &w, &tick)
    })?;
    bar.finish_and_clear();
    let o = match result {
        Ok(o) => o,
        Err(direct_search::SearchError::Problem(e)) => return Err(in_file(path)(e)),
        Err(direct_search::SearchError::Settings(e)) => return Err(flag_error(e)),
        Err(direct_search::SearchError::Infeasible(no)) => {
            let json = OptimizeDocument::NoDesign(NoDesignDocument::of(&no));
            let e = direct_search::SearchError::Infeasible(no);
            eprintln!("stickslip: {}: {e}", path.display());
            return Ok(Answered {
                text: String::new(),
                json,
                code: EXIT_INFEASIBLE,
                status: "infeasible",
                design: None,
                validation: None,
            });
        }
    };
    if let Some(w) = report::search::validation_warning(&o.validation, "the simulated optimum") {
        eprintln!("{w}");
    }
    let mut text = report::search::search_table(&o, title);
    let mut json = SearchDocument::of(&o);
    let block = how_far_it_holds(path, problem, (settings, tol), run, &o, &mut json)?;
    text.push_str(&block);
    Ok(Answered {
        text,
        json: OptimizeDocument::Simulation(Box::new(json)),
        code: exit_code(o.status),
        status: o.status.name(),
        design: Some(o.evaluation),
        validation: Some(o.validation),
    })
}

/// How far the simulated optimum `o` holds: its robustness over `tol` where the problem
/// has `[tolerances]`, else its fragility (warned about on stderr), set in `json`; the
/// table's block.
fn how_far_it_holds(
    path: &Path,
    problem: &Problem,
    (settings, tol): (&SimulationSettings, Option<&Tolerances>),
    run: &RunArgs,
    o: &direct_search::SearchOptimum,
    json: &mut SearchDocument,
) -> Result<String, Failure> {
    let design = o.evaluation.design.to_design();
    if let Some(tol) = tol {
        let r = robustness_of(path, problem, &design, settings, (tol, run.threads))?;
        let block = report::robustness::robustness_table(&r);
        json.robustness = Some(r);
        return Ok(block);
    }
    let speed = o.simulation.simulated.speed;
    let s = with_threads(run.threads, || {
        robust::sensitivity(problem, &design, settings, speed)
    })?
    .map_err(|e| {
        Failure::input(anyhow::anyhow!(
            "simulation of the optimum's variations: {e}"
        ))
    })?;
    if let Some(w) = report::sensitivity::sensitivity_warning(&s, "the simulated optimum") {
        eprintln!("{w}");
    }
    let block = report::sensitivity::sensitivity_table(&s);
    json.sensitivity = Some(s);
    Ok(block)
}

/// The formula model's optimum with the simulation's verdict on it.
fn formula(
    path: &Path,
    problem: &Problem,
    settings: &SimulationSettings,
    run: &RunArgs,
    model: &ModelArgs,
    title: &str,
) -> Result<Answered, Failure> {
    let bar = progress_bar(run.starts, run.quiet, 1);
    let tick = || bar.inc(1);
    let formula = settings_of(run)?;
    let optimum = with_threads(run.threads, || optimize::optimize(problem, &formula, &tick))?
        .map_err(in_file(path))?;
    bar.finish_and_clear();
    let mut json = FormulaOptimumDocument::new(OptimumDocument::of(&optimum));
    let mut text = format!(
        "model: formula (eqs. 39-42)\n{}",
        report::optimum::optimum_table(&optimum, title)
    );
    let mut code = exit_code(optimum.status);
    let mut validation = None;
    if !model.no_verdict && optimum.status != Status::Infeasible {
        let design = optimum.evaluation.design.to_design();
        let (v, _) = verdict::judge(problem, &design, settings)
            .map_err(|e| Failure::input(anyhow::anyhow!("simulation of the optimum: {e}")))?;
        json.validation = Some(ValidationDocument::of(&v));
        text.push_str(&format!(
            "\n{}\n",
            report::search::validation_line(&v, optimum.evaluation.performance.speed)
        ));
        if let Some(w) = report::search::validation_warning(&v, "the formula optimum") {
            eprintln!("{w}");
            if model.strict && code == EXIT_OK {
                code = EXIT_CHECK_FAILED;
            }
        }
        validation = Some(v);
    }
    Ok(Answered {
        text,
        json: OptimizeDocument::Formula(Box::new(json)),
        code,
        status: optimum.status.name(),
        design: Some(optimum.evaluation),
        validation,
    })
}

fn exit_code(s: Status) -> u8 {
    match s {
        Status::Optimal => EXIT_OK,
        Status::Infeasible => EXIT_INFEASIBLE,
        Status::NotConverged => EXIT_NOT_CONVERGED,
    }
}
