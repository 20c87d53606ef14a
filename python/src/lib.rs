//! `stickslip._native`: the engine of the `stickslip` crate for Python. The public API and
//! its docstrings are in `stickslip/__init__.py`, which passes each call's keyword arguments
//! on to the native function's own; this module runs the engine (off the GIL, answering
//! Ctrl-C) and returns the command line's JSON documents as dicts, trajectories as numpy
//! arrays.

/// The [`Options`] of a call's keyword arguments, each named as its argument.
macro_rules! keywords {
    ($py:expr; $($key:ident),*) => {
        Options::new($py, vec![$((stringify!($key), $key)),*])
    };
}

mod commands;
mod convert;
mod failure;
mod options;
mod robust;
mod run;

use std::path::PathBuf;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use serde::Serialize;
use stickslip::document::Stamped;
use stickslip::front_end::{TrajectoryError, trajectory_fits};
use stickslip::problem::{Problem, SpeedModel, limits};
use stickslip::simulate as simulation;
use stickslip::units::Dimension;

use convert::document_to_python;
use failure::Failure;
use options::Options;

/// A checked problem (the engine's `Problem`).
#[pyclass(name = "Problem", module = "stickslip._native", frozen)]
struct NativeProblem {
    problem: Problem,
    /// The file it was read from, as given (`None`: from TOML text).
    file: Option<String>,
}

