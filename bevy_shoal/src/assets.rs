//! Species and scene files as Bevy assets, read by `shoal-schema`'s loader.
//!
//! The asset server reads the files (so it watches them for hot reload): the scene
//! loader reads the scene, then every file it stands on as a *loader dependency* (each
//! species it names, the files those `extends`, their `look.model`s), so that saving any
//! of them reloads the scene asset, and hands the texts to the schema's [`Loader`]. A
//! file with errors logs its located diagnostics once and fails the load; Bevy then
//! keeps the last good version of the asset.
//!
//! Each file has one loader: `.toml` files are the scene loader's (the asset server
//! picks a loader by extension when it retries a failed reload, and a scene read as a
//! species would report false errors). The species loader is picked by its asset type
//! only: `server.load::<ShoalSpecies>(path)`.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use bevy_asset::io::Reader;
use bevy_asset::{Asset, AssetLoader, AssetPath, LoadContext};
use bevy_log::error;
use bevy_reflect::TypePath;
use shoal_schema::{LoadError, Loader, Scene, SceneFile, Species};

/// A scene file and every species it names, validated.
#[derive(Asset, TypePath, Debug, Clone)]
pub struct ShoalScene(pub Scene);

/// One species file, validated.
#[derive(Asset, TypePath, Debug, Clone)]
pub struct ShoalSpecies(pub Species);

/// Why a species or scene asset did not load.
#[derive(Debug, thiserror::Error)]
pub enum ShoalAssetError {
    /// The file, or a species it names, could not be read.
    #[error("could not read `{path}`: {source}")]
    Read {
        /// The asset.
        path: String,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A species file was loaded as a scene: ask for it by type,
    /// `server.load::<ShoalSpecies>(path)`.
    #[error("`{path}` is a species file, not a scene: load it as `ShoalSpecies`")]
    NotAScene {
        /// The asset.
        path: String,
    },
    /// The file is not valid; the diagnostics were logged, located.
    #[error("`{path}` has errors (logged above): the last good version stays in use")]
    Invalid {
        /// The asset.
        path: String,
        /// The schema's verdict.
        #[source]
        source: Box<LoadError>,
    },
}

/// Loads scene files (`.toml` with a `population`) as [`ShoalScene`].
#[derive(TypePath, Debug, Clone)]
pub struct SceneLoader {
    /// The folder the default asset source reads: species files name their models and
    /// the files they extend relative to themselves, on disk.
    pub root: PathBuf,
    /// What the last failed load of each asset said, shared with the plugin.
    pub(crate) failures: Failures,
}

/// Loads species files as [`ShoalSpecies`], when asked for by type.
#[derive(TypePath, Debug, Clone)]
pub struct SpeciesLoader {
    /// As [`SceneLoader::root`].
    pub root: PathBuf,
    /// As [`SceneLoader`]'s.
    pub(crate) failures: Failures,
}

impl SceneLoader {
    /// A scene loader reading the files under `root` on disk.
    #[must_use]
    pub fn new(root: PathBuf) -> Self {
        Self {
            root,
            failures: Failures::default(),
        }
    }
}

impl SpeciesLoader {
    /// A species loader reading the files under `root` on disk.
    #[must_use]
    pub fn new(root: PathBuf) -> Self {
        Self {
            root,
            failures: Failures::default(),
        }
    }
}

/// Per asset path, the diagnostics its last failed load logged (cleared when it loads).
///
/// The asset server retries a failed reload untyped, reading the same text again: the
/// same verdict is not logged twice.
#[derive(Debug, Clone, Default)]
pub(crate) struct Failures(Arc<Mutex<std::collections::HashMap<String, Vec<String>>>>);

impl Failures {
    /// Records `diagnostics` as `path`'s failure; false when they were its last already.
    fn record(&self, path: &str, diagnostics: Vec<String>) -> bool {
        let mut map = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if map.get(path) == Some(&diagnostics) {
            return false;
        }
        map.insert(path.to_owned(), diagnostics);
        true
    }

    /// Forgets `path`'s failure: it loaded.
    fn clear(&self, path: &str) {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .remove(path);
    }

