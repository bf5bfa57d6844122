//! Events with a source: a fish that hears an alarm remembers where it came from, a
//! `source` behaviour steers it away from there (the distance to the emitter grows over
//! the next second), and `heard(alarm)` reads how far away that is.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// A fish that stays put and raises the alarm once, a tenth of a second in.
const SENTINEL: &str = r#"
name = "sentinel"
initial_state = "watch"
body = { radius = 0.1, mass = 1.0, max_force = 1.0, max_speed = 1.0, cruise_speed = 0.0, min_speed = 0.0 }
perception = { range = 4.0, fov = 300, sees = ["kin"] }
require_exits = false

[behaviours.hold]
kind = "arrive"
point = [0.0, 30.0, 0.0]

[states.watch]
behaviours = { hold = 1.0 }
[states.alarmed]
behaviours = { hold = 1.0 }

[[transitions]]
from = "watch"
to = "alarmed"
when = "time_in_state > 0.1"
actions = [{ emit = "alarm", range = 20 }]
"#;

/// A fish that idles until it hears the alarm, flees its origin, and stops fleeing once
/// it is more than 7 m from there. `HEED` is the fleeing state's behaviours.
const LISTENER: &str = r#"
name = "listener"
initial_state = "idle"
body = { radius = 0.1, mass = 1.0, max_force = 8.0, max_speed = 4.0, cruise_speed = 0.2, min_speed = 0.0 }
perception = { range = 4.0, fov = 300, sees = ["kin"] }
require_exits = false

[behaviours.away]
kind = "source"
event = "alarm"
[behaviours.drift]
kind = "wander"

[states.idle]
behaviours = { drift = 0.1 }
[states.fleeing]
behaviours = HEED
[states.safe]
behaviours = { drift = 0.1 }

[[transitions]]
from = "idle"
to = "fleeing"
on = "alarm"

[[transitions]]
from = "fleeing"
to = "safe"
when = "heard(alarm) > 7"
"#;

fn species(name: &str, text: &str) -> Species {
    let (report, species) = shoal_schema::parse_species(&common::repo(name), text);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// The listener's distance from the sentinel at each step over two seconds, and the
/// states it went through.
fn run(heed: &str) -> (Vec<f32>, Vec<String>) {
    let listener = species("tests/listener.toml", &LISTENER.replace("HEED", heed));
    let sentinel = species("tests/sentinel.toml", SENTINEL);
    let mut world: World = common::open_world(Vec3::splat(60.0), &[sentinel, listener], 1);
    let at = Vec3::new(0.0, 30.0, 0.0);
    world.spawn(0, at, Vec3::ZERO);
    let fish = world.spawn(1, at + Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.1));
    let (mut distance, mut states) = (Vec::new(), Vec::new());
    common::run(&mut world, 2.0, |w| {
        distance.push(w.fish.pos(fish).distance(w.fish.pos(0)));
        let state = w.state_name(fish).to_owned();
        if states.last() != Some(&state) {
            states.push(state);
        }
    });
    (distance, states)
}

#[test]
fn the_listener_flees_the_alarms_origin() {
    let (distance, states) = run("{ away = 1.0 }");
    assert!(
        states.iter().any(|s| s == "fleeing"),
        "heard the alarm: {states:?}"
    );
    // The alarm is raised a tenth of a second in and heard the step after.
    let start = distance[10];
    let later = distance[10 + 60];
    assert!(
        later > start + 2.0,
        "a second after the alarm it is farther from the emitter: {start} → {later}"
    );
}

#[test]
fn heard_reads_the_distance_to_the_origin() {
    let (distance, states) = run("{ away = 1.0 }");
    assert_eq!(states, ["idle", "fleeing", "safe"], "{distance:?}");
    let safe_at = distance
        .iter()
        .position(|&d| d > 7.0)
        .expect("got 7 m away");
    assert!(distance[safe_at] < 8.0, "and it stopped fleeing there");
}

#[test]
fn without_the_source_behaviour_it_stays_where_it_was() {
    let (distance, states) = run("{ drift = 0.1 }");
    assert!(
        states.iter().any(|s| s == "fleeing"),
        "it heard the alarm: {states:?}"
    );
    assert!(
        (distance[70] - distance[10]).abs() < 1.0,
        "but nothing moved it away: {} → {}",
        distance[10],
        distance[70]
    );
}
