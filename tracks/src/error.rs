//! What can be wrong with a tracks file or its description, and where.

use std::path::PathBuf;

/// Why tracks could not be read: each names the file and, where it can, the line, the
/// column and the key (a CSV column or a sidecar key).
#[derive(Debug, thiserror::Error)]
pub enum TracksError {
    /// The file could not be read at all.
    #[error("{}: could not read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A mistake at a place in a file.
    #[error("{}:{line}:{column}: {}{message}", path.display(), keyed(key))]
    At {
        /// The file.
        path: PathBuf,
        /// Line, from 1.
        line: u64,
        /// Column, from 1.
        column: u64,
        /// The column of the CSV or the key of the sidecar.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A mistake in the file as a whole (no rows, no frame rate given anywhere).
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A description given on the command line (or to a function) that cannot be used.
    #[error("{what}: {message}")]
    Given {
        /// What was given (`--frame-rate`, `positions`).
        what: String,
        /// What is wrong.
        message: String,
    },
}

/// `` `key`: `` before a message, or nothing where the mistake has no key (a sidecar
/// that is not TOML at all).
fn keyed(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!("`{key}`: ")
    }
}

impl TracksError {
    /// A mistake at `line:column` of `path`, under `key`.
    pub(crate) fn at(
        path: &std::path::Path,
        (line, column): (u64, u64),
        key: &str,
        message: impl Into<String>,
    ) -> Self {
        Self::At {
            path: path.to_owned(),
            line,
            column,
            key: key.to_owned(),
            message: message.into(),
        }
    }

    /// A mistake in `path` as a whole.
    pub(crate) fn file(path: &std::path::Path, message: impl Into<String>) -> Self {
        Self::File {
            path: path.to_owned(),
            message: message.into(),
        }
    }
}
