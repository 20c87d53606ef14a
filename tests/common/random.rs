//! Random problems: a problem file from drawn parameters.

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

/// A drawn problem: its file's text, and the drawn values the tests look at again.
#[derive(Debug, Clone)]
pub struct Drawn {
    /// The problem file.
    pub text: String,
    /// The floor's friction coefficient.
    pub mu: f64,
    /// The upper end of the voltage bound, V.
    pub v_max: f64,
    /// The friction margin.
    pub margin: f64,
}

proptest::prop_compose! {
    /// Random problems over the materials, leg counts, bounds, constraints and both
    /// thickness rules.
    pub fn drawn_problem()(
        piezo in 0usize..4, metal in 0usize..7, legs in 1u32..7, body_g in 0.2f64..40.0, mu in 0.05f64..1.5,
        free in proptest::bool::ANY, hp_lo in 30.0f64..150.0, hp_span in 1.5f64..8.0, l_lo in 2.0f64..8.0, l_span in 1.2f64..4.0,
        v_max in 20.0f64..300.0, f_max in 200.0f64..20000.0, margin in 1.0f64..3.0,
        ratio in proptest::option::of(2.5f64..8.0), tip in proptest::option::of(0.005f64..0.1),
    ) -> Drawn {
        let text = problem_text(piezo, metal, legs, body_g, mu, free, (hp_lo, hp_lo * hp_span), (l_lo, l_lo * l_span), v_max, f_max, margin, ratio, tip);
        Drawn { text, mu, v_max, margin }
    }
}
