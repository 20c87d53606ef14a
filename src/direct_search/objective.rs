//! The simulated speed as an objective over the program's log variables: feasibility by the
//! problem's constraints (cheap, from the formula's model), the value by simulation, each
//! design simulated once (a cache shared by every search, and by a study's problems that
//! simulate alike: [`SharedRuns`]).

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use nalgebra::{DMatrix, DVector};

use crate::constraints::ConstraintKind;
use crate::model::LegModel;
use crate::optimize::nlp::Nlp;
use crate::problem::{Bounds, Problem};
use crate::simulate::report::SimulationReport;
use crate::simulate::{SimulationSettings, State};
use crate::simulate::{Warmup, simulate_from};
use crate::verdict::SLIP_LIMIT;

/// Scaled violation below which a design counts as feasible (as in the formula model).
pub const FEASIBILITY: f64 = 1e-9;

/// A point moved onto the feasible set by Gauss-Newton steps on the violated constraints
/// (the least change in log variables that meets their linearisation), kept in the box.
fn restore_into_box(nlp: &Nlp, x0: &DVector<f64>) -> DVector<f64> {
    let mut x = x0.clone();
    for _ in 0..20 {
        let f = nlp.first_order(&x);
        let violated: Vec<usize> = (0..f.values.slacks.len())
            .filter(|&i| f.values.slacks[i] < 0.0)
            .collect();
        if violated.is_empty() {
            break;
        }
        let j = DMatrix::from_fn(violated.len(), x.len(), |r, c| f.jacobian[(violated[r], c)]);
        // aim a little inside, so that curvature does not leave the point just outside
        let g = DVector::from_fn(violated.len(), |r, _| -f.values.slacks[violated[r]] + 1e-6);
        let Some(y) = (&j * j.transpose()).lu().solve(&g) else {
            break;
        };
        x += j.transpose() * y;
        for k in 0..x.len() {
            x[k] = x[k].clamp(nlp.lower[k], nlp.upper[k]);
        }
    }
    x
}

/// A design's value, each damping case's state at the end of its run, and the run's report
/// where it ran from rest; kept by the bits of its log variables.
#[derive(Debug)]
struct Evaluated {
    value: f64,
    ends: Vec<State>,
    from_rest: Option<SimulationReport>,
}

/// The periods a run simulated, over its damping cases.
fn periods_of(r: &SimulationReport) -> usize {
    r.cases.iter().map(|c| c.periods).sum()
}

/// The cache key of a point: the bits of its log variables.
fn key(x: &DVector<f64>) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The cache key of a point rated from the states `near`: the point's bits, then each
/// state's continuous part's and its phase's.
fn key_near(x: &DVector<f64>, near: &[State]) -> Vec<u64> {
    let mut k = key(x);
    for s in near {
        let c = crate::simulate::Simulator::continuous_part(s);
        k.extend(c.iter().map(|v| v.to_bits()));
        k.push(match s.phase {
            crate::simulate::Phase::Stick => 0,
            crate::simulate::Phase::Slip(f) => f.to_bits(),
        });
    }
    k
}

/// Runs kept by the key of their point.
type Cache = Arc<Mutex<HashMap<Vec<u64>, Evaluated>>>;

/// What a run of a point depends on besides the point: the problem's model and friction,
/// its bounds (which map the point to a design), and the simulation settings. Not its
/// constraints: each objective checks its own before it looks for a run.
#[derive(Debug, Clone, PartialEq)]
struct RunsOf {
    model: LegModel,
    friction: f64,
    bounds: Option<Bounds>,
    settings: SimulationSettings,
    gait: bool,
}

/// The runs from rest of a study's objectives ([`Objective::sharing`]), one store for each
/// model, friction, bounds and simulation settings: problems that differ only in their
/// constraints (a front's points, one tolerance target each) find each other's runs, and
/// simulate each point once for the whole study; problems that simulate differently keep
/// apart. A run is a deterministic function of the point and those, so sharing changes no
/// value.
#[derive(Debug, Default)]
pub struct SharedRuns {
    stores: Mutex<Vec<(RunsOf, Cache)>>,
}

impl SharedRuns {
    /// The store of the runs of `of`.
    fn store(&self, of: RunsOf) -> Cache {
        let Ok(mut stores) = self.stores.lock() else {
            return Cache::default();
        };
        if let Some((_, c)) = stores.iter().find(|(s, _)| *s == of) {
            return Arc::clone(c);
        }
        let c = Cache::default();
        stores.push((of, Arc::clone(&c)));
        c
    }
}

/// The simulated-speed objective of a problem.
#[derive(Debug)]
pub struct Objective<'a> {
    /// The program: its box and the constraints the simulation model keeps.
    pub nlp: Nlp<'a>,
    /// The settings every simulation runs with.
    pub settings: SimulationSettings,
    cache: Cache,
    simulations: AtomicUsize,
    periods: AtomicUsize,
    /// How the runs behind [`value`](Self::value) begin: from rest, as `simulate` runs,
    /// unless [`warm_started`](Self::warm_started) or [`extrapolated`](Self::extrapolated).
    warmup: Warmup,
}

