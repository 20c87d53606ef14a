//! The built-in library of piezo ceramics and leg metals, each number with its source.

use serde::Serialize;

/// A piezoelectric ceramic: the active layer of the unimorph leg.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Piezo {
    /// Name as written in problem files (`"PZT-5A"`), or `"inline"`.
    pub name: String,
    /// In-plane short-circuit Young's modulus `Y11E = 1/s11E`, Pa.
    pub youngs_modulus: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Piezoelectric strain coefficient `d31`, m/V (negative for PZT; the model uses `|d31|`).
    pub d31: f64,
    /// Largest drive field the ceramic tolerates under the bipolar sawtooth, V/m (every
    /// library ceramic has one; an inline table may leave it to `[constraints] max_field`).
    pub max_field: Option<f64>,
    /// Where the numbers come from.
    pub source: String,
}

/// A metal: the passive layer of the unimorph leg.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Metal {
    /// Name as written in problem files (`"brass"`), or `"inline"`.
    pub name: String,
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Where the numbers come from.
    pub source: String,
}

const ERTURK: &str = "Erturk & Inman, Piezoelectric Energy Harvesting (Wiley 2011), App. E";
const APC: &str = "APC International, physical and piezoelectric properties chart";
const HANDBOOK: &str = "engineering handbook tables (engineeronadisk)";
const SEASTROM: &str = "Seastrom machining supplier material tables";

/// One entry of the piezo table: name, Y11E (GPa), d31 (pm/V), density, max field (V/um),
/// source, and why the field limit is what it is.
struct PiezoRow(&'static str, f64, f64, f64, f64, &'static str);

/// The piezo ceramics. Field limits: the sawtooth is bipolar (-V0 to +V0), so the reverse
/// field must stay at a third to a half of the coercive field (0.8-1.2 kV/mm for soft PZT,
/// about twice that for hard PZT) or the ceramic depoles; docs/src/references.md, "Drive field".
const PIEZOS: [PiezoRow; 4] = [
    // s11E = 16.4 pm^2/N -> 61.0 GPa; d31 = -171 pm/V; 7750 kg/m^3 (Erturk & Inman).
    // 0.5 V/um: about half of a soft ceramic's ~1 kV/mm coercive field.
    PiezoRow("PZT-5A", 61.0, -171.0, 7750.0, 0.5, ERTURK),
    // s11E = 16.5 pm^2/N -> 60.6 GPa; d31 = -274 pm/V; 7500 kg/m^3 (Erturk & Inman).
    // 0.35 V/um: 5H is the softest grade (coercive ~0.8 kV/mm), so less than 5A.
    PiezoRow("PZT-5H", 60.6, -274.0, 7500.0, 0.35, ERTURK),
    // APC 840 (Navy I, PZT-4 type): 80 GPa, d31 = -125 pm/V, 7600 kg/m^3.
    // 1.0 V/um: hard ceramic, about twice the soft grades' tolerance.
    PiezoRow("PZT-4", 80.0, -125.0, 7600.0, 1.0, APC),
    // APC 880 (Navy III, PZT-8 type): 90 GPa, d31 = -95 pm/V, 7600 kg/m^3.
    // 1.0 V/um: hard ceramic, as PZT-4.
    PiezoRow("PZT-8", 90.0, -95.0, 7600.0, 1.0, APC),
];

/// The leg metals: name, Young's modulus (GPa), density (kg/m^3), source.
const METALS: [(&str, f64, f64, &str); 7] = [
    // 96-110 GPa, 100 typical; 8400-8600 kg/m^3, 8500 taken as the middle.
    ("brass", 100.0, 8500.0, HANDBOOK),
    // 193 GPa (28e6 psi), 7900 kg/m^3 (300 series).
    ("stainless-steel", 193.0, 7900.0, SEASTROM),
    // 6061-T6: 69-70 GPa, 69 taken; 2700 kg/m^3.
    ("aluminium", 69.0, 2700.0, HANDBOOK),
    // 110-120 GPa, 115 taken as the middle; 8900 kg/m^3.
    ("copper", 115.0, 8900.0, HANDBOOK),
    // 131 GPa (19e6 psi), 8260 kg/m^3.
    ("beryllium-copper", 131.0, 8260.0, SEASTROM),
    // commercially pure: 103 GPa (14.9e6 psi), 4500 kg/m^3.
    ("titanium", 103.0, 4500.0, SEASTROM),
    // Ti-6Al-4V: 114 GPa (16.5e6 psi), 4430 kg/m^3.
    ("Ti-6Al-4V", 114.0, 4430.0, SEASTROM),
];

/// Other spellings a user may type for a metal.
const METAL_ALIASES: [(&str, &str); 6] = [
    ("stainless steel", "stainless-steel"),
    ("steel", "stainless-steel"),
    ("aluminum", "aluminium"),
    ("beryllium copper", "beryllium-copper"),
    ("BeCu", "beryllium-copper"),
    ("Ti64", "Ti-6Al-4V"),
];

