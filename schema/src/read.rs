//! Reading species and scene files: one capped, regular-files-only reader, and the
//! report of a file that is not UTF-8.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diagnostic::{Diagnostic, FileReport};

/// The largest species or scene file Shoal reads (16 MiB): far above any real one, and
/// a bound on what a hostile file can make it hold.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// The bytes of the regular file at `path`, refusing other kinds of file (FIFOs,
/// devices, sockets) and files over `limit` bytes.
///
/// # Errors
/// The file cannot be read, is not a regular file, or is too large.
pub fn read_capped(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than the {} MiB limit", limit >> 20),
        ));
    }
    Ok(bytes)
}

/// The report of a file that is not UTF-8: its text as far as it can be shown, and an
/// error at the first bad byte.
pub(crate) fn not_utf8(path: &Path, bytes: &[u8], bad: usize) -> FileReport {
    let text = String::from_utf8_lossy(bytes).into_owned();
    let at = crate::line_col(&text, bad);
    let byte = bytes.get(bad).copied().unwrap_or(0);
    let mut report = FileReport::new(path, Arc::from(text.as_str()));
    let span = bad..(bad + char::REPLACEMENT_CHARACTER.len_utf8()).min(text.len());
    report.diagnostics.push(
        Diagnostic::error(
            "not-utf8",
            "",
            format!(
                "the file is not UTF-8 text: byte 0x{byte:02X} at line {}, column {} is not valid UTF-8",
                at.line, at.column
            ),
        )
        .at(Some(span))
        .label("not UTF-8")
        .help(Some("save the file as UTF-8 (species and scene files are TOML, which is always UTF-8)".to_owned())),
    );
    report
}

/// The path with links and `..` resolved, where it exists (files are told apart by it).
pub(crate) fn canonical(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned())
}

/// `to` written relative to the folder `from` (both as given: a scene's folder and a
/// species file beside it), with `/` between parts, as scene and species files write
/// paths.
#[must_use]
pub fn relative_path(from: &Path, to: &Path) -> String {
    let (from, to) = (
        std::fs::canonicalize(from).unwrap_or_else(|_| from.to_owned()),
        std::fs::canonicalize(to).unwrap_or_else(|_| to.to_owned()),
    );
    let a: Vec<_> = from.components().collect();
    let b: Vec<_> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".to_owned(); a.len() - common];
    parts.extend(
        b[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}
