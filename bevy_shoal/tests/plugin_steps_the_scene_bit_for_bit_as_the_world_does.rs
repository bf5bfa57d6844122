//! The default scene stepped 600 fixed ticks through the plugin gives the same fish,
//! bit for bit, as the runtime's `World` stepped directly with the same seed (with the
//! entities' transforms interpolated, as by default), and every fish in the water has an
//! entity whose pose (`Shoal::pose`) ends where the fish is and whose `Transform` is drawn on the
//! way there (at the start of it: each update here runs exactly one fixed step).

#![expect(clippy::float_cmp, reason = "the claim is exact equality")]

mod common;

use bevy_shoal::{Fish, FishState, Shoal};
use bevy_transform::components::Transform;
use shoal_runtime::World;

#[test]
fn six_hundred_ticks_through_the_plugin_match_the_world() {
    let root = common::repo();
    let mut app = common::app(&root, "species/scenes/default.toml", false);
    common::until_running(&mut app);
    common::step(&mut app, 600);

    let scene = shoal_schema::load_scene(&root.join("species/scenes/default.toml")).expect("scene");
    let mut direct = World::from_scene(&scene).expect("world");
    for _ in 0..600 {
        direct.step(scene.file.dt);
    }
    let shoal = app.world().resource::<Shoal>();
    let world = shoal.world().expect("running");
    assert_eq!(world.steps(), 600, "one step per fixed tick");
    assert_eq!(world.fish.len(), direct.fish.len());
    for id in 0..world.fish.len() {
        assert_eq!(
            world.fish.pos(id),
            direct.fish.pos(id),
            "fish {id}'s position"
        );
        assert_eq!(
            world.fish.vel(id),
            direct.fish.vel(id),
            "fish {id}'s velocity"
        );
        assert_eq!(
            world.fish.state(id),
            direct.fish.state(id),
            "fish {id}'s state"
        );
    }

    let mut mirrored = 0;
    let mut query = app.world_mut().query::<(&Fish, &Transform, &FishState)>();
    let (shoal, ecs) = (app.world().resource::<Shoal>(), app.world());
    assert!(shoal.interpolates(), "interpolation is on by default");
    let world = shoal.world().expect("running");
    for (fish, transform, state) in query.iter(ecs) {
        let id = fish.id as usize;
        let pose = shoal.pose(fish.id).expect("a fish in the water has a pose");
        assert!(
            world.fish.alive(id),
            "no entity for a fish out of the water"
        );
        assert_eq!(
            pose.current.translation.to_array(),
            world.fish.pos(id).to_array()
        );
        assert_eq!(transform.translation, pose.previous.translation);
        assert_eq!(&*state.name, world.state_name(id));
        mirrored += 1;
    }
    let alive = (0..world.fish.len())
        .filter(|&id| world.fish.alive(id))
        .count();
    assert_eq!(mirrored, alive, "one entity per fish in the water");
}
