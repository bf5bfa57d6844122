//! What a tracks file does not say about itself: its frame rate, the unit of its
//! coordinates and the fish's body length, from flags or a sidecar TOML beside it (the
//! file's name with `.toml` for its extension: `school.csv` and `school.toml`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::TracksError;

/// The unit of a file's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Metres.
    Metre,
    /// Centimetres (TRex's default once `cm_per_pixel` is set).
    Centimetre,
    /// Millimetres.
    Millimetre,
    /// Pixels of the video (idtracker.ai's and an uncalibrated TRex's unit): the body
    /// length is then given in pixels too.
    Pixel,
    /// Body lengths: the coordinates are already in the unit the statistics use.
    BodyLength,
}

impl Unit {
    /// Every unit with its name in files and flags.
    pub const ALL: [(Self, &'static str); 5] = [
        (Self::Metre, "m"),
        (Self::Centimetre, "cm"),
        (Self::Millimetre, "mm"),
        (Self::Pixel, "px"),
        (Self::BodyLength, "bl"),
    ];

    /// The unit named `name` (`m`, `cm`, `mm`, `px` or `bl`).
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .find(|(_, n)| n.eq_ignore_ascii_case(name))
            .map(|(u, _)| *u)
    }

    /// Its name in files and flags.
    #[must_use]
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(u, _)| *u == self)
            .map_or("m", |(_, n)| n)
    }

    /// The names, for messages.
    #[must_use]
    pub fn names() -> String {
        Self::ALL.map(|(_, n)| n).join(", ")
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The fish's body length, in the file's unit: one for all, or one per species (Shoal's
/// own runs, where each species has its size).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum BodyLength {
    /// Every fish's.
    One(f64),
    /// By species name.
    PerSpecies(BTreeMap<String, f64>),
}

impl BodyLength {
    /// The body length of `species` (or of every fish).
    #[must_use]
    pub fn of(&self, species: Option<&str>) -> Option<f64> {
        match self {
            Self::One(l) => Some(*l),
            Self::PerSpecies(map) => species.and_then(|s| map.get(s).copied()),
        }
    }
}

impl std::fmt::Display for BodyLength {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::One(l) => write!(f, "{l}"),
            Self::PerSpecies(map) => {
                let each: Vec<String> = map.iter().map(|(s, l)| format!("{s} = {l}")).collect();
                write!(f, "{{ {} }}", each.join(", "))
            }
        }
    }
}

/// Where a value of the description came from, so a mistake can be shown there.
#[derive(Debug, Clone, PartialEq)]
enum Origin {
    Flag(&'static str),
    Sidecar { path: PathBuf, at: (u64, u64) },
}

/// The description of a tracks file: any of its three values may be missing where the
/// file itself says it (Shoal's runs carry their times; `bl` needs no body length).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Meta {
    frame_rate: Option<(f64, Origin)>,
    unit: Option<(Unit, Origin)>,
    body_length: Option<(BodyLength, Origin)>,
    /// The sidecar is not to be read (`--no-sidecar`).
    no_sidecar: bool,
}

/// The keys of Shoal's sidecar: a `NAME.toml` holding none of them is another tool's.
const SIDECAR_KEYS: [&str; 3] = ["frame_rate", "unit", "body_length"];

/// Whether a sidecar's `text` is TOML holding none of Shoal's keys (text that does not
/// parse is Shoal's to report, at its place).
fn is_foreign(text: &str) -> bool {
    toml::from_str::<toml::Table>(text)
        .is_ok_and(|table| !SIDECAR_KEYS.iter().any(|k| table.contains_key(*k)))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    frame_rate: Option<toml::Spanned<f64>>,
    unit: Option<toml::Spanned<String>>,
    body_length: Option<toml::Spanned<BodyLength>>,
}

