//! The recovery journal of a species file with unsaved edits: a hidden file beside it,
//! written atomically while the edits are unsaved and removed on save or discard, so a
//! killed editor, a power cut or a panic loses at most the last moments of work.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

use crate::layout::Layout;

/// What a journal keeps: the unsaved text and node places.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Journal {
    /// The species file's text with the unsaved edits.
    pub text: String,
    /// Its nodes' places.
    #[serde(default)]
    pub layout: Layout,
}

/// A journal found when a file is opened.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// What it holds.
    pub journal: Journal,
    /// Whether it was written after the file last was.
    pub newer: bool,
}

/// The journal of the species file at `path`: `.NAME.toml.recovery` in its folder.
#[must_use]
pub fn path_for(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "species".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.recovery"))
}

/// Writes the journal of `path`, atomically.
///
/// # Errors
/// The journal could not be written.
pub fn write(path: &Path, journal: &Journal) -> std::io::Result<()> {
    let json = serde_json::to_string(journal).map_err(std::io::Error::other)?;
    shoal_schema::write_atomic(&path_for(path), json.as_bytes())
}

/// Removes the journal of `path`, if there is one.
pub fn remove(path: &Path) {
    let _ = std::fs::remove_file(path_for(path));
}

/// The journal of `path` when it holds something other than `text` (the file's).
#[must_use]
pub fn find(path: &Path, text: &str) -> Option<Found> {
    let at = path_for(path);
    let journal: Journal = serde_json::from_str(&std::fs::read_to_string(&at).ok()?).ok()?;
    if journal.text == text {
        // Nothing to recover: a journal of the file as it is.
        remove(path);
        return None;
    }
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let newer = modified(&at).unwrap_or(SystemTime::UNIX_EPOCH)
        >= modified(path).unwrap_or(SystemTime::UNIX_EPOCH);
    Some(Found { journal, newer })
}
