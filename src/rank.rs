//! Material ranking: the problem optimised for every piezo-and-metal pair, fastest first.

use rayon::prelude::*;

use crate::materials::{self, Metal, Piezo};
use crate::optimize::Status;
use crate::problem::{Problem, ProblemError, SettingsError};
use crate::study::{self, Answer, Optimiser, StudyError};

/// Pairs that the simulation model searches in full after screening all of them.
pub const FULL_SEARCHES: usize = 3;

/// One pair's result.
#[derive(Debug, Clone)]
pub struct Ranked {
    /// The piezo ceramic.
    pub piezo: Piezo,
    /// The leg metal.
    pub metal: Metal,
    /// Its optimum.
    pub answer: Answer,
}

/// Why no ranking.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RankError {
    /// The problem lacks bounds.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A name given with `--piezo` or `--metal` is not in the library.
    #[error("unknown {kind} `{name}` (not in the material library)")]
    Unknown {
        /// piezo or metal
        kind: &'static str,
        /// the name
        name: String,
    },
    /// A setting is out of its range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

/// What a ranking ranks, and how.
#[derive(Debug, Clone, Copy)]
pub struct RankRequest<'a> {
    /// Piezo ceramics by library name (all of the library when empty).
    pub piezos: &'a [String],
    /// Leg metals by library name (all of the library when empty).
    pub metals: &'a [String],
    /// The optimiser of every pair.
    pub optimiser: &'a Optimiser,
    /// Whether each formula answer is also simulated for its verdict.
    pub validate: bool,
}

/// The library entries `names` asks for (all of `library` when it is empty).
fn pick<T>(
    names: &[String],
    library: fn() -> Vec<T>,
    find: fn(&str) -> Option<T>,
    kind: &'static str,
) -> Result<Vec<T>, RankError> {
    if names.is_empty() {
        return Ok(library());
    }
    names
        .iter()
        .map(|n| {
            find(n).ok_or_else(|| RankError::Unknown {
                kind,
                name: n.clone(),
            })
        })
        .collect()
}

/// Optimises `problem` for each pair of the listed materials and returns them fastest
/// first; infeasible pairs last. Each pair is held to its own piezo's field limit from the
/// library, unless the problem file sets `max_field` itself. With `validate`, each pair's
/// optimum is also simulated (the formula model's verdict; the simulation model's answers
/// are simulated already). The simulation model screens every pair with
/// [`study::continuation`]'s lighter search, then searches the [`FULL_SEARCHES`] fastest
/// again in full (each then equals its own `optimize`), and sorts again. `progress` is
/// called as each pair's screening ends.
pub fn rank(
    problem: &Problem,
    request: &RankRequest,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Ranked>, RankError> {
    problem.require_bounds()?;
    let RankRequest {
        optimiser,
        validate,
        ..
    } = *request;
    let pick_p = pick(request.piezos, materials::piezos, materials::piezo, "piezo")?;
    let pick_m = pick(request.metals, materials::metals, materials::metal, "metal")?;
    let pairs: Vec<(Piezo, Metal)> = pick_p
        .iter()
        .flat_map(|p| pick_m.iter().map(move |m| (p.clone(), m.clone())))
        .collect();
    let pair_problem = |piezo: &Piezo, metal: &Metal| {
        let mut p = problem.clone();
        if let (false, Some(own)) = (p.constraints.max_field_given, piezo.max_field) {
            p.constraints.max_field = own;
        }
        p.model.piezo = piezo.clone();
        p.model.metal = metal.clone();
        p
    };
    // The simulation model screens every pair with a continuation's search, then searches
    // the leading pairs in full: their rows are what `optimize` gives for them.
    let screening = match optimiser {
        Optimiser::Simulation(w) => Optimiser::Simulation(study::continuation(w)),
        formula => *formula,
    };
    let mut out: Vec<Ranked> = pairs
        .into_par_iter()
        .map(|(piezo, metal)| {
            let p = pair_problem(&piezo, &metal);
            let mut answer = study::solve(&p, &screening, &[])?;
            if validate {
                study::validate_all(&mut [(&p, &mut answer)]);
            }
            progress();
            Ok(Ranked {
                piezo,
                metal,
                answer,
            })
        })
        .collect::<Result<_, StudyError>>()
        .map_err(StudyError::into_error::<RankError>)?;
    out.sort_by(order);
    if let Optimiser::Simulation(_) = optimiser {
        let lead = out.len().min(FULL_SEARCHES);
        out[..lead]
            .par_iter_mut()
            .try_for_each(|r| -> Result<(), StudyError> {
                let p = pair_problem(&r.piezo, &r.metal);
                r.answer = study::solve(&p, optimiser, &[])?;
                Ok(())
            })
            .map_err(StudyError::into_error::<RankError>)?;
        out.sort_by(order);
    }
    Ok(out)
}

/// One row of a ranking: a library pair, or the problem's own (marked, ranked with the rest).
#[derive(Debug, Clone)]
pub struct RankRow {
    /// The pair and its optimum.
    pub ranked: Ranked,
    /// Whether it is the problem's own pair rather than a library one.
    pub own: bool,
}

/// The problem's own materials optimised as they stand (validated as [`rank`] validates).
fn own_pair(
    problem: &Problem,
    optimiser: &Optimiser,
    validate: bool,
) -> Result<RankRow, StudyError> {
    let mut answer = study::solve(problem, optimiser, &[])?;
    if validate {
        study::validate_all(&mut [(problem, &mut answer)]);
    }
    let ranked = Ranked {
        piezo: problem.model.piezo.clone(),
        metal: problem.model.metal.clone(),
        answer,
    };
    Ok(RankRow { ranked, own: true })
}

/// [`rank`] of the library pairs with the problem's own pair among them, fastest first (a
/// stable sort: the own pair after an equally fast library pair); `progress` is called once
/// more, as the own pair ends.
pub fn rank_with_own(
    problem: &Problem,
    request: &RankRequest,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<RankRow>, RankError> {
    let (library, own) = rayon::join(
        || rank(problem, request, progress),
        || {
            let own = own_pair(problem, request.optimiser, request.validate);
            progress();
            own
        },
    );
    let mut rows: Vec<RankRow> = library?
        .into_iter()
        .map(|ranked| RankRow { ranked, own: false })
        .collect();
    rows.push(own.map_err(StudyError::into_error::<RankError>)?);
    rows.sort_by(|a, b| order(&a.ranked, &b.ranked));
    Ok(rows)
}

/// Fastest first, infeasible pairs last (for a stable sort, so equal speeds keep their
/// order).
fn order(a: &Ranked, b: &Ranked) -> std::cmp::Ordering {
    order_key(b).total_cmp(&order_key(a))
}

/// What a ranking sorts by, fastest first: the speed, infeasible pairs last.
pub fn order_key(r: &Ranked) -> f64 {
    if r.answer.status == Some(Status::Infeasible) {
        f64::NEG_INFINITY
    } else {
        r.answer.speed()
    }
}
