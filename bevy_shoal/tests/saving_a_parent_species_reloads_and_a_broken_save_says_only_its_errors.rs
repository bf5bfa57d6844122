//! Every file a scene reads is a dependency of its asset: saving the file a species
//! `extends` changes the fish within a few ticks. A broken save of it logs exactly that
//! file's diagnostics, once (no scene read as a species, no retry said twice), sends one
//! `SceneFailed` with them, and the last good version keeps running; the next good save
//! is taken up and says `SceneReady`.

#![expect(
    clippy::float_cmp,
    reason = "the cruise speed is read back exactly as written"
)]

mod common;

use std::sync::{Mutex, PoisonError};

use bevy_app::{App, Update};
use bevy_log::tracing::{self, Level, field::Visit};
use bevy_log::tracing_subscriber::layer::{Context, Layer, SubscriberExt};
use bevy_log::tracing_subscriber::registry::Registry;
use bevy_shoal::Shoal;
use common::SceneNews;

/// Every error record logged in this test binary, as text.
static ERRORS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Keeps the text of every error record.
struct KeepErrors;

struct Message(String);

impl Visit for Message {
    fn record_debug(&mut self, field: &tracing::field::Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            self.0 = format!("{value:?}");
        }
    }
}

impl<S: tracing::Subscriber> Layer<S> for KeepErrors {
    fn on_event(&self, event: &tracing::Event<'_>, _: Context<'_, S>) {
        if *event.metadata().level() == Level::ERROR {
            let mut message = Message(String::new());
            event.record(&mut message);
            ERRORS
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .push(message.0);
        }
    }
}

fn errors() -> Vec<String> {
    ERRORS
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .clone()
}

fn cruise(app: &App) -> f32 {
    let world = app.world().resource::<Shoal>().world().expect("running");
    world.plan(0).species.file.body.cruise_speed
}

/// Updates for `seconds` of wall time, as a game's frames.
fn run_for(app: &mut App, seconds: f32) {
    let wait = std::time::Instant::now();
    while wait.elapsed().as_secs_f32() < seconds {
        app.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// The number of diagnostics in `rendered` (one `shoal::code` line each).
fn diagnostics_in(rendered: &str) -> usize {
    rendered
        .lines()
        .filter(|l| l.trim_start().starts_with("shoal::"))
        .count()
}

#[test]
fn saving_the_parent_reloads_and_a_broken_parent_says_only_its_own_errors() {
    tracing::subscriber::set_global_default(Registry::default().with(KeepErrors))
        .expect("the only subscriber of this binary");
    let dir = tempfile::tempdir().expect("temp dir");
    common::write_whole(dir.path(), "base.toml", &common::shipped_tetra("1.6"));
    common::write_whole(
        dir.path(),
        "child.toml",
        "extends = \"base.toml\"\nname = \"child\"\n[body]\nradius = 0.17\n",
    );
    common::write_whole(
        dir.path(),
        "tank.toml",
        "name = \"tank\"\nseed = 2\n[world]\nsize = [20.0, 10.0, 20.0]\n\
         [[population]]\nspecies = \"child.toml\"\ncount = 40\n",
    );
    let mut app = common::app(dir.path(), "tank.toml", true);
    app.init_resource::<SceneNews>()
        .add_systems(Update, common::listen_scene_news);
    common::until_running(&mut app);
    assert_eq!(cruise(&app), 1.6);
    common::update_until(&mut app, 5, "SceneReady", |app| {
        !app.world().resource::<SceneNews>().ready.is_empty()
    });

    // The parent saved: the child's fish change.
    common::write_whole(dir.path(), "base.toml", &common::shipped_tetra("3.0"));
    common::update_until(&mut app, 30, "the saved parent to be taken up", |app| {
        cruise(app) == 3.0
    });
    common::update_until(&mut app, 5, "SceneReady for the reload", |app| {
        app.world().resource::<SceneNews>().ready.len() == 2
    });
    let said = app.world().resource::<SceneNews>();
    assert!(
        !said.ready[1].fresh,
        "the species swapped into the running world"
    );
    assert!(
        errors().is_empty(),
        "a good save logs no error: {:?}",
        errors()
    );

    // A broken save of the parent.
    common::write_whole(dir.path(), "base.toml", &common::shipped_tetra("\"fast\""));
    run_for(&mut app, 3.0);
    assert_eq!(cruise(&app), 3.0, "the last good version keeps running");
    let broken = shoal_schema::parse_species(
        &dir.path().join("base.toml"),
        &common::shipped_tetra("\"fast\""),
    )
    .0;
    let expected = broken.error_count();
    assert!(expected > 0, "the broken parent has errors");
    let logged = errors();
    let ours: Vec<&String> = logged.iter().filter(|e| diagnostics_in(e) > 0).collect();
    assert_eq!(
        ours.len(),
        1,
        "one report logged, the broken file's, once: {logged:#?}"
    );
    assert!(ours[0].contains("base.toml"), "it names the broken file");
    assert_eq!(
        diagnostics_in(ours[0]),
        expected,
        "exactly the broken file's diagnostics: {}",
        ours[0]
    );
    for false_error in ["missing", "unknown key `population`"] {
        assert!(
            !logged.iter().any(|e| e.contains(false_error)),
            "no false error ({false_error}): {logged:#?}"
        );
    }
    let said = app.world().resource::<SceneNews>();
    assert_eq!(said.failed.len(), 1, "one SceneFailed for one broken save");
    assert_eq!(said.failed[0].scene, "tank.toml");
    assert_eq!(said.failed[0].diagnostics, vec![ours[0].clone()]);

    // The next good save is taken up.
    common::write_whole(dir.path(), "base.toml", &common::shipped_tetra("2.4"));
    common::update_until(&mut app, 30, "the mended parent to be taken up", |app| {
        cruise(app) == 2.4
    });
    common::update_until(&mut app, 5, "SceneReady after the mend", |app| {
        app.world().resource::<SceneNews>().ready.len() == 3
    });
}
