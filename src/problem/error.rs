//! Errors in problem files: each names the key, the value and its line and column.

use std::fmt;
use std::ops::Range;

/// A line and column in a problem file, both from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl Location {
    /// The location of byte offset `offset` in `source`.
    pub fn of_offset(source: &str, offset: usize) -> Location {
        let offset = offset.min(source.len());
        let before = source.get(..offset).unwrap_or(source);
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        Location { line, column }
    }
}

impl Location {
    /// The start of `source`'s last line with text: where a missing table's error points,
    /// since that is where one is added.
    pub fn end_of(source: &str) -> Location {
        let text = source.trim_end();
        let start = text.rfind('\n').map_or(0, |i| i + 1);
        Location::of_offset(source, start)
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// The key of an error that belongs to no key (the file is not TOML at all, say).
pub const WHOLE_FILE: &str = "(file)";

/// Something wrong with a problem file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{}{}{message}",
    location.map(|l| format!("{l}: ")).unwrap_or_default(),
    if key == WHOLE_FILE { String::new() } else { format!("key `{key}`: ") }
)]
pub struct ProblemError {
    /// The dotted key (`bounds.leg_length`), or the table for a missing key.
    pub key: String,
    /// Where in the file; `None` when the file has no place for it.
    pub location: Option<Location>,
    /// What is wrong, with the value.
    pub message: String,
}

impl ProblemError {
    /// An error at a span of the source.
    pub fn at(
        source: &str,
        span: Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ProblemError {
            key: key.into(),
            location: Some(Location::of_offset(source, span.start)),
            message: message.into(),
        }
    }

    /// A missing top-level table's error, at the file's last line ([`Location::end_of`]).
    pub fn missing_table(
        end: Location,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ProblemError {
            key: key.into(),
            location: Some(end),
            message: message.into(),
        }
    }

    /// An error with no place in the file.
    pub fn nowhere(key: impl Into<String>, message: impl Into<String>) -> Self {
        ProblemError {
            key: key.into(),
            location: None,
            message: message.into(),
        }
    }
}

/// Why a problem file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read, or is not text. The message names the path; what the
    /// system said is the source, as an error chain (`{:#}` of anyhow) shows it.
    #[error("cannot read {path}")]
    Io {
        /// the path
        path: String,
        /// what the system said (`InvalidData` for a file that is not UTF-8)
        #[source]
        source: std::io::Error,
    },
    /// The file was read but is not a valid problem.
    #[error("{path}: {error}")]
    Invalid {
        /// the path
        path: String,
        /// what is wrong
        error: ProblemError,
    },
}
