//! What a mirrored fish entity carries, and the component that makes any entity a body
//! the fish see.

use std::sync::Arc;

use bevy_ecs::component::Component;
use shoal_runtime::mind::motivation::{MAX_MOTIVATIONS, Model, Motive};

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
/// the fish that changed state. Compare it with a [`StateHandle`] (`state.is(&fleeing)`)
/// rather than by name.
#[derive(Component, Debug, Clone, PartialEq, Eq)]
pub struct FishState {
    /// Index of the fish's species in the scene's `population`.
    pub species: u16,
    /// Index in the species' states (the compiled machine's order).
    pub index: u16,
    /// The state's name.
    pub name: Arc<str>,
}

impl FishState {
    /// Whether the fish is in the state `handle` names (of its own species).
    #[must_use]
    pub fn is(&self, handle: &StateHandle) -> bool {
        self.species == handle.species
            && (Arc::ptr_eq(&self.name, &handle.name) || self.name == handle.name)
    }
}

/// A state of one species, resolved once from its name by
/// [`crate::Shoal::state_handle`], to compare with [`FishState::is`]. While the species
/// is unchanged the comparison is two integers and a pointer; it stays right after a hot
/// reload renumbers the states.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct StateHandle {
    /// Index of the species in the scene's `population`.
    pub species: u16,
    /// The state's name, shared with the [`FishState`]s that are in it.
    pub name: Arc<str>,
}

/// A fish's velocity after the last fixed step, m/s in world axes (for animation
/// blending, sound and trails).
#[derive(Component, Debug, Clone, Copy, PartialEq, Default)]
pub struct FishVelocity(pub bevy_math::Vec3);

/// Where a fish was at the last two fixed steps ([`crate::Shoal::pose`]). With
/// interpolation on (the default, [`crate::ShoalPlugin::interpolate`]) its entity's
/// `Transform` is drawn between them every frame, by how far the frame is into the next
/// fixed step: one step behind the world, and smooth at any frame rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FishPose {
    /// At the step before the last (its place when it first came into the water, for a
    /// new fish).
    pub previous: bevy_transform::components::Transform,
    /// At the last step: where the fish is in the world now.
    pub current: bevy_transform::components::Transform,
}

impl FishPose {
    /// The pose `fraction` (0 to 1) of the way from `previous` to `current`: the place
    /// on the straight segment between them, the rotation normalised-lerped (a fixed
    /// step turns a fish by a few degrees, where it is as good as a slerp and cheaper).
    #[must_use]
    pub fn at(&self, fraction: f32) -> bevy_transform::components::Transform {
        let (a, b) = (&self.previous, &self.current);
        bevy_transform::components::Transform {
            translation: a.translation.lerp(b.translation, fraction),
            rotation: a.rotation.lerp(b.rotation, fraction),
            scale: b.scale,
        }
    }
}

/// Put this on one fish entity to see what it perceives: after every step the plugin
/// writes its [`crate::Perception`] on it. The runtime explains one fish at a time; with
/// several marked, the plugin watches the first it finds and warns once.
#[derive(Component, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WatchPerception;

/// A fish's motivations, in its species' declaration order.
///
/// It holds what the runtime keeps of each (its stock) and the species' compiled models,
/// and makes the values when read: mirroring copies a few numbers per fish.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct Motivations {
    /// The motivations' names, shared by every fish of the species.
    pub names: Arc<[String]>,
    /// Each motivation's model (the fish's own, where it drew its own values).
    pub(crate) models: Arc<[Model]>,
    /// Each motivation's stock after the last step.
    pub(crate) stock: [f32; MAX_MOTIVATIONS],
    /// The plugin's count of species reloads when `models` was taken.
    pub(crate) generation: u32,
}

impl Motivations {
    /// The values after the last step, in the order of [`Motivations::names`].
    #[must_use]
    pub fn values(&self) -> impl ExactSizeIterator<Item = f32> + '_ {
        self.models
            .iter()
            .zip(&self.stock)
            .map(|(model, &stock)| model.value(stock))
    }

    /// The value of the motivation called `name`, if the species has one.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f32> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(self.models.get(i)?.value(*self.stock.get(i)?))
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
