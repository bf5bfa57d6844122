//! The parse pipeline: TOML syntax, schema checks, serde types, then semantic checks,
//! each finding a located [`Diagnostic`]. Reading files (`read.rs`), the schemas
//! (`json_schema.rs`), `extends` (`inherit.rs`) and the checks themselves
//! (`validate/`) live beside it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::de::DeserializeOwned;
use serde_json::Value as Json;

use crate::compiled::Species;
use crate::diagnostic::{Diagnostic, FileReport};
use crate::inherit::{self, relocate};
use crate::json_schema::{FileKind, scene_walk_schema, species_walk_schema};
use crate::read::{MAX_FILE_BYTES, canonical, not_utf8, read_capped};
use crate::scene::SceneFile;
use crate::source::{KeyPath, SourceDoc};
use crate::species::SpeciesFile;
use crate::validate::assets::{self, path_diagnostic};
use crate::validate::{keys, scene as scene_checks, species as species_checks};
use crate::variation::{self, Varying};

/// A failure to load a file; the [`FileReport`] inside says what and where.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("could not read `{}`", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but is not valid.
    #[error("`{}` is not a valid {kind} file ({} error(s))", report.path.display(), report.error_count())]
    Invalid {
        /// `species` or `scene`.
        kind: &'static str,
        /// What is wrong.
        report: Box<FileReport>,
    },
    /// A species named by a scene could not be loaded.
    #[error("scene `{}` names species `{}`, which could not be loaded", scene.display(), species.display())]
    Species {
        /// The scene file.
        scene: PathBuf,
        /// The species file.
        species: PathBuf,
        /// Why.
        #[source]
        source: Box<LoadError>,
    },
}

/// A validated scene with its species loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The file as written.
    pub file: SceneFile,
    /// Where it was loaded from.
    pub path: PathBuf,
    /// One species per `population` entry, in the same order.
    pub species: Vec<Species>,
}

/// Guesses the kind from the text: scenes have a `population`.
#[must_use]
pub fn detect_kind(text: &str) -> FileKind {
    let is_scene = SourceDoc::parse(text).ok().is_some_and(|d| {
        d.root()
            .table()
            .is_some_and(|t| t.contains_key("population"))
    });
    if is_scene {
        FileKind::Scene
    } else {
        FileKind::Species
    }
}

/// Parses and type-checks a file; the document is kept for locating later findings.
fn parse_typed<T: DeserializeOwned>(
    text: &str,
    schema: &Json,
    report: &mut FileReport,
) -> Option<(T, SourceDoc)> {
    let doc = parse_doc(text, report)?;
    typed(text, doc, schema, report)
}

/// Checks an already parsed document against the schema and types it.
fn typed<T: DeserializeOwned>(
    text: &str,
    doc: SourceDoc,
    schema: &Json,
    report: &mut FileReport,
) -> Option<(T, SourceDoc)> {
    report.diagnostics.extend(keys::check(&doc, schema));
    match toml::from_str::<T>(text) {
        Ok(value) => Some((value, doc)),
        Err(e) => {
            let key = e
                .span()
                .map_or_else(KeyPath::root, |s| doc.path_at(s.start));
            let message = e.message().trim_end().to_owned();
            // The schema walk already reported bad numbers; serde sees them only as type noise.
            let missing = message
                .strip_prefix("missing field `")
                .and_then(|m| m.split('`').next())
                .map(|field| format!("did you mean `{field}`?"));
            let field = message
                .strip_prefix("missing field `")
                .and_then(|m| m.split('`').next());
            let duplicate = report.diagnostics.iter().any(|d| {
                (d.key == key.to_string() && !d.key.is_empty())
                    || (missing.is_some() && d.help == missing)
                    || field.is_some_and(|f| {
                        d.code == "missing-key" && d.message.ends_with(&format!("`{f}`"))
                    })
            });
            if !duplicate {
                let code = if message.starts_with("missing field") {
                    "missing-key"
                } else {
                    "type"
                };
                let message = if key.0.is_empty() {
                    message
                } else {
                    format!("`{key}`: {message}")
                };
                report
                    .diagnostics
                    .push(Diagnostic::error(code, key.to_string(), message).at(e.span()));
            }
            None
        }
    }
}

