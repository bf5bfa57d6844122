//! Writing a file so that it is never left half-written: the bytes go to a fresh
//! temporary file in the same folder, are flushed to disk, and the temporary file is
//! renamed over the target. Every tool that writes species, scenes, schemas or models
//! uses this one function.

use std::io::Write as _;
use std::path::Path;

/// Writes `bytes` to `path` atomically: a reader (or a crash) sees the old file or the
/// new one, never a mix. Creates the folder if it is missing.
///
/// # Errors
/// The folder could not be created, or the temporary file could not be written,
/// flushed to disk or renamed into place.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    if let Some(permissions) = permissions_for(path) {
        tmp.as_file().set_permissions(permissions)?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// The permissions a file written at `path` gets: those of the file it replaces, else
/// those of a newly created file (temporary files start private to their owner).
/// `None` where the platform's defaults are already right.
#[must_use]
pub fn permissions_for(path: &Path) -> Option<std::fs::Permissions> {
    if let Ok(meta) = std::fs::metadata(path) {
        return Some(meta.permissions());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        Some(std::fs::Permissions::from_mode(0o644))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_whole_file_and_leaves_no_temporary_behind() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let path = dir.path().join("fish.toml");
        std::fs::write(&path, "a much longer old text").expect("write");
        write_atomic(&path, b"new").expect("atomic write");
        assert_eq!(std::fs::read(&path).expect("read"), b"new");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, ["fish.toml"]);
    }

    #[test]
    fn a_folder_that_cannot_be_written_is_an_error() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let blocked = dir.path().join("file");
        std::fs::write(&blocked, "x").expect("write");
        // A path under a plain file: its folder can never be created.
        assert!(write_atomic(&blocked.join("fish.toml"), b"new").is_err());
    }
}