    /// What `path`'s last failed load said, if it failed.
    pub(crate) fn of(&self, path: &str) -> Option<Vec<String>> {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get(path)
            .cloned()
    }
}

/// Reads the whole asset as UTF-8 text.
async fn read_text(
    reader: &mut dyn Reader,
    path: &AssetPath<'_>,
) -> Result<String, ShoalAssetError> {
    let read = |source: Box<dyn std::error::Error + Send + Sync>| ShoalAssetError::Read {
        path: path.to_string(),
        source,
    };
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .await
        .map_err(|e| read(e.into()))?;
    String::from_utf8(bytes).map_err(|e| read(e.into()))
}

/// Diagnostics that only point at another file's errors (a scene's broken species, a
/// species' broken parent): that file's own report says what is wrong.
const POINTERS: [&str; 2] = ["invalid-species", "invalid-parent"];

/// Every report of `loader` with errors of its own, rendered with file, line and column
/// (a report whose only errors are [`POINTERS`] is left out).
fn rendered_errors(loader: &Loader) -> Vec<String> {
    loader
        .reports()
        .iter()
        .filter(|r| {
            r.diagnostics
                .iter()
                .any(|d| d.is_error() && !POINTERS.contains(&d.code))
        })
        .map(|r| r.render(false))
        .collect()
}

/// The loader's verdict as the asset's result; a failure's diagnostics are logged, once
/// for the same text.
fn verdict<T>(
    loader: &Loader,
    failures: &Failures,
    path: &AssetPath<'_>,
    result: Result<T, LoadError>,
) -> Result<T, ShoalAssetError> {
    let key = path.to_string();
    match result {
        Ok(asset) => {
            failures.clear(&key);
            Ok(asset)
        }
        Err(source) => {
            let mut said = rendered_errors(loader);
            if said.is_empty() {
                said.push(source.to_string());
            }
            if failures.record(&key, said.clone()) {
                for report in said {
                    error!("{report}");
                }
            }
            Err(ShoalAssetError::Invalid {
                path: key,
                source: Box::new(source),
            })
        }
    }
}

/// The files a species' text stands on, as asset paths: the file it `extends` and its
/// `look.model`, each relative to the species.
fn stands_on(species: &AssetPath<'_>, text: &str) -> Vec<AssetPath<'static>> {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return Vec::new();
    };
    let extends = table.get("extends").and_then(toml::Value::as_str);
    let model = table
        .get("look")
        .and_then(|l| l.get("model"))
        .and_then(toml::Value::as_str);
    [extends, model]
        .into_iter()
        .flatten()
        .filter_map(|p| species.resolve_embed_str(p).ok())
        .map(AssetPath::into_owned)
        .collect()
}

/// Reads species `species` and every file it stands on through the asset server, so
/// that each is a dependency of the asset being loaded, and gives `loader` the texts.
async fn read_species_files(
    load_context: &mut LoadContext<'_>,
    root: &Path,
    species: AssetPath<'static>,
    loader: &mut Loader,
) {
    let mut queue = vec![species];
    let mut seen = std::collections::HashSet::new();
    while let Some(path) = queue.pop() {
        // A bounded walk: an `extends` loop is the schema's to report.
        if !seen.insert(path.clone()) || seen.len() > 64 {
            continue;
        }
        let Ok(bytes) = load_context.read_asset_bytes(path.clone()).await else {
            continue;
        };
        let is_toml = path
            .path()
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if is_toml && let Ok(text) = String::from_utf8(bytes) {
            queue.extend(stands_on(&path, &text));
            loader.provide(&on_disk(root, &path), text);
        }
    }
}

/// Whether `text` is plainly a species file (a `body` or `states`, no `population`):
/// a species asked for without its type reaches the scene loader, which says so rather
/// than report a species' keys as a scene's errors.
fn is_species_file(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| {
        !t.contains_key("population") && (t.contains_key("body") || t.contains_key("states"))
    })
}

/// Where asset `path` is on disk under `root`.
fn on_disk(root: &Path, path: &AssetPath<'_>) -> PathBuf {
    root.join(path.path())
}

impl AssetLoader for SceneLoader {
    type Asset = ShoalScene;
    type Settings = ();
    type Error = ShoalAssetError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        (): &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<ShoalScene, ShoalAssetError> {
        let path = load_context.path().clone_owned();
        let text = read_text(reader, &path).await?;
        if is_species_file(&text) {
            return Err(ShoalAssetError::NotAScene {
                path: path.to_string(),
            });
        }
        let mut loader = Loader::new();
        // The files the scene stands on, read through the asset server so that it
        // watches them; a scene that does not parse is left to the schema to report.
        if let Ok(file) = toml::from_str::<SceneFile>(&text) {
            for population in &file.population {
                if let Ok(species) = path.resolve_embed_str(&population.species) {
                    let species = species.into_owned();
                    read_species_files(load_context, &self.root, species, &mut loader).await;
                }
            }
        }
        let scene = loader.scene_text(&on_disk(&self.root, &path), &text);
        verdict(&loader, &self.failures, &path, scene).map(ShoalScene)
    }

    fn extensions(&self) -> &[&str] {
        &["toml"]
    }
}

impl AssetLoader for SpeciesLoader {
    type Asset = ShoalSpecies;
    type Settings = ();
    type Error = ShoalAssetError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        (): &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<ShoalSpecies, ShoalAssetError> {
        let path = load_context.path().clone_owned();
        let text = read_text(reader, &path).await?;
        let mut loader = Loader::new();
        for parent in stands_on(&path, &text) {
            read_species_files(load_context, &self.root, parent, &mut loader).await;
        }
        let file = on_disk(&self.root, &path);
        loader.provide(&file, text);
        let species = loader.species(&file);
        verdict(&loader, &self.failures, &path, species).map(ShoalSpecies)
    }

    /// None: `.toml` is the scene loader's, and this one is found by its asset type.
    fn extensions(&self) -> &[&str] {
        &[]
    }
}