/// The program of the simulation model: every constraint of the problem, except the
/// formula's stick condition `f >= 2 f0` unless the file sets it (the simulation itself tells
/// whether the tip sticks).
pub fn program<'a>(problem: &'a Problem, bounds: &Bounds) -> Nlp<'a> {
    let mut nlp = Nlp::new(problem, bounds);
    if !problem.constraints.min_frequency_ratio_given {
        nlp.constraints
            .retain(|c| c.kind != ConstraintKind::MinFrequencyRatio);
    }
    nlp
}

impl<'a> Objective<'a> {
    /// The objective of `problem` under `settings`.
    pub fn new(problem: &'a Problem, bounds: &Bounds, settings: SimulationSettings) -> Self {
        Objective {
            nlp: program(problem, bounds),
            settings,
            cache: Cache::default(),
            simulations: AtomicUsize::new(0),
            periods: AtomicUsize::new(0),
            warmup: Warmup {
                search: true,
                ..Warmup::default()
            },
        }
    }

    /// This objective with its values' runs started from `states` (each damping case's
    /// state at the end of a run of a design close by), not from rest: a warm start settles
    /// in fewer periods, but can settle on another orbit, so its values guide a search and
    /// are never reported ([`report`](Self::report) stays a run from rest).
    pub fn warm_started(mut self, states: Vec<State>) -> Self {
        self.warmup.states = states;
        self.cache = Cache::default();
        self
    }

    /// This objective with its values' runs extrapolated toward their orbits
    /// ([`Warmup::extrapolate`]): settled in fewer periods, a search's values, not a
    /// report's.
    pub fn extrapolated(mut self) -> Self {
        self.warmup.extrapolate = true;
        self.cache = Cache::default();
        self
    }

    /// This objective with its runs kept in `runs`' store for what they depend on, shared
    /// with the other objectives of the study there (none: its own). Only runs from rest are
    /// shared: a [`warm_started`](Self::warm_started) or [`extrapolated`](Self::extrapolated)
    /// objective keeps its own, whichever was called first.
    pub fn sharing(mut self, runs: Option<&SharedRuns>) -> Self {
        let alone = self.warmup.states.is_empty() && !self.warmup.extrapolate;
        if let Some(runs) = runs.filter(|_| alone) {
            let p = self.nlp.problem;
            self.cache = runs.store(RunsOf {
                model: p.model.clone(),
                friction: p.friction,
                bounds: p.bounds.clone(),
                settings: self.settings,
                gait: self.warmup.gait,
            });
        }
        self
    }

    /// Whether it rates designs by their gaits ([`rated_by_gait`](Self::rated_by_gait)).
    pub fn gait_rated(&self) -> bool {
        self.warmup.gait
    }

    /// Whether its runs start from rest, as `simulate` runs.
    fn runs_from_rest(&self) -> bool {
        self.warmup.states.is_empty() && !self.warmup.extrapolate && !self.warmup.gait
    }

    /// This objective with each design rated by its steady gait ([`Warmup::gait`]): solved
    /// for from a neighbouring design's orbit where [`rate`](Self::rate) is given one, along
    /// the path of dampings from rest where not. A search's values, not a report's.
    pub fn rated_by_gait(mut self) -> Self {
        self.warmup.gait = true;
        self.cache = Cache::default();
        self
    }

    /// Each damping case's state at the end of the run from rest of `x`: the one
    /// [`value`](Self::value) ran, where it did.
    pub fn end_states(&self, x: &DVector<f64>) -> Option<Vec<State>> {
        let ends = |e: &Evaluated| e.from_rest.as_ref().map(|_| e.ends.clone());
        self.read_run_from_rest(x, ends, |(_, ends)| ends)
            .filter(|e| !e.is_empty())
    }

    /// Whether `x` lies in the box and meets every constraint.
    pub fn feasible(&self, x: &DVector<f64>) -> bool {
        let in_box = (0..x.len()).all(|j| x[j] >= self.nlp.lower[j] && x[j] <= self.nlp.upper[j]);
        in_box && Nlp::worst_violation(&self.nlp.values(x)) <= FEASIBILITY
    }

    /// `x` restored onto the feasible set, if that succeeds.
    pub fn restore(&self, x: &DVector<f64>) -> Option<DVector<f64>> {
        let y = restore_into_box(&self.nlp, x);
        self.feasible(&y).then_some(y)
    }

    /// The simulation of the design at `x`, from rest, as `simulate` reports it (with its
    /// steady gait, which the runs of [`value`](Self::value) leave out): a run of its own,
    /// counted.
    pub fn report(&self, x: &DVector<f64>) -> Option<SimulationReport> {
        self.simulations.fetch_add(1, Ordering::Relaxed);
        let run = self.run(x, &Warmup::default());
        if let Some((r, _)) = &run {
            self.periods.fetch_add(periods_of(r), Ordering::Relaxed);
        }
        run.map(|(r, _)| r)
    }

