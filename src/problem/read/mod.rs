//! Reading the raw TOML items into a checked [`Problem`]: units, ranges, defaults, and errors
//! that name the key, the value and its line and column. Single values are read in
//! `scalars`, the layers in `materials`, `[constraints]`, `[bounds]` and `[design]` in
//! `sections`, `[simulation]` and `[optimize]` in `simulation`, `[tolerances]` in `tolerances`; this file assembles them.

mod key_path;
mod materials;
mod scalars;
mod sections;
mod simulation;
mod tolerances;

pub(super) use key_path::key_at;

use super::limits;
use super::raw::{Item, RawMaterials, RawProblem, RawRobot, RawSubstrate, RawVariables};
use super::{Location, Problem, ProblemError};
use crate::materials::{Metal, Piezo};
use crate::model::{LegModel, ThicknessRule};
use crate::units::Dimension;

/// Interprets raw items against the source text, for errors with line and column.
pub(super) struct Reader<'a> {
    pub(super) source: &'a str,
}

/// What `[robot]` gives.
struct Robot {
    legs: u32,
    thickness_rule: ThicknessRule,
    body_mass: Option<f64>,
}

impl Reader<'_> {
    pub(super) fn err(&self, item: &Item, key: &str, message: impl Into<String>) -> ProblemError {
        ProblemError::at(self.source, item.span(), key, message)
    }

    fn missing<T>(&self, table: &toml::Spanned<T>, key: &str, what: &str) -> ProblemError {
        ProblemError::at(self.source, table.span(), key, format!("missing: {what}"))
    }

    pub(super) fn problem(
        &self,
        raw: RawProblem,
        default_name: &str,
    ) -> Result<Problem, ProblemError> {
        let name = raw
            .name
            .map_or_else(|| default_name.to_string(), |n| n.into_inner());
        let end = Location::end_of(self.source);
        let materials = required(raw.materials.as_ref(), "materials", end)?;
        let robot = required(raw.robot.as_ref(), "robot", end)?;
        let substrate = required(raw.substrate.as_ref(), "substrate", end)?;
        let (piezo, metal) = self.materials(materials)?;
        let Robot {
            legs,
            thickness_rule,
            body_mass,
        } = self.robot(robot.get_ref())?;
        let friction = self.friction(substrate)?;
        let constraints = self.constraints(raw.constraints.as_ref(), &piezo)?;
        let simulation = self.simulation(raw.simulation.as_ref(), friction)?;
        let speed_model = self.speed_model(raw.optimize.as_ref())?;
        self.body_mass_once(raw.bounds.as_ref(), robot.get_ref())?;
        let bounds = match &raw.bounds {
            Some(b) => Some(self.bounds(b, thickness_rule, body_mass)?),
            None => None,
        };
        let design = match &raw.design {
            Some(d) => Some(self.design(d, thickness_rule, body_mass, bounds.as_ref())?),
            None => None,
        };
        let mut problem = Problem {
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
            tolerances: None,
            objective: None,
            warnings: super::magnitudes::warnings(
                self.source,
                [
                    ("design", raw.design.as_ref()),
                    ("bounds", raw.bounds.as_ref()),
                ],
            ),
            end,
        };
        problem.tolerances = self.tolerances(raw.tolerances.as_ref(), &problem)?;
        problem.objective = self.objective(raw.optimize.as_ref(), problem.tolerances.is_some())?;
        Ok(problem)
    }

    /// `[materials]`: the piezo, then the metal.
    fn materials(
        &self,
        table: &toml::Spanned<RawMaterials>,
    ) -> Result<(Piezo, Metal), ProblemError> {
        let m = table.get_ref();
        let piezo = m.piezo.as_ref().ok_or_else(|| {
            self.missing(
                table,
                "materials.piezo",
                "a library name such as \"PZT-5A\" or an inline table",
            )
        })?;
        let piezo = self.material(piezo)?;
        let metal = m.metal.as_ref().ok_or_else(|| {
            self.missing(
                table,
                "materials.metal",
                "a library name such as \"brass\" or an inline table",
            )
        })?;
        Ok((piezo, self.material(metal)?))
    }

    /// `[robot]`: legs (default 1), the thickness rule (default Wang's), the body mass.
    fn robot(&self, r: &RawRobot) -> Result<Robot, ProblemError> {
        let legs = match &r.legs {
            Some(item) => {
                let (low, high) = (*limits::LEGS.start(), *limits::LEGS.end());
                self.integer(item, "robot.legs", low.into(), high.into())? as u32
            }
            None => 1,
        };
        let thickness_rule = match &r.thickness_rule {
            None => ThicknessRule::Wang,
            Some(item) => self.thickness_rule(item)?,
        };
        let body_mass = match &r.body_mass {
            Some(item) => Some(self.positive(item, "robot.body_mass", Dimension::MASS)?),
            None => None,
        };
        Ok(Robot {
            legs,
            thickness_rule,
            body_mass,
        })
    }

    fn thickness_rule(&self, item: &Item) -> Result<ThicknessRule, ProblemError> {
        let key = "robot.thickness_rule";
        match self.string(item, key)?.to_ascii_lowercase().as_str() {
            "wang" => Ok(ThicknessRule::Wang),
            "free" => Ok(ThicknessRule::Free),
            other => Err(self.err(
                item,
                key,
                format!("`{other}` is not a thickness rule: use \"wang\" or \"free\""),
            )),
        }
    }

    /// `[substrate] friction`, in the friction range.
    fn friction(&self, table: &toml::Spanned<RawSubstrate>) -> Result<f64, ProblemError> {
        let key = "substrate.friction";
        let item = table
            .get_ref()
            .friction
            .as_ref()
            .ok_or_else(|| self.missing(table, key, "the Coulomb friction coefficient"))?;
        let friction = self.quantity(item, key, Dimension::DIMENSIONLESS)?;
        limits::friction(key, friction).map_err(|e| self.err(item, key, e.message()))?;
        Ok(friction)
    }

    /// A body mass fixed in `[robot]` may not have a range in `[bounds]` too.
    fn body_mass_once(
        &self,
        bounds: Option<&toml::Spanned<RawVariables>>,
        robot: &RawRobot,
    ) -> Result<(), ProblemError> {
        if let (Some(b), Some(fixed)) = (bounds, &robot.body_mass)
            && let Some(range) = &b.get_ref().body_mass
        {
            let line = Location::of_offset(self.source, fixed.span().start).line;
            return Err(self.err(
                range,
                "bounds.body_mass",
                format!("body_mass is fixed in [robot] (line {line}); give it in one place only"),
            ));
        }
        Ok(())
    }
}