impl Meta {
    /// A description given by flags (or arguments): frame rate in frames per second,
    /// unit, body length in that unit.
    ///
    /// # Errors
    /// A frame rate or body length that is not a positive finite number.
    pub fn given(
        frame_rate: Option<f64>,
        unit: Option<Unit>,
        body_length: Option<f64>,
    ) -> Result<Self, TracksError> {
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(TracksError::Given {
                    what: what.to_owned(),
                    message: format!("{v} is not a positive number"),
                })
            }
        };
        if let Some(f) = frame_rate {
            positive("--frame-rate", f)?;
        }
        if let Some(l) = body_length {
            positive("--body-length", l)?;
        }
        Ok(Self {
            frame_rate: frame_rate.map(|f| (f, Origin::Flag("--frame-rate"))),
            unit: unit.map(|u| (u, Origin::Flag("--unit"))),
            body_length: body_length.map(|l| (BodyLength::One(l), Origin::Flag("--body-length"))),
            no_sidecar: false,
        })
    }

    /// This description, told to read no sidecar beside the tracks.
    #[must_use]
    pub fn without_sidecar(self) -> Self {
        Self {
            no_sidecar: true,
            ..self
        }
    }

    /// The sidecar path of `tracks` when a file is there that is TOML but not Shoal's
    /// (none of `frame_rate`, `unit` or `body_length`: a lab's own notes, say), which
    /// [`Meta::with_sidecar_of`] then passes over.
    #[must_use]
    pub fn foreign_sidecar(tracks: &Path) -> Option<PathBuf> {
        let path = tracks.with_extension("toml");
        if path == tracks || !path.is_file() {
            return None;
        }
        let text = std::fs::read_to_string(&path).ok()?;
        is_foreign(&text).then_some(path)
    }

    /// The sidecar of `tracks` (`NAME.toml` beside `NAME.csv`), read into this
    /// description; a value both give must agree. Nothing is read when the description
    /// says so ([`Meta::without_sidecar`]) or the file is another tool's
    /// ([`Meta::foreign_sidecar`]).
    ///
    /// # Errors
    /// A sidecar that does not parse, has an unknown key, a non-positive frame rate or
    /// body length, an unknown unit, or a value that differs from what was given.
    pub fn with_sidecar_of(self, tracks: &Path) -> Result<Self, TracksError> {
        let path = tracks.with_extension("toml");
        if self.no_sidecar || path == tracks || !path.is_file() {
            return Ok(self);
        }
        let text = std::fs::read_to_string(&path).map_err(|source| TracksError::Io {
            path: path.clone(),
            source,
        })?;
        if is_foreign(&text) {
            return Ok(self);
        }
        self.with_sidecar(&path, &text)
    }

    /// This description with the sidecar `text` (read from `path`) added.
    ///
    /// # Errors
    /// As [`Meta::with_sidecar_of`].
    pub fn with_sidecar(mut self, path: &Path, text: &str) -> Result<Self, TracksError> {
        let at = |span: std::ops::Range<usize>| line_column(text, span.start);
        let sidecar: Sidecar = toml::from_str(text).map_err(|e| {
            let place = e.span().map_or((1, 1), at);
            TracksError::at(path, place, "", e.message().to_owned())
        })?;
        let origin = |span| Origin::Sidecar {
            path: path.to_owned(),
            at: at(span),
        };
        if let Some(f) = sidecar.frame_rate {
            let (span, f) = (f.span(), f.into_inner());
            if !(f.is_finite() && f > 0.0) {
                return Err(TracksError::at(
                    path,
                    at(span),
                    "frame_rate",
                    format!(
                        "the frame rate is {f}, but it must be greater than 0 frames per second"
                    ),
                ));
            }
            self.frame_rate = Some(agree(self.frame_rate, (f, origin(span)), "frame_rate")?);
        }
        if let Some(u) = sidecar.unit {
            let span = u.span();
            let name = u.into_inner();
            let unit = Unit::parse(&name).ok_or_else(|| {
                TracksError::at(
                    path,
                    at(span.clone()),
                    "unit",
                    format!("`{name}` is not a unit; write one of {}", Unit::names()),
                )
            })?;
            self.unit = Some(agree(self.unit, (unit, origin(span)), "unit")?);
        }
        if let Some(l) = sidecar.body_length {
            let span = l.span();
            let l = l.into_inner();
            let values: Vec<f64> = match &l {
                BodyLength::One(v) => vec![*v],
                BodyLength::PerSpecies(m) => m.values().copied().collect(),
            };
            if let Some(bad) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                return Err(TracksError::at(
                    path,
                    at(span),
                    "body_length",
                    format!("a body length of {bad} is not a positive length"),
                ));
            }
            self.body_length = Some(agree(self.body_length, (l, origin(span)), "body_length")?);
        }
        Ok(self)
    }

    /// The frame rate, if given.
    #[must_use]
    pub fn frame_rate(&self) -> Option<f64> {
        self.frame_rate.as_ref().map(|(f, _)| *f)
    }

    /// The unit, if given.
    #[must_use]
    pub fn unit(&self) -> Option<Unit> {
        self.unit.as_ref().map(|(u, _)| *u)
    }

    /// The body length, if given.
    #[must_use]
    pub fn body_length(&self) -> Option<&BodyLength> {
        self.body_length.as_ref().map(|(l, _)| l)
    }

    /// The unit a file's header names (`x_cm`), checked against the given one.
    ///
    /// # Errors
    /// The header's unit differs from the description's.
    pub(crate) fn check_unit(
        &self,
        header_unit: Unit,
        path: &Path,
        place: (u64, u64),
        column: &str,
    ) -> Result<(), TracksError> {
        match &self.unit {
            Some((unit, origin)) if *unit != header_unit => Err(TracksError::at(
                path,
                place,
                column,
                format!(
                    "mixed units: the column is in {}, but {} says {}",
                    header_unit.name(),
                    describe(origin),
                    unit.name()
                ),
            )),
            _ => Ok(()),
        }
    }
}

fn describe(origin: &Origin) -> String {
    match origin {
        Origin::Flag(flag) => format!("`{flag}`"),
        Origin::Sidecar { path, at } => format!("{}:{}:{}", path.display(), at.0, at.1),
    }
}

/// The value `new` from a sidecar, unless `old` was given and differs.
fn agree<T: PartialEq + std::fmt::Display>(
    old: Option<(T, Origin)>,
    new: (T, Origin),
    key: &str,
) -> Result<(T, Origin), TracksError> {
    match old {
        Some((value, origin)) if value != new.0 => {
            let Origin::Sidecar { path, at } = &new.1 else {
                return Ok(new);
            };
            Err(TracksError::at(
                path,
                *at,
                key,
                format!(
                    "mixed descriptions: this says {}, but {} says {value}",
                    new.0,
                    describe(&origin)
                ),
            ))
        }
        _ => Ok(new),
    }
}

/// Line and column, from 1, of byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (u64, u64) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line as u64, column as u64)
}
