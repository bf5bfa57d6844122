//! What game code asks of the fish, as Bevy commands: `commands.spawn_fish(…)`.

use bevy_ecs::entity::Entity;
use bevy_ecs::system::Commands;
use bevy_ecs::world::World;
use bevy_log::warn;
use bevy_math::Vec3;

use crate::components::{DrivenFish, Fish};
use crate::shoal::{Shoal, to_shoal};

/// Shoal's commands on Bevy's [`Commands`]. Each runs when the commands are applied; with
/// no world yet (the scene still loading) it logs a warning and does nothing.
pub trait ShoalCommands {
    /// Adds a fish of the scene's species `species` at `at`, heading a random way (drawn
    /// from the world's seed: the same calls give the same run); returns its entity.
    fn spawn_fish(&mut self, species: impl Into<String>, at: Vec3) -> Entity;
    /// Drops `count` food pellets about `at`; they sink and go stale, and fish that
    /// sense `food` find and eat them.
    fn drop_food(&mut self, at: Vec3, count: u32);
    /// Sets motivation `motivation` of the fish (or body) `fish` to `value`. A motivation
    /// its model recomputes every step from what the fish senses (fear by proximity)
    /// keeps it only until the next step: the first such call for a species says so.
    fn set_motivation(&mut self, fish: Entity, motivation: impl Into<String>, value: f32);
    /// Takes the fish of entity `fish` out of the water for good and despawns the entity
    /// (despawning it yourself does the same): it is not seen, schooled with, fled from
    /// or respawned again, and no message names it afterwards.
    fn despawn_fish(&mut self, fish: Entity);
    /// Takes every fish out of the water for good and despawns their entities: the world
    /// is empty. Bodies ([`crate::ShoalBody`]) are the game's own entities and stay in
    /// the water while the game keeps them.
    fn clear(&mut self);
    /// Runs the scene at asset path `scene` in place of the one running: the old world
    /// keeps running while the new one loads, then its fish entities are despawned and
    /// the new ones spawned ([`crate::SceneReady`]). A scene that cannot be loaded sends
    /// [`crate::SceneFailed`] and the old one runs on. Loading the scene that runs starts
    /// it afresh.
    fn load_scene(&mut self, scene: impl Into<String>);
    /// Stops the scene: the world goes and every fish entity is despawned (the game's
    /// [`crate::ShoalBody`] entities stay, and claim bodies of the next scene).
    fn unload_scene(&mut self);
}

impl ShoalCommands for Commands<'_, '_> {
    fn spawn_fish(&mut self, species: impl Into<String>, at: Vec3) -> Entity {
        let species = species.into();
        let entity = self.spawn_empty().id();
        self.queue(move |w: &mut World| spawn_fish(w, entity, &species, at));
        entity
    }

    fn drop_food(&mut self, at: Vec3, count: u32) {
        self.queue(move |w: &mut World| {
            if let Some(world) = w.resource_mut::<Shoal>().world_mut() {
                world.drop_food(to_shoal(at), count);
            } else {
                warn!("shoal: no world yet, food not dropped");
            }
        });
    }

    fn set_motivation(&mut self, fish: Entity, motivation: impl Into<String>, value: f32) {
        let motivation = motivation.into();
        self.queue(move |w: &mut World| {
            let id = w
                .get::<Fish>(fish)
                .map(|f| f.id)
                .or_else(|| w.get::<DrivenFish>(fish).map(|d| d.id));
            let Some(id) = id else {
                warn!("shoal: entity {fish} is not a fish");
                return;
            };
            let Some(running) = w.resource_mut::<Shoal>().into_inner().running.as_mut() else {
                return;
            };
            let id = id as usize;
            if let Err(e) = running.world.set_motivation(id, &motivation, value) {
                warn!("shoal: {e}");
                return;
            }
            // Said once per species and motivation: a game sets it every frame.
            let species = running.world.fish.species(id);
            if let Ok(Some(why)) = running.world.motivation_recomputed(id, &motivation)
                && running
                    .told_recomputed
                    .insert((species, motivation.clone()))
            {
                warn!(
                    "shoal: `{motivation}` of entity {fish} set to {value}, but {why}: the \
                     next step replaces it (said once per species and motivation)"
                );
            }
        });
    }

    fn despawn_fish(&mut self, fish: Entity) {
        self.queue(move |w: &mut World| {
            if w.get::<Fish>(fish).is_some() {
                // Its fish retires as the `Fish` goes (`despawn::retire_removed`).
                w.despawn(fish);
            } else {
                warn!("shoal: entity {fish} is not a fish, not despawned");
            }
        });
    }

    fn clear(&mut self) {
        self.queue(clear);
    }

    fn load_scene(&mut self, scene: impl Into<String>) {
        let scene = scene.into();
        self.queue(move |w: &mut World| {
            let mut shoal = w.resource_mut::<Shoal>();
            shoal.path = Some(scene);
            shoal.handle = None;
            shoal.fresh = true;
            shoal.last_failure = None;
        });
    }

    fn unload_scene(&mut self) {
        self.queue(|w: &mut World| {
            let mut shoal = w.resource_mut::<Shoal>();
            shoal.path = None;
            shoal.handle = None;
            shoal.running = None;
            shoal.last_failure = None;
            // The fish entities are despawned by the next `request_scene`.
        });
    }
}

/// Retires every fish but the game's bodies, and despawns the entities of those it had.
fn clear(w: &mut World) {
    let Some(running) = w.resource_mut::<Shoal>().into_inner().running.as_mut() else {
        warn!("shoal: no world yet, nothing to clear");
        return;
    };
    let mut entities = Vec::new();
    for id in 0..running.world.fish.len() {
        if !running.world.is_driven(id) {
            entities.push(running.retire(id));
        }
    }
    for entity in entities.into_iter().filter(|&e| e != Entity::PLACEHOLDER) {
        w.despawn(entity);
    }
}

/// Adds the fish and makes `entity` its mirror.
fn spawn_fish(w: &mut World, entity: Entity, species: &str, at: Vec3) {
    let mut shoal = w.resource_mut::<Shoal>();
    let Some(running) = shoal.running.as_mut() else {
        warn!("shoal: no world yet, no `{species}` spawned");
        w.despawn(entity);
        return;
    };
    let index = match running.world.species_index(species) {
        Ok(index) => index,
        Err(e) => {
            warn!("shoal: {e}");
            w.despawn(entity);
            return;
        }
    };
    let id = running.world.spawn_in_ball(index, to_shoal(at), 0.0);
    running.link(id, entity);
    let bundle = running.fish_bundle(id);
    w.entity_mut(entity).insert(bundle);
}