/// Parses the TOML, or reports its syntax error.
fn parse_doc(text: &str, report: &mut FileReport) -> Option<SourceDoc> {
    match SourceDoc::parse(text) {
        Ok(doc) => Some(doc),
        Err(e) => {
            report.diagnostics.push(
                Diagnostic::error(
                    "syntax",
                    "",
                    format!("TOML syntax error: {}", e.message().trim_end()),
                )
                .at(e.span())
                .label("here"),
            );
            None
        }
    }
}

/// Loads one species from text. Pure but for its model asset, which is opened to check
/// that it exists and names nothing outside the project, and for the files it
/// `extends`, which are read and validated first.
#[must_use]
pub fn parse_species(path: &Path, text: &str) -> (FileReport, Option<Species>) {
    parse_species_in(path, text, &mut Vec::new())
}

/// [`parse_species`] within a chain of `extends` (the files below it, canonical).
fn parse_species_in(
    path: &Path,
    text: &str,
    chain: &mut Vec<PathBuf>,
) -> (FileReport, Option<Species>) {
    let mut report = FileReport::new(path, Arc::from(text));
    // Distributions are read out first, their central values left in their place.
    let mut varying = Vec::new();
    let doc = parse_doc(text, &mut report);
    let extracted = doc
        .as_ref()
        .map(|doc| variation::extract(doc, text, species_walk_schema()));
    let (doc, text) = match extracted {
        Some(e) if !e.varying.is_empty() || !e.diagnostics.is_empty() => {
            report.diagnostics.extend(e.diagnostics);
            varying = e.varying;
            (
                SourceDoc::parse(&e.text).ok(),
                std::borrow::Cow::Owned(e.text),
            )
        }
        _ => (doc, std::borrow::Cow::Borrowed(text)),
    };
    let text = text.as_ref();
    // The text is parsed once; a file that extends another is typed after the merge.
    let parsed = doc.and_then(|doc| {
        let extends = doc
            .root()
            .table()
            .and_then(|t| t.get("extends"))
            .and_then(|i| i.as_str())
            .map(str::to_owned);
        match extends {
            None => typed::<SpeciesFile>(text, doc, species_walk_schema(), &mut report)
                .map(|(file, doc)| (file, doc, None)),
            Some(parent) => inherit::parse_extending(
                path,
                text,
                doc,
                parent,
                chain,
                &mut report,
                parse_species_in,
            ),
        }
    });
    let Some((file, doc, inherited)) = parsed else {
        report.sort();
        return (report, None);
    };
    let (found, machine) = species_checks::check(&file, &doc);
    match &inherited {
        None => report.diagnostics.extend(found),
        Some(inherited) => {
            let extends = doc.value_span(&KeyPath::parse("extends"));
            report.diagnostics.extend(
                found
                    .into_iter()
                    .filter_map(|d| relocate(d, &doc, inherited, extends.clone())),
            );
        }
    }
    let model = match &inherited {
        // A model the child does not name is the parent's, found from the parent's file.
        Some(i) if !doc.locate(&KeyPath::parse("look.model")).exact => i.parent.model.clone(),
        _ => check_model(path, &file, &doc, &mut report),
    };
    report.sort();
    if let Some(inherited) = &inherited {
        // The parent's varying keys that this file writes as plain numbers vary no more.
        let own = &varying;
        let kept = inherited
            .parent
            .variation
            .iter()
            .chain(&inherited.parent.per_kick)
            .filter(|v| !doc.locate(&v.key).exact && !own.iter().any(|o| o.key == v.key));
        let mut all: Vec<Varying> = kept.cloned().collect();
        all.append(&mut varying);
        varying = all;
    }
    for (keys, message) in variation::speeds_out_of_order(&file.body, &varying) {
        // At the key this file writes (the drawn one where it writes both); an order
        // that only the parent's keys break is the parent's own warning.
        let Some(key) = keys.into_iter().find(|k| doc.locate(k).exact) else {
            continue;
        };
        let at = doc.value_span(&key);
        report.diagnostics.push(
            Diagnostic::warning("wide-spread", key.to_string(), message)
                .at(at)
                .help(Some(
                    "narrow the spreads, or move the speeds further apart: every fish needs min_speed ≤ cruise_speed ≤ max_speed".to_owned(),
                )),
        );
    }
    report.sort();
    // A gait's distributions are drawn at each kick, not once for the fish.
    let (per_kick, varying) = varying.into_iter().partition(Varying::is_per_kick);
    let species = machine
        .filter(|_| !report.has_errors())
        .map(|machine| Species {
            variation: varying,
            per_kick,
            swim: file.swim.resolve(),
            file,
            path: path.to_owned(),
            parent: inherited.map(|i| i.parent.path),
            model,
            machine,
        });
    (report, species)
}

