//! What the random-problem tests share: a problem file from drawn parameters.

const PIEZOS: [&str; 4] = ["PZT-5A", "PZT-5H", "PZT-4", "PZT-8"];
const METALS: [&str; 7] = [
    "brass",
    "stainless-steel",
    "aluminium",
    "copper",
    "beryllium-copper",
    "titanium",
    "Ti-6Al-4V",
];

#[allow(clippy::too_many_arguments)]
pub fn problem_text(
    piezo: usize,
    metal: usize,
    legs: u32,
    body_g: f64,
    mu: f64,
    free: bool,
    hp: (f64, f64),
    l: (f64, f64),
    v_max: f64,
    f_max: f64,
    margin: f64,
    ratio: Option<f64>,
    tip: Option<f64>,
) -> String {
    let mut s = format!(
        "[materials]\npiezo = \"{}\"\nmetal = \"{}\"\n[robot]\nlegs = {legs}\nbody_mass = \"{body_g} g\"\nthickness_rule = \"{}\"\n[substrate]\nfriction = {mu}\n[bounds]\npiezo_thickness = [\"{} um\", \"{} um\"]\nleg_length = [\"{} mm\", \"{} mm\"]\nleg_width = [\"0.5 mm\", \"4 mm\"]\nvoltage = [\"5 V\", \"{v_max} V\"]\nfrequency = [\"10 Hz\", \"{f_max} Hz\"]\n",
        PIEZOS[piezo],
        METALS[metal],
        if free { "free" } else { "wang" },
        hp.0,
        hp.1,
        l.0,
        l.1
    );
    if free {
        s.push_str("metal_thickness = [\"20 um\", \"600 um\"]\n");
    }
    s.push_str(&format!("[constraints]\nfriction_margin = {margin}\n"));
    if let Some(r) = ratio {
        s.push_str(&format!("max_frequency_ratio = {r}\n"));
    }
    if let Some(t) = tip {
        s.push_str(&format!("max_tip_deflection = {t}\n"));
    }
    s
}
