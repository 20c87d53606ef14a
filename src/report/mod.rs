//! Reports: readable tables, JSON, CSV and plots, and files written atomically.

pub mod bounds;
pub mod handoff;
pub mod optimum;
pub mod plot;
pub mod study;
pub mod walk;

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde_json::{Value, json};

use crate::constraints::ConstraintValue;
use crate::evaluate::Evaluation;

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed to disk,
/// then renamed over the target, so an interrupted run leaves the old file whole.
///
/// The file gets the mode a plain [`File::create`] would give it: an existing target keeps
/// its permissions, a new one gets `0o666` less the umask (0644 under umask 022). An error
/// names no temporary file, so the caller can name `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut staged = Staged::beside(path)?;
    staged.file.write_all(bytes)?;
    staged.commit(path)
}

/// A temporary file beside a target, to be renamed over it by [`Staged::commit`]; removed
/// when dropped uncommitted.
pub(crate) struct Staged {
    path: PathBuf,
    file: File,
    committed: bool,
}

impl Staged {
    /// Creates a new, empty file with a unique hidden name (ending in the target's
    /// extension) in the target's folder, with the target's permissions if it exists and
    /// otherwise those a new file gets from the umask.
    pub(crate) fn beside(target: &Path) -> io::Result<Staged> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut options = OpenOptions::new();
        options.write(true).create_new(true);
        // The kernel applies the umask to the mode, as for any new file (`File::create`
        // asks for the same 0o666). Without this the file would be 0600.
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o666);
        let mut collisions = 0;
        let (path, file) = loop {
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let mut name = OsString::from(format!(".stickslip-{}-{n}.tmp", std::process::id()));
            if let Some(ext) = target.extension() {
                name.push(".");
                name.push(ext);
            }
            let path = dir.join(name);
            match options.open(&path) {
                Ok(file) => break (path, file),
                // left over by an earlier process with the same id
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && collisions < 100 => {
                    collisions += 1;
                }
                Err(e) => return Err(e),
            }
        };
        let staged = Staged {
            path,
            file,
            committed: false,
        };
        #[cfg(unix)]
        if let Ok(meta) = fs::metadata(target)
            && meta.is_file()
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = meta.permissions().mode() & 0o777;
            // Best effort, as on file systems without modes, where the rename still works.
            let _ = staged
                .file
                .set_permissions(fs::Permissions::from_mode(mode));
        }
        Ok(staged)
    }

    /// The temporary file's path, for writers that open a file by name.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file to disk and renames it over `target`.
    pub(crate) fn commit(mut self, target: &Path) -> io::Result<()> {
        self.file.sync_all()?;
        fs::rename(&self.path, target)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// A number with an SI prefix: `si(1.27e-4, "m")` is `"127 um"`.
pub fn si(value: f64, unit: &str) -> String {
    si_digits(value, unit, 4)
}

/// Decimals that show `x` to `significant` digits (one fewer where rounding reaches the
/// next power of ten: 99.996 to four digits is `100.0`).
fn decimals(x: f64, significant: usize) -> usize {
    let magnitude = x.abs().log10().floor() as i64;
    let d = (significant as i64 - 1 - magnitude).max(0) as usize;
    let rounded: f64 = format!("{:.d$}", x.abs()).parse().unwrap_or(x.abs());
    if d > 0 && rounded >= 10f64.powi(magnitude as i32 + 1) {
        d - 1
    } else {
        d
    }
}

/// [`si`] to `significant` digits.
pub fn si_digits(value: f64, unit: &str, significant: usize) -> String {
    if !value.is_finite() {
        return format!("{value} {unit}");
    }
    if value == 0.0 {
        return format!("0 {unit}");
    }
    // kilograms are shown in grams and milligrams.
    let (value, unit) = if unit == "kg" {
        (value * 1e3, "g")
    } else {
        (value, unit)
    };
    const PREFIXES: [(f64, &str); 9] = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "u"),
        (1e-9, "n"),
        (1e-12, "p"),
        (1e-15, "f"),
    ];
    let mag = value.abs();
    let (scale, p) = PREFIXES
        .iter()
        .copied()
        .find(|(s, _)| mag >= *s * 0.9995)
        .unwrap_or((1e-15, "f"));
    let x = value / scale;
    let digits = decimals(x, significant);
    format!("{x:.digits$} {p}{unit}")
}

/// A value in the unit of its constraint, readable; a violated constraint's to as many
/// digits as show the violation (up to 15).
fn constraint_number(c: &ConstraintValue, x: f64) -> String {
    let significant = if c.satisfied {
        4
    } else {
        (2.0 - c.slack.abs().log10().floor()).clamp(4.0, 15.0) as usize
    };
    match c.kind.unit() {
        "1" if c.satisfied => format!("{x:.4}"),
        "1" => format!("{x:.*}", decimals(x, significant).max(4)),
        u => si_digits(x, u, significant),
    }
}

