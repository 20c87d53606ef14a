//! A simulation from rest: one run per damping case until settled (or a fixed count of
//! periods), the worst case beside the formula, and a scan over drive frequencies.

use super::damping_path::gait_near;
use super::extrapolate::{RunRecords, run_extrapolated};
use super::gait::Orbit;
use super::report::{
    Analytic, Case, FrequencyScan, GaitFigures, ScanPoint, Simulated, SimulationReport,
    VerticalFigures,
};
use super::{Sample, SimulationError, SimulationSettings, Simulator, State, steady};
use crate::model::Design;
use crate::problem::Problem;

/// How a run begins: from rest or from a state per damping case (a warm start), and whether
/// it jumps toward its periodic orbit (reduced rank extrapolation, `extrapolate.rs`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Warmup {
    /// Each damping case's start state, its time and tip position reset; from rest where
    /// missing. Horizontal runs only: the vertical model's state has a flight phase
    /// besides, and its runs start from rest.
    pub states: Vec<State>,
    /// Whether a run until settled extrapolates toward its orbit (horizontal runs without
    /// samples); its steady state is then judged over the periods after its last jump.
    pub extrapolate: bool,
    /// Whether the run rates a design in a search: its report leaves out the steady gait
    /// ([`Simulated::gait`], solved for only in a report).
    pub search: bool,
    /// Whether each case is the steady gait solved for instead of a run (horizontal runs
    /// without samples): by Newton from the case's state in `states` (a neighbouring
    /// design's orbit), or along the path of dampings from rest
    /// ([`damping_path`](super::damping_path)); such a case is settled whatever `cycles`
    /// says, and a case with no stable gait runs from rest as without it (its periods
    /// count the solver's too). A search's values, never a report's.
    pub gait: bool,
}

/// The residual of an extrapolation round (a period's largest change of a state component,
/// relative to the component's size), as a fraction of the settling tolerance, at or below
/// which a run is near enough its orbit that it makes no further jump.
const ON_ORBIT: f64 = 1e-2;

/// The periods of a run from `start` (rest where `None`), until settled or a fixed count,
/// and the window of the last periods the steady state is judged over.
fn periods_from(
    sim: &mut Simulator,
    (start, extrapolate): (Option<&State>, bool),
    voltage: f64,
    settings: &SimulationSettings,
    samples: Option<&mut Vec<Sample>>,
) -> Result<(RunRecords, usize), SimulationError> {
    let (cycles, window) = match settings.cycles {
        Some(c) => (c.max(1), steady::fixed_window(c)),
        None => (settings.max_cycles.max(1), steady::WINDOW),
    };
    let until_settled = settings.cycles.is_none();
    let mut done = |records: &[super::PeriodRecord]| {
        until_settled && records.len() >= window + steady::MAX_ORBIT && {
            let steps: Vec<f64> = records[records.len() - window - steady::MAX_ORBIT..]
                .iter()
                .map(|r| r.step)
                .collect();
            steady::steady(&steps, window, settings.settle).settled
        }
    };
    let start = match start {
        Some(s) if s.psi.len() == sim.dynamics.modes && !settings.vertical => State {
            p: 0.0,
            time: 0.0,
            ..s.clone()
        },
        _ => sim.rest(),
    };
    if extrapolate && until_settled && !settings.vertical && samples.is_none() {
        let on_orbit = ON_ORBIT * settings.settle;
        let judged = window + steady::MAX_ORBIT;
        let run = run_extrapolated(sim, start, (cycles, judged, voltage), on_orbit, &mut done)?;
        return Ok((run, window));
    }
    let (end, records) = sim.run_until(start, cycles, voltage, samples, &mut done)?;
    let run = RunRecords {
        periods: records.len(),
        records,
        judged_from: 0,
        end,
    };
    Ok((run, window))
}

/// The most stick-slip events in a half-period of a search's run before its motion counts
/// as chatter: a gait has a few, and a motion that chatters runs to the simulation's own
/// limit of 100,000 at a cost of about 0.4 s (84 such designs cost the quad's search 32 s of
/// its 36 s of ratings).
pub const SEARCH_EVENTS_PER_HALF: usize = 1000;

