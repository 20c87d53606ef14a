//! Rules the two front ends (the command line and the Python module) apply to what they are
//! given, written once: the overrides of a problem's `[simulation]`, the size limit of a
//! recorded trajectory.

use crate::model::Design;
use crate::problem::{Damping, DampingModel, Problem, SettingsError, SimulationSettings};
use crate::simulate::{SimulationError, Simulator};

/// Overrides of a problem's `[simulation]` (the command line's simulation flags, Python's
/// keywords); `None` or `false`: the file's setting stands.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SimulationOverrides {
    /// Cantilever modes.
    pub modes: Option<usize>,
    /// A modal damping ratio or range; it replaces the file's damping of either model.
    pub damping_ratio: Option<Damping>,
    /// The damping model itself (Python's `damping_model` with its Rayleigh pairs).
    pub damping_model: Option<DampingModel>,
    /// Static friction coefficient; it also caps the file's kinetic one unless that is given.
    pub static_friction: Option<f64>,
    /// Kinetic friction coefficient.
    pub kinetic_friction: Option<f64>,
    /// A fixed number of periods.
    pub cycles: Option<usize>,
    /// The most periods of a run until settled.
    pub max_cycles: Option<usize>,
    /// Relative spread of the last steps that counts as settled.
    pub settle: Option<f64>,
    /// Refuse designs whose motion does not settle (can only be switched on).
    pub require_settled: bool,
    /// Simulate the vertical motion (can only be switched on).
    pub vertical: bool,
}

impl SimulationOverrides {
    /// `base` with these overrides, checked once by [`SimulationSettings::validate`].
    pub fn apply(&self, base: &SimulationSettings) -> Result<SimulationSettings, SettingsError> {
        let mut s = *base;
        if let Some(m) = self.modes {
            s.modes = m;
        }
        if let Some(d) = self.damping_ratio {
            s.damping_ratio = d;
            s.damping_model = DampingModel::Modal;
        }
        if let Some(m) = self.damping_model {
            if self.damping_ratio.is_some() && m != DampingModel::Modal {
                return Err(SettingsError {
                    key: "damping_ratio",
                    value: s.damping_ratio.to_string(),
                    rule: "left out with Rayleigh damping (its ratios are rayleigh_ratios)".into(),
                });
            }
            s.damping_model = m;
        }
        if let Some(x) = self.static_friction {
            s = s.with_static_friction(x);
        }
        if let Some(x) = self.kinetic_friction {
            s.kinetic_friction = x;
        }
        if let Some(c) = self.cycles {
            s.cycles = Some(c);
        }
        if let Some(c) = self.max_cycles {
            s.max_cycles = c;
        }
        if let Some(x) = self.settle {
            s.settle = x;
        }
        s.require_settled |= self.require_settled;
        s.vertical |= self.vertical;
        s.validate()?;
        Ok(s)
    }
}

/// The most samples a recorded trajectory may hold (every exact step is one).
pub const MAX_TRAJECTORY_SAMPLES: f64 = 5e6;

/// Why a trajectory is not recorded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The simulation cannot run on this input.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The run would record more than [`MAX_TRAJECTORY_SAMPLES`].
    #[error("would record about {0:.0} samples (at most {MAX_TRAJECTORY_SAMPLES:.0})")]
    TooLong(f64),
}

/// Refuses a trajectory that would not fit in memory: the run's periods times two
/// half-periods of the finer phase's exact steps. The periods are the fixed count, else the
/// most a run until settled may take, else (where those would not fit) the periods the run
/// takes: a run without samples first, which a run with them repeats to the last bit.
pub fn trajectory_fits(
    problem: &Problem,
    design: &Design<f64>,
    settings: &SimulationSettings,
) -> Result<(), TrajectoryError> {
    let xi = settings.damping_ratio.cases()[0];
    let sim = Simulator::new(&problem.model, design, settings, xi)?;
    let (stick, slip) = sim.steps_per_half();
    let per_period = 2.0 * stick.max(slip);
    let cycles = match settings.cycles {
        Some(c) => c,
        None if settings.max_cycles as f64 * per_period <= MAX_TRAJECTORY_SAMPLES => {
            settings.max_cycles
        }
        None => {
            let run = crate::simulate::simulate(problem, design, settings, None)?;
            run.cases.iter().map(|c| c.periods).max().unwrap_or(0)
        }
    };
    let estimate = cycles as f64 * per_period;
    if estimate > MAX_TRAJECTORY_SAMPLES {
        return Err(TrajectoryError::TooLong(estimate));
    }
    Ok(())
}
