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

/// The shipped neon tetra's text, its model left out (a test's folder has no assets),
/// at cruise speed `cruise` (written as given: a broken value makes a broken file).
pub fn shipped_tetra(cruise: &str) -> String {
    let text = std::fs::read_to_string(repo().join("species/neon_tetra.toml")).expect("tetra");
    text.lines()
        .filter(|l| !l.starts_with("model = \"../assets/"))
        .map(|l| {
            if l.starts_with("cruise_speed = ") {
                format!("cruise_speed = {cruise}")
            } else {
                l.to_owned()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Writes `text` to `dir/name` whole, then renames it into place: a file watcher sees
/// one complete file.
pub fn write_whole(dir: &Path, name: &str, text: &str) {
    let tmp = dir.join(format!(".{name}.tmp"));
    std::fs::write(&tmp, text).expect("write");
    std::fs::rename(&tmp, dir.join(name)).expect("rename");
}

/// What the plugin said about its scene, gathered by [`listen_scene_news`].
#[derive(bevy_ecs::resource::Resource, Default)]
pub struct SceneNews {
    pub ready: Vec<bevy_shoal::SceneReady>,
    pub failed: Vec<bevy_shoal::SceneFailed>,
}

/// Gathers every `SceneReady` and `SceneFailed` into [`SceneNews`].
pub fn listen_scene_news(
    mut news: bevy_ecs::system::ResMut<SceneNews>,
    mut ready: bevy_ecs::message::MessageReader<bevy_shoal::SceneReady>,
    mut failed: bevy_ecs::message::MessageReader<bevy_shoal::SceneFailed>,
) {
    news.ready.extend(ready.read().cloned());
    news.failed.extend(failed.read().cloned());
}
