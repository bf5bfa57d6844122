//! CSV tracks: a tracker's long table (`frame, id, x, y[, z]`, one row per fish per
//! frame) or Shoal's own `trajectories.csv` (`step, time, fish, species, state, x, y, z,
//! …`), told apart by their headers.

use std::collections::HashMap;
use std::path::Path;

use glam::DVec3;

use super::grid;
use crate::{Meta, Space, Tracks, TracksError, Unit};

/// A parsed header cell: its index and where it is.
#[derive(Debug, Clone, Copy)]
struct Column {
    index: usize,
    place: (u64, u64),
}

/// One table read row by row.
struct Table<'a> {
    path: &'a Path,
    header: Vec<String>,
    places: Vec<(u64, u64)>,
    reader: csv::Reader<&'a [u8]>,
}

impl<'a> Table<'a> {
    fn open(path: &'a Path, bytes: &'a [u8]) -> Result<Self, TracksError> {
        if bytes.iter().all(u8::is_ascii_whitespace) {
            return Err(TracksError::file(
                path,
                "the file is empty: tracks need a header (`frame,id,x,y`) and rows",
            ));
        }
        // Untrimmed, so a field's column can be counted from the line's start.
        let mut reader = csv::ReaderBuilder::new().from_reader(bytes);
        let record = reader.headers().map_err(|e| csv_error(path, &e))?.clone();
        let header = record
            .iter()
            .map(|h| h.trim().to_ascii_lowercase())
            .collect();
        let places = (0..record.len())
            .map(|i| (1, column_of(&record, i)))
            .collect();
        Ok(Self {
            path,
            header,
            places,
            reader,
        })
    }

    fn find(&self, name: &str) -> Option<Column> {
        self.header
            .iter()
            .position(|h| h == name)
            .map(|index| Column {
                index,
                place: self.places[index],
            })
    }

    fn require(&self, name: &str, layout: &str) -> Result<Column, TracksError> {
        self.find(name).ok_or_else(|| {
            TracksError::at(
                self.path,
                (1, 1),
                name,
                format!(
                    "no `{name}` column: {layout} needs it (the header has: {})",
                    self.header.join(", ")
                ),
            )
        })
    }
}

/// The column, from 1, where field `index` of `record` starts: the record keeps its
/// fields without their commas, so each field before it adds one (exact for unquoted
/// fields, as trackers write them).
fn column_of(record: &csv::StringRecord, index: usize) -> u64 {
    record
        .range(index)
        .map_or(1, |r| (r.start + index) as u64 + 1)
}

fn csv_error(path: &Path, e: &csv::Error) -> TracksError {
    let line = e.position().map_or(1, csv::Position::line);
    TracksError::at(path, (line, 1), "", e.to_string())
}

/// A cell's text and where it is.
struct Cell<'r> {
    text: &'r str,
    place: (u64, u64),
    key: &'r str,
}

impl Cell<'_> {
    fn error(&self, path: &Path, message: impl Into<String>) -> TracksError {
        TracksError::at(path, self.place, self.key, message)
    }

    /// A coordinate: empty, `nan` or an infinity is a missed detection (NaN).
    fn coordinate(&self, path: &Path) -> Result<f64, TracksError> {
        self.parsed::<f64>(path)
    }

    /// A coordinate Shoal wrote from a float32 (every digit it needs): read back as that
    /// float32 exactly, so a run's file gives the statistics its run in memory does.
    fn single(&self, path: &Path) -> Result<f64, TracksError> {
        self.parsed::<f32>(path)
    }

    /// A coordinate parsed as a `T` and widened: NaN for a missed detection.
    fn parsed<T>(&self, path: &Path) -> Result<f64, TracksError>
    where
        T: std::str::FromStr,
        f64: From<T>,
    {
        let t = self.text;
        if t.is_empty() || t.eq_ignore_ascii_case("nan") || t.to_ascii_lowercase().contains("inf") {
            return Ok(f64::NAN);
        }
        t.parse::<T>()
            .map(f64::from)
            .map_err(|_| self.error(path, format!("`{t}` is not a number")))
    }

    /// A whole number (written `12` or `12.0`).
    #[expect(
        clippy::cast_possible_truncation,
        reason = "checked whole and in range"
    )]
    fn whole(&self, path: &Path) -> Result<i64, TracksError> {
        let t = self.text;
        if let Ok(v) = t.parse::<i64>() {
            return Ok(v);
        }
        match t.parse::<f64>() {
            Ok(v) if v.fract() == 0.0 && v.abs() < 1e15 => Ok(v as i64),
            _ => Err(self.error(path, format!("`{t}` is not a whole number"))),
        }
    }
}

fn cell<'r>(record: &'r csv::StringRecord, column: Column, key: &'r str, line: u64) -> Cell<'r> {
    Cell {
        text: record.get(column.index).unwrap_or_default().trim(),
        place: (line, column_of(record, column.index)),
        key,
    }
}

