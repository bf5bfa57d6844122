//! Entities with a [`ShoalBody`] drive host-moved bodies: before every step, each body
//! is put where its entity's `Transform` is, moving as the entity moved since the last
//! step.

use bevy_ecs::entity::Entity;
use bevy_ecs::lifecycle::RemovedComponents;
use bevy_ecs::system::{Commands, Query, ResMut};
use bevy_log::error;
use bevy_transform::components::Transform;
use shoal_runtime::World;

use crate::components::{DrivenFish, ShoalBody};
use crate::shoal::{Running, Shoal, to_shoal};

/// Moves every body to its entity; links new bodies, retires removed ones.
pub(crate) fn drive_bodies(
    mut shoal: ResMut<Shoal>,
    mut commands: Commands,
    mut bodies: Query<(Entity, &ShoalBody, &Transform, Option<&mut DrivenFish>)>,
    mut removed: RemovedComponents<ShoalBody>,
) {
    let Some(running) = shoal.running.as_mut() else {
        return;
    };
    for gone in removed.read() {
        if let Some(id) = running.entities.iter().position(|&e| e == gone) {
            running.retire(id);
        }
    }
    let dt = running.scene.file.dt;
    for (entity, body, transform, driven) in &mut bodies {
        let at = transform.translation;
        let pos = to_shoal(at);
        match driven {
            Some(mut driven) => {
                let id = driven.id as usize;
                if running.entities.get(id) != Some(&entity) {
                    // Removed and given back: the same body comes back to the water.
                    running.link(id, entity);
                    let _ = running.world.revive(id);
                }
                let vel = to_shoal(at - driven.last) / dt;
                if let Err(e) = running.world.drive(id, pos, vel) {
                    error!("shoal: {e}");
                }
                driven.last = at;
            }
            None => match claim(running, entity, &body.species) {
                Ok(id) => {
                    let _ = running.world.drive(id, pos, glam::Vec3::ZERO);
                    #[expect(clippy::cast_possible_truncation, reason = "fish ids fit in u32")]
                    commands.entity(entity).insert(DrivenFish {
                        id: id as u32,
                        last: at,
                    });
                }
                Err(why) => {
                    error!(
                        "shoal: entity {entity} cannot be a `{}` body: {why}",
                        body.species
                    );
                    commands.entity(entity).remove::<ShoalBody>();
                }
            },
        }
    }
}

/// A fish for a new body of `species`: one the scene placed that no entity drives yet,
/// else a new one.
fn claim(running: &mut Running, entity: Entity, species: &str) -> Result<usize, String> {
    let world: &mut World = &mut running.world;
    let index = world.species_index(species).map_err(|e| e.to_string())?;
    if !world.plan(index).driven {
        return Err(format!(
            "`{species}` swims by itself: its file needs `body.motion = \"host\"`"
        ));
    }
    let entities = &running.entities;
    let free = world.members(index).into_iter().find(|&id| {
        world.fish.alive(id) && entities.get(id).is_none_or(|&e| e == Entity::PLACEHOLDER)
    });
    let id = free.unwrap_or_else(|| world.spawn(index, glam::Vec3::ZERO, glam::Vec3::ZERO));
    running.link(id, entity);
    Ok(id)
}
