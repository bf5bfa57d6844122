//! An entity with a `ShoalBody` of the diver (tagged `predator`, moved by the game) swum
//! through a school makes the tetras enter `flee` within a second; the same scene
//! without it does not.

#![expect(clippy::float_cmp, reason = "the claim is exact equality")]

mod common;

use bevy_app::FixedUpdate;
use bevy_ecs::prelude::*;
use bevy_math::Vec3;
use bevy_shoal::{DrivenFish, FishState, Shoal, ShoalBody, ShoalSystems};
use bevy_transform::components::Transform;

/// The game's diver: straight through the school at 3 m/s.
fn swim_diver(mut divers: Query<&mut Transform, With<ShoalBody>>) {
    for mut t in &mut divers {
        t.translation += Vec3::X * 3.0 / 60.0;
    }
}

/// Tetras in `flee` after a second of school, with a diver swum through it or not.
fn fleeing_after_a_second(with_diver: bool) -> usize {
    let mut app = common::app(&common::repo(), "tests/scenes/school_and_diver.toml", false);
    app.add_systems(FixedUpdate, swim_diver.before(ShoalSystems::Drive));
    common::until_running(&mut app);
    common::step(&mut app, 60);
    if with_diver {
        let start = Transform::from_xyz(-4.0, 6.0, 0.0);
        app.world_mut().spawn((ShoalBody::new("diver"), start));
    }
    let mut most = 0;
    for _ in 0..60 {
        common::step(&mut app, 1);
        let mut states = app.world_mut().query::<&FishState>();
        let fleeing = states
            .iter(app.world())
            .filter(|s| &*s.name == "flee")
            .count();
        most = most.max(fleeing);
    }
    if with_diver {
        let mut bodies = app.world_mut().query::<(&DrivenFish, &Transform)>();
        let (driven, transform) = bodies.single(app.world()).expect("one diver");
        let world = app.world().resource::<Shoal>().world().expect("running");
        assert_eq!(
            world.fish.pos(driven.id as usize).to_array(),
            transform.translation.to_array(),
            "the diver is where the game put it"
        );
    }
    most
}

#[test]
fn a_diver_swum_through_a_school_sets_it_fleeing() {
    let without = fleeing_after_a_second(false);
    assert_eq!(without, 0, "nothing to fear without the diver");
    let with = fleeing_after_a_second(true);
    assert!(
        with >= 10,
        "tetras fled the diver within a second: {with} of 80"
    );
}
