//! A headless Bevy app running a Shoal scene: the task pools, time, assets and the
//! plugin, one fixed step per update.

#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bevy_app::{App, TaskPoolPlugin};
use bevy_asset::AssetPlugin;
use bevy_shoal::{Shoal, ShoalPlugin};
use bevy_time::{TimePlugin, TimeUpdateStrategy};

/// The repository root, where the shipped species live.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the crate sits in the workspace")
        .to_owned()
}

/// An app whose assets are read from `root`, running the scene at asset path `scene`,
/// watching the files for changes when `watch`.
pub fn app(root: &Path, scene: &str, watch: bool) -> App {
    let mut app = App::new();
    app.add_plugins((
        TaskPoolPlugin::default(),
        TimePlugin,
        AssetPlugin {
            file_path: root.display().to_string(),
            watch_for_changes_override: Some(watch),
            ..AssetPlugin::default()
        },
        ShoalPlugin::new(scene),
    ));
    // Every update runs `FixedUpdate` exactly once.
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    app
}

/// Updates `app` until `done` holds, for at most `seconds` of wall time.
pub fn update_until(
    app: &mut App,
    seconds: u64,
    what: &str,
    mut done: impl FnMut(&mut App) -> bool,
) {
    let deadline = Instant::now() + Duration::from_secs(seconds);
    while !done(app) {
        assert!(Instant::now() < deadline, "gave up waiting for {what}");
        app.update();
        std::thread::sleep(Duration::from_millis(1));
    }
}

/// Updates `app` until its scene has loaded and the world runs.
pub fn until_running(app: &mut App) {
    update_until(app, 60, "the scene to load", |app| {
        app.world().resource::<Shoal>().world().is_some()
    });
}

/// The steps the app's world has taken.
pub fn steps(app: &App) -> u64 {
    app.world()
        .resource::<Shoal>()
        .world()
        .map_or(0, shoal_runtime::World::steps)
}

/// Updates `app` until its world has taken `n` more steps.
pub fn step(app: &mut App, n: u64) {
    let target = steps(app) + n;
    update_until(app, 120, "the world to step", |app| steps(app) >= target);
}
