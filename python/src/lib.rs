//! `stickslip._native`: the engine of the `stickslip` crate for Python. The public API, its
//! keyword arguments and docstrings are in `stickslip/__init__.py`, which hands each call's
//! arguments over as one dict; this module runs the engine (off the GIL, answering Ctrl-C)
//! and returns the command line's JSON documents as dicts, trajectories as numpy arrays.

mod commands;
mod convert;
mod failure;
mod options;
mod run;

use std::path::PathBuf;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use stickslip::front_end::{TrajectoryError, trajectory_fits};
use stickslip::problem::Problem;
use stickslip::simulate as simulation;
use stickslip::units::Dimension;

use convert::to_python;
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

    fn evaluate<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
        let design = o.design(&self.problem)?;
        let settings = o
            .run()?
            .validate
            .then(|| o.simulation(&self.problem))
            .transpose()?;
        let problem = self.problem.clone();
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::evaluate(&problem, &design, settings.as_ref())
            }),
        )
    }

    fn optimize<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
        let (settings, r) = (o.simulation(&self.problem)?, o.run()?);
        let problem = self.problem.clone();
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::optimize(&problem, &settings, &r)
            }),
        )
    }

    fn pareto<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
        let points = o.count("points", 2..=10_000)?.unwrap_or(25) as usize;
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

    fn rank<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
        let (piezos, metals) = (o.texts("piezos")?, o.texts("metals")?);
        let (problem, r) = (self.study_problem(&o)?, o.run()?);
        self.document(
            py,
            run::run(py, o.threads()?, move || {
                commands::rank(&problem, &piezos, &metals, &r)
            }),
        )
    }

    fn sweep<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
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
            steps: o.count("steps", 1..=100_000)?.unwrap_or(21) as usize,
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
    fn simulate<'py>(
        &self,
        opts: &Bound<'py, PyDict>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (py, o) = (opts.py(), Options::new(opts));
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
        let json = serde_json::to_value(&report).map_err(|e| failure::internal(e.to_string()))?;
        let arrays = if keep {
            trajectory(py, &samples)?.into_any()
        } else {
            py.None().into_bound(py)
        };
        Ok((to_python(py, &self.stamp(json))?, arrays))
    }

    /// `simulate --frequency-scan A B N --json` of the design.
    fn frequency_scan<'py>(&self, opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
        let (py, o) = (opts.py(), Options::new(opts));
        let (design, settings) = (o.design(&self.problem)?, o.simulation(&self.problem)?);
        let frequency = |key| match o.quantity(key, Dimension::FREQUENCY)? {
            Some(f) if f > 0.0 => Ok(f),
            f => Err(o.bad(key, format!("must be a positive frequency, got {f:?}"))),
        };
        let (low, high) = (frequency("low")?, frequency("high")?);
        if low > high {
            return Err(o.bad("low", format!("{low} Hz exceeds high = {high} Hz")));
        }
        let count = o.count("count", 1..=10_000)?.unwrap_or(21) as usize;
        let problem = self.problem.clone();
        let scan = run::run(py, o.threads()?, move || {
            simulation::frequency_scan(&problem, &design, &settings, low, high, count)
                .map_err(Failure::simulation)
        })?;
        let json = serde_json::to_value(&scan).map_err(|e| failure::internal(e.to_string()))?;
        to_python(py, &self.stamp(json))
    }
}

impl NativeProblem {
    /// `json` after the problem it answers and the version, as the command line prints it.
    fn stamp(&self, json: serde_json::Value) -> serde_json::Value {
        stickslip::front_end::stamped(&self.problem, self.file.as_deref(), json)
    }

    /// A command's document, stamped, as a Python object.
    fn document<'py>(
        &self,
        py: Python<'py>,
        v: PyResult<serde_json::Value>,
    ) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.stamp(v?))
    }

    /// The problem of a study: its `[simulation]` overridden by the arguments.
    fn study_problem(&self, o: &Options<'_>) -> PyResult<Problem> {
        let mut problem = self.problem.clone();
        problem.simulation = o.simulation(&self.problem)?;
        Ok(problem)
    }
}

/// The samples as one numpy array per quantity (SI), and the phase as booleans.
fn trajectory<'py>(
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
    to_python(py, &commands::materials())
}

/// `check --json` of a folder of problems (or of one problem file in its folder), or
/// with `bless` the expected files rewritten (`True`: all, a name: only that problem).
#[pyfunction]
fn check<'py>(opts: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let (py, o) = (opts.py(), Options::new(opts));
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
    to_python(py, &json)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeProblem>()?;
    m.add_function(wrap_pyfunction!(materials, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    Ok(())
}
