//! Species and scene files as Bevy assets, read by `shoal-schema`'s loader.
//!
//! The asset server reads the files (so it watches them for hot reload): the scene
//! loader reads the scene, then each species it names as a *loader dependency*, so that
//! saving a species file reloads the scene asset, and hands those texts to the schema's
//! [`Loader`]. A file with errors logs its located diagnostics and fails the load; Bevy
//! then keeps the last good version of the asset.

use std::path::{Path, PathBuf};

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
}

/// Loads species files as [`ShoalSpecies`].
#[derive(TypePath, Debug, Clone)]
pub struct SpeciesLoader {
    /// As [`SceneLoader::root`].
    pub root: PathBuf,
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

/// Logs every report of `loader` that has findings, rendered with file, line and column.
fn log_reports(loader: &Loader) {
    for report in loader.reports() {
        if report.has_errors() {
            error!("{}", report.render(false));
        }
    }
}

/// The loader's verdict as the asset's result.
fn verdict<T>(
    loader: &Loader,
    path: &AssetPath<'_>,
    result: Result<T, LoadError>,
) -> Result<T, ShoalAssetError> {
    result.map_err(|source| {
        log_reports(loader);
        ShoalAssetError::Invalid {
            path: path.to_string(),
            source: Box::new(source),
        }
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
        let mut loader = Loader::new();
        // The species the scene names, read through the asset server so that it watches
        // them; a scene that does not parse is left to the schema to report.
        if let Ok(file) = toml::from_str::<SceneFile>(&text) {
            for population in &file.population {
                let Ok(species) = path.resolve_embed_str(&population.species) else {
                    continue;
                };
                if let Ok(bytes) = load_context.read_asset_bytes(species.clone()).await
                    && let Ok(species_text) = String::from_utf8(bytes)
                {
                    loader.provide(&on_disk(&self.root, &species), species_text);
                }
            }
        }
        let scene = loader.scene_text(&on_disk(&self.root, &path), &text);
        verdict(&loader, &path, scene).map(ShoalScene)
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
        let file = on_disk(&self.root, &path);
        loader.provide(&file, text);
        let species = loader.species(&file);
        verdict(&loader, &path, species).map(ShoalSpecies)
    }

    fn extensions(&self) -> &[&str] {
        &["toml"]
    }
}