/// Reads CSV tracks of either layout.
pub(super) fn read(
    path: &Path,
    bytes: &[u8],
    meta: &Meta,
    species: Option<&str>,
) -> Result<Tracks, TracksError> {
    let table = Table::open(path, bytes)?;
    if table.find("step").is_some() && table.find("species").is_some() {
        read_shoal(table, meta, species)
    } else {
        read_long(table, meta)
    }
}

/// A coordinate column `x`, `x_cm`, `x[cm]` or `x (cm)`, with its unit if it names one.
fn coordinate_column(
    table: &Table<'_>,
    axis: &str,
) -> Result<Option<(Column, String, Option<Unit>)>, TracksError> {
    for (index, name) in table.header.iter().enumerate() {
        let Some(rest) = name.strip_prefix(axis) else {
            continue;
        };
        let suffix = rest.trim_matches(|c: char| "_[]() ".contains(c));
        if rest.is_empty() {
            return Ok(Some((
                Column {
                    index,
                    place: table.places[index],
                },
                name.clone(),
                None,
            )));
        }
        if rest.starts_with(['_', '[', '(', ' ']) {
            let unit = Unit::parse(suffix).ok_or_else(|| {
                TracksError::at(
                    table.path,
                    table.places[index],
                    name,
                    format!("`{suffix}` is not a unit; write one of {}", Unit::names()),
                )
            })?;
            return Ok(Some((
                Column {
                    index,
                    place: table.places[index],
                },
                name.clone(),
                Some(unit),
            )));
        }
    }
    Ok(None)
}

/// The unit of the coordinate columns: the one they all name, or the description's.
fn coordinate_unit(
    table: &Table<'_>,
    columns: &[(Column, String, Option<Unit>)],
    meta: &Meta,
) -> Result<Unit, TracksError> {
    let mut named: Option<(Unit, &str)> = None;
    for (column, name, unit) in columns {
        let Some(unit) = *unit else { continue };
        if let Some((first, first_name)) = named
            && first != unit
        {
            return Err(TracksError::at(
                table.path,
                column.place,
                name,
                format!(
                    "mixed units: `{first_name}` is in {}, `{name}` in {}",
                    first.name(),
                    unit.name()
                ),
            ));
        }
        meta.check_unit(unit, table.path, column.place, name)?;
        named = Some((unit, name));
    }
    named.map(|(u, _)| u).or_else(|| meta.unit()).ok_or_else(|| {
        TracksError::file(
            table.path,
            "the coordinates' unit is not given: name it in the header (`x_cm`), or give `--unit` or `unit` in the sidecar TOML",
        )
    })
}

/// Metres (or the file's unit) per body length.
fn body_length_of(
    path: &Path,
    meta: &Meta,
    unit: Unit,
    species: Option<&str>,
) -> Result<f64, TracksError> {
    if unit == Unit::BodyLength {
        return Ok(1.0);
    }
    meta.body_length().and_then(|b| b.of(species)).ok_or_else(|| {
        TracksError::file(
            path,
            format!(
                "the fish's body length{} is not given: the statistics are in body lengths, so give `--body-length` or `body_length` in the sidecar TOML (in {})",
                species.map(|s| format!(" of `{s}`")).unwrap_or_default(),
                unit.name()
            ),
        )
    })
}

fn read_long(mut table: Table<'_>, meta: &Meta) -> Result<Tracks, TracksError> {
    let layout = "a long table (frame, id, x, y[, z])";
    let frame = table.require("frame", layout)?;
    let id = table.require("id", layout)?;
    let mut columns = Vec::new();
    for axis in ["x", "y"] {
        let column = coordinate_column(&table, axis)?.ok_or_else(|| {
            TracksError::at(
                table.path,
                (1, 1),
                axis,
                format!(
                    "no `{axis}` column: {layout} needs it (the header has: {})",
                    table.header.join(", ")
                ),
            )
        })?;
        columns.push(column);
    }
    let depth = coordinate_column(&table, "z")?;
    let space = if depth.is_some() {
        Space::Volume
    } else {
        Space::Plane
    };
    columns.extend(depth);
    let unit = coordinate_unit(&table, &columns, meta)?;
    let scale = 1.0 / body_length_of(table.path, meta, unit, None)?;
    let frame_rate = meta.frame_rate().ok_or_else(|| {
        TracksError::file(
            table.path,
            "the frame rate is not given: give `--frame-rate` or `frame_rate` in the sidecar TOML",
        )
    })?;

    let path = table.path;
    let mut ids: HashMap<String, usize> = HashMap::new();
    let mut names = Vec::new();
    let mut rows = Vec::new();
    let mut seen = HashMap::new();
    let mut record = csv::StringRecord::new();
    while table
        .reader
        .read_record(&mut record)
        .map_err(|e| csv_error(path, &e))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let f = cell(&record, frame, "frame", line).whole(path)?;
        let name = cell(&record, id, "id", line);
        if name.text.is_empty() {
            return Err(name.error(path, "a row without a fish id"));
        }
        let next = names.len();
        let k = *ids.entry(name.text.to_owned()).or_insert(next);
        if k == next {
            names.push(name.text.to_owned());
        }
        if let Some(first) = seen.insert((f, k), line) {
            return Err(name.error(
                path,
                format!(
                    "fish `{}` has a second row at frame {f} (the first is on line {first})",
                    name.text
                ),
            ));
        }
        let mut v = [0.0; 3];
        for (axis, (column, key, _)) in columns.iter().enumerate() {
            v[axis] = cell(&record, *column, key, line).coordinate(path)? * scale;
        }
        // The file's x, y (the horizontal plane) and z (up) in Shoal's axes.
        rows.push((f, k, DVec3::new(v[0], v[2], v[1])));
    }
    let (first, positions) = grid(path, names.len(), &rows)?;
    Tracks::new(frame_rate, first, names, space, positions)
}

