//! `[materials]`: each layer a library name or an inline table. The piezo and the metal share
//! the lookup and what every layer gives (a name, Young's modulus, density); the piezo adds
//! `d31` and an optional `max_field`.

use toml::Value;

use super::Reader;
use super::scalars::{Sign, type_name};
use crate::materials::{self, Metal, Piezo};
use crate::problem::ProblemError;
use crate::problem::raw::{Item, RawMetal, RawPiezo};
use crate::units::Dimension;

const PIEZO: &str = "materials.piezo";
const METAL: &str = "materials.metal";

/// What every inline layer gives.
struct Layer {
    name: String,
    youngs_modulus: f64,
    density: f64,
    source: String,
}

impl Reader<'_> {
    /// A material by library name, or an inline table read by `inline`.
    fn material<M, R: serde::de::DeserializeOwned>(
        &self,
        item: &Item,
        (key, kind): (&str, &str),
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

    /// One number `name` of the inline material table `table` at `key`, if given, of sign
    /// `sign`. Items of an inline table lack spans of their own; errors point at the table.
    fn inline_field(
        &self,
        (table, key): (&Item, &str),
        name: &str,
        value: &Option<Value>,
        (dim, sign): (Dimension, Sign),
    ) -> Result<Option<f64>, ProblemError> {
        let Some(v) = value else { return Ok(None) };
        let item = toml::Spanned::new(table.span(), v.clone());
        self.signed(&item, &format!("{key}.{name}"), dim, sign)
            .map(Some)
    }

    /// [`Reader::inline_field`] for a number the table must give.
    fn required_field(
        &self,
        at: (&Item, &str),
        name: &str,
        value: &Option<Value>,
        rule: (Dimension, Sign),
    ) -> Result<f64, ProblemError> {
        self.inline_field(at, name, value, rule)?.ok_or_else(|| {
            self.err(
                at.0,
                &format!("{}.{name}", at.1),
                "missing in the inline material table",
            )
        })
    }

    /// The name, modulus and density every inline layer table gives.
    fn layer(
        &self,
        at: (&Item, &str),
        name: Option<String>,
        youngs_modulus: &Option<Value>,
        density: &Option<Value>,
    ) -> Result<Layer, ProblemError> {
        let positive = |dim| (dim, Sign::Positive);
        Ok(Layer {
            name: name.unwrap_or_else(|| "inline".into()),
            youngs_modulus: self.required_field(
                at,
                "youngs_modulus",
                youngs_modulus,
                positive(Dimension::MODULUS),
            )?,
            density: self.required_field(at, "density", density, positive(Dimension::DENSITY))?,
            source: "problem file".into(),
        })
    }

    pub(super) fn piezo(&self, item: &Item) -> Result<Piezo, ProblemError> {
        let known = materials::piezos().into_iter().map(|p| p.name).collect();
        let at = (item, PIEZO);
        self.material(
            item,
            (PIEZO, "piezo"),
            materials::piezo,
            known,
            |raw: RawPiezo| {
                let layer = self.layer(at, raw.name, &raw.youngs_modulus, &raw.density)?;
                let d31 = (Dimension::PIEZO_COEFFICIENT, Sign::Nonzero);
                Ok(Piezo {
                    d31: self.required_field(at, "d31", &raw.d31, d31)?,
                    // optional: [constraints] max_field may give it instead
                    max_field: self.inline_field(
                        at,
                        "max_field",
                        &raw.max_field,
                        (Dimension::FIELD, Sign::Positive),
                    )?,
                    name: layer.name,
                    youngs_modulus: layer.youngs_modulus,
                    density: layer.density,
                    source: layer.source,
                })
            },
        )
    }

    pub(super) fn metal(&self, item: &Item) -> Result<Metal, ProblemError> {
        let known = materials::metals().into_iter().map(|m| m.name).collect();
        let at = (item, METAL);
        self.material(
            item,
            (METAL, "metal"),
            materials::metal,
            known,
            |raw: RawMetal| {
                let layer = self.layer(at, raw.name, &raw.youngs_modulus, &raw.density)?;
                Ok(Metal {
                    name: layer.name,
                    youngs_modulus: layer.youngs_modulus,
                    density: layer.density,
                    source: layer.source,
                })
            },
        )
    }
}
