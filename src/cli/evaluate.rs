//! `materials`, `evaluate` and `paper`.

use std::path::Path;

use anyhow::Context;

use stickslip::evaluate::Evaluation;
use stickslip::materials;
use stickslip::paper;
use stickslip::report::{self, plot};

use super::common::*;
use super::{EXIT_CHECK_FAILED, EXIT_OK, Failure, SimArgs, emit};

pub fn materials(as_json: bool) -> Result<u8, Failure> {
    let piezos = materials::piezos();
    let metals = materials::metals();
    if as_json {
        emit(&json_text(&stickslip::front_end::materials_json()));
        return Ok(EXIT_OK);
    }
    let mut s = String::from("piezo ceramics\n");
    s.push_str(&format!(
        "  {:<10} {:>10} {:>8} {:>12} {:>10}  {}\n",
        "name", "Y11E GPa", "kg/m^3", "d31 pm/V", "max V/um", "source"
    ));
    for p in &piezos {
        s.push_str(&format!(
            "  {:<10} {:>10.1} {:>8.0} {:>12.0} {:>10.2}  {}\n",
            p.name,
            p.youngs_modulus / 1e9,
            p.density,
            p.d31 / 1e-12,
            p.max_field / 1e6,
            p.source
        ));
    }
    s.push_str("\nleg metals\n");
    s.push_str(&format!(
        "  {:<18} {:>8} {:>8}  {:<28} {}\n",
        "name", "E GPa", "kg/m^3", "also accepted as", "source"
    ));
    for m in &metals {
        s.push_str(&format!(
            "  {:<18} {:>8.1} {:>8.0}  {:<28} {}\n",
            m.name,
            m.youngs_modulus / 1e9,
            m.density,
            materials::metal_aliases(&m.name).join(", "),
            m.source
        ));
    }
    s.push_str(
        "\nnames match ignoring case, spaces and dashes (\"pzt5a\" is PZT-5A, \"Stainless Steel\" is stainless-steel)\n",
    );
    emit(&s);
    Ok(EXIT_OK)
}

pub fn evaluate(
    path: &Path,
    (design_json, csv): (Option<&Path>, Option<&Path>),
    as_json: bool,
    strict: bool,
    validate: Option<&SimArgs>,
) -> Result<u8, Failure> {
    let problem = load(path)?;
    let design = &chosen_design(&problem, path, design_json)?;
    let e = Evaluation::new(&problem, design);
    let json = stickslip::front_end::evaluation_json(&problem, &e);
    let mut json = stamped(&problem, path, json);
    let mut text = report::evaluation_table(&e, &format!("{} ({})", problem.name, path.display()));
    if let Some(b) = &problem.bounds {
        text.push_str(&report::bounds::bounds_table(b, &e.design));
    }
    let mut walks = true;
    let mut validation = None;
    if let Some(sim) = validate {
        let settings = simulation_settings(&problem, sim)?;
        let (v, _) =
            stickslip::verdict::validate(&problem, design, &settings).map_err(in_file(path))?;
        json["validation"] = report::walk::validation_json(&v);
        text.push_str(&format!(
            "\n{}\n",
            report::walk::validation_line(&v, e.performance.speed)
        ));
        if let Some(w) = report::walk::validation_warning(&v, "this design") {
            eprintln!("{w}");
            walks = false;
        }
        validation = Some(v);
    }
    if let Some(csv) = csv {
        let (mut header, mut cells) = report::evaluation_csv(&e);
        header.extend(VALIDATION_COLUMNS.map(String::from));
        cells.extend(validation_cells(validation.as_ref()));
        save_csv(csv, header, vec![cells])?;
    }
    emit(&if as_json { json_text(&json) } else { text });
    Ok(if strict && (!e.feasible() || !walks) {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    })
}

/// Where `paper` writes: a folder and the format, or a plot file's folder, its stem as a
/// prefix and its extension as the format.
fn paper_files(out: &Path, format: &str) -> (std::path::PathBuf, String, String) {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .filter(|e| e == "svg" || e == "png");
    match ext {
        Some(ext) => {
            let dir = out
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let stem = out
                .file_stem()
                .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
            (dir.to_path_buf(), format!("{stem}-"), ext)
        }
        None => (
            out.to_path_buf(),
            String::new(),
            format.to_ascii_lowercase(),
        ),
    }
}

pub fn paper(
    out: &Path,
    format: &str,
    points: usize,
    size: Option<(u32, u32)>,
) -> Result<u8, Failure> {
    let (dir, prefix, format) = paper_files(out, format);
    let file = |name: &str, ext: &str| dir.join(format!("{prefix}{name}.{ext}"));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let fig3 = paper::figure3(points)
        .into_iter()
        .map(|(z, y)| record([z, y]))
        .collect();
    save_csv(
        &file("fig3", "csv"),
        ["zeta [1]", "alpha_f_mu_max [1]"],
        fig3,
    )?;
    let fig4 = paper::figure4(points);
    let mut header = vec!["zeta [1]".to_string()];
    header.extend(
        fig4.iter()
            .map(|(am, _)| format!("v_over_theta_at_alpha_f_mu_{am:.4} [1]")),
    );
    let rows = (0..points)
        .map(|i| {
            record(std::iter::once(fig4[0].1[i].0).chain(fig4.iter().map(|(_, pts)| pts[i].1)))
        })
        .collect();
    save_csv(&file("fig4", "csv"), header, rows)?;
    plot::save_sized(
        &file("fig3", &format),
        &[paper::figure3_chart(points)],
        size,
    )?;
    plot::save_sized(
        &file("fig4", &format),
        &[paper::figure4_chart(points)],
        size,
    )?;
    let written: Vec<String> = [
        ("fig3", "csv"),
        ("fig4", "csv"),
        ("fig3", &format),
        ("fig4", &format),
    ]
    .iter()
    .map(|(n, e)| file(n, e).display().to_string())
    .collect();
    emit(&format!("wrote {}\n", written.join(", ")));
    Ok(EXIT_OK)
}
