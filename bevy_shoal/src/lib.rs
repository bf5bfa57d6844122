//! Shoal in a Bevy game: species and scene files as assets, the world stepped in
//! `FixedUpdate` and every fish mirrored into an entity, bodies the game moves that the
//! fish see, commands for game code, messages for what happened, and species
//! hot-reloaded while the game runs.
//!
//! ```no_run
//! use bevy_app::{App, Update};
//! use bevy_asset::AssetPlugin;
//! use bevy_ecs::prelude::*;
//! use bevy_shoal::{FishCaught, ShoalBody, ShoalCommands, ShoalPlugin};
//! use bevy_transform::components::Transform;
//!
//! fn setup(mut commands: Commands) {
//!     // The player: tetras flee a "predator", the sharks leave a non-edible body alone.
//!     commands.spawn((ShoalBody::new("diver"), Transform::default()));
//!     commands.drop_food(bevy_math::Vec3::new(0.0, 8.0, 0.0), 20);
//! }
//!
//! fn crunch(mut caught: MessageReader<FishCaught>) {
//!     for c in caught.read() {
//!         println!("{:?} ate {:?} at {}", c.predator, c.prey, c.at);
//!     }
//! }
//!
//! App::new()
//!     .add_plugins(AssetPlugin::default())
//!     .add_plugins(ShoalPlugin::new("species/scenes/aquarium.toml"))
//!     .add_systems(bevy_app::Startup, setup)
//!     .add_systems(Update, crunch);
//! ```

#![expect(
    clippy::needless_pass_by_value,
    reason = "Bevy systems take their resources (`Res`) by value"
)]

mod assets;
mod commands;
mod components;
mod despawn;
mod drive;
mod follow;
mod messages;
mod mirror;
mod perception;
mod plugin;
mod shoal;

pub use assets::{SceneLoader, ShoalAssetError, ShoalScene, ShoalSpecies, SpeciesLoader};
pub use commands::ShoalCommands;
pub use components::{
    DrivenFish, Fish, FishPose, FishSpecies, FishState, FishSwim, FishVelocity, Motivations,
    ShoalBody, StateHandle, WatchPerception,
};
pub use messages::{
    EventEmitted, FishCaught, FishChangedState, FoodEaten, SceneFailed, SceneReady,
};
pub use perception::{LastTransition, Perception, Sensed};
pub use plugin::{ShoalPlugin, ShoalSystems};
pub use shoal::{Shoal, ShoalError, size_of, transform_of};
