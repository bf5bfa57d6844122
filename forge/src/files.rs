//! The species and scene files a path names: itself, or every one under a folder.

use std::path::{Path, PathBuf};

/// Why the files under a path could not be listed.
#[derive(Debug, thiserror::Error)]
pub enum CollectError {
    /// The path is a link that leads nowhere.
    #[error("`{}` is a symbolic link that leads nowhere (a loop, or a missing target)", .0.display())]
    Dangling(PathBuf),
    /// The path does not exist.
    #[error("`{}` does not exist", .0.display())]
    Missing(PathBuf),
    /// A folder under it could not be listed.
    #[error("could not list `{}`", path.display())]
    List {
        /// The path given.
        path: PathBuf,
        /// Why.
        #[source]
        source: walkdir::Error,
    },
}

/// Files under a folder that are tool configuration, not species or scenes.
const NOT_SPECIES: [&str; 3] = ["Cargo.toml", "shoal.toml", "rust-toolchain.toml"];

/// Every species or scene file under `path`, sorted so output is stable: `.toml` files,
/// not in hidden folders, not tool configuration. A symlink is followed only where it
/// stays inside the project; links that lead out are listed in `skipped`. A file named
/// on the command line is taken whatever its name.
///
/// # Errors
/// `path` does not exist, or a folder under it cannot be listed.
pub fn collect(
    path: &Path,
    out: &mut Vec<PathBuf>,
    skipped: &mut Vec<PathBuf>,
) -> Result<(), CollectError> {
    if !path.is_dir() {
        if !path.exists() {
            if std::fs::symlink_metadata(path).is_ok() {
                return Err(CollectError::Dangling(path.to_owned()));
            }
            return Err(CollectError::Missing(path.to_owned()));
        }
        out.push(path.to_owned());
        return Ok(());
    }
    let root = shoal_schema::validate::assets::project_root(&path.join("x"));
    let hidden = |e: &walkdir::DirEntry| {
        e.depth() > 0 && e.file_name().to_str().is_some_and(|n| n.starts_with('.'))
    };
    for entry in walkdir::WalkDir::new(path)
        .sort_by_file_name()
        .into_iter()
        .filter_entry(|e| !hidden(e))
    {
        let entry = entry.map_err(|source| CollectError::List {
            path: path.to_owned(),
            source,
        })?;
        let name = entry.file_name().to_string_lossy();
        if !name.ends_with(".toml") || NOT_SPECIES.contains(&name.as_ref()) {
            continue;
        }
        if entry.file_type().is_dir() {
            continue;
        }
        let file = entry.into_path();
        if std::fs::symlink_metadata(&file).is_ok_and(|m| m.file_type().is_symlink())
            && !shoal_schema::validate::assets::inside(&file, &root)
        {
            skipped.push(file);
            continue;
        }
        out.push(file);
    }
    Ok(())
}

/// The files under some paths, each loaded and checked as `shoal validate` checks them.
#[derive(Debug)]
pub struct Checked {
    /// The loader, holding one report per file read (with the files they pulled in).
    pub loader: shoal_schema::Loader,
    /// Links passed over because they lead out of the project.
    pub skipped: Vec<PathBuf>,
    /// Files that could not be read, each as `could not read `PATH`: WHY`.
    pub unreadable: Vec<String>,
}

/// Collects the species and scene files under each of `paths` ([`collect`]) and loads
/// each one: the validate flow of the command line and the Python package, written once.
///
/// # Errors
/// A path that does not exist or a folder that cannot be listed.
pub fn check(paths: &[PathBuf]) -> Result<Checked, CollectError> {
    let (mut files, mut skipped) = (Vec::new(), Vec::new());
    for path in paths {
        collect(path, &mut files, &mut skipped)?;
    }
    let mut loader = shoal_schema::Loader::new();
    let mut unreadable = Vec::new();
    for file in &files {
        if let Err(shoal_schema::LoadError::Io { path, source }) = loader.any(file) {
            unreadable.push(format!("could not read `{}`: {source}", path.display()));
        }
    }
    Ok(Checked {
        loader,
        skipped,
        unreadable,
    })
}
