//! The running world as a Bevy resource, and the names its mirrored components share.

use std::sync::Arc;

use bevy_asset::Handle;
use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use bevy_math::{Quat, Vec3};
use bevy_transform::components::Transform;
use shoal_runtime::World;
use shoal_runtime::body::locomotion::body_axes;
use shoal_schema::Scene;

use crate::assets::ShoalScene;
use crate::components::{
    Fish, FishPose, FishSpecies, FishState, FishVelocity, Motivations, StateHandle,
};
use crate::perception::LastTransition;

/// What a [`Shoal`] query could not answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShoalError {
    /// No scene runs yet (still loading, failed, or none asked for).
    #[error("no scene runs yet")]
    NotRunning,
    /// The scene has no species of that name.
    #[error("the scene has no species `{species}` (it has: {})", known.join(", "))]
    UnknownSpecies {
        /// The name asked for.
        species: String,
        /// The scene's species.
        known: Vec<String>,
    },
    /// The species has no state of that name.
    #[error("species `{species}` has no state `{state}` (it has: {})", known.join(", "))]
    UnknownState {
        /// The species.
        species: String,
        /// The name asked for.
        state: String,
        /// The species' states.
        known: Vec<String>,
    },
}

/// The Shoal world of the app: the scene it runs and, once that has loaded, the world
/// stepping in `FixedUpdate` and which entity is which fish.
///
/// Switch scenes with [`crate::ShoalCommands::load_scene`] and
/// [`crate::ShoalCommands::unload_scene`]; a `Shoal` inserted in place of this one starts
/// afresh (the old scene's fish entities are despawned).
#[derive(Resource, Debug)]
pub struct Shoal {
    /// The scene asset's path, if a scene is wanted.
    pub(crate) path: Option<String>,
    /// The scene asset, once asked for.
    pub(crate) handle: Option<Handle<ShoalScene>>,
    /// The world, once the scene has loaded.
    pub(crate) running: Option<Running>,
    /// Whether fish entities' transforms are drawn between fixed steps.
    pub(crate) interpolate: bool,
    /// The next load builds a new world even if the scene is the one running.
    pub(crate) fresh: bool,
    /// What the last [`crate::SceneFailed`] said, so that a failure is sent once.
    pub(crate) last_failure: Option<Vec<String>>,
}

/// A world and its bookkeeping.
#[derive(Debug)]
pub(crate) struct Running {
    pub world: World,
    /// The scene it was built from (for telling a species' reload from the scene's).
    pub scene: Scene,
    /// Per fish id, its entity: a mirrored fish's, a [`crate::ShoalBody`]'s, or
    /// [`Entity::PLACEHOLDER`].
    pub entities: Vec<Entity>,
    /// Fish whose entities the last mirror despawned, so that messages about them (the
    /// prey of a catch) still name their entity.
    pub departed: Vec<(u32, Entity)>,
    pub names: Names,
    /// Per fish id, what its entity shows after the last step.
    pub staged: Vec<crate::mirror::Staged>,
    /// The same after the step before (swapped with `staged` each step), to draw
    /// between.
    pub previous: Vec<crate::mirror::Staged>,
    /// The (species, motivation) pairs whose `set_motivation` was already said not to
    /// last (a recomputed motivation).
    pub told_recomputed: std::collections::HashSet<(usize, String)>,
    /// Per fish id, its size against its species' typical fish ([`size_of`]), drawn
    /// when it came into the water; emptied when a species is reloaded.
    pub sizes: Vec<f32>,
    /// Species reloads so far: a [`Motivations`] taken before the last takes its models
    /// again.
    pub generation: u32,
    /// Per fish id, its last transition.
    pub transitions: crate::perception::Transitions,
    /// The fish the world probes for its [`crate::Perception`].
    pub watched: Option<usize>,
}

/// The names the mirrored components and messages share, per species.
#[derive(Debug, Default)]
pub(crate) struct Names {
    pub species: Vec<Arc<str>>,
    pub states: Vec<Vec<Arc<str>>>,
    pub motivations: Vec<Arc<[String]>>,
    /// Per species, its motivations' compiled models.
    pub models: Vec<Arc<[shoal_runtime::mind::motivation::Model]>>,
    /// Per species, each `[[transitions]]` entry's guard as written.
    pub guards: Vec<Vec<Arc<str>>>,
    pub events: Vec<Arc<str>>,
}

