//! An optimum handed on as a problem file: the input problem with `[design]` set to it, so
//! that `evaluate` and `simulate` take it as it is.

use crate::evaluate::DesignReport;
use crate::model::{ThicknessRule, Variable};
use crate::problem::{Problem, ProblemError};

use super::si;

/// The keys `[design]` accepts for `problem`: every variable but the metal thickness under
/// Wang's rule (the rule sets it) and a body mass fixed in `[robot]`.
pub fn design_keys(problem: &Problem) -> Vec<Variable> {
    Variable::ALL
        .into_iter()
        .filter(|&v| {
            let set_by_rule = v == Variable::MetalThickness
                && problem.model.thickness_rule == ThicknessRule::Wang;
            let fixed_in_robot = v == Variable::BodyMass && problem.body_mass.is_some();
            !(set_by_rule || fixed_in_robot)
        })
        .collect()
}

/// The `[design]` table of `design`: plain SI numbers in shortest round-trip form (each
/// reads back to the same `f64`), each with its value in units as a comment.
pub fn design_table(problem: &Problem, design: &DesignReport) -> String {
    let mut s = String::from("[design]\n");
    for v in design_keys(problem) {
        let x = design.get(v);
        s.push_str(&format!(
            "{} = {x:?}  # {}\n",
            v.key(),
            si(x, v.dimension().si_unit())
        ));
    }
    s
}

/// Whether a line opens a table (`[name]` or `[[name]]`, after indentation).
fn is_table_header(line: &str) -> bool {
    line.trim_start().starts_with('[')
}

/// `source` without its `[design]` table (the header line through the line before the next
/// table header).
fn without_design(source: &str) -> String {
    let mut out = String::new();
    let mut in_design = false;
    for line in source.split_inclusive('\n') {
        if is_table_header(line) {
            let name = line.trim_start().trim_start_matches('[');
            in_design = name.split(']').next().is_some_and(|n| n.trim() == "design");
        }
        if !in_design {
            out.push_str(line);
        }
    }
    out
}

/// The problem file `source` with its `[design]` replaced by `design`, under `header` (each
/// line of it a comment). The text is read back and must give exactly `design`; otherwise
/// (a `[design]` written as dotted keys or an inline table) it is an error, never a wrong
/// file.
pub fn problem_with_design(
    source: &str,
    problem: &Problem,
    design: &DesignReport,
    header: &str,
) -> Result<String, ProblemError> {
    let mut text: String = header.lines().map(|l| format!("# {l}\n")).collect();
    let body = without_design(source);
    text.push_str(body.trim_end());
    text.push_str("\n\n");
    text.push_str(&design_table(problem, design));
    let back = Problem::from_toml(&text, &problem.name)?;
    let same = back.design.is_some_and(|d| {
        design_keys(problem)
            .into_iter()
            .all(|v| d.get(v) == design.get(v))
    });
    if same {
        Ok(text)
    } else {
        Err(ProblemError::nowhere(
            "design",
            "the file's [design] could not be replaced (write it as a [design] table)",
        ))
    }
}

/// Today's date in UTC as `YYYY-MM-DD` (the civil calendar from days since 1970, after
/// H. Hinnant's `civil_from_days`).
pub fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    civil_date((secs / 86_400) as i64)
}

/// The date `days` after 1970-01-01.
fn civil_date(days: i64) -> String {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_design_table_is_replaced_and_the_rest_kept() {
        let source = "name = \"x\"\n[materials]\npiezo = \"PZT-5A\"\nmetal = \"brass\"\n\
                      [robot]\nbody_mass = \"1 g\"\n[substrate]\nfriction = 0.3 # floor\n\
                      [design]  # old\npiezo_thickness = \"1 mm\"\nleg_length = \"10 mm\"\n\
                      leg_width = \"2 mm\"\nvoltage = \"60 V\"\nfrequency = \"1 kHz\"\n\
                      [simulation]\nmodes = 2\n";
        let problem = Problem::from_toml(source, "x").expect("problem");
        let mut design = crate::evaluate::Evaluation::new(&problem, &problem.design.unwrap())
            .design
            .to_owned();
        design.leg_length = 0.1 + 0.2; // 0.30000000000000004: needs all 17 digits
        let text = problem_with_design(source, &problem, &design, "written\nby a test")
            .expect("rewritten");
        assert!(text.starts_with("# written\n# by a test\n"), "{text}");
        assert!(text.contains("friction = 0.3 # floor"), "{text}");
        assert!(!text.contains("# old"), "{text}");
        let table = text.split("[design]").nth(1).expect("a [design] table");
        assert!(!table.contains("body_mass"), "fixed in [robot]: {text}");
        let back = Problem::from_toml(&text, "x").expect("reads back");
        assert_eq!(back.simulation.modes, 2);
        assert_eq!(
            back.design.unwrap().leg_length.to_bits(),
            (0.1f64 + 0.2).to_bits()
        );
    }

    #[test]
    fn dates_of_the_civil_calendar() {
        // day counts by hand: 30 years of 365 days and 7 leap days give 2000-01-01 at 10957,
        // plus 31 + 29 days of January and leap February for 2000-03-01
        assert_eq!(civil_date(0), "1970-01-01");
        assert_eq!(civil_date(10_957), "2000-01-01");
        assert_eq!(civil_date(10_957 + 60), "2000-03-01");
        assert_eq!(civil_date(10_957 + 59), "2000-02-29");
        assert_eq!(today().len(), 10);
    }
}