fn read_shoal(
    mut table: Table<'_>,
    meta: &Meta,
    species: Option<&str>,
) -> Result<Tracks, TracksError> {
    let layout = "Shoal's trajectories.csv";
    let step = table.require("step", layout)?;
    let time = table.require("time", layout)?;
    let fish = table.require("fish", layout)?;
    let kind = table.require("species", layout)?;
    let xyz = [
        table.require("x", layout)?,
        table.require("y", layout)?,
        table.require("z", layout)?,
    ];
    let path = table.path;
    let mut record = csv::StringRecord::new();
    let mut all_species: Vec<String> = Vec::new();
    let mut rows = Vec::new();
    let mut ids: HashMap<String, usize> = HashMap::new();
    let mut names = Vec::new();
    let mut times: Vec<(i64, f64)> = Vec::new();
    while table
        .reader
        .read_record(&mut record)
        .map_err(|e| csv_error(path, &e))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let s = cell(&record, kind, "species", line).text;
        if !all_species.iter().any(|k| k == s) {
            all_species.push(s.to_owned());
        }
        if species.is_some_and(|want| want != s) {
            continue;
        }
        let st = cell(&record, step, "step", line).whole(path)?;
        let t = cell(&record, time, "time", line).coordinate(path)?;
        if times.last().is_none_or(|l| l.0 != st) {
            times.push((st, t));
        }
        let name = cell(&record, fish, "fish", line).text.to_owned();
        let next = names.len();
        let k = *ids.entry(name.clone()).or_insert(next);
        if k == next {
            names.push(name);
        }
        let mut v = [0.0; 3];
        for (axis, (column, key)) in xyz.iter().zip(["x", "y", "z"]).enumerate() {
            v[axis] = cell(&record, *column, key, line).single(path)?;
        }
        rows.push((st, k, DVec3::from_array(v)));
    }
    let chosen = match species {
        Some(s) if !all_species.iter().any(|k| k == s) => {
            return Err(TracksError::file(
                path,
                format!(
                    "no fish of species `{s}` (the file has: {})",
                    all_species.join(", ")
                ),
            ));
        }
        Some(s) => s.to_owned(),
        None if all_species.len() > 1 => {
            return Err(TracksError::file(
                path,
                format!(
                    "the run has several species ({}): pick one with `--species`",
                    all_species.join(", ")
                ),
            ));
        }
        None => all_species.first().cloned().unwrap_or_default(),
    };
    let unit = meta.unit().unwrap_or(Unit::Metre);
    let scale = 1.0 / body_length_of(path, meta, unit, Some(&chosen))?;
    // Rows come every `every` steps: frames are steps divided by that stride.
    let stride = times
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .filter(|d| *d > 0)
        .min()
        .unwrap_or(1);
    let frame_rate = match meta.frame_rate() {
        Some(f) => f,
        None => shoal_frame_rate(path, &times, stride)?,
    };
    for r in &mut rows {
        r.0 = r.0.div_euclid(stride);
        r.2 *= scale;
    }
    let (first, positions) = grid(path, names.len(), &rows)?;
    Tracks::new(frame_rate, first, names, Space::Volume, positions)
}

/// Frames per second of a Shoal run from its steps and times.
#[expect(clippy::cast_precision_loss, reason = "step counts")]
fn shoal_frame_rate(path: &Path, times: &[(i64, f64)], stride: i64) -> Result<f64, TracksError> {
    let (Some(a), Some(b)) = (times.first(), times.last()) else {
        return Err(TracksError::file(path, "there are no rows of positions"));
    };
    let seconds = b.1 - a.1;
    if b.0 <= a.0 || seconds.is_nan() || seconds <= 0.0 {
        return Err(TracksError::file(
            path,
            "the run has a single time: give `--frame-rate`",
        ));
    }
    Ok((b.0 - a.0) as f64 / stride as f64 / seconds)
}