#[pymethods]
impl NativeProblem {
    /// Reads and checks a problem file.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let loaded = py.detach(|| Problem::from_file(&path));
        let file = Some(path.display().to_string());
        loaded
            .map(|problem| NativeProblem { problem, file })
            .map_err(|e| failure::load_error(py, e))
    }

    /// Checks a problem given as TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str, name: &str) -> PyResult<Self> {
        Problem::from_toml(text, name)
            .map(|problem| NativeProblem {
                problem,
                file: None,
            })
            .map_err(|e| Failure::Problem(e).into_pyerr(py))
    }

    /// The problem's name.
    #[getter]
    fn name(&self) -> String {
        self.problem.name.clone()
    }

    #[pyo3(signature = (*, design=None, tolerances=None, samples=None, validate=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        design: Option<Bound<'py, PyAny>>,
        tolerances: Option<Bound<'py, PyAny>>,
        samples: Option<Bound<'py, PyAny>>,
        validate: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; design, tolerances, samples, validate, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let design = o.design(&self.problem)?;
        let settings = o
            .run()?
            .validate
            .then(|| o.simulation(&self.problem))
            .transpose()?;
        // the tolerances are sampled only with the simulation's verdict, as on the command line
        let problem = self.with_tolerances(&o, settings.is_some())?;
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::evaluate(&problem, &design, settings.as_ref())
            }),
        )
    }

    #[pyo3(signature = (*, model=None, objective=None, tolerances=None, samples=None, starts=None, seed=None, validate=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        model: Option<Bound<'py, PyAny>>,
        objective: Option<Bound<'py, PyAny>>,
        tolerances: Option<Bound<'py, PyAny>>,
        samples: Option<Bound<'py, PyAny>>,
        starts: Option<Bound<'py, PyAny>>,
        seed: Option<Bound<'py, PyAny>>,
        validate: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; model, objective, tolerances, samples, starts, seed, validate, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let (settings, r) = (o.simulation(&self.problem)?, o.run()?);
        // the formula model samples no tolerances, as on the command line
        let chosen = r.model(&self.problem, SpeedModel::Simulation);
        let problem = self.with_tolerances(&o, chosen == SpeedModel::Simulation)?;
        let robust = o.goal(&problem, chosen)?;
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                let robust = robust.as_ref().map(|(goal, tol)| (*goal, tol));
                commands::optimize(&problem, &settings, &r, robust)
            }),
        )
    }

    #[pyo3(signature = (*, points=None, tolerance_range=None, model=None, starts=None, seed=None, validate=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn pareto<'py>(
        &self,
        py: Python<'py>,
        points: Option<Bound<'py, PyAny>>,
        tolerance_range: Option<Bound<'py, PyAny>>,
        model: Option<Bound<'py, PyAny>>,
        starts: Option<Bound<'py, PyAny>>,
        seed: Option<Bound<'py, PyAny>>,
        validate: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; points, tolerance_range, model, starts, seed, validate, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let points = o
            .count("points", 2..=stickslip::pareto::MAX_POINTS as u64)?
            .unwrap_or(25) as usize;
        let range = match o.get("tolerance_range")? {
            None => None,
            Some(r) => match r.extract::<(f64, f64)>()? {
                (a, b) if a.is_finite() && b.is_finite() && a > 0.0 && a <= b => Some((a, b)),
                r => return Err(o.bad("tolerance_range", format!("needs 0 < A <= B, got {r:?}"))),
            },
        };
        let (problem, r) = (self.study_problem(&o)?, o.run()?);
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::pareto(&problem, points, range, &r)
            }),
        )
    }

    #[pyo3(signature = (*, piezos=None, metals=None, model=None, starts=None, seed=None, validate=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn rank<'py>(
        &self,
        py: Python<'py>,
        piezos: Option<Bound<'py, PyAny>>,
        metals: Option<Bound<'py, PyAny>>,
        model: Option<Bound<'py, PyAny>>,
        starts: Option<Bound<'py, PyAny>>,
        seed: Option<Bound<'py, PyAny>>,
        validate: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; piezos, metals, model, starts, seed, validate, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let (piezos, metals) = (o.texts("piezos")?, o.texts("metals")?);
        let (problem, r) = (self.study_problem(&o)?, o.run()?);
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::rank(&problem, &piezos, &metals, &r)
            }),
        )
    }

    #[pyo3(signature = (*, param=None, from=None, to=None, steps=None, optimize=None, model=None, starts=None, seed=None, validate=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        param: Option<Bound<'py, PyAny>>,
        from: Option<Bound<'py, PyAny>>,
        to: Option<Bound<'py, PyAny>>,
        steps: Option<Bound<'py, PyAny>>,
        optimize: Option<Bound<'py, PyAny>>,
        model: Option<Bound<'py, PyAny>>,
        starts: Option<Bound<'py, PyAny>>,
        seed: Option<Bound<'py, PyAny>>,
        validate: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; param, from, to, steps, optimize, model, starts, seed, validate, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let name = o
            .text("param")?
            .ok_or_else(|| o.bad("param", "is required"))?;
        let param =
            stickslip::sweep::SweepParameter::from_name(&name).map_err(|e| o.bad("param", e))?;
        let value = |key| {
            o.quantity(key, param.dimension())?
                .ok_or_else(|| o.bad(key, "is required"))
        };
        let req = commands::SweepRequest {
            param,
            from: value("from")?,
            to: value("to")?,
            steps: o
                .count("steps", 1..=limits::MAX_STEPS as u64)?
                .unwrap_or(21) as usize,
            optimize: o.flag("optimize", false)?,
        };
        let (problem, r) = (self.study_problem(&o)?, o.run()?);
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::sweep(&problem, &req, &r)
            }),
        )
    }

    /// `simulate --json` of the design, and its trajectory as arrays (`None` without
    /// `trajectory`).
    #[pyo3(signature = (*, design=None, trajectory=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        design: Option<Bound<'py, PyAny>>,
        trajectory: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let o = keywords!(py; design, trajectory, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let (design, settings) = (o.design(&self.problem)?, o.simulation(&self.problem)?);
        let keep = o.flag("trajectory", true)?;
        if keep {
            trajectory_fits(&self.problem, &design, &settings).map_err(|e| {
                match e {
                    TrajectoryError::Simulation(e) => Failure::simulation(e),
                    e => Failure::input(
                        Some("trajectory"),
                        format!("{e}: use fewer cycles or max_cycles, or trajectory=False"),
                    ),
                }
                .into_pyerr(py)
            })?;
        }
        let problem = self.problem.clone();
        let (report, samples) = run::run(py, o.threads()?, move || {
            let mut samples = Vec::new();
            let r =
                simulation::simulate(&problem, &design, &settings, keep.then_some(&mut samples))
                    .map_err(Failure::simulation)?;
            Ok((r, samples))
        })?;
        let arrays = if keep {
            trajectory_arrays(py, &samples)?.into_any()
        } else {
            py.None().into_bound(py)
        };
        Ok((document_to_python(py, &self.stamp(report))?, arrays))
    }

    /// `simulate --frequency-scan A B N --json` of the design.
    #[pyo3(signature = (*, low=None, high=None, count=None, design=None, threads=None, modes=None, damping_ratio=None, static_friction=None, kinetic_friction=None, cycles=None, max_cycles=None, settle=None, require_settled=None, vertical=None, damping_model=None, rayleigh_ratios=None, rayleigh_frequencies=None))]
    #[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
    fn frequency_scan<'py>(
        &self,
        py: Python<'py>,
        low: Option<Bound<'py, PyAny>>,
        high: Option<Bound<'py, PyAny>>,
        count: Option<Bound<'py, PyAny>>,
        design: Option<Bound<'py, PyAny>>,
        threads: Option<Bound<'py, PyAny>>,
        modes: Option<Bound<'py, PyAny>>,
        damping_ratio: Option<Bound<'py, PyAny>>,
        static_friction: Option<Bound<'py, PyAny>>,
        kinetic_friction: Option<Bound<'py, PyAny>>,
        cycles: Option<Bound<'py, PyAny>>,
        max_cycles: Option<Bound<'py, PyAny>>,
        settle: Option<Bound<'py, PyAny>>,
        require_settled: Option<Bound<'py, PyAny>>,
        vertical: Option<Bound<'py, PyAny>>,
        damping_model: Option<Bound<'py, PyAny>>,
        rayleigh_ratios: Option<Bound<'py, PyAny>>,
        rayleigh_frequencies: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let o = keywords!(py; low, high, count, design, threads, modes, damping_ratio, static_friction, kinetic_friction, cycles, max_cycles, settle, require_settled, vertical, damping_model, rayleigh_ratios, rayleigh_frequencies);
        let (design, settings) = (o.design(&self.problem)?, o.simulation(&self.problem)?);
        let frequency = |key| match o.quantity(key, Dimension::FREQUENCY)? {
            Some(f) if f > 0.0 => Ok(f),
            f => Err(o.bad(key, format!("must be a positive frequency, got {f:?}"))),
        };
        let (low, high) = (frequency("low")?, frequency("high")?);
        if low > high {
            return Err(o.bad("low", format!("{low} Hz exceeds high = {high} Hz")));
        }
        let count = o
            .count("count", 1..=limits::MAX_SCAN_POINTS as u64)?
            .unwrap_or(21) as usize;
        let problem = self.problem.clone();
        let scan = run::run(py, o.threads()?, move || {
            simulation::frequency_scan(&problem, &design, &settings, low, high, count)
                .map_err(Failure::simulation)
        })?;
        document_to_python(py, &self.stamp(scan))
    }
}