/// The species' model, resolved and checked, or a located error.
fn check_model(
    path: &Path,
    file: &SpeciesFile,
    doc: &SourceDoc,
    report: &mut FileReport,
) -> Option<PathBuf> {
    let asset = file.look.model.as_ref()?;
    let key = KeyPath::parse("look.model");
    match assets::resolve(path, asset) {
        Ok(p) => {
            let ext = p
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            if !matches!(ext.as_deref(), Some("glb" | "gltf")) {
                report.diagnostics.push(
                    Diagnostic::error(
                        "asset-path",
                        key.to_string(),
                        "a model must be a glTF file (`.glb` or `.gltf`)",
                    )
                    .at(doc.value_span(&key)),
                );
            } else if let Err(why) = crate::validate::model::check(&p) {
                report.diagnostics.push(
                    Diagnostic::error("bad-model", key.to_string(), why)
                        .at(doc.value_span(&key))
                        .label("this model"),
                );
            } else {
                return Some(p);
            }
        }
        Err(problem) => report
            .diagnostics
            .push(path_diagnostic(&problem, &key, doc, "model")),
    }
    None
}

/// Loads files, each once, and keeps every file's report for display.
#[derive(Debug, Default)]
pub struct Loader {
    species: HashMap<PathBuf, Option<Species>>,
    reports: Vec<FileReport>,
    /// Texts given by [`Loader::provide`], read instead of their files.
    provided: HashMap<PathBuf, String>,
}

/// Checks a scene file's text on its own, as the loader does before it reads the species
/// the scene names: its types, ranges and the scene's own checks (the step, the box, the
/// populations). The species are not read.
#[must_use]
pub fn parse_scene_file(path: &Path, text: &str) -> (FileReport, Option<SceneFile>) {
    let mut report = FileReport::new(path, Arc::from(text));
    let parsed = parse_typed::<SceneFile>(text, scene_walk_schema(), &mut report);
    let file = parsed.map(|(file, doc)| {
        report.diagnostics.extend(scene_checks::check(&file, &doc));
        file
    });
    report.sort();
    let file = file.filter(|_| !report.has_errors());
    (report, file)
}

impl Loader {
    /// A loader with nothing loaded.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Every report so far, in load order.
    #[must_use]
    pub fn reports(&self) -> &[FileReport] {
        &self.reports
    }

    /// Gives the text of the file at `path`, to be used instead of reading it: a host
    /// that reads files its own way (a game engine's asset server, which also watches
    /// them) hands the loader what it read.
    pub fn provide(&mut self, path: &Path, text: String) {
        self.provided.insert(canonical(path), text);
    }

    /// Reads a species or scene file: a regular file (a FIFO or device would hang or
    /// never end) of at most [`MAX_FILE_BYTES`], in UTF-8. Bytes that are not UTF-8 make
    /// an invalid file, reported at the first bad byte.
    fn read(&mut self, path: &Path) -> Result<String, LoadError> {
        let io = |source| LoadError::Io {
            path: path.to_owned(),
            source,
        };
        if let Some(text) = self.provided.get(&canonical(path)) {
            return Ok(text.clone());
        }
        let bytes = read_capped(path, MAX_FILE_BYTES).map_err(io)?;
        String::from_utf8(bytes).map_err(|e| {
            let key = canonical(path);
            let report = if let Some(done) = self.reports.iter().find(|r| canonical(&r.path) == key)
            {
                done.clone()
            } else {
                let report = not_utf8(path, e.as_bytes(), e.utf8_error().valid_up_to());
                self.reports.push(report.clone());
                report
            };
            LoadError::Invalid {
                kind: "text",
                report: Box::new(report),
            }
        })
    }

