//! What happened in a step, as Bevy messages: read them with `MessageReader` to drive
//! sound and effects. Each is written once per event, after the step it happened in,
//! in the runtime's log order (fish by fish).

use bevy_ecs::entity::Entity;
use bevy_ecs::message::Message;
use bevy_math::Vec3;
use std::sync::Arc;

/// A fish took a transition.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct FishChangedState {
    /// The fish's entity.
    pub fish: Entity,
    /// The state it left.
    pub from: Arc<str>,
    /// The state it entered.
    pub to: Arc<str>,
    /// The guard that fired, as written in the transition's `when`.
    pub guard: Arc<str>,
}

/// A scene is running: the first load, a scene put in place of another
/// ([`crate::ShoalCommands::load_scene`]), or a saved file taken up.
#[derive(Message, Debug, Clone, PartialEq, Eq)]
pub struct SceneReady {
    /// The scene's asset path.
    pub scene: String,
    /// Its `name`.
    pub name: String,
    /// Fish in its world.
    pub fish: usize,
    /// True when a new world was built (its fish entities are new); false when a saved
    /// species was swapped into the running world (fish, places and entities kept).
    pub fresh: bool,
}

/// A scene could not be loaded (or a saved file taken up): the world that ran before,
/// if any, keeps running.
#[derive(Message, Debug, Clone, PartialEq, Eq)]
pub struct SceneFailed {
    /// The scene's asset path.
    pub scene: String,
    /// What is wrong, one rendered report per file with errors (file, line, column, key),
    /// or why the file could not be read.
    pub diagnostics: Vec<String>,
}

/// A predator caught a fish (or an `edible` body); the prey's entity is despawned in the
/// same step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct FishCaught {
    /// The predator's entity.
    pub predator: Entity,
    /// The prey's entity.
    pub prey: Entity,
    /// Where the prey was caught.
    pub at: Vec3,
}

/// A fish ate an item of food.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct FoodEaten {
    /// The fish's entity.
    pub fish: Entity,
    /// Where the item was.
    pub at: Vec3,
}

/// A fish emitted an event (an action's `emit`); others in range hear it next step.
#[derive(Message, Debug, Clone, PartialEq)]
pub struct EventEmitted {
    /// The fish's entity.
    pub fish: Entity,
    /// The event's name.
    pub event: Arc<str>,
    /// Where the fish was.
    pub at: Vec3,
}
