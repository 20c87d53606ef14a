//! `materials`, `evaluate` and `paper`.

use std::path::Path;

use anyhow::Context;
use serde_json::json;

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
        emit(&json_text(&json!({
            "version": env!("CARGO_PKG_VERSION"), "piezos": piezos, "metals": metals
        })));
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
        "  {:<18} {:>8} {:>8}  {}\n",
        "name", "E GPa", "kg/m^3", "source"
    ));
    for m in &metals {
        s.push_str(&format!(
            "  {:<18} {:>8.1} {:>8.0}  {}\n",
            m.name,
            m.youngs_modulus / 1e9,
            m.density,
            m.source
        ));
    }
    emit(&s);
    Ok(EXIT_OK)
}

pub fn evaluate(
    path: &Path,
    design_json: Option<&Path>,
    as_json: bool,
    strict: bool,
    validate: Option<&SimArgs>,
) -> Result<u8, Failure> {
    let problem = load(path)?;
    let design = &chosen_design(&problem, path, design_json)?;
    let e = Evaluation::new(&problem, design);
    let mut json = stamped(&problem, path, report::evaluation_json(&e));
    let mut text = report::evaluation_table(&e, &format!("{} ({})", problem.name, path.display()));
    let mut walks = true;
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
    }
    emit(&if as_json { json_text(&json) } else { text });
    Ok(if strict && (!e.feasible() || !walks) {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    })
}

pub fn paper(out: &Path, format: &str, points: usize) -> Result<u8, Failure> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let fig3 = paper::figure3(points)
        .into_iter()
        .map(|(z, y)| record([z, y]))
        .collect();
    save_csv(&out.join("fig3.csv"), ["zeta", "alpha_f_mu_max"], fig3)?;
    let fig4 = paper::figure4(points);
    let mut header = vec!["zeta".to_string()];
    header.extend(
        fig4.iter()
            .map(|(am, _)| format!("v_over_theta_at_alpha_f_mu_{am:.4}")),
    );
    let rows = (0..points)
        .map(|i| {
            record(std::iter::once(fig4[0].1[i].0).chain(fig4.iter().map(|(_, pts)| pts[i].1)))
        })
        .collect();
    save_csv(&out.join("fig4.csv"), header, rows)?;
    plot::save(
        &out.join(format!("fig3.{format}")),
        &[paper::figure3_chart(points)],
    )?;
    plot::save(
        &out.join(format!("fig4.{format}")),
        &[paper::figure4_chart(points)],
    )?;
    emit(&format!(
        "wrote {0}/fig3.csv, {0}/fig4.csv, {0}/fig3.{1}, {0}/fig4.{1}\n",
        out.display(),
        format
    ));
    Ok(EXIT_OK)
}
