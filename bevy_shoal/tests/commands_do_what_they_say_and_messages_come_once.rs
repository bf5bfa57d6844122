//! Game code's commands do what they say (a fish spawned where asked, with its entity;
//! food dropped; a motivation set), and every catch, food eaten, state change and
//! emitted event of a step arrives as exactly one message, naming the right entities.

mod common;

use bevy_app::FixedUpdate;
use bevy_ecs::prelude::*;
use bevy_ecs::world::CommandQueue;
use bevy_math::Vec3;
use bevy_shoal::{
    EventEmitted, Fish, FishCaught, FishChangedState, FoodEaten, Shoal, ShoalCommands, ShoalSystems,
};
use shoal_runtime::Event;

/// Per fixed step: the runtime's events and the messages that came, by kind
/// (catches, food, state changes, emitted events).
#[derive(Resource, Default)]
struct Tally {
    events: Vec<[usize; 4]>,
    messages: Vec<[usize; 4]>,
    /// Each catch's predator and prey, as the message names them.
    catches: Vec<(Entity, Entity)>,
}

#[expect(clippy::needless_pass_by_value, reason = "a Bevy system's resource")]
fn tally(
    shoal: Res<Shoal>,
    mut tally: ResMut<Tally>,
    mut caught: MessageReader<FishCaught>,
    mut fed: MessageReader<FoodEaten>,
    mut changed: MessageReader<FishChangedState>,
    mut emitted: MessageReader<EventEmitted>,
) {
    let Some(world) = shoal.world() else { return };
    let mut events = [0; 4];
    for e in world.events() {
        match *e {
            Event::Ate { .. } => events[0] += 1,
            Event::AteFood { .. } => events[1] += 1,
            Event::StateChanged { .. } => events[2] += 1,
            Event::Emitted { events: bits, .. } => events[3] += bits.count_ones() as usize,
            _ => {}
        }
    }
    let catches: Vec<_> = caught.read().map(|c| (c.predator, c.prey)).collect();
    let messages = [
        catches.len(),
        fed.read().count(),
        changed.read().count(),
        emitted.read().count(),
    ];
    tally.catches.extend(catches);
    tally.events.push(events);
    tally.messages.push(messages);
}

fn world_of(app: &bevy_app::App) -> &shoal_runtime::World {
    app.world().resource::<Shoal>().world().expect("running")
}

#[test]
fn commands_spawn_feed_and_motivate() {
    let mut app = common::app(&common::repo(), "species/scenes/feeding_time.toml", false);
    common::until_running(&mut app);
    let (fish_before, food_before) = (world_of(&app).fish.len(), world_of(&app).food().len());
    let at = Vec3::new(2.0, 3.0, -1.0);
    let shark_id = world_of(&app).members(1)[0];
    let shark = app
        .world()
        .resource::<Shoal>()
        .entity(u32::try_from(shark_id).expect("id"));
    common::step(&mut app, 1);
    let shark = shark.or_else(|| {
        app.world()
            .resource::<Shoal>()
            .entity(u32::try_from(shark_id).expect("id"))
    });
    let shark = shark.expect("the shark has an entity");

    let mut queue = CommandQueue::default();
    let mut commands = Commands::new(&mut queue, app.world());
    let tetra = commands.spawn_fish("neon_tetra_feeding", at);
    commands.drop_food(at, 12);
    commands.set_motivation(shark, "hunger", 0.9);
    queue.apply(app.world_mut());

    let w = world_of(&app);
    assert_eq!(w.fish.len(), fish_before + 1, "one fish spawned");
    let id = app
        .world()
        .get::<Fish>(tetra)
        .expect("the new fish's entity is mirrored")
        .id as usize;
    assert_eq!(
        w.species_index("neon_tetra_feeding").ok(),
        Some(w.fish.species(id))
    );
    let spawned = w.fish.pos(id);
    assert!(
        spawned.distance(glam::Vec3::from_array(at.to_array())) < 1e-6,
        "spawned where asked: {spawned}"
    );
    assert_eq!(w.food().len(), food_before + 12, "twelve pellets dropped");
    let hunger = w
        .motivation_named(shark_id, "hunger")
        .expect("sharks hunger");
    assert!((hunger - 0.9).abs() < 1e-4, "hunger set: {hunger}");

    let mut queue = CommandQueue::default();
    let nobody = Commands::new(&mut queue, app.world()).spawn_fish("no_such_species", at);
    queue.apply(app.world_mut());
    assert!(
        app.world().get_entity(nobody).is_err(),
        "an unknown species spawns nothing"
    );
    assert_eq!(world_of(&app).fish.len(), fish_before + 1);
}

/// Runs `scene` for `ticks` with its species `starving` at hunger 1 (and the others of
/// `predators` as they are); the kinds' totals, after checking that each step's events
/// and messages match and name the right entities.
fn tally_run(scene: &str, ticks: u64, starving: usize, predators: &[usize]) -> [usize; 4] {
    let mut app = common::app(&common::repo(), scene, false);
    app.init_resource::<Tally>()
        .add_systems(FixedUpdate, tally.after(ShoalSystems::Mirror));
    common::until_running(&mut app);
    // Starving predators, so that there are catches to tell of.
    let world = app
        .world_mut()
        .resource_mut::<Shoal>()
        .into_inner()
        .world_mut()
        .expect("running");
    for fish in world.members(starving) {
        world
            .set_motivation(fish, "hunger", 1.0)
            .expect("the predator hungers");
    }
    common::step(&mut app, ticks);

    let t = app.world().resource::<Tally>();
    assert_eq!(
        t.events, t.messages,
        "{scene}: per step and kind, one message per event"
    );
    let world = world_of(&app);
    for &(predator, prey) in &t.catches {
        let id = app
            .world()
            .get::<Fish>(predator)
            .expect("the predator is a fish")
            .id;
        let species = world.fish.species(id as usize);
        assert!(
            predators.contains(&species),
            "a predator caught it, not a {species}"
        );
        assert!(
            app.world().get::<Fish>(prey).is_none(),
            "the prey's entity was despawned"
        );
    }
    t.messages
        .iter()
        .fold([0; 4], |a, m| std::array::from_fn(|k| a[k] + m[k]))
}

#[test]
fn each_event_of_a_step_is_one_message() {
    // Feeding time: pellets at 5 s, a starving shark; guppies: alarms and a barracuda.
    let feeding = tally_run("species/scenes/feeding_time.toml", 1200, 1, &[1, 2]);
    let guppies = tally_run("species/scenes/guppies.toml", 1800, 2, &[2]);
    let [caught, fed, changed, emitted] = std::array::from_fn(|k| feeding[k] + guppies[k]);
    assert!(
        caught > 0 && fed > 0 && changed > 0 && emitted > 0,
        "catches, food, state changes and alarms all came: {feeding:?} {guppies:?}"
    );
}
