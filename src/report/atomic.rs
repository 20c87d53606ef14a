//! Files written atomically: a whole new file or the old one, never half of either.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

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

/// Whether `path` could be written by [`write_atomic`]: a temporary file can be made beside
/// it (and is removed at once), and `path` is no folder. For checking an output path before
/// the work that fills it.
pub fn check_writable(path: &Path) -> io::Result<()> {
    if path.is_dir() {
        return Err(io::Error::new(io::ErrorKind::IsADirectory, "is a folder"));
    }
    Staged::beside(path).map(drop)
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