    /// What `read` takes from the run from rest of `x` that [`value`](Self::value) ran, or
    /// else what `take` takes from a new run from rest (counted, not kept).
    fn read_run_from_rest<T>(
        &self,
        x: &DVector<f64>,
        read: impl Fn(&Evaluated) -> Option<T>,
        take: impl FnOnce((SimulationReport, Vec<State>)) -> T,
    ) -> Option<T> {
        if let Some(known) = self.known(x, read) {
            return Some(known);
        }
        self.simulations.fetch_add(1, Ordering::Relaxed);
        let run = self.run(x, &self.warmup_from_rest());
        if let Some((r, _)) = &run {
            self.periods.fetch_add(periods_of(r), Ordering::Relaxed);
        }
        run.map(take)
    }

    /// A search's run from rest.
    fn warmup_from_rest(&self) -> Warmup {
        Warmup {
            search: true,
            ..Warmup::default()
        }
    }

    /// The run of the design at `x`, begun as `warmup` says, and the states it ended in.
    fn run(&self, x: &DVector<f64>, warmup: &Warmup) -> Option<(SimulationReport, Vec<State>)> {
        let design = self.nlp.design(x);
        simulate_from(self.nlp.problem, &design, &self.settings, None, warmup).ok()
    }

    /// The worst simulated speed over the damping cases, m/s; minus infinity where the design
    /// is infeasible, cannot be simulated, does not walk by stick-slip in every case (its tip
    /// slips for more than [`SLIP_LIMIT`] of the period: the verdict `slips`), or does not
    /// settle when settling is required.
    pub fn value(&self, x: &DVector<f64>) -> f64 {
        self.rate(x, &[]).0
    }

    /// [`value`](Self::value), a gait-rated objective's gaits solved for from `near` (each
    /// damping case's orbit of a design close by, as [`rate`](Self::rate) returns it; from
    /// rest where empty), and each case's state at the end: the orbit's start, or the run's
    /// end. Kept by the point and `near`, so that a value never depends on which search
    /// asked first.
    pub fn rate(&self, x: &DVector<f64>, near: &[State]) -> (f64, Vec<State>) {
        if !self.feasible(x) {
            return (f64::NEG_INFINITY, Vec::new());
        }
        let near = if self.warmup.gait { near } else { &[] };
        let k = key_near(x, near);
        if let Some(known) = self.known_key(&k, |e| Some((e.value, e.ends.clone()))) {
            return known;
        }
        let warmup = Warmup {
            states: if near.is_empty() {
                self.warmup.states.clone()
            } else {
                near.to_vec()
            },
            ..self.warmup.clone()
        };
        let (value, ends, report) = match self.run(x, &warmup) {
            Some((r, ends)) if self.admits(&r) => {
                let worst = r
                    .cases
                    .iter()
                    .map(|c| c.speed)
                    .fold(f64::INFINITY, f64::min);
                (worst, ends, Some(r))
            }
            Some((r, ends)) => (f64::NEG_INFINITY, ends, Some(r)),
            None => (f64::NEG_INFINITY, Vec::new(), None),
        };
        let periods = report.as_ref().map_or(0, periods_of);
        let from_rest = report.filter(|_| self.runs_from_rest());
        let entry = Evaluated {
            value,
            ends: ends.clone(),
            from_rest,
        };
        // Counted once per design: two threads may simulate the same design at once, and
        // the count must not depend on that.
        if let Ok(mut c) = self.cache.lock()
            && c.insert(k, entry).is_none()
        {
            self.simulations.fetch_add(1, Ordering::Relaxed);
            self.periods.fetch_add(periods, Ordering::Relaxed);
        }
        (value, ends)
    }

    /// Whether a run counts: the tip sticks in every damping case, and the motion settles
    /// where that is required.
    fn admits(&self, r: &SimulationReport) -> bool {
        r.cases
            .iter()
            .all(|c| c.slip_fraction <= SLIP_LIMIT && (c.settled || !self.settings.require_settled))
    }

    /// What `read` takes from the cache entry of `x` (rated from rest), if there is one.
    fn known<T>(&self, x: &DVector<f64>, read: impl Fn(&Evaluated) -> Option<T>) -> Option<T> {
        self.known_key(&key(x), read)
    }

    /// What `read` takes from the cache entry of key `k`, if there is one.
    fn known_key<T>(&self, k: &[u64], read: impl Fn(&Evaluated) -> Option<T>) -> Option<T> {
        self.cache.lock().ok()?.get(k).and_then(read)
    }

    /// Simulations run so far: each design [`Objective::rate`] simulated once from each
    /// set of states it was rated from, plus every [`Objective::report`], and every
    /// [`Objective::end_states`] that found no such run.
    pub fn simulations(&self) -> usize {
        self.simulations.load(Ordering::Relaxed)
    }

    /// Periods simulated by the runs [`simulations`](Self::simulations) counts.
    pub fn periods(&self) -> usize {
        self.periods.load(Ordering::Relaxed)
    }
}
