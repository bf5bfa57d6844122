//! [`ShoalPlugin`]: the scene as an asset, its world stepped in `FixedUpdate` and
//! mirrored into entities.

use std::path::PathBuf;

use bevy_app::{
    App, FixedUpdate, Plugin, RunFixedMainLoop, RunFixedMainLoopSystems, Startup, Update,
};
use bevy_asset::io::file::FileAssetReader;
use bevy_asset::{AssetApp, AssetPlugin};
use bevy_ecs::resource::Resource;
use bevy_ecs::schedule::{IntoScheduleConfigs, SystemSet};
use bevy_ecs::system::Res;

use crate::assets::{Failures, SceneLoader, ShoalScene, ShoalSpecies, SpeciesLoader};
use crate::messages::{
    EventEmitted, FishCaught, FishChangedState, FoodEaten, SceneFailed, SceneReady,
};
use crate::shoal::Shoal;
use crate::{despawn, drive, follow, mirror, perception};

/// Runs a Shoal scene in a Bevy app: add it after Bevy's `AssetPlugin` (the species
/// files are read from its folder).
///
/// Every `FixedUpdate` (at the scene's `dt`, which the plugin sets as the fixed
/// timestep) it drives the [`crate::ShoalBody`] entities' bodies, steps the world, and
/// mirrors every fish into an entity with [`crate::Fish`], `Transform`,
/// [`crate::FishVelocity`], [`crate::FishPose`], [`crate::FishSpecies`],
/// [`crate::FishState`] and [`crate::Motivations`], then writes what happened as
/// messages. Every frame each fish's `Transform` is drawn between its last two
/// fixed-step poses (unless [`ShoalPlugin::interpolate`] is off). Saving any file the
/// scene reads while the app runs changes the fish already swimming.
#[derive(Debug, Clone)]
pub struct ShoalPlugin {
    /// The scene's asset path, e.g. `species/scenes/default.toml`; `None` runs nothing
    /// until [`crate::ShoalCommands::load_scene`].
    pub scene: Option<String>,
    /// Draw each fish entity's `Transform` between fixed steps, every frame (on by
    /// default): smooth at any frame rate, one fixed step behind the world.
    pub interpolate: bool,
}

impl ShoalPlugin {
    /// Runs the scene at asset path `scene`.
    #[must_use]
    pub fn new(scene: impl Into<String>) -> Self {
        Self {
            scene: Some(scene.into()),
            interpolate: true,
        }
    }

    /// Runs no scene until game code loads one ([`crate::ShoalCommands::load_scene`]).
    #[must_use]
    pub fn without_scene() -> Self {
        Self {
            scene: None,
            interpolate: true,
        }
    }

    /// Each `Transform` is the fish's pose at the last fixed step, not drawn between
    /// steps.
    #[must_use]
    pub fn without_interpolation(mut self) -> Self {
        self.interpolate = false;
        self
    }
}

/// The diagnostics of the loaders' last failed loads, for [`SceneFailed`].
#[derive(Resource, Debug, Clone)]
pub(crate) struct LoadFailures(pub Failures);

/// The plugin's systems in `FixedUpdate`, in this order (and, every frame,
/// [`ShoalSystems::Interpolate`]): order game systems that read the fish after
/// [`ShoalSystems::Mirror`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShoalSystems {
    /// Bodies are put where their entities are.
    Drive,
    /// The world takes one step.
    Step,
    /// Entities are brought up to date and messages written.
    Mirror,
    /// Every frame, after the fixed steps (in `RunFixedMainLoop`): each fish entity's
    /// `Transform` is drawn between its last two fixed-step poses.
    Interpolate,
}

impl Plugin for ShoalPlugin {
    fn build(&self, app: &mut App) {
        let folder = app
            .get_added_plugins::<AssetPlugin>()
            .first()
            .map_or_else(|| "assets".to_owned(), |p| p.file_path.clone());
        let root: PathBuf = FileAssetReader::get_base_path().join(folder);
        let scenes = SceneLoader::new(root.clone());
        let species = SpeciesLoader {
            failures: scenes.failures.clone(),
            ..SpeciesLoader::new(root)
        };
        let mut shoal = self.scene.clone().map_or_else(Shoal::empty, Shoal::new);
        shoal.set_interpolation(self.interpolate);
        app.init_asset::<ShoalScene>()
            .init_asset::<ShoalSpecies>()
            .insert_resource(LoadFailures(scenes.failures.clone()))
            .register_asset_loader(scenes)
            .register_asset_loader(species)
            .add_message::<FishChangedState>()
            .add_message::<FishCaught>()
            .add_message::<FoodEaten>()
            .add_message::<EventEmitted>()
            .add_message::<SceneReady>()
            .add_message::<SceneFailed>()
            .insert_resource(shoal)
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
            .add_systems(Startup, say_if_unlogged)
            .add_systems(
                Update,
                (follow::request_scene, follow::follow_scene).chain(),
            )
            .add_systems(
                FixedUpdate,
                (
                    (drive::drive_bodies, perception::watch).in_set(ShoalSystems::Drive),
                    mirror::step_world.in_set(ShoalSystems::Step),
                    (
                        mirror::mirror_fish,
                        mirror::mirror_swim,
                        mirror::write_messages,
                        perception::write_perception,
                    )
                        .chain()
                        .in_set(ShoalSystems::Mirror),
                ),
            )
            .add_systems(
                RunFixedMainLoop,
                mirror::interpolate
                    .run_if(interpolating)
                    .in_set(ShoalSystems::Interpolate)
                    .in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
            );
    }
}

/// Whether the fish entities' transforms are drawn between steps.
fn interpolating(shoal: Res<Shoal>) -> bool {
    shoal.interpolates()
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
