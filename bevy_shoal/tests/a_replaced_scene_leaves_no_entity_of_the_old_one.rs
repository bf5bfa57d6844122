//! Scenes that change at run time: `load_scene` puts a new scene in place of the one
//! running and no entity of the old one is left; a missing scene sends `SceneFailed`
//! and the old one runs on; `unload_scene` leaves no fish entity; a `Shoal` resource put
//! in place of the plugin's leaves no orphan.

mod common;

use std::collections::HashSet;

use bevy_app::{App, Update};
use bevy_ecs::prelude::*;
use bevy_ecs::world::CommandQueue;
use bevy_shoal::{Fish, Shoal, ShoalCommands};
use common::SceneNews;

fn fish_entities(app: &mut App) -> HashSet<Entity> {
    let mut q = app.world_mut().query_filtered::<Entity, With<Fish>>();
    q.iter(app.world()).collect()
}

fn alive_fish(app: &App) -> usize {
    let w = app.world().resource::<Shoal>().world().expect("running");
    (0..w.fish.len())
        .filter(|&i| w.fish.alive(i) && !w.is_driven(i))
        .count()
}

fn command(app: &mut App, f: impl FnOnce(&mut Commands)) {
    let mut queue = CommandQueue::default();
    let mut commands = Commands::new(&mut queue, app.world());
    f(&mut commands);
    queue.apply(app.world_mut());
}

fn scene_name(app: &App) -> String {
    let shoal = app.world().resource::<Shoal>();
    shoal
        .scene()
        .map(|s| s.file.name.clone())
        .unwrap_or_default()
}

#[test]
fn scenes_replace_and_unload_without_leaving_entities() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    app.init_resource::<SceneNews>()
        .add_systems(Update, common::listen_scene_news);
    common::until_running(&mut app);
    common::step(&mut app, 3);
    let old = fish_entities(&mut app);
    assert_eq!(old.len(), alive_fish(&app), "one entity per fish");
    let old_name = scene_name(&app);

    // Replaced: the old scene runs until the new one is ready, then none of its
    // entities is left.
    command(&mut app, |c| {
        c.load_scene("species/scenes/feeding_time.toml");
    });
    common::update_until(&mut app, 60, "the new scene", |app| {
        app.world().resource::<SceneNews>().ready.len() == 2
    });
    let ready = app.world().resource::<SceneNews>().ready[1].clone();
    assert!(ready.fresh);
    assert_eq!(ready.scene, "species/scenes/feeding_time.toml");
    assert_ne!(scene_name(&app), old_name);
    common::step(&mut app, 2);
    let new = fish_entities(&mut app);
    assert!(
        old.is_disjoint(&new),
        "no entity of the old scene is a fish"
    );
    for e in &old {
        assert!(
            app.world().get_entity(*e).is_err(),
            "the old scene's entity {e} was despawned"
        );
    }
    assert_eq!(
        new.len(),
        alive_fish(&app),
        "one entity per fish of the new scene"
    );

    // A missing scene: said, and the running one runs on.
    let steps = common::steps(&app);
    command(&mut app, |c| {
        c.load_scene("species/scenes/no_such_scene.toml");
    });
    common::update_until(&mut app, 30, "SceneFailed", |app| {
        !app.world().resource::<SceneNews>().failed.is_empty()
    });
    let failed = app.world().resource::<SceneNews>().failed[0].clone();
    assert_eq!(failed.scene, "species/scenes/no_such_scene.toml");
    assert!(
        failed
            .diagnostics
            .iter()
            .any(|d| d.contains("no_such_scene")),
        "it says which file: {failed:?}"
    );
    common::step(&mut app, 2);
    assert!(common::steps(&app) > steps, "the running scene ran on");
    assert_eq!(fish_entities(&mut app), new, "its fish kept their entities");

    // Unloaded: no world, no fish entity.
    command(&mut app, |c| c.unload_scene());
    app.update();
    app.update();
    assert!(app.world().resource::<Shoal>().world().is_none());
    assert!(fish_entities(&mut app).is_empty(), "no fish entity left");

    // Loaded again, then the resource replaced by hand: no orphan.
    command(&mut app, |c| c.load_scene("species/scenes/default.toml"));
    common::until_running(&mut app);
    common::step(&mut app, 2);
    assert!(!fish_entities(&mut app).is_empty());
    app.insert_resource(Shoal::empty());
    app.update();
    app.update();
    assert!(
        fish_entities(&mut app).is_empty(),
        "the old fish entities went"
    );
}