impl Names {
    /// The names of `world`'s species, states, motivations and events.
    pub fn of(world: &World) -> Self {
        let mut names = Self::default();
        for species in world.species() {
            names.species.push(Arc::from(species.name()));
            let states = species.machine.states.iter();
            names
                .states
                .push(states.map(|s| Arc::from(s.name.as_str())).collect());
            let motivations = species.file.motivations.keys().cloned();
            names
                .motivations
                .push(motivations.collect::<Vec<_>>().into());
            names.models.push(Arc::from(
                world.plan(names.models.len()).motivations.as_slice(),
            ));
            let guards = species.file.transitions.iter();
            names
                .guards
                .push(guards.map(|t| Arc::from(t.when.as_str())).collect());
        }
        names.events = world
            .event_names()
            .iter()
            .map(|e| Arc::from(e.as_str()))
            .collect();
        names
    }
}

impl Shoal {
    /// A Shoal that will run the scene at asset path `path` once it loads.
    #[must_use]
    pub fn new(path: impl Into<String>) -> Self {
        Self {
            path: Some(path.into()),
            ..Self::empty()
        }
    }

    /// A Shoal with no scene, until [`crate::ShoalCommands::load_scene`].
    #[must_use]
    pub fn empty() -> Self {
        Self {
            path: None,
            handle: None,
            running: None,
            interpolate: true,
            fresh: false,
            last_failure: None,
        }
    }

    /// Whether each fish entity's `Transform` is drawn between its last two fixed-step
    /// poses every frame ([`crate::FishPose`]); on unless the plugin was told otherwise.
    #[must_use]
    pub fn interpolates(&self) -> bool {
        self.interpolate
    }

    /// Turns interpolation on or off. Off, each `Transform` is the fish's pose at the
    /// last fixed step, written once per step.
    pub fn set_interpolation(&mut self, on: bool) {
        self.interpolate = on;
    }

    /// The asset path of the scene wanted (running, or loading to replace the one that
    /// runs).
    #[must_use]
    pub fn scene_path(&self) -> Option<&str> {
        self.path.as_deref()
    }

    /// A handle on state `state` of species `species`, to test fish with
    /// [`crate::FishState::is`].
    ///
    /// # Errors
    /// No world yet, or a species or state the scene lacks (the error lists those it
    /// has).
    pub fn state_handle(&self, species: &str, state: &str) -> Result<StateHandle, ShoalError> {
        let running = self.running.as_ref().ok_or(ShoalError::NotRunning)?;
        let names = &running.names;
        let index = names
            .species
            .iter()
            .position(|s| &**s == species)
            .ok_or_else(|| ShoalError::UnknownSpecies {
                species: species.to_owned(),
                known: names.species.iter().map(ToString::to_string).collect(),
            })?;
        let states = &names.states[index];
        let name =
            states
                .iter()
                .find(|s| &***s == state)
                .ok_or_else(|| ShoalError::UnknownState {
                    species: species.to_owned(),
                    state: state.to_owned(),
                    known: states.iter().map(ToString::to_string).collect(),
                })?;
        #[expect(clippy::cast_possible_truncation, reason = "species counts fit")]
        Ok(StateHandle {
            species: index as u16,
            name: name.clone(),
        })
    }

    /// Where fish `id` was at the last two fixed steps, if it is in the water and was
    /// mirrored (a fish new to the water was at its first place at both).
    #[must_use]
    pub fn pose(&self, id: u32) -> Option<FishPose> {
        self.running.as_ref()?.pose(id as usize)
    }

    /// Fish `id`'s last transition, with the guard that fired, if it took one.
    #[must_use]
    pub fn last_transition(&self, id: u32) -> Option<LastTransition> {
        self.running.as_ref()?.last_transition(id as usize)
    }

    /// The world, once the scene has loaded.
    #[must_use]
    pub fn world(&self) -> Option<&World> {
        self.running.as_ref().map(|r| &r.world)
    }

    /// The world, to change it from game code (prefer [`crate::ShoalCommands`], which
    /// keeps the entities in step).
    pub fn world_mut(&mut self) -> Option<&mut World> {
        self.running.as_mut().map(|r| &mut r.world)
    }

    /// The scene the world runs, once loaded.
    #[must_use]
    pub fn scene(&self) -> Option<&Scene> {
        self.running.as_ref().map(|r| &r.scene)
    }

    /// The entity of fish `id` (a mirrored fish or a body), if it has one.
    #[must_use]
    pub fn entity(&self, id: u32) -> Option<Entity> {
        let running = self.running.as_ref()?;
        let e = *running.entities.get(id as usize)?;
        (e != Entity::PLACEHOLDER).then_some(e)
    }
}

