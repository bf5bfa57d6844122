//! After every step: each fish's entity is brought up to date (spawned for new and
//! respawned fish, despawned for eaten ones), then what happened is written as messages.

use bevy_ecs::entity::Entity;
use bevy_ecs::message::MessageWriter;
use bevy_ecs::system::{Commands, Query, Res, ResMut};
use bevy_math::{Quat, Vec3};
use bevy_time::{Fixed, Time};
use bevy_transform::components::Transform;
use rayon::prelude::*;
use shoal_runtime::body::lanes::{LANES, body_rotations};
use shoal_runtime::mind::motivation::MAX_MOTIVATIONS;
use shoal_runtime::{Event, Fish as Record};

use crate::components::{Fish, FishState, FishSwim, FishVelocity, Motivations};
use crate::messages::{EventEmitted, FishCaught, FishChangedState, FoodEaten};
use crate::shoal::{Running, Shoal, size_of, to_bevy};

/// Steps the world by the scene's `dt` (the fixed timestep the plugin set).
pub(crate) fn step_world(mut shoal: ResMut<Shoal>) {
    if let Some(running) = shoal.running.as_mut() {
        let dt = running.scene.file.dt;
        running.world.step(dt);
    }
}

/// A mirrored fish entity's components the mirror writes every step.
type Mirrored<'a> = (
    &'a Fish,
    &'a mut Transform,
    &'a mut FishVelocity,
    &'a mut FishState,
    &'a mut Motivations,
);

/// Spawns and despawns fish entities, then writes every mirrored fish's components (from
/// values staged on all of the world's threads).
pub(crate) fn mirror_fish(
    mut shoal: ResMut<Shoal>,
    mut commands: Commands,
    mut fish: Query<Mirrored<'_>>,
) {
    let interpolate = shoal.interpolate;
    let Some(running) = shoal.running.as_mut() else {
        return;
    };
    crate::perception::record_transitions(running);
    let changed = stage(running);
    spawn_and_despawn(running, &changed, &mut commands);
    let running = &*running;
    let (staged, names) = (&running.staged, &running.names);
    // In the entities' order, which is (nearly) the staged values' id order. A `for`
    // loop rather than `for_each`: the closure was compiled as a call per fish, which
    // cost a third of the copy.
    for (f, mut transform, mut vel, mut state, mut motivations) in &mut fish {
        let Some(now) = staged.get(f.id as usize).filter(|s| s.alive) else {
            continue;
        };
        if !interpolate {
            *transform = now.transform(running.sizes[f.id as usize]);
        }
        vel.0 = now.vel;
        if state.index != now.state || state.species != now.species {
            let species = usize::from(now.species);
            *state = FishState {
                species: now.species,
                index: now.state,
                name: names.states[species][usize::from(now.state)].clone(),
            };
        }
        // Compared first, bit for bit: a write marks the component changed.
        if !motivations.names.is_empty()
            && motivations.stock.map(f32::to_bits) != now.motivations.map(f32::to_bits)
        {
            motivations.stock = now.motivations;
        }
        if motivations.generation != running.generation {
            motivations.models = running.motivation_models(f.id as usize);
            motivations.generation = running.generation;
        }
    }
}

/// Every frame, with interpolation on: each fish entity's `Transform` drawn between its
/// last two fixed-step poses, by how far the frame is into the next fixed step.
pub(crate) fn interpolate(
    time: Res<Time<Fixed>>,
    shoal: Res<Shoal>,
    mut fish: Query<(&Fish, &mut Transform)>,
) {
    let Some(running) = shoal.running.as_ref() else {
        return;
    };
    let fraction = time.overstep_fraction();
    for (f, mut transform) in &mut fish {
        if let Some(pose) = running.pose(f.id as usize) {
            *transform = pose.at(fraction);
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

/// What one fish's entity shows after a step. Kept small, 80 bytes (a `Transform`, 48
/// with its padding and scale, made it 112; the size is kept apart, drawn once per
/// fish): mirroring costs about as much as the bytes it moves.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Staged {
    /// Its heading and bank.
    rotation: Quat,
    /// Its place.
    translation: Vec3,
    vel: Vec3,
    /// The motivations' stock.
    motivations: [f32; MAX_MOTIVATIONS],
    species: u16,
    state: u16,
    pub alive: bool,
}

impl Staged {
    /// Where it is drawn, at `size`.
    pub fn transform(&self, size: f32) -> Transform {
        Transform {
            translation: self.translation,
            rotation: self.rotation,
            scale: Vec3::splat(size),
        }
    }
}

/// Stages every fish's pose, velocity, state and motivations in id order, the order
/// the entities were spawned in and so the order the mirror's query visits them: the
/// records are gathered from the world's cell order here, on all of the world's threads
/// (rotations eight at a time), so that the single-threaded copy into the entities reads
/// in sequence. Returns the fish whose life and entity disagree (born, respawned, eaten).
fn stage(running: &mut Running) -> Vec<usize> {
    const CHUNK: usize = LANES * 64;
    let world = &running.world;
    // Sizes are drawn when a fish comes into the water: kept, not read every step.
    let known = running.sizes.len();
    running
        .sizes
        .extend((known..world.fish.len()).map(|id| size_of(world, id)));
    let entities = &running.entities;
    // The last step's values become the previous ones; every value is staged afresh.
    std::mem::swap(&mut running.staged, &mut running.previous);
    running.staged.resize(world.fish.len(), Staged::default());
    let changed: Vec<Vec<usize>> = running
        .staged
        .par_chunks_mut(CHUNK)
        .enumerate()
        .map(|(c, staged)| {
            let mut changed = Vec::new();
            for (l, staged) in staged.chunks_mut(LANES).enumerate() {
                let (first, last) = (c * CHUNK + l * LANES, staged.len() - 1);
                let records: [&Record; LANES] =
                    std::array::from_fn(|k| world.fish.get(first + k.min(last)));
                let vel = std::array::from_fn(|k| records[k].vel);
                let up = std::array::from_fn(|k| records[k].up);
                let rotations = body_rotations(&vel, &up);
                for (k, (s, rotation)) in staged.iter_mut().zip(rotations).enumerate() {
                    let (id, record) = (first + k, records[k]);
                    let has = entities.get(id).is_some_and(|&e| e != Entity::PLACEHOLDER);
                    if record.alive != has {
                        changed.push(id);
                    }
                    *s = Staged {
                        rotation: Quat::from_array(rotation.to_array()),
                        translation: to_bevy(record.pos),
                        vel: to_bevy(record.vel),
                        motivations: record.motivation_stock,
                        species: record.species,
                        state: record.state,
                        alive: record.alive,
                    };
                }
            }
            changed
        })
        .collect();
    let changed = changed.concat();
    // A fish back in the water (respawned) may have drawn a new size.
    for &id in &changed {
        if running.staged[id].alive {
            running.sizes[id] = size_of(&running.world, id);
        }
    }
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
            Event::StateChanged {
                fish,
                from,
                to,
                transition,
            } => {
                let species = world.fish.species(fish as usize);
                let states = &names.states[species];
                changed.write(FishChangedState {
                    fish: running.entity_of(fish),
                    from: states[usize::from(from)].clone(),
                    to: states[usize::from(to)].clone(),
                    guard: names.guards[species][usize::from(transition)].clone(),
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
