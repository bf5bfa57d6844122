//! Interpolation: with frames three times as often as fixed steps, every fish entity's
//! `Transform` moves every frame and stays on the segment between its two last
//! fixed-step positions; `FishVelocity` is the fish's velocity; without interpolation the
//! `Transform` is the last step's pose.

#![expect(clippy::float_cmp, reason = "the pose is the fish's place, exactly")]

mod common;

use std::collections::HashMap;
use std::time::Duration;

use bevy_app::App;
use bevy_ecs::prelude::*;
use bevy_math::Vec3;
use bevy_shoal::{Fish, FishPose, FishVelocity, Shoal};
use bevy_time::TimeUpdateStrategy;
use bevy_transform::components::Transform;

/// Each fish entity's drawn place, its pose's two ends, its velocity, and its fish's
/// place and velocity in the world.
type Drawn = (Vec3, Vec3, Vec3, Vec3, glam::Vec3, glam::Vec3);

fn drawn(app: &mut App) -> HashMap<Entity, Drawn> {
    let mut q = app
        .world_mut()
        .query::<(Entity, &Fish, &Transform, &FishVelocity)>();
    let shoal = app.world().resource::<Shoal>();
    let world = shoal.world().expect("running");
    q.iter(app.world())
        .map(|(e, f, t, v)| {
            let FishPose { previous, current } = shoal.pose(f.id).expect("a pose");
            let id = f.id as usize;
            let fish = (world.fish.pos(id), world.fish.vel(id));
            (
                e,
                (
                    t.translation,
                    previous.translation,
                    current.translation,
                    v.0,
                    fish.0,
                    fish.1,
                ),
            )
        })
        .collect()
}

/// How far `p` is off the segment from `a` to `b`.
fn off_segment(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

#[test]
fn at_three_frames_a_step_each_fish_moves_every_frame_between_its_steps() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    common::until_running(&mut app);
    common::step(&mut app, 10);
    let dt = app
        .world()
        .resource::<Shoal>()
        .scene()
        .expect("running")
        .file
        .dt;
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(
        f64::from(dt) / 3.0,
    )));
    let start = common::steps(&app);
    let mut last = drawn(&mut app);
    let mut frames = 0;
    while common::steps(&app) < start + 30 {
        app.update();
        frames += 1;
        let now = drawn(&mut app);
        for (e, &(at, previous, current, vel, pos, fish_vel)) in &now {
            assert_eq!(
                current.to_array(),
                pos.to_array(),
                "the pose's end is the fish"
            );
            assert_eq!(vel.to_array(), fish_vel.to_array(), "its velocity");
            let off = off_segment(at, previous, current);
            assert!(
                off < 1e-4,
                "entity {e} drawn {off} m off its segment {previous} to {current}: {at}"
            );
            if let Some(&(before, ..)) = last.get(e)
                && previous != current
            {
                assert_ne!(at, before, "entity {e} moved in frame {frames}");
            }
        }
        last = now;
    }
    assert!(
        (85..=95).contains(&frames),
        "about three frames a step: {frames} frames for 30 steps"
    );
}

#[test]
fn without_interpolation_each_transform_is_the_last_step() {
    let mut app = App::new();
    app.add_plugins((
        bevy_app::TaskPoolPlugin::default(),
        bevy_time::TimePlugin,
        bevy_asset::AssetPlugin {
            file_path: common::repo().display().to_string(),
            ..bevy_asset::AssetPlugin::default()
        },
        bevy_shoal::ShoalPlugin::new("species/scenes/default.toml").without_interpolation(),
    ));
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
    common::until_running(&mut app);
    common::step(&mut app, 5);
    for (e, (at, _, current, ..)) in drawn(&mut app) {
        assert_eq!(at, current, "entity {e} is where its fish is");
    }
}
