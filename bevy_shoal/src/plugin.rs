//! [`ShoalPlugin`]: the scene as an asset, its world stepped in `FixedUpdate` and
//! mirrored into entities.

use std::path::PathBuf;

use bevy_app::{App, FixedUpdate, Plugin, Startup, Update};
use bevy_asset::io::file::FileAssetReader;
use bevy_asset::{AssetApp, AssetPlugin};
use bevy_ecs::schedule::{IntoScheduleConfigs, SystemSet};

use crate::assets::{SceneLoader, ShoalScene, ShoalSpecies, SpeciesLoader};
use crate::messages::{EventEmitted, FishCaught, FishChangedState, FoodEaten};
use crate::shoal::Shoal;
use crate::{despawn, drive, follow, mirror};

/// Runs a Shoal scene in a Bevy app: add it after Bevy's `AssetPlugin` (the species
/// files are read from its folder).
///
/// Every `FixedUpdate` (at the scene's `dt`, which the plugin sets as the fixed
/// timestep) it drives the [`crate::ShoalBody`] entities' bodies, steps the world, and
/// mirrors every fish into an entity with [`crate::Fish`], `Transform`,
/// [`crate::FishSpecies`], [`crate::FishState`] and [`crate::Motivations`], then writes
/// what happened as messages. Saving a species file while the app runs changes the
/// fish already swimming.
#[derive(Debug, Clone)]
pub struct ShoalPlugin {
    /// The scene's asset path, e.g. `species/scenes/default.toml`.
    pub scene: String,
}

impl ShoalPlugin {
    /// Runs the scene at asset path `scene`.
    #[must_use]
    pub fn new(scene: impl Into<String>) -> Self {
        Self {
            scene: scene.into(),
        }
    }
}

/// The plugin's systems in `FixedUpdate`, in this order: order game systems that read
/// the fish after [`ShoalSystems::Mirror`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShoalSystems {
    /// Bodies are put where their entities are.
    Drive,
    /// The world takes one step.
    Step,
    /// Entities are brought up to date and messages written.
    Mirror,
}

impl Plugin for ShoalPlugin {
    fn build(&self, app: &mut App) {
        let folder = app
            .get_added_plugins::<AssetPlugin>()
            .first()
            .map_or_else(|| "assets".to_owned(), |p| p.file_path.clone());
        let root: PathBuf = FileAssetReader::get_base_path().join(folder);
        app.init_asset::<ShoalScene>()
            .init_asset::<ShoalSpecies>()
            .register_asset_loader(SceneLoader { root: root.clone() })
            .register_asset_loader(SpeciesLoader { root })
            .add_message::<FishChangedState>()
            .add_message::<FishCaught>()
            .add_message::<FoodEaten>()
            .add_message::<EventEmitted>()
            .insert_resource(Shoal::new(self.scene.clone()))
            .add_observer(despawn::retire_removed)
            .configure_sets(
                FixedUpdate,
                (
                    ShoalSystems::Drive,
                    ShoalSystems::Step,
                    ShoalSystems::Mirror,
                )
                    .chain(),
            )
            .add_systems(Startup, (follow::request_scene, say_if_unlogged))
            .add_systems(Update, follow::follow_scene)
            .add_systems(
                FixedUpdate,
                (
                    drive::drive_bodies.in_set(ShoalSystems::Drive),
                    mirror::step_world.in_set(ShoalSystems::Step),
                    (
                        mirror::mirror_fish,
                        mirror::mirror_swim,
                        mirror::write_messages,
                    )
                        .chain()
                        .in_set(ShoalSystems::Mirror),
                ),
            );
    }
}

/// Says on stderr, once at start, that no log subscriber is installed: the species'
/// diagnostics and the plugin's warnings are log records, and would vanish unseen.
fn say_if_unlogged() {
    if !bevy_log::tracing::dispatcher::has_been_set() {
        eprintln!(
            "shoal: no log subscriber is installed (Bevy's `LogPlugin`, in `DefaultPlugins`, \
             or your own), so species diagnostics and Shoal's warnings will not be shown"
        );
    }
}