impl Running {
    /// Fish `id`'s motivation models: its species' shared ones, or its own.
    pub fn motivation_models(&self, id: usize) -> Arc<[shoal_runtime::mind::motivation::Model]> {
        let species = self.world.fish.species(id);
        let own = self.world.motivation_models(id);
        let shared = &self.names.models[species];
        if std::ptr::eq(own.as_ptr(), self.world.plan(species).motivations.as_ptr()) {
            shared.clone()
        } else {
            Arc::from(own)
        }
    }

    /// Fish `id`'s pose at the last two steps, as staged by the mirror.
    pub fn pose(&self, id: usize) -> Option<FishPose> {
        let size = *self.sizes.get(id)?;
        let current = self.staged.get(id).filter(|s| s.alive)?.transform(size);
        let previous = self
            .previous
            .get(id)
            .filter(|s| s.alive)
            .map_or(current, |s| s.transform(size));
        Some(FishPose { previous, current })
    }

    /// The entity a message about fish `id` names: its own, or the one just despawned.
    pub fn entity_of(&self, id: u32) -> Entity {
        match self.entities.get(id as usize) {
            Some(&e) if e != Entity::PLACEHOLDER => e,
            _ => self
                .departed
                .iter()
                .find(|&&(d, _)| d == id)
                .map_or(Entity::PLACEHOLDER, |&(_, e)| e),
        }
    }

    /// Takes fish `id` out of the water for good and unlinks its entity, which it
    /// returns ([`Entity::PLACEHOLDER`] for none).
    pub fn retire(&mut self, id: usize) -> Entity {
        self.world.retire(id);
        self.entities.get_mut(id).map_or(Entity::PLACEHOLDER, |e| {
            std::mem::replace(e, Entity::PLACEHOLDER)
        })
    }

    /// Records `entity` as fish `id`'s.
    pub fn link(&mut self, id: usize, entity: Entity) {
        if self.entities.len() <= id {
            self.entities.resize(id + 1, Entity::PLACEHOLDER);
        }
        self.entities[id] = entity;
    }

    /// The components of a new mirrored entity for fish `id`.
    pub fn fish_bundle(&self, id: usize) -> FishBundle {
        let species = self.world.fish.species(id);
        let state = self.world.fish.state(id);
        let motivations = &self.names.motivations[species];
        let f = self.world.fish.get(id);
        let transform = transform_of(f).with_scale(Vec3::splat(size_of(&self.world, id)));
        #[expect(clippy::cast_possible_truncation, reason = "fish ids and states fit")]
        (
            Fish { id: id as u32 },
            FishSpecies {
                index: species,
                name: self.names.species[species].clone(),
            },
            FishState {
                species: species as u16,
                index: state as u16,
                name: self.names.states[species][state].clone(),
            },
            Motivations {
                names: motivations.clone(),
                models: self.motivation_models(id),
                stock: f.motivation_stock,
                generation: self.generation,
            },
            transform,
            FishVelocity(to_bevy(f.vel)),
        )
    }
}

/// What a new mirrored fish entity carries.
pub(crate) type FishBundle = (
    Fish,
    FishSpecies,
    FishState,
    Motivations,
    Transform,
    FishVelocity,
);

/// A runtime vector as Bevy's.
pub(crate) fn to_bevy(v: glam::Vec3) -> Vec3 {
    Vec3::from_array(v.to_array())
}

/// Bevy's vector as the runtime's.
pub(crate) fn to_shoal(v: Vec3) -> glam::Vec3 {
    glam::Vec3::from_array(v.to_array())
}

/// How large fish `id` is against its species' typical fish: 1, unless it drew its
/// `body.radius` from a distribution. The plugin scales each fish's entity by it, so a
/// model made at its species' size shows each fish at its own.
#[must_use]
pub fn size_of(world: &World, id: usize) -> f32 {
    let own = world.individual_species(id).file.body.radius;
    let typical = world.plan(world.fish.species(id)).species.file.body.radius;
    if typical > 0.0 { own / typical } else { 1.0 }
}

/// Where a fish is and how it is turned: its centre, its local −X along its heading and
/// +Y its banked back (the axes of the shipped glTF models), at scale 1 (the plugin
/// scales each entity by [`size_of`]).
#[must_use]
pub fn transform_of(f: &shoal_runtime::Fish) -> Transform {
    let axes = body_axes(f.vel, f.up);
    let rotation = glam::Quat::from_mat3(&axes);
    Transform {
        translation: to_bevy(f.pos),
        rotation: Quat::from_array(rotation.to_array()),
        scale: Vec3::ONE,
    }
}
