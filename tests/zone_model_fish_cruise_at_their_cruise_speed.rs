//! Avoidance and the zone model steer a fish's heading; they do not set its speed. Zone-
//! model fish free to swim between 1 and 6 m/s, with the always-on avoidance, in the round
//! lab tank (its wall and their neighbours pushing them all the time), cruise within 5 %
//! of their `cruise_speed` of 3 m/s, at Couzin's τ = 0.1 s and at a quarter of it, and with
//! a force that reaches the desired velocity in less than a step.

mod common;

use shoal_runtime::World;

/// The mean speed of the lab tank's fish over 60 s after 20 s, stepped at `dt`, with the
/// body's `max_force` set to `max_force` and its speeds opened to 1–6 m/s.
fn mean_speed(dt: f32, max_force: f32) -> f32 {
    let mut scene = common::scene("species/schooling/scenes/lab_tank.toml");
    let body = &mut scene.species[0].file.body;
    (body.min_speed, body.max_speed, body.max_force) = (1.0, 6.0, max_force);
    assert!(
        scene.species[0].file.avoidance.weight > 0.0,
        "the test needs the inherited avoidance on"
    );
    let mut world = World::from_scene_with_seed(&scene, 4).expect("world");
    let mut sum = 0.0_f64;
    let mut n = 0_u32;
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "small positive step counts"
    )]
    let (settle, run) = ((20.0 / dt).round() as u32, (60.0 / dt).round() as u32);
    for step in 0..settle + run {
        world.step(dt);
        if step >= settle {
            for i in 0..world.fish_count() {
                sum += f64::from(world.fish.vel(i).length());
                n += 1;
            }
        }
    }
    #[expect(clippy::cast_possible_truncation, reason = "a speed")]
    let mean = (sum / f64::from(n)) as f32;
    mean
}

#[test]
fn zone_model_fish_with_avoidance_cruise_at_their_cruise_speed() {
    for (dt, max_force) in [(0.1, 30.0), (0.025, 30.0), (0.1, 120.0), (0.025, 120.0)] {
        let speed = mean_speed(dt, max_force);
        assert!(
            (speed / 3.0 - 1.0).abs() <= 0.05,
            "at dt = {dt} s and max_force = {max_force} N the fish swim at {speed:.2} m/s, not their cruise speed of 3"
        );
    }
}
