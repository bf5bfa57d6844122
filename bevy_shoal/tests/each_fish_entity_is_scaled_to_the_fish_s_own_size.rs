//! Individuals that differ in size differ in the game too: in the spatial-sorting scene,
//! whose fish draw their `body.radius` (log-normal), every fish's entity is scaled by its
//! own radius against its species' typical one, so a model made at the species' size
//! shows each fish at its own, and the scales differ from fish to fish.

mod common;

use bevy_shoal::{Fish, Shoal, size_of};
use bevy_transform::components::Transform;

#[test]
fn each_entity_s_scale_is_its_fish_s_radius_against_its_species_typical_one() {
    let root = common::repo();
    let mut app = common::app(
        &root,
        "species/schooling/scenes/spatial_sorting.toml",
        false,
    );
    common::until_running(&mut app);
    common::step(&mut app, 3);

    let mut query = app.world_mut().query::<(&Fish, &Transform)>();
    let (shoal, ecs) = (app.world().resource::<Shoal>(), app.world());
    let world = shoal.world().expect("running");
    let typical = world.plan(0).species.file.body.radius;
    let (mut smallest, mut largest, mut mirrored) = (f32::INFINITY, 0.0_f32, 0);
    for (fish, transform) in query.iter(ecs) {
        let id = fish.id as usize;
        let own = world.individual_species(id).file.body.radius;
        let scale = transform.scale;
        assert!(
            (scale.x - own / typical).abs() < 1e-6 && scale == bevy_math::Vec3::splat(scale.x),
            "fish {id} of radius {own} m (typical {typical} m) has scale {scale}"
        );
        assert!((size_of(world, id) - scale.x).abs() < f32::EPSILON);
        (smallest, largest) = (smallest.min(scale.x), largest.max(scale.x));
        mirrored += 1;
    }
    assert!(mirrored >= 50, "the scene's fish have entities: {mirrored}");
    assert!(
        largest > 1.2 * smallest,
        "the drawn sizes differ: scales from {smallest} to {largest}"
    );
}
