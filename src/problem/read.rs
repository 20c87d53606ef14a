//! Reading the raw TOML items into checked values: units, ranges, defaults, and errors that
//! name the key, the value and its line and column.

use toml::Value;

use super::limits;
use super::raw::{self, Item, RawProblem, RawVariables};
use super::{Bounds, Constraints, Location, Problem, ProblemError, Range};
use crate::materials::{self, Metal, Piezo};
use crate::model::{Design, LegModel, ThicknessRule, Variable};
use crate::units::{Dimension, parse_quantity};

/// The key whose line holds `offset`, for parse errors that carry only a span.
pub(super) fn key_at(source: &str, offset: usize) -> String {
    let before = source.get(..offset.min(source.len())).unwrap_or("");
    let table = before
        .lines()
        .rev()
        .find_map(|l| {
            let t = l.trim();
            (t.starts_with('[') && t.contains(']'))
                .then(|| t.trim_matches(|c| c == '[' || c == ']').trim().to_string())
        })
        .unwrap_or_default();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = source[line_start..].lines().next().unwrap_or("");
    let key = line
        .split_once('=')
        .map(|(k, _)| k.trim().to_string())
        .filter(|k| !k.starts_with('['))
        .unwrap_or_default();
    match (table.is_empty(), key.is_empty()) {
        (true, true) => super::error::WHOLE_FILE.to_string(),
        (true, false) => key,
        (false, true) => table,
        (false, false) => format!("{table}.{key}"),
    }
}

pub(super) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// Interprets raw items against the source text, for errors with line and column.
pub(super) struct Reader<'a> {
    pub(super) source: &'a str,
}

