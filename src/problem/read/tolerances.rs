//! Reading `[tolerances]`: each half-width relative (`"5%"`) or absolute (`"0.1 mm"`), the
//! floor's friction as a range or a relative half-width, the damping ratio's range, the
//! yield's speed and the sample; a half-width that could make a dimension zero or negative
//! at the design or the lower bounds is refused on its line.

use serde::Deserialize;
use toml::{Spanned, Value};

use super::{Reader, shape_error};
use crate::model::{Design, Variable};
use crate::problem::limits;
use crate::problem::raw::{Item, RawTolerances};
use crate::problem::{DampingModel, Problem, ProblemError};
use crate::robust::tolerances::{
    DEFAULT_SAMPLES, DEFAULT_SEED, FloorSpread, MAX_SAMPLES, Spread, Tolerances,
};
use crate::units::Dimension;

/// A document of one table, `[tolerances]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TolerancesOnly {
    tolerances: Spanned<RawTolerances>,
}

impl Problem {
    /// `table` (the keys of a `[tolerances]` table) checked by the rules of the file's
    /// `[tolerances]`, against this problem's floor, damping model, design and bounds. An
    /// error names the key (`tolerances.friction`) and the value as the file's would, with
    /// no line: the table is in no file.
    pub fn tolerances_from_table(&self, table: &toml::Table) -> Result<Tolerances, ProblemError> {
        let document = toml::Table::from_iter([("tolerances".to_string(), table.clone().into())]);
        let source = toml::to_string(&document)
            .map_err(|e| ProblemError::nowhere("tolerances", e.to_string()))?;
        let nowhere = |e: ProblemError| ProblemError::nowhere(e.key, e.message);
        let raw: TolerancesOnly =
            toml::from_str(&source).map_err(|e| nowhere(shape_error(&source, &e)))?;
        let reader = Reader { source: &source };
        reader
            .tolerance_table(&raw.tolerances, self)
            .map_err(nowhere)
    }
}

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
        raw.map(|raw| self.tolerance_table(raw, p)).transpose()
    }

    /// The table `raw`, checked against `p` (its floor, damping model, design and bounds).
    fn tolerance_table(
        &self,
        raw: &Spanned<RawTolerances>,
        p: &Problem,
    ) -> Result<Tolerances, ProblemError> {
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
        Ok(tol)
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

#[cfg(test)]
mod tests {
    use crate::problem::Problem;

    const QUAD: &str = "[materials]\npiezo = \"PZT-5A\"\nmetal = \"brass\"\n[robot]\nlegs = 4\n\
        body_mass = \"2 g\"\n[substrate]\nfriction = 0.3\n[design]\npiezo_thickness = \"127 um\"\n\
        leg_length = \"10 mm\"\nleg_width = \"2 mm\"\nvoltage = \"30 V\"\nfrequency = \"1 kHz\"\n";

    const TABLE: &str = "piezo_thickness = \"5%\"\nleg_length = \"0.1 mm\"\n\
        friction = [0.25, 0.35]\ndamping_ratio = [0.005, 0.02]\nmin_speed = \"20 mm/s\"\n\
        samples = 16\nseed = 3\n";

    #[test]
    fn a_table_reads_as_the_files_table() {
        let in_file = Problem::from_toml(&format!("{QUAD}[tolerances]\n{TABLE}"), "t")
            .expect("valid")
            .tolerances
            .expect("[tolerances]");
        let p = Problem::from_toml(QUAD, "t").expect("valid");
        let table: toml::Table = TABLE.parse().expect("toml");
        assert_eq!(p.tolerances_from_table(&table), Ok(in_file));
    }

    #[test]
    fn a_bad_table_names_its_key_and_no_line() {
        let p = Problem::from_toml(QUAD, "t").expect("valid");
        let bad = [
            (
                "friction = [0.35, 0.25]",
                "tolerances.friction",
                "[0.35, 0.25]",
            ),
            (
                "frction = [0.25, 0.35]",
                "tolerances.frction",
                "unknown field",
            ),
            ("leg_width = \"2%\"\nsamples = 0", "tolerances.samples", "0"),
            ("seed = 2", "tolerances", "gives no spread"),
        ];
        for (text, key, says) in bad {
            let table: toml::Table = text.parse().expect("toml");
            let e = p.tolerances_from_table(&table).expect_err(text);
            assert_eq!(e.key, key, "{text}: {e}");
            assert!(e.message.contains(says), "{text}: {}", e.message);
            assert_eq!(e.location, None, "{text}: {e}");
        }
    }
}
