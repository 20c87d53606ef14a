//! Reading `[simulation]` and `[optimize]`: values with units read here, ranges checked once
//! by [`SimulationSettings::validate`], whose error is placed on the key's line.

use toml::{Spanned, Value};

use super::Reader;
use crate::problem::raw::{Item, RawOptimize, RawSimulation};
use crate::problem::{
    Damping, DampingModel, Goal, ProblemError, SettingsError, SimulationSettings, SpeedModel,
};
use crate::units::Dimension;

impl Reader<'_> {
    fn damping(&self, item: &Item) -> Result<Damping, ProblemError> {
        let key = "simulation.damping_ratio";
        match item.get_ref() {
            Value::Array(a) if a.len() == 2 => {
                let low = self.value_quantity(&a[0], item, key, Dimension::DIMENSIONLESS)?;
                let high = self.value_quantity(&a[1], item, key, Dimension::DIMENSIONLESS)?;
                Ok(Damping::Range([low, high]))
            }
            Value::Array(a) => Err(self.err(
                item,
                key,
                format!(
                    "expected a ratio or [low, high], found an array of {}",
                    a.len()
                ),
            )),
            _ => Ok(Damping::Ratio(self.quantity(
                item,
                key,
                Dimension::DIMENSIONLESS,
            )?)),
        }
    }

    /// `damping_model` with `rayleigh_ratios` and `rayleigh_frequencies`.
    fn damping_model(&self, s: &RawSimulation) -> Result<Option<DampingModel>, ProblemError> {
        let rayleigh = match &s.damping_model {
            None => false,
            Some(item) => match self.string(item, "simulation.damping_model")? {
                "modal" => false,
                "rayleigh" => true,
                other => {
                    return Err(self.err(
                        item,
                        "simulation.damping_model",
                        format!("expected \"modal\" or \"rayleigh\", got \"{other}\""),
                    ));
                }
            },
        };
        let keys = [
            ("simulation.rayleigh_ratios", &s.rayleigh_ratios),
            ("simulation.rayleigh_frequencies", &s.rayleigh_frequencies),
        ];
        for (key, item) in keys {
            match (item, rayleigh) {
                (Some(i), false) => {
                    return Err(self.err(i, key, "needs damping_model = \"rayleigh\""));
                }
                (None, true) => {
                    let place = s.damping_model.as_ref().map(|i| i.span()).unwrap_or(0..0);
                    return Err(ProblemError::at(
                        self.source,
                        place,
                        key,
                        "missing: damping_model = \"rayleigh\" needs rayleigh_ratios and rayleigh_frequencies",
                    ));
                }
                _ => {}
            }
        }
        if let (true, Some(i)) = (rayleigh, &s.damping_ratio) {
            let message = "is the modal model's: with damping_model = \"rayleigh\" the ratios are rayleigh_ratios";
            return Err(self.err(i, "simulation.damping_ratio", message));
        }
        let (Some(r), Some(f)) = (&s.rayleigh_ratios, &s.rayleigh_frequencies) else {
            return Ok(None);
        };
        Ok(Some(DampingModel::Rayleigh {
            ratios: self.pair(r, "simulation.rayleigh_ratios", Dimension::DIMENSIONLESS)?,
            frequencies: self.pair(f, "simulation.rayleigh_frequencies", Dimension::FREQUENCY)?,
        }))
    }

    pub(super) fn simulation(
        &self,
        raw: Option<&Spanned<RawSimulation>>,
        friction: f64,
    ) -> Result<SimulationSettings, ProblemError> {
        let mut out = SimulationSettings::default().with_friction(friction);
        let Some(raw) = raw else {
            return Ok(out);
        };
        let s = raw.get_ref();
        let whole = |i: &Item, key: &str| -> Result<usize, ProblemError> {
            Ok(self.integer(i, key, 0, i64::MAX)? as usize)
        };
        let number = |i: &Item, key: &str| self.quantity(i, key, Dimension::DIMENSIONLESS);
        if let Some(i) = &s.modes {
            out.modes = whole(i, "simulation.modes")?;
        }
        if let Some(i) = &s.damping_ratio {
            out.damping_ratio = self.damping(i)?;
        }
        if let Some(i) = &s.static_friction {
            out = out.with_static_friction(number(i, "simulation.static_friction")?);
        }
        if let Some(i) = &s.kinetic_friction {
            out.kinetic_friction = number(i, "simulation.kinetic_friction")?;
        }
        if let Some(i) = &s.cycles {
            out.cycles = Some(whole(i, "simulation.cycles")?);
        }
        if let Some(i) = &s.max_cycles {
            out.max_cycles = whole(i, "simulation.max_cycles")?;
        }
        if let Some(i) = &s.settle {
            out.settle = number(i, "simulation.settle")?;
        }
        if let Some(i) = &s.require_settled {
            out.require_settled = self.boolean(i, "simulation.require_settled")?;
        }
        if let Some(i) = &s.vertical {
            out.vertical = self.boolean(i, "simulation.vertical")?;
        }
        if let Some(m) = self.damping_model(s)? {
            out.damping_model = m;
        }
        out.validate().map_err(|e| self.settings_error(&e, raw))?;
        Ok(out)
    }

    /// A `[simulation]` setting out of its range, placed on its key's line (or the table's
    /// when the key is not written there).
    fn settings_error(&self, e: &SettingsError, raw: &Spanned<RawSimulation>) -> ProblemError {
        let s = raw.get_ref();
        let item = match e.key {
            "modes" => &s.modes,
            "damping_ratio" => &s.damping_ratio,
            "static_friction" => &s.static_friction,
            "kinetic_friction" => &s.kinetic_friction,
            "cycles" => &s.cycles,
            "max_cycles" => &s.max_cycles,
            "rayleigh_ratios" => &s.rayleigh_ratios,
            "rayleigh_frequencies" => &s.rayleigh_frequencies,
            _ => &s.settle,
        };
        let key = format!("simulation.{}", e.key);
        let message = e.message();
        match item {
            Some(i) => self.err(i, &key, message),
            None => ProblemError::at(self.source, raw.span(), key, message),
        }
    }

    pub(super) fn speed_model(
        &self,
        raw: Option<&Spanned<RawOptimize>>,
    ) -> Result<Option<SpeedModel>, ProblemError> {
        let Some(item) = raw.and_then(|r| r.get_ref().model.as_ref()) else {
            return Ok(None);
        };
        let key = "optimize.model";
        let name = self.string(item, key)?;
        SpeedModel::from_name(name).map(Some).ok_or_else(|| {
            self.err(
                item,
                key,
                format!("expected \"simulation\" or \"formula\", got \"{name}\""),
            )
        })
    }

    /// `[optimize] objective`: a robust goal needs `[tolerances]`.
    pub(super) fn objective(
        &self,
        raw: Option<&Spanned<RawOptimize>>,
        has_tolerances: bool,
    ) -> Result<Option<Goal>, ProblemError> {
        let Some(item) = raw.and_then(|r| r.get_ref().objective.as_ref()) else {
            return Ok(None);
        };
        let key = "optimize.objective";
        let name = self.string(item, key)?;
        let goal = Goal::from_name(name).ok_or_else(|| {
            self.err(
                item,
                key,
                format!("expected \"nominal\", \"p10\" or \"yield\", got \"{name}\""),
            )
        })?;
        if goal != Goal::Nominal && !has_tolerances {
            let message = format!("\"{name}\" is a spread over [tolerances]: add the table");
            return Err(self.err(item, key, message));
        }
        Ok(Some(goal))
    }
}