/// One run from rest (or from `start`) with damping ratio `xi` and its figures.
fn run_case(
    problem: &Problem,
    design: &Design<f64>,
    (settings, xi): (&SimulationSettings, f64),
    (start, search, gait): ((Option<&State>, bool), bool, bool),
    samples: Option<&mut Vec<Sample>>,
) -> Result<CaseRun, SimulationError> {
    let mut sim = Simulator::new(&problem.model, design, settings, xi)?;
    if search || gait {
        sim = sim.with_event_cap(SEARCH_EVENTS_PER_HALF);
    }
    let mut start = start;
    let mut solved = 0;
    if gait && !settings.vertical && samples.is_none() {
        let (orbit, periods) = gait_near(&mut sim, &problem.model, design, xi, start.0);
        if let Some(orbit) = orbit.ok().filter(Orbit::stable) {
            return Ok(gait_case(problem, design, &sim, (xi, orbit, periods)));
        }
        (start, solved) = ((None, false), periods);
    }
    let (run, window) = periods_from(&mut sim, start, design.voltage, settings, samples)?;
    let records = &run.records;
    let steps: Vec<f64> = records[run.judged_from..].iter().map(|r| r.step).collect();
    let st = steady::steady(&steps, window, settings.settle);
    let last = &records[records.len() - st.averaged..];
    let period = 1.0 / design.frequency;
    let slip_fraction =
        last.iter().map(|r| r.slip_time).sum::<f64>() / (last.len() as f64 * period);
    let speed = st.mean_step * design.frequency;
    let lambda = super::vertical::lambda(&problem.model, design);
    let weight = sim.dynamics.weight;
    let vertical = VerticalFigures::of(last, lambda, settings.vertical, weight, period);
    // a run from rest, as it ran (no jump toward its orbit)
    let from_rest = start.0.is_none() && run.judged_from == 0 && run.periods == records.len();
    let gait = (from_rest && !search && !settings.vertical)
        .then(|| {
            gait_figures(
                &mut sim,
                &run,
                (st.mean_step, settings.settle),
                design.frequency,
            )
        })
        .flatten();
    let xi = sim.damping_ratio(xi);
    let simulated = Simulated {
        speed,
        step_length: st.mean_step,
        step_spread: st.spread,
        slip_fraction,
        peak_friction: last.iter().map(|r| r.peak_friction).fold(0.0, f64::max),
        stick_fundamental: sim.dynamics.stick_fundamental(),
        settled: st.settled,
        orbit_period: st.orbit_period,
        vertical,
        gait: gait.clone(),
    };
    let case = Case {
        damping_ratio: xi,
        speed,
        settled: st.settled,
        slip_fraction,
        orbit_period: st.orbit_period,
        periods: run.periods + solved,
        vertical,
        gait,
    };
    Ok(CaseRun {
        simulated,
        case,
        modes: sim.dynamics.modes,
        averaged: st.averaged,
        trace: Vec::new(),
        end: run.end,
    })
}

/// The gait the solver finds from the end of `run` (whose mean step is `mean_step`,
/// settled to `settle`), beside the run: `None` where it finds none.
fn gait_figures(
    sim: &mut Simulator,
    run: &RunRecords,
    (mean_step, settle): (f64, f64),
    frequency: f64,
) -> Option<GaitFigures> {
    let start = State {
        time: 0.0,
        p: 0.0,
        ..run.end.clone()
    };
    let orbit = sim.steady_gait(&start).0.ok()?;
    let step = orbit.mean_step();
    let reached = (mean_step - step).abs() <= settle.max(1e-4) * step.abs();
    let steps: Vec<f64> = run.records.iter().map(|r| r.step).collect();
    Some(GaitFigures {
        floquet_multipliers: orbit.multipliers.clone(),
        stable: orbit.stable(),
        orbit_period: orbit.period,
        speed: step * frequency,
        reached_from_rest: reached,
        startup_periods: reached
            .then(|| startup(&steps, step, orbit.period))
            .flatten(),
        startup_estimate: orbit.startup_estimate(),
    })
}

/// The periods `steps` took to come within 1% of `step` and stay there, each judged by
/// the mean of the `k` periods up to it (one orbit of a period-`k` gait).
fn startup(steps: &[f64], step: f64, k: usize) -> Option<usize> {
    if steps.len() < k {
        return None;
    }
    let far = |i: usize| {
        let mean = steps[i + 1 - k..=i].iter().sum::<f64>() / k as f64;
        (mean - step).abs() > 0.01 * step.abs()
    };
    match (k - 1..steps.len()).rev().find(|&i| far(i)) {
        Some(i) if i + 1 == steps.len() => None,
        // the window ending at i + 1 is the first within, after i + 2 periods
        Some(i) => Some(i + 2),
        None => Some(k),
    }
}

/// The case of the stable gait `orbit` at damping `xi`, found in `periods` periods: its
/// figures are the orbit's, its end the orbit's start.
fn gait_case(
    problem: &Problem,
    design: &Design<f64>,
    sim: &Simulator,
    (xi, orbit, periods): (f64, Orbit, usize),
) -> CaseRun {
    let period = 1.0 / design.frequency;
    let k = orbit.period;
    let step = orbit.mean_step();
    let high = orbit.steps.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let low = orbit.steps.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    let slip_fraction = orbit.slip_time / (k as f64 * period);
    let lambda = super::vertical::lambda(&problem.model, design);
    let vertical = VerticalFigures::of(&[], lambda, false, sim.dynamics.weight, period);
    let xi = sim.damping_ratio(xi);
    let speed = step * design.frequency;
    CaseRun {
        simulated: Simulated {
            speed,
            step_length: step,
            step_spread: high - low,
            slip_fraction,
            peak_friction: f64::NAN,
            stick_fundamental: sim.dynamics.stick_fundamental(),
            settled: true,
            orbit_period: k,
            vertical,
            gait: None,
        },
        case: Case {
            damping_ratio: xi,
            speed,
            settled: true,
            slip_fraction,
            orbit_period: k,
            periods,
            vertical,
            gait: None,
        },
        modes: sim.dynamics.modes,
        averaged: k,
        trace: Vec::new(),
        end: orbit.start,
    }
}

