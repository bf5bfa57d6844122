//! The game owns the fish entities: despawning ten of them (five with Bevy's own
//! `despawn`, five with `despawn_fish`) takes their fish out of the water in the next
//! step, for good (not respawned, named by no message); a fish whose mates' entities were
//! despawned sees none of them; and `clear` empties the world and its entities.

mod common;

use bevy_ecs::prelude::*;
use bevy_ecs::world::CommandQueue;
use bevy_shoal::{
    EventEmitted, Fish, FishCaught, FishChangedState, FishSpecies, FoodEaten, Shoal, ShoalCommands,
};
use shoal_runtime::Event;

/// Every entity any message named since the last call.
#[derive(Resource, Default)]
struct Named(Vec<Entity>);

fn note_names(
    mut named: ResMut<Named>,
    mut caught: MessageReader<FishCaught>,
    mut fed: MessageReader<FoodEaten>,
    mut changed: MessageReader<FishChangedState>,
    mut emitted: MessageReader<EventEmitted>,
) {
    named
        .0
        .extend(caught.read().flat_map(|c| [c.predator, c.prey]));
    named.0.extend(fed.read().map(|f| f.fish));
    named.0.extend(changed.read().map(|c| c.fish));
    named.0.extend(emitted.read().map(|e| e.fish));
}

fn world_of(app: &bevy_app::App) -> &shoal_runtime::World {
    app.world().resource::<Shoal>().world().expect("running")
}

fn alive(app: &bevy_app::App) -> usize {
    let w = world_of(app);
    (0..w.fish.len()).filter(|&i| w.fish.alive(i)).count()
}

/// Ten tetra entities and their fish ids.
fn ten_tetras(app: &mut bevy_app::App) -> Vec<(Entity, u32)> {
    let mut q = app.world_mut().query::<(Entity, &Fish, &FishSpecies)>();
    q.iter(app.world())
        .filter(|(_, _, s)| s.index == 0)
        .map(|(e, f, _)| (e, f.id))
        .take(10)
        .collect()
}

#[test]
fn despawned_fish_entities_leave_the_water_for_good() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    app.init_resource::<Named>()
        .add_systems(bevy_app::FixedPostUpdate, note_names);
    common::until_running(&mut app);
    common::step(&mut app, 2);
    let gone = ten_tetras(&mut app);
    assert_eq!(gone.len(), 10, "ten tetras with entities");
    let before = alive(&app);
    let mut queue = CommandQueue::default();
    let mut commands = Commands::new(&mut queue, app.world());
    for &(entity, _) in &gone[..5] {
        commands.entity(entity).despawn();
    }
    for &(entity, _) in &gone[5..] {
        commands.despawn_fish(entity);
    }
    queue.apply(app.world_mut());
    app.world_mut().resource_mut::<Named>().0.clear();
    common::step(&mut app, 1);
    // Catches and respawns of the step itself, beside the ten.
    let (mut eaten, mut back) = (0, 0);
    for e in world_of(&app).events() {
        match e {
            Event::Ate { .. } => eaten += 1,
            Event::Respawned { .. } => back += 1,
            _ => {}
        }
    }
    assert_eq!(
        alive(&app) + 10 + eaten,
        before + back,
        "ten fewer fish alive the next step"
    );
    common::step(&mut app, 600);
    let shoal = app.world().resource::<Shoal>();
    let w = world_of(&app);
    for &(entity, id) in &gone {
        assert!(
            !w.fish.alive(id as usize),
            "fish {id} stays out of the water"
        );
        assert_eq!(shoal.entity(id), None, "fish {id} has no entity");
        assert!(app.world().get_entity(entity).is_err(), "{entity} is gone");
        assert!(
            !app.world().resource::<Named>().0.contains(&entity),
            "no message names {entity}"
        );
    }
}

/// What the probed fish sees of its kin (slot 1 of the tetra's `sees`) after a step.
fn kin_seen(app: &mut bevy_app::App) -> f32 {
    common::step(app, 1);
    world_of(app).probed().expect("probed").visible[1]
}

#[test]
fn no_fish_sees_the_mates_whose_entities_were_despawned() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    common::until_running(&mut app);
    // Ten seconds: the tetras have schooled.
    common::step(&mut app, 600);
    let w = world_of(&app);
    let tetras: Vec<usize> = w
        .members(0)
        .into_iter()
        .filter(|&i| w.fish.alive(i))
        .collect();
    // Every other tetra that could come into a tetra's view within the next step.
    let near = |me: usize| -> Vec<u32> {
        let here = w.fish.pos(me);
        tetras
            .iter()
            .filter(|&&i| i != me && w.fish.pos(i).distance(here) < 5.5)
            .map(|&i| u32::try_from(i).expect("id"))
            .collect()
    };
    // The tetra with the most mates about it watches.
    let watcher = *tetras
        .iter()
        .max_by_key(|&&i| near(i).len())
        .expect("tetras");
    let near = near(watcher);
    assert!(
        near.len() >= 10,
        "a school about the watcher: {}",
        near.len()
    );
    let shoal = app.world().resource::<Shoal>();
    let entities: Vec<Entity> = near.iter().filter_map(|&id| shoal.entity(id)).collect();
    assert_eq!(entities.len(), near.len(), "every tetra has its entity");
    let probe = |app: &mut bevy_app::App| {
        let mut shoal = app.world_mut().resource_mut::<Shoal>();
        shoal.world_mut().expect("running").set_probe(Some(watcher));
    };
    probe(&mut app);
    let before = kin_seen(&mut app);
    assert!(before > 0.0, "the watcher sees mates before: {before}");
    let mut queue = CommandQueue::default();
    let mut commands = Commands::new(&mut queue, app.world());
    for e in entities {
        commands.despawn_fish(e);
    }
    queue.apply(app.world_mut());
    assert!(
        kin_seen(&mut app) < 1.0,
        "the watcher sees none of the {} despawned mates it saw {before} of",
        near.len()
    );
}

#[test]
fn clear_empties_the_world_and_its_entities() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    common::until_running(&mut app);
    common::step(&mut app, 2);
    let mut queue = CommandQueue::default();
    Commands::new(&mut queue, app.world()).clear();
    queue.apply(app.world_mut());
    common::step(&mut app, 600);
    assert_eq!(alive(&app), 0, "no fish in the water, none respawned");
    let mut fish = app.world_mut().query::<&Fish>();
    assert_eq!(fish.iter(app.world()).count(), 0, "no fish entity");
}
