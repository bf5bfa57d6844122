//! What embedding costs: with 10,000 fish, the time the plugin spends mirroring the
//! world into entities after each step (spawning, despawning, every pose, velocity,
//! state and motivation, the messages) against the time of the step itself, as a ratio
//! in one run; and, apart, the time of drawing every `Transform` between steps, which
//! is paid once per frame (here one frame per fixed step). Exits with 1 when mirroring
//! costs more than 15 % of a step.
//!
//! `cargo bench -p bevy_shoal --bench mirroring [-- STEPS]`

use std::path::Path;
use std::time::{Duration, Instant};

use bevy_app::{App, FixedUpdate, RunFixedMainLoop, RunFixedMainLoopSystems, TaskPoolPlugin};
use bevy_asset::AssetPlugin;
use bevy_ecs::prelude::*;
use bevy_shoal::{Fish, Shoal, ShoalPlugin, ShoalSystems};
use bevy_time::{TimePlugin, TimeUpdateStrategy};

/// The most mirroring may cost, as a fraction of a step.
const BUDGET: f64 = 0.15;

/// Wall time of the step and of the mirror, summed over the timed steps.
#[derive(Resource, Default)]
struct Clock {
    started: Option<Instant>,
    step: Duration,
    mirror: Duration,
    /// Drawing transforms between steps, once a frame.
    draw: Duration,
    timing: bool,
}

fn start(mut clock: ResMut<Clock>) {
    clock.started = Some(Instant::now());
}

fn stepped(mut clock: ResMut<Clock>) {
    let now = Instant::now();
    if let Some(t) = clock.started.replace(now)
        && clock.timing
    {
        clock.step += now - t;
    }
}

fn drawing(mut clock: ResMut<Clock>) {
    clock.started = Some(Instant::now());
}

fn drawn(mut clock: ResMut<Clock>) {
    if let Some(t) = clock.started.take()
        && clock.timing
    {
        clock.draw += t.elapsed();
    }
}

fn mirrored(mut clock: ResMut<Clock>) {
    if let Some(t) = clock.started.take()
        && clock.timing
    {
        clock.mirror += t.elapsed();
    }
}

fn main() {
    let steps: u32 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(200);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut app = App::new();
    app.add_plugins((
        TaskPoolPlugin::default(),
        TimePlugin,
        AssetPlugin {
            file_path: root.display().to_string(),
            // The dev-dependency's `file_watcher` would otherwise watch the whole
            // repository, `target/` included, from a thread of its own.
            watch_for_changes_override: Some(false),
            ..AssetPlugin::default()
        },
        ShoalPlugin::new("tests/scenes/crowd_of_ten_thousand.toml"),
    ))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
    .init_resource::<Clock>()
    .add_systems(
        FixedUpdate,
        (
            start.before(ShoalSystems::Step),
            stepped
                .after(ShoalSystems::Step)
                .before(ShoalSystems::Mirror),
            mirrored.after(ShoalSystems::Mirror),
        ),
    )
    .add_systems(
        RunFixedMainLoop,
        (
            drawing.before(ShoalSystems::Interpolate),
            drawn.after(ShoalSystems::Interpolate),
        )
            .in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
    );
    let loading = Instant::now();
    while app.world().resource::<Shoal>().world().is_none() {
        assert!(
            loading.elapsed() < Duration::from_mins(2),
            "the scene did not load"
        );
        app.update();
    }
    // Warm up: every fish gets its entity, the caches fill.
    for _ in 0..30 {
        app.update();
    }
    app.world_mut().resource_mut::<Clock>().timing = true;
    for _ in 0..steps {
        app.update();
    }
    let entities = app.world_mut().query::<&Fish>().iter(app.world()).count();
    let fish = app
        .world()
        .resource::<Shoal>()
        .world()
        .map_or(0, shoal_runtime::World::fish_count);
    let clock = app.world().resource::<Clock>();
    let per = |d: Duration| d.as_secs_f64() * 1e3 / f64::from(steps);
    let ratio = clock.mirror.as_secs_f64() / clock.step.as_secs_f64();
    println!("fish {fish}, entities {entities}, steps {steps}");
    println!("step   {:8.3} ms", per(clock.step));
    println!("mirror {:8.3} ms a step", per(clock.mirror));
    println!("draw   {:8.3} ms a frame", per(clock.draw));
    println!(
        "mirror / step {:.1} % (budget {:.0} %); draw / step {:.1} % a frame",
        ratio * 100.0,
        BUDGET * 100.0,
        clock.draw.as_secs_f64() / clock.step.as_secs_f64() * 100.0
    );
    if ratio > BUDGET {
        eprintln!(
            "error: mirroring costs more than {:.0} % of a step",
            BUDGET * 100.0
        );
        std::process::exit(1);
    }
}
