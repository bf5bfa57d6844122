//! The running world as a Bevy resource, and the names its mirrored components share.

use std::sync::Arc;

use bevy_asset::Handle;
use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use bevy_math::{Quat, Vec3};
use bevy_transform::components::Transform;
use shoal_runtime::World;
use shoal_runtime::body::locomotion::body_axes;
use shoal_runtime::mind::motivation::MAX_MOTIVATIONS;
use shoal_schema::Scene;

use crate::assets::ShoalScene;
use crate::components::{Fish, FishSpecies, FishState, Motivations};

/// The Shoal world of the app: the scene it runs and, once that has loaded, the world
/// stepping in `FixedUpdate` and which entity is which fish.
#[derive(Resource, Debug)]
pub struct Shoal {
    /// The scene asset's path.
    pub(crate) path: String,
    /// The scene asset, once asked for.
    pub(crate) handle: Option<Handle<ShoalScene>>,
    /// The world, once the scene has loaded.
    pub(crate) running: Option<Running>,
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
    /// Per record (in the world's storage order), what its entity shows after the last
    /// step.
    pub staged: Vec<crate::mirror::Staged>,
    /// The (species, motivation) pairs whose `set_motivation` was already said not to
    /// last (a recomputed motivation).
    pub told_recomputed: std::collections::HashSet<(usize, String)>,
}

/// The names the mirrored components and messages share, per species.
#[derive(Debug, Default)]
pub(crate) struct Names {
    pub species: Vec<Arc<str>>,
    pub states: Vec<Vec<Arc<str>>>,
    pub motivations: Vec<Arc<[String]>>,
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
            path: path.into(),
            handle: None,
            running: None,
        }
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
    pub fn fish_bundle(&self, id: usize) -> (Fish, FishSpecies, FishState, Motivations, Transform) {
        let species = self.world.fish.species(id);
        let state = self.world.fish.state(id);
        let motivations = &self.names.motivations[species];
        #[expect(clippy::cast_possible_truncation, reason = "fish ids and states fit")]
        (
            Fish { id: id as u32 },
            FishSpecies {
                index: species,
                name: self.names.species[species].clone(),
            },
            FishState {
                index: state as u16,
                name: self.names.states[species][state].clone(),
            },
            Motivations {
                names: motivations.clone(),
                values: motivation_array(&self.world, self.world.fish.get(id)),
            },
            transform_of(self.world.fish.get(id)).with_scale(Vec3::splat(size_of(&self.world, id))),
        )
    }
}

/// The values of the motivations of fish `f`, padded with zeros.
pub(crate) fn motivation_array(world: &World, f: &shoal_runtime::Fish) -> [f32; MAX_MOTIVATIONS] {
    let mut values = [0.0; MAX_MOTIVATIONS];
    for (v, now) in values.iter_mut().zip(world.motivation_values(f)) {
        *v = now;
    }
    values
}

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
