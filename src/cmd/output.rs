//! Output files written safely: each goes to a temporary file beside its target and is
//! renamed into place only when the whole run succeeded, so a failed or interrupted run
//! leaves the previous output as it was; every write, flush and rename is checked and
//! names the file; a target that is a symbolic link or not a regular file is refused
//! before any work starts.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use tempfile::NamedTempFile;

/// A file being written: its temporary, and where it goes when the run completes.
#[derive(Debug)]
pub struct Staged {
    /// The temporary file, in the target's folder.
    pub file: NamedTempFile,
    /// The file it becomes.
    pub target: PathBuf,
}

/// Refuses to write over `target` when it is a link or something other than a file.
///
/// # Errors
/// `target` is a symbolic link, a folder or another non-file.
pub fn check_target(target: &Path) -> Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(target) else {
        return Ok(());
    };
    anyhow::ensure!(
        !meta.file_type().is_symlink(),
        "refusing to write `{}`: it is a symbolic link",
        target.display()
    );
    anyhow::ensure!(
        meta.is_file(),
        "refusing to write `{}`: it exists and is not a regular file",
        target.display()
    );
    Ok(())
}

/// Starts writing `name` in the folder `dir` (created if missing).
///
/// # Errors
/// The folder cannot be created, the target is refused by [`check_target`], or no
/// temporary file can be made there.
pub fn stage(dir: &Path, name: &str) -> Result<Staged> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("could not create `{}`", dir.display()))?;
    let target = dir.join(name);
    check_target(&target)?;
    let file = NamedTempFile::new_in(dir)
        .with_context(|| format!("could not write in `{}`", dir.display()))?;
    if let Some(permissions) = shoal_schema::permissions_for(&target) {
        file.as_file()
            .set_permissions(permissions)
            .with_context(|| format!("could not write in `{}`", dir.display()))?;
    }
    Ok(Staged { file, target })
}

/// Flushes `file` to disk and renames it to `target`.
///
/// # Errors
/// The flush or the rename failed.
pub fn commit(file: NamedTempFile, target: &Path) -> Result<()> {
    file.as_file()
        .sync_all()
        .with_context(|| format!("could not write `{}`", target.display()))?;
    file.persist(target)
        .map_err(|e| e.error)
        .with_context(|| format!("could not write `{}`", target.display()))?;
    Ok(())
}

/// Writes `bytes` to `target` safely (for outputs made whole in memory).
///
/// # Errors
/// As [`check_target`] and [`commit`].
pub fn write(target: &Path, bytes: &[u8]) -> Result<()> {
    check_target(target)?;
    shoal_schema::write_atomic(target, bytes)
        .with_context(|| format!("could not write `{}`", target.display()))
}

/// A CSV file being written row by row, staged as [`stage`] does and committed whole.
pub struct StagedCsv {
    writer: csv::Writer<NamedTempFile>,
    target: PathBuf,
}

impl StagedCsv {
    /// Stages `target` and writes its `header`.
    ///
    /// # Errors
    /// The target is refused, or the folder or file cannot be made or written.
    pub fn create<I, T>(target: &Path, header: I) -> Result<Self>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .with_context(|| format!("`{}` names no file", target.display()))?;
        let staged = stage(dir, name)?;
        let mut out = Self {
            writer: csv::Writer::from_writer(staged.file),
            target: staged.target,
        };
        out.row(header)?;
        Ok(out)
    }

    /// Writes one row.
    ///
    /// # Errors
    /// The write fails.
    pub fn row<I, T>(&mut self, record: I) -> Result<()>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        self.writer
            .write_record(record)
            .with_context(|| format!("could not write `{}`", self.target.display()))
    }

    /// Flushes the rows and renames the file into place.
    ///
    /// # Errors
    /// The flush, sync or rename fails.
    pub fn commit(self) -> Result<()> {
        let target = self.target;
        let file = self
            .writer
            .into_inner()
            .map_err(|e| anyhow::anyhow!("{}", e.error()))
            .with_context(|| format!("could not write `{}`", target.display()))?;
        commit(file, &target)
    }
}