/// The text table of `evaluate`.
pub fn evaluation_table(e: &Evaluation, title: &str) -> String {
    let d = &e.design;
    let p = &e.performance;
    let mut s = String::new();
    s.push_str(&format!("{title}\n\ndesign\n"));
    let rows = [
        ("piezo thickness h_p", si(d.piezo_thickness, "m")),
        ("metal thickness h_m", si(d.metal_thickness, "m")),
        ("leg length L", si(d.leg_length, "m")),
        ("leg width b", si(d.leg_width, "m")),
        ("body mass m_b", si(d.body_mass, "kg")),
        ("voltage V0", si(d.voltage, "V")),
        ("frequency f", si(d.frequency, "Hz")),
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<28} {v:>14}\n"));
    }
    s.push_str("\nperformance\n");
    let motion = if p.net_motion {
        "yes".to_string()
    } else {
        "no (mu >= mu_max: the robot oscillates in place)".to_string()
    };
    let rows = [
        ("average speed v", si(p.speed, "m/s")),
        ("step length d", si(p.step_length, "m")),
        ("mu_max", format!("{:.6}", p.mu_max)),
        ("net motion", motion),
        ("natural frequency f0", si(p.natural_frequency, "Hz")),
        ("f/f0", format!("{:.4}", p.frequency_ratio)),
        ("zeta = m_leg/m", format!("{:.6}", p.zeta)),
        ("alpha_F", format!("{:.6}", p.alpha_f)),
        ("theta", si(p.theta, "m/s")),
        ("tip deflection at V0", si(p.tip_deflection, "m")),
        (
            "tip deflection at T/2",
            si(p.tip_deflection_half_period, "m"),
        ),
        ("electric field V0/h_p", si(p.electric_field, "V/m")),
        ("leg mass (all legs)", si(p.leg_mass, "kg")),
        ("total mass m", si(p.total_mass, "kg")),
    ];
    for (k, v) in rows {
        s.push_str(&format!("  {k:<28} {v:>14}\n"));
    }
    s.push_str("\nconstraints\n");
    s.push_str(&format!(
        "  {:<22} {:>14} {:>3} {:>14}  {}\n",
        "name", "value", "", "limit", "status"
    ));
    for c in &e.constraints {
        let op = if c.kind.sense() == crate::constraints::Sense::Lower {
            ">="
        } else {
            "<="
        };
        let status = if c.satisfied {
            "ok".to_string()
        } else {
            format!("VIOLATED by {:.2e} of the limit", c.slack.abs())
        };
        s.push_str(&format!(
            "  {:<22} {:>14} {:>3} {:>14}  {}\n",
            c.kind.name(),
            constraint_number(c, c.value),
            op,
            constraint_number(c, c.limit),
            status
        ));
    }
    s
}

/// One constraint as JSON: `name, value, limit, satisfied` and its slack.
pub fn constraint_json(c: &ConstraintValue) -> Value {
    json!({
        "name": c.kind.name(),
        "value": c.value,
        "limit": c.limit,
        "satisfied": c.satisfied,
        "slack": c.slack,
        "unit": c.kind.unit(),
    })
}

/// `evaluate --json`: `{"design", "performance", "constraints"}` in SI units.
pub fn evaluation_json(e: &Evaluation) -> Value {
    json!({
        "design": e.design,
        "performance": e.performance,
        "constraints": e.constraints.iter().map(constraint_json).collect::<Vec<_>>(),
    })
}

/// One design's CSV columns (`name [unit]`, SI) and cells: the design, the formula's
/// figures, and each constraint's value, limit and whether it is met.
pub fn evaluation_csv(e: &Evaluation) -> (Vec<String>, Vec<String>) {
    let (d, p) = (&e.design, &e.performance);
    let columns: [(&str, &str, f64); 20] = [
        ("piezo_thickness", "m", d.piezo_thickness),
        ("metal_thickness", "m", d.metal_thickness),
        ("leg_length", "m", d.leg_length),
        ("leg_width", "m", d.leg_width),
        ("body_mass", "kg", d.body_mass),
        ("voltage", "V", d.voltage),
        ("frequency", "Hz", d.frequency),
        ("speed", "m/s", p.speed),
        ("step_length", "m", p.step_length),
        ("mu_max", "1", p.mu_max),
        ("natural_frequency", "Hz", p.natural_frequency),
        ("frequency_ratio", "1", p.frequency_ratio),
        ("zeta", "1", p.zeta),
        ("alpha_f", "1", p.alpha_f),
        ("theta", "m/s", p.theta),
        ("tip_deflection", "m", p.tip_deflection),
        (
            "tip_deflection_half_period",
            "m",
            p.tip_deflection_half_period,
        ),
        ("total_mass", "kg", p.total_mass),
        ("leg_mass", "kg", p.leg_mass),
        ("electric_field", "V/m", p.electric_field),
    ];
    let mut header: Vec<String> = columns
        .iter()
        .map(|(n, u, _)| format!("{n} [{u}]"))
        .collect();
    let mut cells: Vec<String> = columns.iter().map(|c| c.2.to_string()).collect();
    for c in &e.constraints {
        let (name, unit) = (c.kind.name(), c.kind.unit());
        header.extend([
            format!("{name} [{unit}]"),
            format!("{name}_limit [{unit}]"),
            format!("{name}_satisfied"),
        ]);
        cells.extend([
            c.value.to_string(),
            c.limit.to_string(),
            c.satisfied.to_string(),
        ]);
    }
    (header, cells)
}
