//! Hot reload: rewriting the tetra's file while the app runs changes the fish already
//! swimming within a few ticks (their cruise speed), keeping their places, states and
//! entities; a broken save keeps the last good version running; the next good save is
//! taken up.

#![expect(
    clippy::float_cmp,
    reason = "the cruise speed is read back exactly as written"
)]

mod common;

use std::collections::HashMap;

use bevy_app::App;
use bevy_ecs::entity::Entity;
use bevy_shoal::{Fish, Shoal};

fn cruise(app: &App) -> f32 {
    let world = app.world().resource::<Shoal>().world().expect("running");
    world.plan(0).species.file.body.cruise_speed
}

/// Each fish's entity, position and state.
fn snapshot(app: &mut App) -> HashMap<u32, (Entity, glam::Vec3, String)> {
    let mut fish = app.world_mut().query::<(Entity, &Fish)>();
    let world = app.world().resource::<Shoal>().world().expect("running");
    fish.iter(app.world())
        .map(|(e, f)| {
            let id = f.id as usize;
            (
                f.id,
                (e, world.fish.pos(id), world.state_name(id).to_owned()),
            )
        })
        .collect()
}

/// Updates until the tetra's cruise speed is `want`, checking that the update that
/// took the new file up moved no fish farther than a step does and changed no entity.
fn until_cruise(app: &mut App, want: f32) {
    common::update_until(app, 30, "the saved species to be taken up", |app| {
        let before = snapshot(app);
        app.update();
        if cruise(app) != want {
            return false;
        }
        let after = snapshot(app);
        assert_eq!(before.len(), after.len(), "no fish came or went");
        for (id, (entity, pos, state)) in &before {
            let (e, p, s) = &after[id];
            assert_eq!(entity, e, "fish {id} kept its entity");
            assert!(
                pos.distance(*p) < 0.2,
                "fish {id} kept its place: {pos} to {p}"
            );
            assert!(
                state == s || s == "flee" || state == "wander",
                "fish {id}: {state} to {s}"
            );
        }
        true
    });
}

fn mean_speed(app: &App) -> f32 {
    let world = app.world().resource::<Shoal>().world().expect("running");
    let n = world.fish.len();
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let mean = (0..n).map(|i| world.fish.vel(i).length()).sum::<f32>() / n as f32;
    mean
}

#[test]
fn a_saved_species_changes_the_running_fish_and_a_broken_one_is_ignored() {
    let dir = tempfile::tempdir().expect("temp dir");
    common::write_whole(dir.path(), "neon_tetra.toml", &common::shipped_tetra("1.6"));
    common::write_whole(
        dir.path(),
        "tank.toml",
        "name = \"tank\"\nseed = 2\n[world]\nsize = [20.0, 10.0, 20.0]\n\
         [[population]]\nspecies = \"neon_tetra.toml\"\ncount = 40\n",
    );
    let mut app = common::app(dir.path(), "tank.toml", true);
    common::until_running(&mut app);
    common::step(&mut app, 120);
    assert_eq!(cruise(&app), 1.6);
    let slow = mean_speed(&app);

    common::write_whole(dir.path(), "neon_tetra.toml", &common::shipped_tetra("4.0"));
    until_cruise(&mut app, 4.0);
    common::step(&mut app, 180);
    let fast = mean_speed(&app);
    assert!(
        fast > slow * 1.5,
        "the fish swim at the new cruise speed: {slow} then {fast}"
    );

    // A broken save: logged, and the last good version keeps running.
    common::write_whole(
        dir.path(),
        "neon_tetra.toml",
        &common::shipped_tetra("\"fast\""),
    );
    let steps = common::steps(&app);
    let wait = std::time::Instant::now();
    while wait.elapsed() < std::time::Duration::from_secs(2) {
        app.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert_eq!(cruise(&app), 4.0, "a broken file changes nothing");
    assert!(common::steps(&app) > steps, "the world kept running");

    common::write_whole(dir.path(), "neon_tetra.toml", &common::shipped_tetra("2.4"));
    until_cruise(&mut app, 2.4);
}