/// One case's run and what the report needs of it.
struct CaseRun {
    simulated: Simulated,
    case: Case,
    modes: usize,
    averaged: usize,
    trace: Vec<Sample>,
    end: State,
}

/// Simulates `design` under `problem` from rest, once per damping case (the worst, the
/// lowest speed, is the headline); `samples` collects the worst case's trajectory.
pub fn simulate(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    samples: Option<&mut Vec<Sample>>,
) -> Result<SimulationReport, SimulationError> {
    simulate_from(problem, design, settings, samples, &Warmup::default()).map(|(r, _)| r)
}

/// [`simulate`], each damping case's run begun as `warmup` says instead of from rest; also
/// returns each case's state at the end. A warm-started or extrapolated run can settle on
/// another orbit than the run from rest: its figures are a search's, not a report's.
pub fn simulate_from(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    samples: Option<&mut Vec<Sample>>,
    warmup: &Warmup,
) -> Result<(SimulationReport, Vec<State>), SimulationError> {
    let keep = samples.is_some();
    let mut worst: Option<CaseRun> = None;
    let mut cases = Vec::new();
    let mut ends = Vec::new();
    for (k, xi) in settings.damping_cases().into_iter().enumerate() {
        let mut trace = Vec::new();
        let case = (settings, xi);
        let mut run = run_case(
            problem,
            design,
            case,
            (
                (warmup.states.get(k), warmup.extrapolate),
                warmup.search,
                warmup.gait,
            ),
            keep.then_some(&mut trace),
        )?;
        run.trace = trace;
        cases.push(run.case.clone());
        ends.push(run.end.clone());
        if worst
            .as_ref()
            .is_none_or(|w| run.simulated.speed < w.simulated.speed)
        {
            worst = Some(run);
        }
    }
    let Some(CaseRun {
        simulated,
        case,
        modes,
        averaged,
        trace,
        ..
    }) = worst
    else {
        return Err(SimulationError::NoCases);
    };
    if let Some(out) = samples {
        *out = trace;
    }
    let perf = problem.model.evaluate(design, problem.friction);
    let analytic_speed = perf.speed();
    let relative_difference =
        (analytic_speed != 0.0).then(|| (simulated.speed - analytic_speed) / analytic_speed);
    let report = SimulationReport {
        settled: simulated.settled,
        periods: case.periods,
        averaged_periods: averaged,
        orbit_period: simulated.orbit_period,
        modes,
        damping_ratio: case.damping_ratio,
        simulated,
        analytic: Analytic {
            speed: analytic_speed,
            step_length: perf.step_length(),
            natural_frequency: perf.natural_frequency,
        },
        relative_difference,
        cases,
    };
    Ok((report, ends))
}

/// Simulates the design at `count` frequencies from `low` to `high` in parallel.
pub fn frequency_scan(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    low: f64,
    high: f64,
    count: usize,
) -> Result<FrequencyScan, SimulationError> {
    frequency_scan_with(problem, design, settings, (low, high, count), &|| {})
}

/// [`frequency_scan`], calling `progress` as each frequency's run ends.
pub fn frequency_scan_with(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
    (low, high, count): (f64, f64, usize),
    progress: &(dyn Fn() + Sync),
) -> Result<FrequencyScan, SimulationError> {
    use rayon::prelude::*;
    let n = count.max(1);
    let freqs: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                low
            } else {
                low + (high - low) * i as f64 / (n - 1) as f64
            }
        })
        .collect();
    let points: Vec<ScanPoint> = freqs
        .par_iter()
        .map(|&f| {
            let mut d = *design;
            d.frequency = f;
            let r = simulate(problem, &d, settings, None)?;
            progress();
            Ok(ScanPoint {
                frequency: f,
                simulated_speed: r.simulated.speed,
                analytic_speed: r.analytic.speed,
                settled: r.settled,
            })
        })
        .collect::<Result<_, SimulationError>>()?;
    let peak_frequency = points
        .iter()
        .fold((f64::NEG_INFINITY, f64::NAN), |(best, f), p| {
            if p.simulated_speed > best {
                (p.simulated_speed, p.frequency)
            } else {
                (best, f)
            }
        })
        .1;
    let mut agreement_ceiling = None;
    for p in &points {
        let agrees = p.analytic_speed != 0.0
            && ((p.simulated_speed - p.analytic_speed) / p.analytic_speed).abs() <= 0.1;
        if !agrees {
            break;
        }
        agreement_ceiling = Some(p.frequency);
    }
    Ok(FrequencyScan {
        points,
        peak_frequency,
        agreement_ceiling,
    })
}
