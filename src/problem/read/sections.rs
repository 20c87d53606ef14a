//! `[constraints]`, `[bounds]` and `[design]`: the design limits with their defaults, and the
//! design variables as ranges or as one design, completed by what `[robot]` fixes.

use toml::{Spanned, Value};

use super::Reader;
use crate::materials::Piezo;
use crate::model::{Design, ThicknessRule, Variable};
use crate::problem::limits::{MIN_FREQUENCY_RATIO, MIN_FRICTION_MARGIN};
use crate::problem::raw::{Item, RawConstraints, RawVariables};
use crate::problem::{Bounds, Constraints, ProblemError, Range};
use crate::units::Dimension;

/// Why `metal_thickness` may not be given under Wang's rule, in `[bounds]` and `[design]`.
const WANG_SETS_METAL: &str =
    "the wang thickness rule sets metal_thickness; remove it or use thickness_rule = \"free\"";

/// Whether Wang's rule sets `v` (the metal thickness), so that the file must not.
fn set_by_rule(v: Variable, rule: ThicknessRule) -> bool {
    v == Variable::MetalThickness && rule == ThicknessRule::Wang
}

impl Reader<'_> {
    pub(super) fn constraints(
        &self,
        raw: Option<&Spanned<RawConstraints>>,
        piezo: &Piezo,
    ) -> Result<Constraints, ProblemError> {
        let c = raw.map(|r| r.get_ref());
        let item = |pick: fn(&RawConstraints) -> &Option<Item>| c.and_then(|c| pick(c).as_ref());
        // a lower limit that is also the default
        let at_least = |pick, key, least: f64, why: &str| -> Result<f64, ProblemError> {
            let rule = format!("must be at least {least} ({why})");
            let x = self.pure_number(item(pick), key, |x| x >= least, &rule)?;
            Ok(x.unwrap_or(least))
        };
        let friction_margin = at_least(
            |c| &c.friction_margin,
            "constraints.friction_margin",
            MIN_FRICTION_MARGIN,
            "mu_max >= margin*mu; below 1 the robot would not move",
        )?;
        let min_frequency_ratio = at_least(
            |c| &c.min_frequency_ratio,
            "constraints.min_frequency_ratio",
            MIN_FREQUENCY_RATIO,
            "below 2 eq. 34's stick condition fails",
        )?;
        let max_frequency_ratio = self.pure_number(
            item(|c| &c.max_frequency_ratio),
            "constraints.max_frequency_ratio",
            |x| x > min_frequency_ratio,
            &format!("must exceed min_frequency_ratio = {min_frequency_ratio}"),
        )?;
        let max_field = self.max_field(raw, piezo)?;
        let max_tip_deflection = self.pure_number(
            item(|c| &c.max_tip_deflection),
            "constraints.max_tip_deflection",
            |x| x > 0.0 && x <= 1.0,
            "is a fraction of the leg length, in (0, 1]",
        )?;
        Ok(Constraints {
            friction_margin,
            min_frequency_ratio,
            max_frequency_ratio,
            max_field,
            max_field_given: c.is_some_and(|c| c.max_field.is_some()),
            min_frequency_ratio_given: c.is_some_and(|c| c.min_frequency_ratio.is_some()),
            max_tip_deflection,
            min_mu_max: None,
        })
    }

    /// `[constraints] max_field`, or else the piezo's own limit.
    fn max_field(
        &self,
        raw: Option<&Spanned<RawConstraints>>,
        piezo: &Piezo,
    ) -> Result<f64, ProblemError> {
        let given = raw.and_then(|r| r.get_ref().max_field.as_ref());
        match (given, piezo.max_field) {
            (Some(i), _) => self.positive(i, "constraints.max_field", Dimension::FIELD),
            (None, Some(own)) => Ok(own),
            (None, None) => Err(ProblemError::at(
                self.source,
                raw.map_or(0..0, |r| r.span()),
                "constraints.max_field",
                "missing: the inline piezo has no max_field, so [constraints] must give one",
            )),
        }
    }

    pub(super) fn bounds(
        &self,
        table: &Spanned<RawVariables>,
        rule: ThicknessRule,
        body_mass: Option<f64>,
    ) -> Result<Bounds, ProblemError> {
        let mut ranges = [None; 7];
        for (v, entry) in Variable::ALL.into_iter().zip(table.get_ref().entries()) {
            let key = format!("bounds.{}", v.key());
            let Some(item) = entry else { continue };
            if set_by_rule(v, rule) {
                return Err(self.err(item, &key, WANG_SETS_METAL));
            }
            ranges[v.index()] = Some(self.range(item, &key, v.dimension())?);
        }
        if let Some(m) = body_mass {
            ranges[Variable::BodyMass.index()] = Some(Range { low: m, high: m });
        }
        for v in Variable::ALL {
            if !set_by_rule(v, rule) && ranges[v.index()].is_none() {
                let hint = if v == Variable::BodyMass {
                    " (or fix body_mass in [robot])"
                } else {
                    ""
                };
                return Err(self.missing(
                    table,
                    &format!("bounds.{}", v.key()),
                    &format!("[\"low\", \"high\"] or a single value{hint}"),
                ));
            }
        }
        Ok(Bounds { ranges })
    }

    /// One variable's range: `["low", "high"]`, or one value that fixes it.
    fn range(&self, item: &Item, key: &str, dim: Dimension) -> Result<Range, ProblemError> {
        let range = match item.get_ref() {
            Value::Array(a) if a.len() == 2 => Range {
                low: self.value_quantity(&a[0], item, key, dim)?,
                high: self.value_quantity(&a[1], item, key, dim)?,
            },
            Value::Array(a) => {
                return Err(self.err(
                    item,
                    key,
                    format!(
                        "expected [\"low\", \"high\"] or a single value, found an array of {}",
                        a.len()
                    ),
                ));
            }
            _ => {
                let x = self.quantity(item, key, dim)?;
                Range { low: x, high: x }
            }
        };
        let unit = dim.si_unit();
        if range.low <= 0.0 {
            let message = format!("must be positive, got low = {} {unit}", range.low);
            return Err(self.err(item, key, message));
        }
        if range.low > range.high {
            let message = format!("low {} > high {} ({unit})", range.low, range.high);
            return Err(self.err(item, key, message));
        }
        Ok(range)
    }

    pub(super) fn design(
        &self,
        table: &Spanned<RawVariables>,
        rule: ThicknessRule,
        body_mass: Option<f64>,
        bounds: Option<&Bounds>,
    ) -> Result<Design<f64>, ProblemError> {
        let mut values = [f64::NAN; 7];
        for (v, entry) in Variable::ALL.into_iter().zip(table.get_ref().entries()) {
            let key = format!("design.{}", v.key());
            values[v.index()] = match entry {
                Some(item) if set_by_rule(v, rule) => {
                    return Err(self.err(item, &key, WANG_SETS_METAL));
                }
                Some(item) if v == Variable::BodyMass && body_mass.is_some() => {
                    return Err(self.err(
                        item,
                        &key,
                        "body_mass is fixed in [robot]; give it in one place only",
                    ));
                }
                Some(item) => self.positive(item, &key, v.dimension())?,
                None if set_by_rule(v, rule) => 0.0,
                None => fixed(v, body_mass, bounds).ok_or_else(|| {
                    self.missing(
                        table,
                        &key,
                        "a value (it is not fixed in [robot] or [bounds] either)",
                    )
                })?,
            };
        }
        Ok(Design::from_array(values))
    }
}

/// The value of `v` that `[robot]` or a one-value range of `[bounds]` fixes, if any.
fn fixed(v: Variable, body_mass: Option<f64>, bounds: Option<&Bounds>) -> Option<f64> {
    let robot = if v == Variable::BodyMass {
        body_mass
    } else {
        None
    };
    robot.or_else(|| {
        bounds
            .and_then(|b| b.get(v))
            .filter(Range::is_fixed)
            .map(|r| r.low)
    })
}
