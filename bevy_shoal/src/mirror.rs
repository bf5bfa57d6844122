//! After every step: each fish's entity is brought up to date (spawned for new and
//! respawned fish, despawned for eaten ones), then what happened is written as messages.

use bevy_ecs::entity::Entity;
use bevy_ecs::message::MessageWriter;
use bevy_ecs::system::{Commands, Query, Res, ResMut};
use bevy_math::{Quat, Vec3};
use bevy_transform::components::Transform;
use rayon::prelude::*;
use shoal_runtime::Event;
use shoal_runtime::body::lanes::{LANES, body_rotations};
use shoal_runtime::mind::motivation::MAX_MOTIVATIONS;

use crate::components::{Fish, FishState, FishSwim, Motivations};
use crate::messages::{EventEmitted, FishCaught, FishChangedState, FoodEaten};
use crate::shoal::{Running, Shoal, motivation_array, size_of, to_bevy};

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
    let changed = stage(running);
    spawn_and_despawn(running, &changed, &mut commands);
    let (world, staged, names) = (&running.world, &running.staged, &running.names);
    // In the entities' order; each finds its fish's staged values (small: in cache).
    for (f, mut transform, mut state, mut motivations) in &mut fish {
        let id = f.id as usize;
        let Some(now) = (id < world.fish.len())
            .then(|| &staged[world.fish.slot(id)])
            .filter(|s| s.alive)
        else {
            continue;
        };
        *transform = now.transform;
        if state.index != now.state {
            let species = usize::from(now.species);
            *state = FishState {
                index: now.state,
                name: names.states[species][usize::from(now.state)].clone(),
            };
        }
        if !motivations.names.is_empty() {
            motivations.values = now.motivations;
        }
    }
}

/// Writes each [`FishSwim`] the game put on a fish entity: the backbone's joint angles
/// and the tail's beat after the step.
pub(crate) fn mirror_swim(shoal: Res<Shoal>, mut fish: Query<(&Fish, &mut FishSwim)>) {
    let Some(world) = shoal.world() else {
        return;
    };
    for (f, mut swim) in &mut fish {
        let id = f.id as usize;
        if id >= world.fish.len() || !world.fish.alive(id) {
            continue;
        }
        let mut angles = [0.0; FishSwim::JOINTS];
        world.joint_angles(id, &mut angles);
        *swim = FishSwim {
            joint_angles: angles,
            beat: world.tail_beat(id),
        };
    }
}

/// What one fish's entity shows after a step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Staged {
    transform: Transform,
    motivations: [f32; MAX_MOTIVATIONS],
    species: u16,
    state: u16,
    alive: bool,
}

/// Stages every fish's pose, state and motivations in the records' own order (the
/// world keeps them in cell order): read in sequence, eight at a time for the
/// rotations, on all of the world's threads. Returns the fish whose life and entity
/// disagree (born, respawned, eaten).
fn stage(running: &mut Running) -> Vec<usize> {
    let (world, entities) = (&running.world, &running.entities);
    let records = world.fish.records();
    running.staged.resize(records.len(), Staged::default());
    let changed: Vec<Vec<usize>> = running
        .staged
        .par_chunks_mut(LANES * 64)
        .zip(records.par_chunks(LANES * 64))
        .map(|(staged, records)| {
            let mut changed = Vec::new();
            for (staged, records) in staged.chunks_mut(LANES).zip(records.chunks(LANES)) {
                let pick = |k: usize| &records[k.min(records.len() - 1)];
                let vel = std::array::from_fn(|k| pick(k).vel);
                let up = std::array::from_fn(|k| pick(k).up);
                let rotations = body_rotations(&vel, &up);
                for ((s, record), rotation) in staged.iter_mut().zip(records).zip(rotations) {
                    let id = record.id as usize;
                    let has = entities.get(id).is_some_and(|&e| e != Entity::PLACEHOLDER);
                    if record.alive != has {
                        changed.push(id);
                    }
                    *s = Staged {
                        transform: Transform {
                            translation: to_bevy(record.pos),
                            rotation: Quat::from_array(rotation.to_array()),
                            scale: Vec3::splat(size_of(world, id)),
                        },
                        motivations: motivation_array(world, record),
                        species: record.species,
                        state: record.state,
                        alive: record.alive,
                    };
                }
            }
            changed
        })
        .collect();
    let mut changed = changed.concat();
    changed.sort_unstable();
    changed
}

/// Gives each fish of `changed` that is in the water an entity, and takes the entity of
/// each that left it; bodies are their hosts' own entities.
fn spawn_and_despawn(running: &mut Running, changed: &[usize], commands: &mut Commands) {
    running.departed.clear();
    running
        .entities
        .resize(running.world.fish.len(), Entity::PLACEHOLDER);
    for &id in changed {
        if running.world.is_driven(id) {
            continue;
        }
        let entity = running.entities[id];
        if entity == Entity::PLACEHOLDER {
            running.entities[id] = commands.spawn(running.fish_bundle(id)).id();
        } else {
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
            Event::Sighted { .. } | Event::Heard { .. } | Event::Respawned { .. } => {}
        }
    }
}
