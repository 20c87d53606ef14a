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

/// What every inline layer gives.
struct Layer {
    name: String,
    youngs_modulus: f64,
    density: f64,
    source: String,
}

impl Reader<'_> {
    /// A material of kind `M` by library name, or an inline table.
    pub(super) fn material<M: Material>(&self, item: &Item) -> Result<M, ProblemError> {
        let key = M::KEY;
        match item.get_ref() {
            Value::String(name) => M::lookup(name).ok_or_else(|| {
                let library = M::library();
                let (kind, known) = (M::KIND, library.join(", "));
                let hint = materials::did_you_mean(name, &library);
                self.err(
                    item,
                    key,
                    format!("unknown {kind} `{name}` (known: {known}){hint}"),
                )
            }),
            Value::Table(t) => {
                let raw: M::Raw =
                    Value::Table(t.clone())
                        .try_into()
                        .map_err(|e: toml::de::Error| {
                            self.err(item, key, e.message().trim().to_string())
                        })?;
                M::inline(self, (item, key), raw)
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
}

/// A layer's material: its key in `[materials]`, its library, and its inline table.
pub(super) trait Material: Sized {
    /// The key in problem files.
    const KEY: &'static str;
    /// What error messages call it.
    const KIND: &'static str;
    /// The inline table as TOML gives it.
    type Raw: serde::de::DeserializeOwned;
    /// The library's entry of a name.
    fn lookup(name: &str) -> Option<Self>;
    /// The library's names, in its order.
    fn library() -> Vec<String>;
    /// The material of an inline table at `at`.
    fn inline(reader: &Reader, at: (&Item, &str), raw: Self::Raw) -> Result<Self, ProblemError>;
}

impl Material for Piezo {
    const KEY: &'static str = "materials.piezo";
    const KIND: &'static str = "piezo";
    type Raw = RawPiezo;

    fn lookup(name: &str) -> Option<Self> {
        materials::piezo(name)
    }

    fn library() -> Vec<String> {
        materials::piezos().into_iter().map(|p| p.name).collect()
    }

    fn inline(reader: &Reader, at: (&Item, &str), raw: RawPiezo) -> Result<Self, ProblemError> {
        let layer = reader.layer(at, raw.name, &raw.youngs_modulus, &raw.density)?;
        let d31 = (Dimension::PIEZO_COEFFICIENT, Sign::Nonzero);
        let field = (Dimension::FIELD, Sign::Positive);
        Ok(Piezo {
            d31: reader.required_field(at, "d31", &raw.d31, d31)?,
            // optional: [constraints] max_field may give it instead
            max_field: reader.inline_field(at, "max_field", &raw.max_field, field)?,
            name: layer.name,
            youngs_modulus: layer.youngs_modulus,
            density: layer.density,
            source: layer.source,
        })
    }
}

impl Material for Metal {
    const KEY: &'static str = "materials.metal";
    const KIND: &'static str = "metal";
    type Raw = RawMetal;

    fn lookup(name: &str) -> Option<Self> {
        materials::metal(name)
    }

    fn library() -> Vec<String> {
        materials::metals().into_iter().map(|m| m.name).collect()
    }

    fn inline(reader: &Reader, at: (&Item, &str), raw: RawMetal) -> Result<Self, ProblemError> {
        let layer = reader.layer(at, raw.name, &raw.youngs_modulus, &raw.density)?;
        Ok(Metal {
            name: layer.name,
            youngs_modulus: layer.youngs_modulus,
            density: layer.density,
            source: layer.source,
        })
    }
}