impl NativeProblem {
    /// `document` after the problem it answers and the version, as the command line prints
    /// it.
    fn stamp<T>(&self, document: T) -> Stamped<T> {
        Stamped::new(&self.problem, self.file.as_deref(), document)
    }

    /// A command's document, stamped, as a Python object.
    fn document<'py, T: Serialize>(
        &self,
        py: Python<'py>,
        v: PyResult<T>,
    ) -> PyResult<Bound<'py, PyAny>> {
        document_to_python(py, &self.stamp(v?))
    }

    /// The problem with the call's tolerances (`tolerances`, else the file's `[tolerances]`),
    /// sampled `samples` times where the command samples them (`sampling`).
    fn with_tolerances(&self, o: &Options<'_>, sampling: bool) -> PyResult<Problem> {
        let tol = o.tolerances(&self.problem)?;
        let mut problem = self.problem.clone();
        problem.tolerances = if sampling { o.sampled(tol)? } else { tol };
        Ok(problem)
    }

    /// The problem of a study: its `[simulation]` overridden by the arguments.
    fn study_problem(&self, o: &Options<'_>) -> PyResult<Problem> {
        let mut problem = self.problem.clone();
        problem.simulation = o.simulation(&self.problem)?;
        Ok(problem)
    }
}

/// The samples as one numpy array per quantity (SI), and the phase as booleans.
fn trajectory_arrays<'py>(
    py: Python<'py>,
    samples: &[stickslip::simulate::Sample],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let column = |f: fn(&stickslip::simulate::Sample) -> f64| {
        samples.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
    };
    out.set_item("time", column(|s| s.time))?;
    out.set_item("voltage", column(|s| s.voltage))?;
    out.set_item("tip", column(|s| s.tip))?;
    out.set_item("body", column(|s| s.body))?;
    out.set_item("centre_of_mass", column(|s| s.centre_of_mass))?;
    out.set_item("friction", column(|s| s.friction))?;
    out.set_item("normal_force", column(|s| s.normal_force))?;
    out.set_item("tip_height", column(|s| s.tip_height))?;
    let flags = |f: fn(&stickslip::simulate::Sample) -> bool| {
        samples
            .iter()
            .map(f)
            .collect::<Vec<bool>>()
            .into_pyarray(py)
    };
    out.set_item("slipping", flags(|s| s.slipping))?;
    out.set_item("flying", flags(|s| s.flying))?;
    Ok(out)
}