fn piezo_from_row(r: &PiezoRow) -> Piezo {
    Piezo {
        name: r.0.to_string(),
        youngs_modulus: r.1 * 1e9,
        d31: r.2 * 1e-12,
        density: r.3,
        max_field: Some(r.4 * 1e6),
        source: r.5.to_string(),
    }
}

/// Every built-in piezo ceramic.
pub fn piezos() -> Vec<Piezo> {
    PIEZOS.iter().map(piezo_from_row).collect()
}

/// Every built-in leg metal.
pub fn metals() -> Vec<Metal> {
    METALS
        .iter()
        .map(|&(name, e, rho, src)| Metal {
            name: name.to_string(),
            youngs_modulus: e * 1e9,
            density: rho,
            source: src.to_string(),
        })
        .collect()
}

/// A name as lookups compare it: letters and digits only, lowercase.
fn normal(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_alphanumeric())
        .collect::<String>()
        .to_lowercase()
}

fn same(a: &str, b: &str) -> bool {
    normal(a) == normal(b)
}

/// The name of `known` nearest to the unknown `name` by edit distance (ignoring case, spaces
/// and dashes, as lookups do), if near enough to be a slip: at most two edits, or a third
/// of the name's length.
pub fn nearest<'a>(name: &str, known: &'a [String]) -> Option<&'a str> {
    let wanted = normal(name);
    let most = 2.max(wanted.chars().count() / 3);
    known
        .iter()
        .map(|k| (strsim::levenshtein(&wanted, &normal(k)), k))
        .filter(|(d, _)| *d <= most)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k.as_str())
}

/// `, did you mean `X`?` for an unknown `name` near one of `known`; empty otherwise.
pub fn did_you_mean(name: &str, known: &[String]) -> String {
    nearest(name, known).map_or_else(String::new, |k| format!("; did you mean `{k}`?"))
}

/// A built-in piezo by name (case, spaces and dashes do not matter: `pzt5a` is `PZT-5A`).
pub fn piezo(name: &str) -> Option<Piezo> {
    PIEZOS.iter().find(|r| same(r.0, name)).map(piezo_from_row)
}

/// The aliases a metal's name is also accepted under (names match ignoring case, spaces
/// and dashes besides).
pub fn metal_aliases(name: &str) -> Vec<&'static str> {
    METAL_ALIASES
        .iter()
        .filter(|(_, canonical)| same(canonical, name))
        .map(|(alias, _)| *alias)
        .collect()
}

/// A built-in metal by name or alias (`aluminum`, `steel`, `BeCu`).
pub fn metal(name: &str) -> Option<Metal> {
    let canonical = METAL_ALIASES
        .iter()
        .find(|(alias, _)| same(alias, name))
        .map_or(name, |(_, c)| c);
    metals().into_iter().find(|m| same(&m.name, canonical))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookups_ignore_case_and_dashes() {
        let p = piezo("pzt5a").expect("PZT-5A");
        assert_eq!(p.name, "PZT-5A");
        assert!((p.youngs_modulus - 61e9).abs() < 1.0);
        assert_eq!(metal("Aluminum").map(|m| m.name), Some("aluminium".into()));
        assert_eq!(
            metal("stainless steel").map(|m| m.name),
            Some("stainless-steel".into())
        );
        assert!(piezo("PZT-9").is_none());
        assert!(metal("unobtainium").is_none());
    }

    #[test]
    fn a_near_name_is_suggested_and_a_far_one_is_not() {
        let metals: Vec<String> = metals().into_iter().map(|m| m.name).collect();
        assert_eq!(nearest("bras", &metals), Some("brass"));
        assert_eq!(nearest("Titanum", &metals), Some("titanium"));
        assert_eq!(nearest("unobtainium", &metals), None);
        let piezos: Vec<String> = piezos().into_iter().map(|p| p.name).collect();
        assert_eq!(nearest("pzt 5aa", &piezos), Some("PZT-5A"));
        assert_eq!(did_you_mean("bras", &metals), "; did you mean `brass`?");
        assert_eq!(did_you_mean("wood", &metals), "");
        assert!(metal("unobtainium").is_none());
    }

    #[test]
    fn wang_thickness_ratios_match_references() {
        // docs/src/references.md: h_p/h_m = sqrt(E_m/E_p) on PZT-5A is about 1.07 on aluminium,
        // 1.28 on brass, 1.47 on beryllium copper, 1.78 on stainless steel.
        let p = piezo("PZT-5A").expect("PZT-5A");
        for (m, ratio) in [
            ("aluminium", 1.07),
            ("brass", 1.28),
            ("beryllium-copper", 1.47),
            ("stainless-steel", 1.78),
        ] {
            let e_m = metal(m).expect("metal").youngs_modulus;
            let r = (e_m / p.youngs_modulus).sqrt();
            // "about": docs/src/references.md rounds with 70 GPa aluminium; the library takes 69.
            assert!((r - ratio).abs() < 0.01, "{m}: {r}");
        }
    }
}