    /// Loads a species file (once; later calls reuse it).
    ///
    /// # Errors
    /// [`LoadError::Io`] or [`LoadError::Invalid`].
    pub fn species(&mut self, path: &Path) -> Result<Species, LoadError> {
        let key = canonical(path);
        if let Some(done) = self.species.get(&key) {
            return done.clone().ok_or_else(|| self.invalid("species", &key));
        }
        let text = self.read(path)?;
        let (report, species) = parse_species(path, &text);
        // A parent's findings are shown in the parent's own file, once.
        for parent in &report.inherited {
            let known = canonical(&parent.path);
            if !self.reports.iter().any(|r| canonical(&r.path) == known) {
                self.reports.push(parent.clone());
            }
        }
        // This file may have been shown already as another's parent: once only.
        match self.reports.iter().position(|r| canonical(&r.path) == key) {
            Some(shown) => self.reports[shown] = report,
            None => self.reports.push(report),
        }
        self.species.insert(key.clone(), species.clone());
        species.ok_or_else(|| self.invalid("species", &key))
    }

    fn invalid(&self, kind: &'static str, key: &Path) -> LoadError {
        let report = self
            .reports
            .iter()
            .find(|r| canonical(&r.path) == key)
            .cloned()
            .unwrap_or_else(|| FileReport::new(key, Arc::from("")));
        LoadError::Invalid {
            kind,
            report: Box::new(report),
        }
    }

    /// Loads a scene file and every species it names.
    ///
    /// # Errors
    /// The first failure: the scene itself, or one of its species.
    pub fn scene(&mut self, path: &Path) -> Result<Scene, LoadError> {
        let text = self.read(path)?;
        self.scene_text(path, &text)
    }

    /// Loads a scene from `text` (a buffer being edited, say) as if read from `path`:
    /// its species are read from disk, relative to `path`.
    ///
    /// # Errors
    /// As [`Loader::scene`].
    pub fn scene_text(&mut self, path: &Path, text: &str) -> Result<Scene, LoadError> {
        let mut report = FileReport::new(path, Arc::from(text));
        let parsed = parse_typed::<SceneFile>(text, scene_walk_schema(), &mut report);
        let mut species = Vec::new();
        let mut failed = None;
        if let Some((file, doc)) = &parsed {
            report.diagnostics.extend(scene_checks::check(file, doc));
            for (i, p) in file.population.iter().enumerate() {
                let key = KeyPath::parse("population").index(i).key("species");
                match assets::resolve(path, &p.species) {
                    Err(problem) => report
                        .diagnostics
                        .push(path_diagnostic(&problem, &key, doc, "species")),
                    Ok(species_path) => match self.species(&species_path) {
                        Ok(s) => species.push(s),
                        Err(e) => {
                            report.diagnostics.push(
                                Diagnostic::error(
                                    "invalid-species",
                                    key.to_string(),
                                    format!("species `{}` is not valid", p.species),
                                )
                                .at(doc.value_span(&key))
                                .label("see that file's errors"),
                            );
                            failed.get_or_insert((species_path, e));
                        }
                    },
                }
            }
            scene_checks::species_fit(file, doc, &species, &mut report);
            scene_checks::unheard_events(&species, doc, &mut report);
            scene_checks::per_step_noise(file, doc, &mut species, &mut report);
        }
        report.sort();
        let ok = !report.has_errors();
        self.reports.push(report);
        match (parsed, ok, failed) {
            (_, _, Some((species, source))) => Err(LoadError::Species {
                scene: path.to_owned(),
                species,
                source: Box::new(source),
            }),
            (Some((file, _)), true, None) => Ok(Scene {
                file,
                path: path.to_owned(),
                species,
            }),
            _ => Err(self.invalid("scene", &canonical(path))),
        }
    }

    /// Loads a file of either kind (told apart by its content); errors land in the reports.
    ///
    /// # Errors
    /// As [`Loader::species`] and [`Loader::scene`].
    pub fn any(&mut self, path: &Path) -> Result<FileKind, LoadError> {
        let text = self.read(path)?;
        let kind = detect_kind(&text);
        match kind {
            FileKind::Scene => self.scene(path).map(|_| kind),
            FileKind::Species => self.species(path).map(|_| kind),
        }
    }
}

/// Loads a scene and its species.
///
/// # Errors
/// See [`Loader::scene`].
pub fn load_scene(path: &Path) -> Result<Scene, LoadError> {
    Loader::new().scene(path)
}

/// Loads one species file.
///
/// # Errors
/// See [`Loader::species`].
pub fn load_species(path: &Path) -> Result<Species, LoadError> {
    Loader::new().species(path)
}
