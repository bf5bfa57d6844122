//! A dolphin has both fear and hunger: it hunts tetras, flees sharks, and when both are
//! in view fear comes first.

mod common;

use glam::Vec3;
use shoal_runtime::{Event, World};

fn world() -> World {
    let all = [
        common::species("dolphin"),
        common::species("neon_tetra"),
        common::species("bull_shark"),
    ];
    common::open_world(Vec3::new(40.0, 12.0, 40.0), &all, 21)
}

#[test]
fn hungry_dolphin_hunts_and_eats_tetras() {
    let mut w = world();
    let dolphin = w.spawn(0, Vec3::new(-6.0, 6.0, 0.0), Vec3::X * 1.8);
    w.set_motivation(dolphin, "hunger", 0.9)
        .expect("dolphins get hungry");
    common::spawn_ball(&mut w, 1, 30, Vec3::new(2.0, 6.0, 0.0), 3.0);
    let mut hunted = false;
    let mut ate = 0;
    common::run(&mut w, 30.0, |w| {
        hunted |= w.state_name(dolphin) == "hunt";
        ate += w
            .events()
            .iter()
            .filter(|e| matches!(e, Event::Ate { predator, .. } if *predator as usize == dolphin))
            .count();
    });
    assert!(hunted);
    assert!(ate >= 1, "the dolphin caught a tetra");
}

#[test]
fn fear_comes_before_hunger() {
    let mut w = world();
    let dolphin = w.spawn(0, Vec3::new(0.0, 6.0, 0.0), Vec3::X * 1.8);
    w.set_motivation(dolphin, "hunger", 0.95).expect("hunger");
    common::spawn_ball(&mut w, 1, 20, Vec3::new(5.0, 6.0, 0.0), 2.0);
    let shark = w.spawn(2, Vec3::new(2.5, 6.0, 1.0), Vec3::NEG_X * 2.0);
    w.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let mut states = Vec::new();
    common::run(&mut w, 2.0, |w| {
        states.push(w.state_name(dolphin).to_owned());
    });
    assert_eq!(
        states[0], "flee",
        "hungry, with tetras in view, it still flees first: {states:?}"
    );
    assert!(!states.iter().any(|s| s == "hunt"), "{states:?}");
    assert!(
        states.iter().all(|s| s == "flee"),
        "it keeps fleeing while the shark is near: {states:?}"
    );
}

#[test]
fn dolphin_goes_from_patrol_to_flee_as_a_shark_approaches() {
    let mut w = world();
    let dolphin = w.spawn(0, Vec3::new(0.0, 6.0, 0.0), Vec3::X * 1.0);
    w.set_motivation(dolphin, "hunger", 0.0).expect("hunger");
    let shark = w.spawn(2, Vec3::new(16.0, 6.0, 0.0), Vec3::NEG_X * 3.0);
    w.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let mut seen = vec![w.state_name(dolphin).to_owned()];
    common::run(&mut w, 8.0, |w| {
        let s = w.state_name(dolphin);
        if seen.last().map(String::as_str) != Some(s) {
            seen.push(s.to_owned());
        }
    });
    assert_eq!(seen[0], "patrol");
    assert!(seen.iter().any(|s| s == "flee"), "{seen:?}");
}
