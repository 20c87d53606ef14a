//! Reading `[tolerances]`: each half-width relative (`"5%"`) or absolute (`"0.1 mm"`), the
//! floor's friction as a range or a relative half-width, the damping ratio's range, the
//! yield's speed and the sample; a half-width that could make a dimension zero or negative
//! at the design or the lower bounds is refused on its line.

use toml::{Spanned, Value};

use super::Reader;
use crate::model::{Design, Variable};
use crate::problem::limits;
use crate::problem::raw::{Item, RawTolerances};
use crate::problem::{DampingModel, Problem, ProblemError};
use crate::robust::tolerances::{
    DEFAULT_SAMPLES, DEFAULT_SEED, FloorSpread, MAX_SAMPLES, Spread, Tolerances,
};
use crate::units::Dimension;

impl Reader<'_> {
    /// `"5%"` as 0.05, if `item` is a percentage: above 0% and below 100%.
    fn percent(&self, item: &Item, key: &str) -> Result<Option<f64>, ProblemError> {
        let Value::String(s) = item.get_ref() else {
            return Ok(None);
        };
        let Some(number) = s.trim().strip_suffix('%') else {
            return Ok(None);
        };
        match number.trim().parse::<f64>() {
            Ok(r) if r > 0.0 && r < 100.0 => Ok(Some(r / 100.0)),
            _ => Err(self.err(
                item,
                key,
                format!("a relative half-width must be above 0% and below 100%, got \"{s}\""),
            )),
        }
    }

    /// A design variable's half-width: relative, or absolute in the variable's dimension.
    fn spread(&self, item: &Item, key: &str, v: Variable) -> Result<Spread, ProblemError> {
        if let Some(r) = self.percent(item, key)? {
            return Ok(Spread::Relative(r));
        }
        Ok(Spread::Absolute(self.positive(item, key, v.dimension())?))
    }

    /// `friction = [low, high]` or `"15%"` about the substrate's `mu`.
    fn floor_spread(&self, item: &Item, mu: f64) -> Result<FloorSpread, ProblemError> {
        let key = "tolerances.friction";
        let check = |x: f64| limits::friction(key, x).map_err(|e| self.err(item, key, e.message()));
        if let Some(r) = self.percent(item, key)? {
            check(mu * (1.0 - r))?;
            check(mu * (1.0 + r))?;
            return Ok(FloorSpread::Relative(r));
        }
        if !matches!(item.get_ref(), Value::Array(_)) {
            let rule = "expected [low, high] or a relative half-width such as \"15%\"";
            return Err(self.err(item, key, rule));
        }
        let [low, high] = self.pair(item, key, Dimension::DIMENSIONLESS)?;
        check(low)?;
        check(high)?;
        if low >= high {
            let message = format!("the low end must be below the high end, got [{low}, {high}]");
            return Err(self.err(item, key, message));
        }
        Ok(FloorSpread::Range([low, high]))
    }

    /// `damping_ratio = [low, high]`, `0 < low < high < 1`, the modal model's.
    fn damping_spread(&self, item: &Item, p: &Problem) -> Result<[f64; 2], ProblemError> {
        let key = "tolerances.damping_ratio";
        if p.simulation.damping_model != DampingModel::Modal {
            let message = "is the modal model's: [simulation] damping_model = \"rayleigh\" has no one ratio to spread";
            return Err(self.err(item, key, message));
        }
        let [low, high] = self.pair(item, key, Dimension::DIMENSIONLESS)?;
        if !(low > 0.0 && low < high && high < 1.0) {
            let message =
                format!("must be [low, high] with 0 < low < high < 1, got [{low}, {high}]");
            return Err(self.err(item, key, message));
        }
        Ok([low, high])
    }

    pub(super) fn tolerances(
        &self,
        raw: Option<&Spanned<RawTolerances>>,
        p: &Problem,
    ) -> Result<Option<Tolerances>, ProblemError> {
        let Some(raw) = raw else { return Ok(None) };
        let t = raw.get_ref();
        let mut variables = Vec::new();
        for (v, item) in Variable::ALL.into_iter().zip(t.variables()) {
            if let Some(item) = item {
                let key = format!("tolerances.{}", v.key());
                variables.push((v, self.spread(item, &key, v)?));
            }
        }
        let friction = match &t.friction {
            Some(i) => Some(self.floor_spread(i, p.friction)?),
            None => None,
        };
        let damping_ratio = match &t.damping_ratio {
            Some(i) => Some(self.damping_spread(i, p)?),
            None => None,
        };
        let min_speed = match &t.min_speed {
            Some(i) => self.nonnegative(i, "tolerances.min_speed", Dimension::SPEED)?,
            None => 0.0,
        };
        let samples = match &t.samples {
            Some(i) => self.integer(i, "tolerances.samples", 1, MAX_SAMPLES as i64)? as usize,
            None => DEFAULT_SAMPLES,
        };
        let seed = match &t.seed {
            Some(i) => self.integer(i, "tolerances.seed", 0, i64::MAX)? as u64,
            None => DEFAULT_SEED,
        };
        let tol = Tolerances {
            variables,
            friction,
            damping_ratio,
            min_speed,
            samples,
            seed,
        };
        if tol.dimensions() == 0 {
            let message = "gives no spread: give a half-width for a design variable, friction or damping_ratio";
            return Err(ProblemError::at(
                self.source,
                raw.span(),
                "tolerances",
                message,
            ));
        }
        self.positive_samples(t, &tol, p)?;
        Ok(Some(tol))
    }

    /// A number of `dim` at least zero.
    fn nonnegative(&self, item: &Item, key: &str, dim: Dimension) -> Result<f64, ProblemError> {
        let x = self.quantity(item, key, dim)?;
        if x < 0.0 {
            let message = format!("must be zero or more, got {x} {}", dim.si_unit());
            return Err(self.err(item, key, message));
        }
        Ok(x)
    }

    /// Every sample positive at the design and at the lower bounds, or an error on the
    /// line of the half-width that is too wide.
    fn positive_samples(
        &self,
        t: &RawTolerances,
        tol: &Tolerances,
        p: &Problem,
    ) -> Result<(), ProblemError> {
        let low = p
            .bounds
            .as_ref()
            .map(|b| Design::from_array(Variable::ALL.map(|v| b.get(v).map_or(0.0, |r| r.low))));
        let places = [(p.design, "the design's"), (low, "the lower bound")];
        for (design, place) in places {
            let Some(d) = design else { continue };
            if let Some((v, nominal, lowest)) = tol.nonpositive(&p.model, &d) {
                let item = t.variables()[v.index()].as_ref();
                let key = format!("tolerances.{}", v.key());
                let unit = v.dimension().si_unit();
                let message = format!(
                    "a sample would make {} {lowest} {unit} at {place} {nominal} {unit}: \
                     a leg's dimensions must stay positive",
                    v.key()
                );
                return Err(match item {
                    Some(i) => self.err(i, &key, message),
                    None => ProblemError::nowhere(key, message),
                });
            }
        }
        Ok(())
    }
}
