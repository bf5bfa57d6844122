//! TRex's exports: one `.npz` per fish (`NAME_fish0.npz`, …), each holding the arrays
//! `frame`, `X` and `Y` (centimetres, TRex's unit once `cm_per_pixel` is set) and, in
//! newer versions, `frame_rate`. A frame where TRex lost the fish holds `inf` or NaN: a
//! gap.

use std::path::{Path, PathBuf};

use glam::DVec3;
use npyz::npz::NpzArchive;

use super::grid;
use crate::{Meta, Space, Tracks, TracksError, Unit};

/// The `.npz` files of `folder`, sorted by name, read as one group.
pub(super) fn read_folder(folder: &Path, meta: &Meta) -> Result<Tracks, TracksError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map_err(|source| TracksError::Io {
            path: folder.to_owned(),
            source,
        })?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("npz")))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(TracksError::file(
            folder,
            "the folder holds no `.npz` files (TRex writes one per fish)",
        ));
    }
    read_files(&files, meta)
}

/// The numbers of array `name` in `archive`, whatever their type, if it is there.
fn numbers(
    archive: &mut NpzArchive<std::io::BufReader<std::fs::File>>,
    path: &Path,
    name: &str,
) -> Result<Option<Vec<f64>>, TracksError> {
    let bad = |e: std::io::Error| {
        TracksError::at(path, (1, 1), name, format!("could not read the array: {e}"))
    };
    macro_rules! attempt {
        ($($t:ty),*) => {$(
            if let Some(array) = archive.by_name(name).map_err(bad)? {
                if let Ok(values) = array.into_vec::<$t>() {
                    #[allow(clippy::cast_precision_loss, clippy::cast_possible_truncation, clippy::unnecessary_cast, clippy::cast_lossless, reason = "frame numbers and coordinates, of whatever type the file holds")]
                    return Ok(Some(values.into_iter().map(|v| v as f64).collect()));
                }
            } else {
                return Ok(None);
            }
        )*};
    }
    attempt!(f64, f32, i64, i32, u64, u32, i16, u16);
    Err(TracksError::at(
        path,
        (1, 1),
        name,
        "the array's numbers are of a type Shoal cannot read (write floats or integers)",
    ))
}

/// One fish per file.
pub(super) fn read_files(files: &[PathBuf], meta: &Meta) -> Result<Tracks, TracksError> {
    let unit = meta.unit().unwrap_or(Unit::Centimetre);
    let mut rows = Vec::new();
    let mut ids = Vec::new();
    let mut frame_rate = meta.frame_rate();
    for (k, path) in files.iter().enumerate() {
        let mut archive = NpzArchive::open(path)
            .map_err(|e| TracksError::file(path, format!("not an `.npz` archive: {e}")))?;
        let need = |archive: &mut NpzArchive<_>, name: &str| {
            numbers(archive, path, name)?.ok_or_else(|| {
                TracksError::at(
                    path,
                    (1, 1),
                    name,
                    format!("no `{name}` array: TRex's exports hold `frame`, `X` and `Y`"),
                )
            })
        };
        let frames = need(&mut archive, "frame")?;
        let xs = match numbers(&mut archive, path, "X")? {
            Some(x) => x,
            None => need(&mut archive, "X#wcentroid")?,
        };
        let ys = match numbers(&mut archive, path, "Y")? {
            Some(y) => y,
            None => need(&mut archive, "Y#wcentroid")?,
        };
        if xs.len() != frames.len() || ys.len() != frames.len() {
            return Err(TracksError::at(
                path,
                (1, 1),
                "X",
                format!(
                    "`frame` has {} values, `X` {} and `Y` {}: they must be as long",
                    frames.len(),
                    xs.len(),
                    ys.len()
                ),
            ));
        }
        if frame_rate.is_none()
            && let Some(rate) =
                numbers(&mut archive, path, "frame_rate")?.and_then(|r| r.first().copied())
            && rate.is_finite()
            && rate > 0.0
        {
            frame_rate = Some(rate);
        }
        let scale = 1.0
            / if unit == Unit::BodyLength {
                1.0
            } else {
                meta.body_length().and_then(|b| b.of(None)).ok_or_else(|| {
                    TracksError::file(path, format!("the fish's body length is not given: give `--body-length` or `body_length` in the sidecar TOML (in {})", unit.name()))
                })?
            };
        for ((f, x), y) in frames.iter().zip(&xs).zip(&ys) {
            if f.fract() != 0.0 || !f.is_finite() {
                return Err(TracksError::at(
                    path,
                    (1, 1),
                    "frame",
                    format!("{f} is not a frame number"),
                ));
            }
            #[expect(clippy::cast_possible_truncation, reason = "a whole frame number")]
            rows.push((*f as i64, k, DVec3::new(*x, 0.0, *y) * scale));
        }
        ids.push(
            path.file_stem()
                .map_or_else(|| k.to_string(), |s| s.to_string_lossy().into_owned()),
        );
    }
    let frame_rate = frame_rate.ok_or_else(|| {
        TracksError::file(&files[0], "the frame rate is not given: the file has no `frame_rate`; give `--frame-rate` or `frame_rate` in the sidecar TOML")
    })?;
    let (first, positions) = grid(&files[0], ids.len(), &rows)?;
    Tracks::new(frame_rate, first, ids, Space::Plane, positions)
}