/// A TOML document `source` that does not have the shape of its struct (an unknown key, a
/// table where a value goes): the error at its key and line.
pub(super) fn shape_error(source: &str, e: &toml::de::Error) -> ProblemError {
    let span = e.span().unwrap_or(0..0);
    let key = key_at(source, span.start);
    ProblemError::at(source, span, key, e.message().trim().to_string())
}

/// A top-level table the file must have; its error points at the file's `end`.
fn required<T>(table: Option<T>, name: &str, end: Location) -> Result<T, ProblemError> {
    table.ok_or_else(|| {
        ProblemError::missing_table(end, name, format!("the [{name}] table is missing"))
    })
}

#[cfg(test)]
mod tests {
    use crate::problem::Problem;

    fn with_piezo(piezo: &str, constraints: &str) -> String {
        format!(
            "[materials]\npiezo = {piezo}\nmetal = \"brass\"\n[robot]\n[substrate]\nfriction = 0.3\n\
             [constraints]\n{constraints}\n"
        )
    }

    const INLINE: &str =
        "{ youngs_modulus = \"61 GPa\", density = \"7750 kg/m^3\", d31 = \"-171 pm/V\"";

    /// Whether the piezo's own limit is `expected` V/m (to a micro-volt per metre).
    fn own_limit_is(p: &Problem, expected: f64) -> bool {
        p.model
            .piezo
            .max_field
            .is_some_and(|f| (f - expected).abs() < 1e-6)
    }

    #[test]
    fn an_inline_piezo_may_leave_its_field_limit_to_the_constraints() {
        // 0.4 V/um = 0.4e6 V/m; the piezo itself has none
        let text = with_piezo(&format!("{INLINE} }}"), "max_field = \"0.4 V/um\"");
        let p = Problem::from_toml(&text, "t").expect("valid");
        assert_eq!(p.model.piezo.max_field, None);
        assert!((p.constraints.max_field - 0.4e6).abs() < 1e-6);
        assert!(p.constraints.max_field_given);
    }

    #[test]
    fn an_inline_piezo_limit_is_the_default_and_none_at_all_is_an_error() {
        let text = with_piezo(&format!("{INLINE}, max_field = \"0.5 V/um\" }}"), "");
        let p = Problem::from_toml(&text, "t").expect("valid");
        // 0.5 V/um = 0.5e6 V/m, in both the piezo and the constraint it sets
        assert!(own_limit_is(&p, 0.5e6));
        assert!((p.constraints.max_field - 0.5e6).abs() < 1e-6);
        assert!(!p.constraints.max_field_given);
        let e = Problem::from_toml(&with_piezo(&format!("{INLINE} }}"), ""), "t")
            .expect_err("no limit anywhere");
        assert_eq!(e.key, "constraints.max_field");
        // the [constraints] header is on line 7 of the file
        assert_eq!(e.location.map(|l| l.line), Some(7));
    }

    /// A missing table's error points at the file's last line with text, where it would
    /// be added: line 5 of this file (the blank lines after it do not count).
    #[test]
    fn a_missing_table_is_placed_at_the_files_last_line() {
        let text = "[materials]\npiezo = \"PZT-5A\"\nmetal = \"brass\"\n[robot]\nlegs = 2\n\n\n";
        let e = Problem::from_toml(text, "t").expect_err("no [substrate]");
        assert_eq!(e.key, "substrate");
        assert_eq!(e.location.map(|l| (l.line, l.column)), Some((5, 1)));
        let p = Problem::from_toml(&format!("{text}[substrate]\nfriction = 0.3\n"), "t")
            .expect("valid");
        let e = p.require_bounds().expect_err("no [bounds]");
        assert_eq!(e.location.map(|l| l.line), Some(9));
    }

    #[test]
    fn the_library_piezo_keeps_its_own_limit() {
        // docs: PZT-5A's bipolar limit is 0.5 V/um (materials.rs)
        let p = Problem::from_toml(&with_piezo("\"PZT-5A\"", ""), "t").expect("valid");
        assert!(own_limit_is(&p, 0.5e6));
        assert!((p.constraints.max_field - 0.5e6).abs() < 1e-6);
    }
}
