//! `materials`: the library's piezo ceramics and leg metals, with their sources.

use crate::materials::{self, metal_aliases};

/// The table of `materials`.
pub fn materials_table() -> String {
    let mut s = String::from("piezo ceramics\n");
    s.push_str(&format!(
        "  {:<10} {:>10} {:>8} {:>12} {:>10}  {}\n",
        "name", "Y11E GPa", "kg/m^3", "d31 pm/V", "max V/um", "source"
    ));
    for p in &materials::piezos() {
        s.push_str(&format!(
            "  {:<10} {:>10.1} {:>8.0} {:>12.0} {:>10}  {}\n",
            p.name,
            p.youngs_modulus / 1e9,
            p.density,
            p.d31 / 1e-12,
            p.max_field
                .map_or_else(|| "-".into(), |f| format!("{:.2}", f / 1e6)),
            p.source
        ));
    }
    s.push_str("\nleg metals\n");
    s.push_str(&format!(
        "  {:<18} {:>8} {:>8}  {:<28} {}\n",
        "name", "E GPa", "kg/m^3", "also accepted as", "source"
    ));
    for m in &materials::metals() {
        s.push_str(&format!(
            "  {:<18} {:>8.1} {:>8.0}  {:<28} {}\n",
            m.name,
            m.youngs_modulus / 1e9,
            m.density,
            metal_aliases(&m.name).join(", "),
            m.source
        ));
    }
    s.push_str(
        "\nnames match ignoring case, spaces and dashes (\"pzt5a\" is PZT-5A, \"Stainless Steel\" is stainless-steel)\n",
    );
    s
}
