//! `materials`, `evaluate` and `paper`.

use std::path::Path;

use anyhow::Context;

use stickslip::document::EvaluateDocument;
use stickslip::evaluate::Evaluation;
use stickslip::paper;
use stickslip::report::evaluation::{Verdicted, verdicted_columns};
use stickslip::report::search::ValidationDocument;
use stickslip::report::{self, plot};

use super::args::{EvaluateArgs, MaterialsArgs, PaperArgs, PlotFormat};
use super::common::*;
use super::paths::{self, Ending};
use super::{EXIT_CHECK_FAILED, EXIT_OK, Failure, emit};

pub fn materials(a: &MaterialsArgs) -> Result<u8, Failure> {
    emit(&if a.json {
        json_text(&stickslip::document::MaterialsDocument::new())
    } else {
        report::materials::materials_table()
    });
    Ok(EXIT_OK)
}

pub fn evaluate(a: &EvaluateArgs) -> Result<u8, Failure> {
    let path = &a.problem;
    if a.model.is_some() {
        return Err(Failure::input(anyhow::anyhow!(
            "evaluate has no --model: it reports both models; \
             --model is taken by optimize, pareto, rank, sweep, check"
        )));
    }
    if let Some(csv) = a.csv.as_deref() {
        paths::output("--csv", csv, Ending::Any)?;
    }
    let problem = load(path)?;
    let design = &chosen_design(&problem, path, a.design.as_deref())?;
    let e = Evaluation::new(&problem, design);
    let mut json = stamped(&problem, path, EvaluateDocument::new(&problem, &e));
    let mut text = report::evaluation_table(&e, &format!("{} ({})", problem.name, path.display()));
    if let Some(b) = &problem.bounds {
        text.push_str(&report::bounds::bounds_table(b, &e.design));
    }
    let mut walks = true;
    let mut validation = None;
    if !a.no_verdict {
        let settings = simulation_settings(&problem, &a.sim)?;
        let v = match stickslip::verdict::judge(&problem, design, &settings) {
            Ok((v, _)) => v,
            Err(error) => {
                // the formula's figures stand without the simulation: shown, then its error
                if let Some(csv) = a.csv.as_deref() {
                    let row: Verdicted = (e.clone(), None);
                    save_table(csv, &verdicted_columns(&row.0), [&row])?;
                }
                emit(&if a.json { json_text(&json) } else { text });
                return Err(in_file(path)(format!("no simulation verdict: {error}")));
            }
        };
        json.document.validation = Some(ValidationDocument::of(&v));
        text.push_str(&format!(
            "\n{}\n",
            report::search::validation_line(&v, e.performance.speed)
        ));
        if let Some(w) = report::search::validation_warning(&v, "this design") {
            eprintln!("{w}");
            walks = false;
        }
        validation = Some(v);
        if let Some(tol) = tolerances(&problem, a.samples)? {
            let r = robustness_of(path, &problem, design, &settings, (&tol, a.threads))?;
            text.push_str(&report::robustness::robustness_table(&r));
            json.document.robustness = Some(r);
        }
    }
    let strict_fail = a.strict && (!e.feasible() || !walks);
    if let Some(csv) = a.csv.as_deref() {
        let row: Verdicted = (e, validation);
        save_table(csv, &verdicted_columns(&row.0), [&row])?;
    }
    emit(&if a.json { json_text(&json) } else { text });
    Ok(if strict_fail {
        EXIT_CHECK_FAILED
    } else {
        EXIT_OK
    })
}

/// Where `paper` writes: a folder and the format, or a plot file's folder, its stem as a
/// prefix and its extension as the format.
fn paper_files(out: &Path, format: PlotFormat) -> (std::path::PathBuf, String, String) {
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
        None => (out.to_path_buf(), String::new(), format.extension().into()),
    }
}

/// `paper --out` checked before the work: a plot file's folder, or the folder itself, can
/// be written into or created; a name with an extension other than a plot's is neither.
fn check_paper_out(out: &Path, format: PlotFormat) -> Result<(), Failure> {
    if !Ending::Plot.allows(out) && out.extension().is_some() && !out.is_dir() {
        return Err(Failure::input(anyhow::anyhow!(
            "--out {}: a plot file must end in .svg or .png; a folder to create takes no extension",
            out.display()
        )));
    }
    paths::folder("--out", &paper_files(out, format).0)
}

pub fn paper(a: &PaperArgs) -> Result<u8, Failure> {
    check_paper_out(&a.out, a.format)?;
    let (dir, prefix, format) = paper_files(&a.out, a.format);
    let points = a.points as usize;
    let file = |name: &str, ext: &str| dir.join(format!("{prefix}{name}.{ext}"));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let fig3 = paper::figure3(points);
    save_table(&file("fig3", "csv"), &paper::figure3_columns(), &fig3)?;
    let fig4 = paper::figure4_rows(points);
    save_table(&file("fig4", "csv"), &paper::figure4_columns(), &fig4)?;
    let charts = [
        ("fig3", paper::figure3_chart(points)),
        ("fig4", paper::figure4_chart(points)),
    ];
    for (name, chart) in charts {
        plot::save_page(&file(name, &format), &[chart], &a.look.page())?;
    }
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
