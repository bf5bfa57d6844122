//! A game's own components on fish entities from the start: an observer on `Add<Fish>`
//! gives every fish entity the plugin spawns (the scene's, respawned ones) the game's
//! component in the same command flush, and a fish the game spawns with `spawn_fish`
//! takes the game's bundle along with it.

mod common;

use bevy_ecs::lifecycle::Add;
use bevy_ecs::observer::On;
use bevy_ecs::prelude::*;
use bevy_ecs::world::CommandQueue;
use bevy_shoal::{Fish, FishSpecies, ShoalCommands};

/// The game's component for every fish: what it draws them with, say.
#[derive(Component)]
struct Glow;

/// The game's component for the fish it spawns itself.
#[derive(Component)]
struct Pet;

#[expect(
    clippy::needless_pass_by_value,
    reason = "an observer takes its trigger by value"
)]
fn glow(add: On<Add, Fish>, mut commands: Commands) {
    commands.entity(add.entity).insert(Glow);
}

#[test]
fn every_fish_entity_carries_the_game_s_components_when_first_seen() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    app.add_observer(glow);
    common::until_running(&mut app);
    let mut pet = None;
    for step in 0..30 {
        app.update();
        let mut q = app
            .world_mut()
            .query::<(Entity, &Fish, Option<&Glow>, Option<&FishSpecies>)>();
        for (e, _, glow, species) in q.iter(app.world()) {
            assert!(
                glow.is_some(),
                "fish entity {e} glows in the frame it appears"
            );
            assert!(species.is_some(), "and carries its fish's components");
        }
        if step == 5 {
            let mut queue = CommandQueue::default();
            let mut commands = Commands::new(&mut queue, app.world());
            let e = commands.spawn_fish("neon_tetra", bevy_math::Vec3::new(0.0, 4.0, 0.0));
            commands.entity(e).insert(Pet);
            queue.apply(app.world_mut());
            pet = Some(e);
            let entity = app.world().entity(e);
            assert!(entity.contains::<Fish>() && entity.contains::<Pet>());
            assert!(entity.contains::<Glow>(), "the observer saw it too");
        }
    }
    assert!(pet.is_some());
}
