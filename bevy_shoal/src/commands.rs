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
    /// Sets motivation `motivation` of the fish (or body) `fish` to `value`.
    fn set_motivation(&mut self, fish: Entity, motivation: impl Into<String>, value: f32);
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
            let Some(world) = w.resource_mut::<Shoal>().into_inner().world_mut() else {
                return;
            };
            if let Err(e) = world.set_motivation(id as usize, &motivation, value) {
                warn!("shoal: {e}");
            }
        });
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
