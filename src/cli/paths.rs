//! Output paths checked before the work that fills them: the ending each kind of file
//! takes, and a folder that exists and can be written, so that a bad path fails at once
//! (exit 2) instead of after the run, and nothing is written.

use std::path::Path;

use stickslip::report;

use super::Failure;
use super::args::Outputs;

/// What an output file's name must end in.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Ending {
    /// A plot: `.svg` or `.png`.
    Plot,
    /// `optimize --out`: `.toml` (the problem with its optimum) or `.json`.
    Answer,
    /// Any name (CSV files).
    Any,
}

impl Ending {
    /// The extensions allowed, lowercase; empty for any.
    fn extensions(self) -> &'static [&'static str] {
        match self {
            Ending::Plot => &["svg", "png"],
            Ending::Answer => &["toml", "json"],
            Ending::Any => &[],
        }
    }

    /// Whether `path`'s extension is one of those allowed (any case).
    pub fn allows(self, path: &Path) -> bool {
        let allowed = self.extensions();
        allowed.is_empty()
            || path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| allowed.iter().any(|a| e.eq_ignore_ascii_case(a)))
    }

    /// The rule, as an error says it.
    fn rule(self) -> String {
        let dotted: Vec<String> = self.extensions().iter().map(|e| format!(".{e}")).collect();
        format!("must end in {}", dotted.join(" or "))
    }
}

/// Fails (exit 2) unless the file `path`, given with `flag`, ends as `ending` says, is no
/// folder, and a file could be written beside it now.
pub fn output(flag: &str, path: &Path, ending: Ending) -> Result<(), Failure> {
    let bad = |why: String| Failure::input(anyhow::anyhow!("{flag} {}: {why}", path.display()));
    if !ending.allows(path) {
        return Err(bad(ending.rule()));
    }
    let dir = folder_of(path);
    if !dir.is_dir() {
        return Err(bad(format!("no folder {}", dir.display())));
    }
    report::check_writable(path).map_err(|e| bad(format!("cannot write: {e}")))
}

/// Fails (exit 2) unless the folder `dir`, given with `flag`, could be written into now,
/// or created (the nearest folder above it that exists can be written into).
pub fn folder(flag: &str, dir: &Path) -> Result<(), Failure> {
    let bad = |why: String| Failure::input(anyhow::anyhow!("{flag} {}: {why}", dir.display()));
    let existing = dir
        .ancestors()
        .map(|a| {
            if a.as_os_str().is_empty() {
                Path::new(".")
            } else {
                a
            }
        })
        .find(|a| a.exists())
        .unwrap_or(Path::new("."));
    if existing == dir && !dir.is_dir() {
        return Err(bad("not a folder".into()));
    }
    if !existing.is_dir() {
        return Err(bad(format!("{} is not a folder", existing.display())));
    }
    // a probe file in the folder, made and removed at once
    report::check_writable(&existing.join("probe"))
        .map_err(|e| bad(format!("cannot write into {}: {e}", existing.display())))
}

/// A study's `--csv` and `--plot`.
pub fn outputs(out: &Outputs) -> Result<(), Failure> {
    if let Some(csv) = out.csv.as_deref() {
        output("--csv", csv, Ending::Any)?;
    }
    if let Some(plot) = out.plot.as_deref() {
        output("--plot", plot, Ending::Plot)?;
    }
    Ok(())
}

/// The folder a file is written into (`.` for a bare name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endings_allow_their_extensions_in_any_case() {
        assert!(Ending::Plot.allows(Path::new("a/f.SVG")));
        assert!(Ending::Plot.allows(Path::new("f.png")));
        assert!(!Ending::Plot.allows(Path::new("f.pdf")));
        assert!(!Ending::Plot.allows(Path::new("f")));
        assert!(Ending::Answer.allows(Path::new("o.Toml")));
        assert!(!Ending::Answer.allows(Path::new("o.txt")));
        assert!(Ending::Any.allows(Path::new("rows")));
        assert_eq!(Ending::Plot.rule(), "must end in .svg or .png");
    }

    #[test]
    fn a_bare_name_is_written_into_the_current_folder() {
        assert_eq!(folder_of(Path::new("f.png")), Path::new("."));
        assert_eq!(folder_of(Path::new("a/f.png")), Path::new("a"));
    }
}
