//! Tracks written back as a long CSV in body lengths, with its sidecar, so tracks read
//! elsewhere (idtracker.ai's `trajectories.npy`, through the Python package) go through
//! the command line like any file.

use std::io::Write as _;
use std::path::Path;

use crate::{Space, Tracks, TracksError};

/// Writes `tracks` to `path` (`frame, id, x_bl, y_bl[, z_bl]`, a gap as an empty cell)
/// and its sidecar (`path` with `.toml`: the frame rate and `unit = "bl"`).
///
/// # Errors
/// A file that could not be written.
pub fn write_csv(tracks: &Tracks, path: &Path) -> Result<(), TracksError> {
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| TracksError::Io { path, source }
    };
    let volume = tracks.space() == Space::Volume;
    let mut out =
        csv::Writer::from_path(path).map_err(|e| TracksError::file(path, e.to_string()))?;
    let mut header = vec!["frame", "id", "x_bl", "y_bl"];
    if volume {
        header.push("z_bl");
    }
    out.write_record(&header)
        .map_err(|e| TracksError::file(path, e.to_string()))?;
    for frame in 0..tracks.frames() {
        let number = (tracks.first_frame() + i64::try_from(frame).unwrap_or(i64::MAX)).to_string();
        for (fish, id) in tracks.ids().iter().enumerate() {
            let cells = tracks.at(frame, fish).map_or_else(
                || vec![String::new(); header.len() - 2],
                |p| {
                    // Shoal's axes back to the file's: x, y in the plane, z up.
                    let mut c = vec![p.x.to_string(), p.z.to_string()];
                    if volume {
                        c.push(p.y.to_string());
                    }
                    c
                },
            );
            let mut row = vec![number.clone(), id.clone()];
            row.extend(cells);
            out.write_record(&row)
                .map_err(|e| TracksError::file(path, e.to_string()))?;
        }
    }
    out.flush().map_err(io(path))?;
    let sidecar = path.with_extension("toml");
    let mut file = std::fs::File::create(&sidecar).map_err(io(&sidecar))?;
    writeln!(
        file,
        "# The description of {}: written by Shoal.\nframe_rate = {}\nunit = \"bl\"",
        path.file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        tracks.frame_rate()
    )
    .map_err(io(&sidecar))?;
    Ok(())
}
