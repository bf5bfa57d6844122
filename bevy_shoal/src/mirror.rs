//! After every step: each fish's entity is brought up to date (spawned for new and
//! respawned fish, despawned for eaten ones), then what happened is written as messages.

use bevy_ecs::entity::Entity;
use bevy_ecs::message::MessageWriter;
use bevy_ecs::system::{Commands, Query, Res, ResMut};
use bevy_transform::components::Transform;
use shoal_runtime::Event;

use crate::components::{Fish, FishState, Motivations};
use crate::messages::{EventEmitted, FishCaught, FishChangedState, FoodEaten};
use crate::shoal::{Running, Shoal, to_bevy, transform_of};

/// Steps the world by the scene's `dt` (the fixed timestep the plugin set).
pub(crate) fn step_world(mut shoal: ResMut<Shoal>) {
    if let Some(running) = shoal.running.as_mut() {
        let dt = running.scene.file.dt;
        running.world.step(dt);
    }
}

/// Spawns and despawns fish entities, then writes every mirrored fish's components.
pub(crate) fn mirror_fish(
    mut shoal: ResMut<Shoal>,
    mut commands: Commands,
    mut fish: Query<(&Fish, &mut Transform, &mut FishState, &mut Motivations)>,
) {
    let Some(running) = shoal.running.as_mut() else {
        return;
    };
    spawn_and_despawn(running, &mut commands);
    let (world, names) = (&running.world, &running.names);
    for (f, mut transform, mut state, mut motivations) in &mut fish {
        let id = f.id as usize;
        let record = world.fish.get(id);
        if !record.alive {
            continue;
        }
        *transform = transform_of(record);
        if state.index != record.state {
            let species = usize::from(record.species);
            *state = FishState {
                index: record.state,
                name: names.states[species][usize::from(record.state)].clone(),
            };
        }
        for (m, value) in motivations.values.iter_mut().enumerate() {
            *value = world.motivation(id, m);
        }
    }
}

/// Gives each living fish that has no entity one, and takes the entity of each fish
/// that left the water; bodies are their hosts' own entities.
fn spawn_and_despawn(running: &mut Running, commands: &mut Commands) {
    running.departed.clear();
    let n = running.world.fish.len();
    running.entities.resize(n, Entity::PLACEHOLDER);
    for id in 0..n {
        if running.world.is_driven(id) {
            continue;
        }
        let (alive, entity) = (running.world.fish.alive(id), running.entities[id]);
        if alive && entity == Entity::PLACEHOLDER {
            running.entities[id] = commands.spawn(running.fish_bundle(id)).id();
        } else if !alive && entity != Entity::PLACEHOLDER {
            commands.entity(entity).despawn();
            #[expect(clippy::cast_possible_truncation, reason = "fish ids fit in u32")]
            running.departed.push((id as u32, entity));
            running.entities[id] = Entity::PLACEHOLDER;
        }
    }
}

/// The step's events as messages, once each.
pub(crate) fn write_messages(
    shoal: Res<Shoal>,
    mut changed: MessageWriter<FishChangedState>,
    mut caught: MessageWriter<FishCaught>,
    mut fed: MessageWriter<FoodEaten>,
    mut emitted: MessageWriter<EventEmitted>,
) {
    let Some(running) = shoal.running.as_ref() else {
        return;
    };
    let (world, names) = (&running.world, &running.names);
    for event in world.events() {
        match *event {
            Event::StateChanged { fish, from, to, .. } => {
                let states = &names.states[world.fish.species(fish as usize)];
                changed.write(FishChangedState {
                    fish: running.entity_of(fish),
                    from: states[usize::from(from)].clone(),
                    to: states[usize::from(to)].clone(),
                });
            }
            Event::Ate { predator, prey } => {
                caught.write(FishCaught {
                    predator: running.entity_of(predator),
                    prey: running.entity_of(prey),
                    at: to_bevy(world.fish.pos(prey as usize)),
                });
            }
            Event::AteFood { fish, at } => {
                fed.write(FoodEaten {
                    fish: running.entity_of(fish),
                    at: bevy_math::Vec3::from_array(at),
                });
            }
            Event::Emitted { fish, events } => {
                let at = to_bevy(world.fish.pos(fish as usize));
                for (bit, name) in (0_u32..).zip(&names.events) {
                    if 1_u32.checked_shl(bit).is_some_and(|b| events & b != 0) {
                        emitted.write(EventEmitted {
                            fish: running.entity_of(fish),
                            event: name.clone(),
                            at,
                        });
                    }
                }
            }
            Event::Sighted { .. } | Event::Respawned { .. } => {}
        }
    }
}