/// `materials --json`.
#[pyfunction]
fn materials(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    document_to_python(py, &commands::materials())
}

/// `check --json` of a folder of problems (or of one problem file in its folder), or
/// with `bless` the expected files rewritten (`True`: all, a name: only that problem).
#[pyfunction]
#[pyo3(signature = (*, path=None, bless=None, rtol=None, model=None, starts=None, seed=None, threads=None))]
#[expect(clippy::too_many_arguments, reason = "one argument a keyword")]
fn check<'py>(
    py: Python<'py>,
    path: Option<Bound<'py, PyAny>>,
    bless: Option<Bound<'py, PyAny>>,
    rtol: Option<Bound<'py, PyAny>>,
    model: Option<Bound<'py, PyAny>>,
    starts: Option<Bound<'py, PyAny>>,
    seed: Option<Bound<'py, PyAny>>,
    threads: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = keywords!(py; path, bless, rtol, model, starts, seed, threads);
    let path: PathBuf = o
        .get("path")?
        .map_or(Ok("problems".into()), |p| p.extract())?;
    let bless = o.bless()?;
    let settings = commands::check_settings(
        &o.run()?,
        o.number("rtol")?.unwrap_or(1e-6),
        bless.is_some(),
    );
    let (dir, file) = if path.is_file() {
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        (dir.map_or(".".into(), PathBuf::from), stem)
    } else {
        (path, None)
    };
    if let (Some(Some(name)), Some(stem)) = (&bless, &file)
        && name != stem
    {
        return Err(o.bad("bless", format!("{name} is not the file checked, {stem}")));
    }
    let only = file.or(bless.flatten());
    let files = stickslip::check::problem_files(&dir, only.as_deref(), &settings)
        .map_err(|e| commands::check_failure(e).into_pyerr(py))?;
    let problems = files
        .iter()
        .map(|f| Problem::from_file(f))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| failure::load_error(py, e))?;
    let json = run::run(py, o.threads()?, move || {
        commands::check(&dir, &files, &problems, &settings)
    })?;
    document_to_python(py, &json)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", stickslip::document::VERSION)?;
    m.add_class::<NativeProblem>()?;
    m.add_function(wrap_pyfunction!(materials, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    Ok(())
}
