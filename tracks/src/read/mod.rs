//! Reading tracks: by the file's kind, into one `Tracks`.

mod csv;
mod npz;

use std::path::Path;

use crate::{Meta, Tracks, TracksError};

/// Reads the tracks at `path`: a CSV (a tracker's long table or Shoal's
/// `trajectories.csv`), a TRex `.npz` (one fish) or a folder of them (one per fish).
/// `meta` adds what the file does not say, with `path`'s sidecar TOML read into it;
/// `species` picks one species of a Shoal run.
///
/// # Errors
/// The file is unreadable, empty or malformed, or its frame rate, unit or body length
/// is not given anywhere (each error names the file, line, column and key it can).
pub fn read(path: &Path, meta: Meta, species: Option<&str>) -> Result<Tracks, TracksError> {
    let meta = meta.with_sidecar_of(path)?;
    if path.is_dir() {
        return npz::read_folder(path, &meta);
    }
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npz"))
    {
        return npz::read_files(&[path.to_owned()], &meta);
    }
    let bytes = std::fs::read(path).map_err(|source| TracksError::Io {
        path: path.to_owned(),
        source,
    })?;
    csv::read(path, &bytes, &meta, species)
}

/// The frame numbers of `rows` made into frame-major positions, NaN where a fish has no
/// row, after checking the table is not absurdly large.
pub(crate) fn grid(
    path: &Path,
    fish: usize,
    rows: &[(i64, usize, glam::DVec3)],
) -> Result<(i64, Vec<glam::DVec3>), TracksError> {
    let (Some(first), Some(last)) = (
        rows.iter().map(|r| r.0).min(),
        rows.iter().map(|r| r.0).max(),
    ) else {
        return Err(TracksError::file(path, "there are no rows of positions"));
    };
    let frames = usize::try_from(last - first + 1).unwrap_or(usize::MAX);
    if frames.saturating_mul(fish) > crate::tracks::MAX_CELLS {
        return Err(TracksError::file(
            path,
            format!(
                "frames {first} to {last} of {fish} fish are more than {} positions: is the frame column right?",
                crate::tracks::MAX_CELLS
            ),
        ));
    }
    let mut positions = vec![glam::DVec3::NAN; frames * fish];
    for &(frame, id, p) in rows {
        let f = usize::try_from(frame - first).unwrap_or_default();
        positions[f * fish + id] = p;
    }
    Ok((first, positions))
}