impl Reader<'_> {
    pub(super) fn err(&self, item: &Item, key: &str, message: impl Into<String>) -> ProblemError {
        ProblemError::at(self.source, item.span(), key, message)
    }

    fn missing<T>(&self, table: &toml::Spanned<T>, key: &str, what: &str) -> ProblemError {
        ProblemError::at(self.source, table.span(), key, format!("missing: {what}"))
    }

    /// A number from a TOML value: a plain number is SI, a string carries its unit.
    pub(super) fn value_quantity(
        &self,
        v: &Value,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            Value::String(s) => {
                parse_quantity(s, dim).map_err(|e| self.err(item, key, e.to_string()))?
            }
            other => {
                return Err(self.err(
                    item,
                    key,
                    format!(
                        "expected {} as a number or a string with a unit, found {}",
                        dim,
                        type_name(other)
                    ),
                ));
            }
        };
        if !x.is_finite() {
            return Err(self.err(item, key, format!("{x} is not a finite number")));
        }
        Ok(x)
    }

    pub(super) fn quantity(
        &self,
        item: &Item,
        key: &str,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        self.value_quantity(item.get_ref(), item, key, dim)
    }

    fn positive(&self, item: &Item, key: &str, dim: Dimension) -> Result<f64, ProblemError> {
        let x = self.quantity(item, key, dim)?;
        if x <= 0.0 {
            return Err(self.err(
                item,
                key,
                format!("must be positive, got {x} {}", dim.si_unit()),
            ));
        }
        Ok(x)
    }

    pub(super) fn integer(
        &self,
        item: &Item,
        key: &str,
        low: i64,
        high: i64,
    ) -> Result<i64, ProblemError> {
        match item.get_ref() {
            Value::Integer(i) if (low..=high).contains(i) => Ok(*i),
            Value::Integer(i) => Err(self.err(
                item,
                key,
                format!("must be {}, got {i}", limits::whole_rule(low, high)),
            )),
            other => Err(self.err(
                item,
                key,
                format!("expected a whole number, found {}", type_name(other)),
            )),
        }
    }

    pub(super) fn string<'v>(&self, item: &'v Item, key: &str) -> Result<&'v str, ProblemError> {
        match item.get_ref() {
            Value::String(s) => Ok(s),
            other => Err(self.err(
                item,
                key,
                format!("expected a string, found {}", type_name(other)),
            )),
        }
    }

    pub(super) fn problem(
        &self,
        raw: RawProblem,
        default_name: &str,
    ) -> Result<Problem, ProblemError> {
        let name = raw
            .name
            .map_or_else(|| default_name.to_string(), |n| n.into_inner());
        let materials = raw.materials.ok_or_else(|| {
            ProblemError::nowhere("materials", "the [materials] table is missing")
        })?;
        let robot = raw
            .robot
            .ok_or_else(|| ProblemError::nowhere("robot", "the [robot] table is missing"))?;
        let substrate = raw.substrate.ok_or_else(|| {
            ProblemError::nowhere("substrate", "the [substrate] table is missing")
        })?;

        let piezo_item = materials.get_ref().piezo.as_ref().ok_or_else(|| {
            self.missing(
                &materials,
                "materials.piezo",
                "a library name such as \"PZT-5A\" or an inline table",
            )
        })?;
        let piezo = self.piezo(piezo_item)?;
        let metal_item = materials.get_ref().metal.as_ref().ok_or_else(|| {
            self.missing(
                &materials,
                "materials.metal",
                "a library name such as \"brass\" or an inline table",
            )
        })?;
        let metal = self.metal(metal_item)?;

        let r = robot.get_ref();
        let legs = match &r.legs {
            Some(item) => self.integer(item, "robot.legs", 1, limits::MAX_LEGS.into())? as u32,
            None => 1,
        };
        let thickness_rule = match &r.thickness_rule {
            None => ThicknessRule::Wang,
            Some(item) => match self
                .string(item, "robot.thickness_rule")?
                .to_ascii_lowercase()
                .as_str()
            {
                "wang" => ThicknessRule::Wang,
                "free" => ThicknessRule::Free,
                other => {
                    return Err(self.err(
                        item,
                        "robot.thickness_rule",
                        format!("`{other}` is not a thickness rule: use \"wang\" or \"free\""),
                    ));
                }
            },
        };
        let body_mass = match &r.body_mass {
            Some(item) => Some(self.positive(item, "robot.body_mass", Dimension::MASS)?),
            None => None,
        };

        let friction_item = substrate.get_ref().friction.as_ref().ok_or_else(|| {
            self.missing(
                &substrate,
                "substrate.friction",
                "the Coulomb friction coefficient",
            )
        })?;
        let friction = self.quantity(
            friction_item,
            "substrate.friction",
            Dimension::DIMENSIONLESS,
        )?;
        limits::friction("substrate.friction", friction)
            .map_err(|e| self.err(friction_item, "substrate.friction", e.message()))?;

        let constraints = self.constraints(raw.constraints.as_ref(), &piezo)?;
        let simulation = self.simulation(raw.simulation.as_ref(), friction)?;
        let speed_model = self.speed_model(raw.optimize.as_ref())?;

        // [bounds]
        if let (Some(b), Some(item)) = (&raw.bounds, &r.body_mass)
            && let Some(bm) = &b.get_ref().body_mass
        {
            return Err(self.err(
                bm,
                "bounds.body_mass",
                format!(
                    "body_mass is fixed in [robot] (line {}); give it in one place only",
                    Location::of_offset(self.source, item.span().start).line
                ),
            ));
        }
        let bounds = match &raw.bounds {
            Some(b) => Some(self.bounds(b, thickness_rule, body_mass)?),
            None => None,
        };
        let design = match &raw.design {
            Some(d) => Some(self.design(d, thickness_rule, body_mass, bounds.as_ref())?),
            None => None,
        };
        Ok(Problem {
            name,
            model: LegModel {
                piezo,
                metal,
                legs,
                thickness_rule,
            },
            friction,
            body_mass,
            bounds,
            constraints,
            design,
            simulation,
            speed_model,
        })
    }

    /// A material by library name, or an inline table read by `inline`.
    fn material<M, R: serde::de::DeserializeOwned>(
        &self,
        item: &Item,
        key: &str,
        kind: &str,
        lookup: impl Fn(&str) -> Option<M>,
        known: Vec<String>,
        inline: impl FnOnce(R) -> Result<M, ProblemError>,
    ) -> Result<M, ProblemError> {
        match item.get_ref() {
            Value::String(name) => lookup(name).ok_or_else(|| {
                self.err(
                    item,
                    key,
                    format!("unknown {kind} `{name}` (known: {})", known.join(", ")),
                )
            }),
            Value::Table(t) => {
                let raw: R = Value::Table(t.clone())
                    .try_into()
                    .map_err(|e: toml::de::Error| {
                        self.err(item, key, e.message().trim().to_string())
                    })?;
                inline(raw)
            }
            other => Err(self.err(
                item,
                key,
                format!(
                    "expected a library name or an inline table, found {}",
                    type_name(other)
                ),
            )),
        }
    }

    /// One number of an inline material table `table` (key `key.name`), if given: positive,
    /// or for `d31` nonzero. Items of an inline table lack spans of their own; errors point
    /// at the table.
    fn inline_field(
        &self,
        table: &Item,
        key: &str,
        name: &str,
        value: &Option<Value>,
        dim: Dimension,
    ) -> Result<Option<f64>, ProblemError> {
        let key = format!("{key}.{name}");
        let Some(v) = value else { return Ok(None) };
        let item = toml::Spanned::new(table.span(), v.clone());
        let x = self.quantity(&item, &key, dim)?;
        let signed = name == "d31";
        if (signed && x == 0.0) || (!signed && x <= 0.0) {
            let rule = if signed { "nonzero" } else { "positive" };
            return Err(self.err(
                &item,
                &key,
                format!("must be {rule}, got {x} {}", dim.si_unit()),
            ));
        }
        Ok(Some(x))
    }

    /// [`Reader::inline_field`] for a number the table must give.
    fn required_field(
        &self,
        table: &Item,
        key: &str,
        name: &str,
        value: &Option<Value>,
        dim: Dimension,
    ) -> Result<f64, ProblemError> {
        self.inline_field(table, key, name, value, dim)?
            .ok_or_else(|| {
                self.err(
                    table,
                    &format!("{key}.{name}"),
                    "missing in the inline material table",
                )
            })
    }

    fn piezo(&self, item: &Item) -> Result<Piezo, ProblemError> {
        const KEY: &str = "materials.piezo";
        let known = materials::piezos().into_iter().map(|p| p.name).collect();
        self.material(
            item,
            KEY,
            "piezo",
            materials::piezo,
            known,
            |raw: raw::RawPiezo| {
                let need = |name: &str, v: &Option<Value>, dim| {
                    self.required_field(item, KEY, name, v, dim)
                };
                Ok(Piezo {
                    name: raw.name.unwrap_or_else(|| "inline".into()),
                    youngs_modulus: need(
                        "youngs_modulus",
                        &raw.youngs_modulus,
                        Dimension::MODULUS,
                    )?,
                    density: need("density", &raw.density, Dimension::DENSITY)?,
                    d31: need("d31", &raw.d31, Dimension::PIEZO_COEFFICIENT)?,
                    // optional: [constraints] max_field may give it instead
                    max_field: self
                        .inline_field(item, KEY, "max_field", &raw.max_field, Dimension::FIELD)?
                        .unwrap_or(f64::NAN),
                    source: "problem file".into(),
                })
            },
        )
    }

    fn metal(&self, item: &Item) -> Result<Metal, ProblemError> {
        const KEY: &str = "materials.metal";
        let known = materials::metals().into_iter().map(|m| m.name).collect();
        self.material(
            item,
            KEY,
            "metal",
            materials::metal,
            known,
            |raw: raw::RawMetal| {
                let need = |name: &str, v: &Option<Value>, dim| {
                    self.required_field(item, KEY, name, v, dim)
                };
                Ok(Metal {
                    name: raw.name.unwrap_or_else(|| "inline".into()),
                    youngs_modulus: need(
                        "youngs_modulus",
                        &raw.youngs_modulus,
                        Dimension::MODULUS,
                    )?,
                    density: need("density", &raw.density, Dimension::DENSITY)?,
                    source: "problem file".into(),
                })
            },
        )
    }

    fn dimensionless<'i>(
        &self,
        item: Option<&'i Item>,
        key: &str,
    ) -> Result<Option<(f64, &'i Item)>, ProblemError> {
        item.map(|i| {
            self.quantity(i, key, Dimension::DIMENSIONLESS)
                .map(|x| (x, i))
        })
        .transpose()
    }

    fn constraints(
        &self,
        raw: Option<&toml::Spanned<raw::RawConstraints>>,
        piezo: &Piezo,
    ) -> Result<Constraints, ProblemError> {
        let c = raw.map(|r| r.get_ref());
        let friction_margin = match self.dimensionless(
            c.and_then(|c| c.friction_margin.as_ref()),
            "constraints.friction_margin",
        )? {
            Some((x, i)) if x < 1.0 => {
                return Err(self.err(i, "constraints.friction_margin", format!("must be at least 1 (mu_max >= margin*mu; below 1 the robot would not move), got {x}")));
            }
            Some((x, _)) => x,
            None => 1.0,
        };
        let min_frequency_ratio = match self.dimensionless(
            c.and_then(|c| c.min_frequency_ratio.as_ref()),
            "constraints.min_frequency_ratio",
        )? {
            Some((x, i)) if x < 2.0 => {
                return Err(self.err(
                    i,
                    "constraints.min_frequency_ratio",
                    format!("must be at least 2 (below 2 eq. 34's stick condition fails), got {x}"),
                ));
            }
            Some((x, _)) => x,
            None => 2.0,
        };
        let max_frequency_ratio = match self.dimensionless(
            c.and_then(|c| c.max_frequency_ratio.as_ref()),
            "constraints.max_frequency_ratio",
        )? {
            Some((x, i)) if x <= min_frequency_ratio => {
                return Err(self.err(
                    i,
                    "constraints.max_frequency_ratio",
                    format!("must exceed min_frequency_ratio = {min_frequency_ratio}, got {x}"),
                ));
            }
            other => other.map(|(x, _)| x),
        };
        let max_field = match c.and_then(|c| c.max_field.as_ref()) {
            Some(i) => self.positive(i, "constraints.max_field", Dimension::FIELD)?,
            None if piezo.max_field.is_finite() => piezo.max_field,
            None => {
                let span = raw.map_or(0..0, |r| r.span());
                return Err(ProblemError::at(
                    self.source,
                    span,
                    "constraints.max_field",
                    "missing: the inline piezo has no max_field, so [constraints] must give one",
                ));
            }
        };
        let max_tip_deflection = match self.dimensionless(
            c.and_then(|c| c.max_tip_deflection.as_ref()),
            "constraints.max_tip_deflection",
        )? {
            Some((x, i)) if !(x > 0.0 && x <= 1.0) => {
                return Err(self.err(
                    i,
                    "constraints.max_tip_deflection",
                    format!("is a fraction of the leg length, in (0, 1], got {x}"),
                ));
            }
            other => other.map(|(x, _)| x),
        };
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

    fn bounds(
        &self,
        table: &toml::Spanned<RawVariables>,
        rule: ThicknessRule,
        body_mass: Option<f64>,
    ) -> Result<Bounds, ProblemError> {
        let mut ranges = [None; 7];
        for (v, entry) in Variable::ALL.into_iter().zip(table.get_ref().entries()) {
            let key = format!("bounds.{}", v.key());
            let Some(item) = entry else { continue };
            if v == Variable::MetalThickness && rule == ThicknessRule::Wang {
                return Err(self.err(item, &key, "the wang thickness rule sets metal_thickness; remove it or use thickness_rule = \"free\""));
            }
            let range = match item.get_ref() {
                Value::Array(a) if a.len() == 2 => {
                    let low = self.value_quantity(&a[0], item, &key, v.dimension())?;
                    let high = self.value_quantity(&a[1], item, &key, v.dimension())?;
                    Range { low, high }
                }
                Value::Array(a) => {
                    return Err(self.err(
                        item,
                        &key,
                        format!(
                            "expected [\"low\", \"high\"] or a single value, found an array of {}",
                            a.len()
                        ),
                    ));
                }
                _ => {
                    let x = self.quantity(item, &key, v.dimension())?;
                    Range { low: x, high: x }
                }
            };
            if range.low <= 0.0 {
                return Err(self.err(
                    item,
                    &key,
                    format!(
                        "must be positive, got low = {} {}",
                        range.low,
                        v.dimension().si_unit()
                    ),
                ));
            }
            if range.low > range.high {
                return Err(self.err(
                    item,
                    &key,
                    format!(
                        "low {} > high {} ({})",
                        range.low,
                        range.high,
                        v.dimension().si_unit()
                    ),
                ));
            }
            ranges[v.index()] = Some(range);
        }
        if let Some(m) = body_mass {
            ranges[Variable::BodyMass.index()] = Some(Range { low: m, high: m });
        }
        for v in Variable::ALL {
            let needed = !(v == Variable::MetalThickness && rule == ThicknessRule::Wang);
            if needed && ranges[v.index()].is_none() {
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

    fn design(
        &self,
        table: &toml::Spanned<RawVariables>,
        rule: ThicknessRule,
        body_mass: Option<f64>,
        bounds: Option<&Bounds>,
    ) -> Result<Design<f64>, ProblemError> {
        let mut values = [f64::NAN; 7];
        for (v, entry) in Variable::ALL.into_iter().zip(table.get_ref().entries()) {
            let key = format!("design.{}", v.key());
            let wang_metal = v == Variable::MetalThickness && rule == ThicknessRule::Wang;
            match entry {
                Some(item) if wang_metal => {
                    return Err(self.err(item, &key, "the wang thickness rule sets metal_thickness; remove it or use thickness_rule = \"free\""));
                }
                Some(item) if v == Variable::BodyMass && body_mass.is_some() => {
                    return Err(self.err(
                        item,
                        &key,
                        "body_mass is fixed in [robot]; give it in one place only",
                    ));
                }
                Some(item) => values[v.index()] = self.positive(item, &key, v.dimension())?,
                None if wang_metal => values[v.index()] = 0.0,
                None => {
                    let fixed = if v == Variable::BodyMass {
                        body_mass
                    } else {
                        None
                    }
                    .or_else(|| {
                        bounds
                            .and_then(|b| b.get(v))
                            .filter(Range::is_fixed)
                            .map(|r| r.low)
                    });
                    values[v.index()] = fixed.ok_or_else(|| {
                        self.missing(
                            table,
                            &key,
                            "a value (it is not fixed in [robot] or [bounds] either)",
                        )
                    })?;
                }
            }
        }
        Ok(Design::from_array(values))
    }
}
