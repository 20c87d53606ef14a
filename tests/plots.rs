//! Figures through the binary: tick labels without useless decimals, units with µ and μ, the
//! paper style's sizes in millimetres and points, the simulation plot's displacement.

mod support;

use support::{arg, run, temp_dir, text};

/// The texts of an SVG's `<text>` elements (plotters writes each on its own line).
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut lines = svg.lines();
    while let Some(line) = lines.next() {
        if line.starts_with("<text") {
            out.extend(lines.next().map(str::to_string));
        }
    }
    out
}

/// An SVG the binary draws with `args` (which name the file as `OUT`).
fn svg_of(args: &[&str]) -> String {
    let dir = temp_dir();
    let out = dir.path().join("f.svg");
    let args: Vec<&str> = args
        .iter()
        .map(|a| if *a == "OUT" { arg(&out) } else { a })
        .collect();
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    std::fs::read_to_string(&out).expect("svg")
}

const FRONT: [&str; 8] = [
    "pareto",
    "problems/pzt5a_brass_quad.toml",
    "--points",
    "5",
    "--no-validate",
    "--quiet",
    "--plot",
    "OUT",
];

/// Ticks carry no decimals their axis does not need: the quad's front spans speeds of tens
/// of mm/s and tolerances 1 to 7, so every tick is a whole number (no `400.0` or `2.0`);
/// the labels write micro as `µ` and the friction coefficient as `μ`.
#[test]
fn ticks_are_plain_and_units_typeset() {
    let svg = svg_of(&FRONT);
    let all = texts(&svg);
    let numbers: Vec<&String> = all.iter().filter(|t| t.parse::<f64>().is_ok()).collect();
    assert!(numbers.len() >= 8, "{all:?}");
    assert!(numbers.iter().all(|t| !t.contains('.')), "{numbers:?}");
    assert!(all.iter().any(|t| t.starts_with("μ_max")), "{all:?}");
    assert!(all.iter().any(|t| t.contains(" µm")), "{all:?}");
    assert!(!all.iter().any(|t| t.contains(" um")), "{all:?}");
}

/// `--style paper`: no title, the size declared in millimetres (85 mm x 60 mm, drawn at 96
/// pixels an inch: 321 x 227), text at 7 pt (7/72 inch, 9.333 pixels at 96 an inch; the
/// SVG states the font's em).
#[test]
fn the_paper_style_is_in_millimetres_and_points_without_a_title() {
    let mut args = FRONT.to_vec();
    args.extend(["--style", "paper"]);
    let svg = svg_of(&args);
    assert!(
        svg.starts_with("<svg width=\"85mm\" height=\"60mm\" viewBox=\"0 0 321 227\""),
        "{}",
        &svg[..120]
    );
    assert!(
        !svg.contains("speed against roughness tolerance"),
        "a title"
    );
    assert!(svg.contains("font-size=\"9.333"), "7 pt text");
    // the screen style keeps its title and pixels
    let screen = svg_of(&FRONT);
    assert!(screen.starts_with("<svg width=\"900\" height=\"560\""));
    assert!(screen.contains("speed against roughness tolerance"));
}

/// A PNG in millimetres gets its pixels at `--dpi` (85 mm at 600 dpi: 85/25.4*600 = 2008
/// pixels; 60 mm: 1417), read from the IHDR chunk (bytes 16-23). Bad sizes and resolutions
/// are refused before any work.
#[test]
fn a_png_in_millimetres_has_its_pixels_at_the_resolution() {
    let dir = temp_dir();
    let png = dir.path().join("f.png");
    let mut args = FRONT.to_vec();
    args.pop();
    args.extend([
        arg(&png),
        "--style",
        "paper",
        "--size",
        "85mmx60mm",
        "--dpi",
        "600",
    ]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let bytes = std::fs::read(&png).expect("png");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    assert_eq!((be(16), be(20)), (2008, 1417));
    for (flag, value) in [
        ("--size", "85mmx60"),
        ("--size", "5mmx5mm"),
        ("--dpi", "10"),
    ] {
        let mut bad = FRONT.to_vec();
        bad.pop();
        bad.extend([arg(&png), flag, value]);
        let o = run(&bad);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {}", text(&o));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(flag),
            "{}",
            text(&o)
        );
    }
}

/// The simulation plot shows displacement from where the body was when the plotted periods
/// start, not absolute positions (the biped's body is some 770 µm from its start by then);
/// its friction panel's limits are named with μ.
#[test]
fn the_simulation_plot_shows_displacement() {
    let svg = svg_of(&[
        "simulate",
        "problems/pzt4_aluminium_biped.toml",
        "--last",
        "2",
        "--quiet",
        "--plot",
        "OUT",
    ]);
    let all = texts(&svg);
    assert!(
        all.iter()
            .any(|t| t.starts_with("displacement since ") && t.ends_with(" (µm)")),
        "{all:?}"
    );
    assert!(all.iter().any(|t| t.starts_with("+μ_s m g = ")), "{all:?}");
}
