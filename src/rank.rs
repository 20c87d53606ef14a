//! Material ranking: the problem optimised for every piezo-and-metal pair, fastest first.

use rayon::prelude::*;

use crate::direct_search::SearchSettings;
use crate::materials::{self, Metal, Piezo};
use crate::optimize::Status;
use crate::problem::{Problem, ProblemError, SettingsError};
use crate::study::{self, Optimiser, Pair, Plan, Point, PointByPoint, Seeds, StudyError};

/// Why no ranking.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RankError {
    /// The problem lacks bounds.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A name given with `--piezo` or `--metal` is not in the library.
    #[error("unknown {kind} `{name}` (not in the material library){hint}")]
    Unknown {
        /// piezo or metal
        kind: &'static str,
        /// the name
        name: String,
        /// `; did you mean `X`?` for a name near a library one, else empty
        hint: String,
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

/// A kind of library entry: all of them, one by name, and an entry's name.
type Library<T> = (fn() -> Vec<T>, fn(&str) -> Option<T>, fn(T) -> String);

/// The library entries `names` asks for, each once (all of `library` when it is empty);
/// `name_of` names an entry, for the suggestion when a name is unknown.
fn pick<T: PartialEq>(
    names: &[String],
    (library, find, name_of): Library<T>,
    kind: &'static str,
) -> Result<Vec<T>, RankError> {
    if names.is_empty() {
        return Ok(library());
    }
    let mut out: Vec<T> = Vec::with_capacity(names.len());
    for n in names {
        let t = find(n).ok_or_else(|| {
            let known: Vec<String> = library().into_iter().map(name_of).collect();
            RankError::Unknown {
                kind,
                name: n.clone(),
                hint: materials::did_you_mean(n, &known),
            }
        })?;
        if !out.contains(&t) {
            out.push(t);
        }
    }
    Ok(out)
}

/// Optimises `problem` for each pair of the listed materials and returns them fastest
/// first; infeasible pairs last. Each pair is held to its own piezo's field limit from the
/// library, unless the problem file sets `max_field` itself. With `validate`, each pair's
/// optimum is also simulated (the formula model's verdict; the simulation model's answers
/// are simulated already). The simulation model screens each piezo's pairs by continuation,
/// each from the previous metal's optimum, then back ([`study::continue_along`]), so a row
/// depends on the metals listed before and after it; then it searches the fastest pair
/// again in full and keeps the faster answer (the leader is at least its own `optimize`).
/// `progress` is called as each pair's screening ends (in the simulation model also as each
/// backward step of a piezo's chain ends), and once more as the leader is settled.
pub fn rank(
    problem: &Problem,
    request: &RankRequest,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point<Pair>>, RankError> {
    rank_knowing(problem, &pairs(request)?, request, None, progress)
}

/// A ranking with the problem's own pair ready to run: the pairs it ranks.
#[derive(Debug, Clone)]
pub struct Ranking<'a> {
    /// What it ranks, and how.
    request: &'a RankRequest<'a>,
    /// Every listed piezo with every listed metal.
    pairs: Vec<(Piezo, Metal)>,
}

impl<'a> Ranking<'a> {
    /// The ranking `request` asks for (an unknown name is an error here).
    pub fn new(request: &'a RankRequest<'a>) -> Result<Self, RankError> {
        Ok(Ranking {
            request,
            pairs: pairs(request)?,
        })
    }

    /// How many times [`Ranking::run`] calls its `progress`: once for each pair the request
    /// ranks (in the simulation model as its piezo's chain's plan says), once for the own
    /// pair, once for the leader.
    pub fn steps(&self) -> usize {
        let each = match self.request.optimiser {
            Optimiser::Simulation(w) => chains(&self.pairs)
                .iter()
                .map(|c| screening(w, Vec::new()).steps(c.len()))
                .sum(),
            Optimiser::Formula(_) => self.pairs.len(),
        };
        each + 2
    }

    /// [`rank_with_own`] of this ranking.
    pub fn run(
        &self,
        problem: &Problem,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Vec<Point<Pair>>, RankError> {
        let (request, pairs) = (self.request, &self.pairs);
        let own = answer(problem, request.optimiser, request.validate)
            .map_err(StudyError::into_error::<RankError>)?;
        progress();
        let mut rows = rank_knowing(problem, pairs, request, Some((problem, &own)), progress)?;
        rows.push(own.at(Pair {
            piezo: problem.model.piezo.clone(),
            metal: problem.model.metal.clone(),
            own: true,
        }));
        rows.sort_by(order);
        Ok(rows)
    }
}

/// The simulation model's plan of a piezo's chain: each pair searched in turn from the
/// previous metal's optimum, then back; the answers `given` stand.
fn screening(w: &SearchSettings, given: Vec<Option<Point>>) -> Plan {
    Plan::PointByPoint(PointByPoint {
        settings: *w,
        given,
        hints: Vec::new(),
        parameters: Vec::new(),
        shared_runs: false,
        pipelined: false,
        backward: true,
    })
}

/// The pairs of each piezo (a ranking lists them piezo by piezo): the simulation model's
/// chains of continuation.
fn chains(pairs: &[(Piezo, Metal)]) -> Vec<&[(Piezo, Metal)]> {
    pairs.chunk_by(|a, b| a.0 == b.0).collect()
}

/// The pairs a request ranks: every listed piezo with every listed metal.
fn pairs(request: &RankRequest) -> Result<Vec<(Piezo, Metal)>, RankError> {
    let piezos: Library<Piezo> = (materials::piezos, materials::piezo, |p: Piezo| p.name);
    let metals: Library<Metal> = (materials::metals, materials::metal, |m: Metal| m.name);
    let pick_p = pick(request.piezos, piezos, "piezo")?;
    let pick_m = pick(request.metals, metals, "metal")?;
    Ok(pick_p
        .iter()
        .flat_map(|p| pick_m.iter().map(move |m| (p.clone(), m.clone())))
        .collect())
}

/// `problem` with the pair's materials, held to the piezo's own field limit from the
/// library unless the file sets `max_field` itself.
fn pair_problem(problem: &Problem, piezo: &Piezo, metal: &Metal) -> Problem {
    let mut p = problem.clone();
    if let (false, Some(own)) = (p.constraints.max_field_given, piezo.max_field) {
        p.constraints.max_field = own;
    }
    p.model.piezo = piezo.clone();
    p.model.metal = metal.clone();
    p
}

/// Whether two problems pose the same optimisation: equal but for the names and sources
/// of the problem and its materials.
fn same_problem(a: &Problem, b: &Problem) -> bool {
    let plain = |p: &Problem| {
        let mut p = p.clone();
        let m = &mut p.model;
        for s in [
            &mut p.name,
            &mut m.piezo.name,
            &mut m.piezo.source,
            &mut m.metal.name,
            &mut m.metal.source,
        ] {
            s.clear();
        }
        p
    };
    plain(a) == plain(b)
}

/// [`rank`], where a pair whose problem is the same as `known`'s problem takes `known`'s
/// answer (a full search's) instead of being optimised again.
fn rank_knowing(
    problem: &Problem,
    pairs: &[(Piezo, Metal)],
    request: &RankRequest,
    known: Option<(&Problem, &Point)>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point<Pair>>, RankError> {
    problem.require_bounds()?;
    let known_answer = |p: &Problem| {
        known
            .filter(|(q, _)| same_problem(q, p))
            .map(|(_, a)| a.clone())
    };
    let mut out = match request.optimiser {
        Optimiser::Simulation(w) => screen(problem, pairs, w, &known_answer, progress),
        formula => optimise_each(
            problem,
            pairs,
            formula,
            request.validate,
            &known_answer,
            progress,
        ),
    }
    .map_err(StudyError::into_error::<RankError>)?;
    out.sort_by(|a, b| order(&a.0, &b.0));
    search_leader(problem, &mut out, request.optimiser)
        .map_err(StudyError::into_error::<RankError>)?;
    progress();
    Ok(out.into_iter().map(|(r, _)| r).collect())
}

/// A ranking's rows: each pair's answer, and whether it was searched in full (or is `known`'s
/// full answer).
type Rows = Vec<(Point<Pair>, bool)>;

/// Each pair optimised on its own by `optimiser` (a full search), in parallel, unless
/// `known` has its answer.
fn optimise_each(
    problem: &Problem,
    pairs: &[(Piezo, Metal)],
    optimiser: &Optimiser,
    validate: bool,
    known: &(dyn Fn(&Problem) -> Option<Point> + Sync),
    progress: &(dyn Fn() + Sync),
) -> Result<Rows, StudyError> {
    pairs
        .par_iter()
        .map(|(piezo, metal)| {
            let p = pair_problem(problem, piezo, metal);
            let answer = match known(&p) {
                Some(a) => a,
                None => answer(&p, optimiser, validate)?,
            };
            progress();
            Ok((answer.at(library_pair(piezo, metal)), true))
        })
        .collect()
}

/// The simulation model's screening: the pairs of each piezo in turn, continued from one
/// metal's optimum to the next ([`study::continue_along`]: their optima differ little), the
/// piezos in parallel; `known`'s answers stand.
fn screen(
    problem: &Problem,
    pairs: &[(Piezo, Metal)],
    w: &SearchSettings,
    known: &(dyn Fn(&Problem) -> Option<Point> + Sync),
    progress: &(dyn Fn() + Sync),
) -> Result<Rows, StudyError> {
    let rows = chains(pairs)
        .par_iter()
        .map(|chain| {
            let problems: Vec<Problem> = chain
                .iter()
                .map(|(piezo, metal)| pair_problem(problem, piezo, metal))
                .collect();
            let given: Vec<Option<Point>> = problems.iter().map(known).collect();
            let full: Vec<bool> = given.iter().map(Option::is_some).collect();
            let answers = study::continue_along(&problems, screening(w, given), progress)?;
            Ok(chain
                .iter()
                .zip(answers.into_iter().zip(full))
                .map(|((piezo, metal), (a, full))| (a.at(library_pair(piezo, metal)), full))
                .collect::<Vec<_>>())
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    Ok(rows.concat())
}

/// A library pair's place.
fn library_pair(piezo: &Piezo, metal: &Metal) -> Pair {
    Pair {
        piezo: piezo.clone(),
        metal: metal.clone(),
        own: false,
    }
}

/// `problem` optimised by `optimiser` on its own, and with `validate` simulated for its
/// verdict.
fn answer(problem: &Problem, optimiser: &Optimiser, validate: bool) -> Result<Point, StudyError> {
    let mut answer = optimiser.solve(problem, &Seeds::default())?;
    if validate {
        study::judge_all(&mut [(problem, &mut answer)]);
    }
    Ok(answer)
}

/// The fastest of the sorted rows `out` searched again with `optimiser` where it was not
/// searched in full already, and the faster of its two answers kept (so it stays the
/// fastest): the ranking's leader is at least what `optimize` gives for its pair (the
/// continuation can find a faster basin than a search of the pair on its own).
fn search_leader(
    problem: &Problem,
    out: &mut [(Point<Pair>, bool)],
    optimiser: &Optimiser,
) -> Result<(), StudyError> {
    let Some((r, full)) = out.first_mut().filter(|(_, full)| !*full) else {
        return Ok(());
    };
    let p = pair_problem(problem, &r.at.piezo, &r.at.metal);
    let searched = optimiser.solve(&p, &Seeds::default())?.at(r.at.clone());
    if order_key(&searched) >= order_key(r) {
        *r = searched;
    }
    *full = true;
    Ok(())
}

/// [`rank`] of the library pairs with the problem's own pair among them (its place marked
/// `own`), fastest first (a stable sort: the own pair after an equally fast library pair).
/// The own pair is optimised first, in full; a library pair that poses the same problem (the
/// file names library materials, or gives their numbers inline) takes its answer.
/// `progress` is called once more, as the own pair ends ([`Ranking::steps`] times in all).
pub fn rank_with_own(
    problem: &Problem,
    request: &RankRequest,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Point<Pair>>, RankError> {
    Ranking::new(request)?.run(problem, progress)
}

/// Fastest first, infeasible pairs last (for a stable sort, so equal speeds keep their
/// order).
fn order(a: &Point<Pair>, b: &Point<Pair>) -> std::cmp::Ordering {
    order_key(b).total_cmp(&order_key(a))
}

/// What a ranking sorts by, fastest first: the speed, infeasible pairs last.
pub fn order_key(r: &Point<Pair>) -> f64 {
    if r.status == Some(Status::Infeasible) {
        f64::NEG_INFINITY
    } else {
        r.speed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A name given twice counts once: PZT-4 with brass and copper are 2 pairs, and
    /// `progress` is called once for each, once for the own pair and once for the leader.
    #[test]
    fn a_name_given_twice_counts_once() {
        let optimiser = Optimiser::Formula(crate::optimize::OptimizeSettings::default());
        let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let (piezos, metals) = (
            names(&["PZT-4", "PZT-4"]),
            names(&["brass", "copper", "brass"]),
        );
        let request = RankRequest {
            piezos: &piezos,
            metals: &metals,
            optimiser: &optimiser,
            validate: false,
        };
        let p = pairs(&request).expect("library names");
        let named: Vec<(&str, &str)> = p.iter().map(|(a, b)| (&*a.name, &*b.name)).collect();
        assert_eq!(named, [("PZT-4", "brass"), ("PZT-4", "copper")]);
        assert_eq!(Ranking::new(&request).map(|r| r.steps()), Ok(4));
    }

    /// The shipped biped gives the library's PZT-4 numbers inline, on the library's
    /// aluminium: the same problem as that library pair, and no longer so when one number
    /// differs.
    #[test]
    fn a_library_pair_with_the_files_numbers_is_the_same_problem() {
        let text = include_str!("../problems/pzt4_aluminium_biped.toml");
        let own = Problem::from_toml(text, "biped").expect("valid");
        let piezo = materials::piezo("PZT-4").expect("in the library");
        let metal = materials::metal("aluminium").expect("in the library");
        assert_ne!(own.model.piezo, piezo, "the names and sources differ");
        assert!(same_problem(&own, &pair_problem(&own, &piezo, &metal)));
        let denser = Metal {
            density: metal.density * 1.01,
            ..metal.clone()
        };
        assert!(!same_problem(&own, &pair_problem(&own, &piezo, &denser)));
        let weaker = Piezo {
            max_field: piezo.max_field.map(|e| e / 2.0),
            ..piezo.clone()
        };
        assert!(!same_problem(&own, &pair_problem(&own, &weaker, &metal)));
        let brass = materials::metal("brass").expect("in the library");
        assert!(!same_problem(&own, &pair_problem(&own, &piezo, &brass)));
    }
}
