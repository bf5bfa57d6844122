//! What a mirrored fish entity carries, and the component that makes any entity a body
//! the fish see.

use std::sync::Arc;

use bevy_ecs::component::Component;
use shoal_runtime::mind::motivation::MAX_MOTIVATIONS;

/// A fish of the running world, mirrored into this entity after every step: its
/// `Transform` (position, heading and bank), [`FishSpecies`], [`FishState`] and
/// [`Motivations`].
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fish {
    /// Its id in the runtime's world (`shoal_runtime::World`): its index in spawn order.
    pub id: u32,
}

/// The species of a fish, as its scene's population lists it.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct FishSpecies {
    /// Index in the scene's `population`.
    pub index: usize,
    /// The species' `name`.
    pub name: Arc<str>,
}

/// The state a fish is in; written only when it changes, so `Changed<FishState>` finds
/// the fish that changed state.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct FishState {
    /// Index in the species' states (the compiled machine's order).
    pub index: u16,
    /// The state's name.
    pub name: Arc<str>,
}

/// The values of a fish's motivations, in its species' declaration order.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct Motivations {
    /// The motivations' names, shared by every fish of the species.
    pub names: Arc<[String]>,
    /// Their values after the last step (inline: no allocation per fish).
    pub(crate) values: [f32; MAX_MOTIVATIONS],
}

impl Motivations {
    /// The values after the last step, in the order of [`Motivations::names`].
    #[must_use]
    pub fn values(&self) -> &[f32] {
        &self.values[..self.names.len().min(MAX_MOTIVATIONS)]
    }

    /// The value of the motivation called `name`, if the species has one.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f32> {
        let i = self.names.iter().position(|n| n == name)?;
        self.values().get(i).copied()
    }
}

/// Makes this entity a body the fish perceive: every fixed step its `Transform`'s
/// translation is where the body is, and its change since the last step its velocity.
/// The species must be one of the scene's with `body.motion = "host"` (its tags and
/// radius are what the fish see): the entity claims a body of that species the scene
/// placed and nobody claimed yet, or else a new one. Removing the component (or the
/// entity) takes the body out of the water.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct ShoalBody {
    /// The host-moved species it is, by `name`.
    pub species: String,
}

impl ShoalBody {
    /// A body of the host-moved species `species`.
    #[must_use]
    pub fn new(species: impl Into<String>) -> Self {
        Self {
            species: species.into(),
        }
    }
}

/// The fish a [`ShoalBody`] entity drives, and where it was at the last step (for its
/// velocity). Inserted by the plugin.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct DrivenFish {
    /// Its id in the runtime's world.
    pub id: u32,
    /// Its position at the last step, in world axes.
    pub last: bevy_math::Vec3,
}

/// How a fish's body bends after the last step, for a game that bends its own rig:
/// each backbone joint's angle (radians, the swimming wave of `docs/model.md`,
/// "Swimming") and how strongly the tail beats (1 to 0: a burst-and-coast fish beats
/// through its kicks and is straight while it glides). Mirrored only onto fish entities
/// that carry it: insert `FishSwim::default()` on those you draw bent.
#[derive(Component, Debug, Clone, Copy, PartialEq, Default)]
pub struct FishSwim {
    /// Each joint's angle from the nose back, radians.
    pub joint_angles: [f32; FishSwim::JOINTS],
    /// How strongly the tail beats, 1 to 0.
    pub beat: f32,
}

impl FishSwim {
    /// Joints mirrored: the shipped glTF fish's `spine.00` to `spine.07`.
    pub const JOINTS: usize = 8;
}
