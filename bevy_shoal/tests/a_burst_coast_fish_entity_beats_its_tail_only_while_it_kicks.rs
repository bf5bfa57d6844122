//! The game sees the gait: a lone rummy-nose tetra (burst-and-coast) whose entity carries
//! `FishSwim` beats its tail through its kicks and is straight while it glides, step by
//! step as the runtime bends it; an entity without the component is left alone.

mod common;

use bevy_shoal::{Fish, FishSwim, Shoal};

#[test]
fn the_mirrored_bend_follows_the_kicks_and_glides() {
    let root = common::repo();
    let mut app = common::app(&root, "species/schooling/scenes/rummy_nose_one.toml", false);
    common::until_running(&mut app);
    common::step(&mut app, 1);
    let entity = {
        let mut query = app.world_mut().query::<(bevy_ecs::entity::Entity, &Fish)>();
        let (entity, _) = query.single(app.world()).expect("one fish");
        entity
    };
    app.world_mut()
        .entity_mut(entity)
        .insert(FishSwim::default());
    let (mut kicking, mut gliding) = (0, 0);
    for _ in 0..300 {
        common::step(&mut app, 1);
        let swim = *app.world().get::<FishSwim>(entity).expect("mirrored");
        let world = app.world().resource::<Shoal>().world().expect("running");
        let mut angles = [0.0; FishSwim::JOINTS];
        world.joint_angles(0, &mut angles);
        // The same numbers, copied: bit for bit.
        assert_eq!(
            swim.joint_angles.map(f32::to_bits),
            angles.map(f32::to_bits),
            "the runtime's bend, as it is"
        );
        assert!((swim.beat - world.tail_beat(0)).abs() < f32::EPSILON);
        let bend = swim
            .joint_angles
            .iter()
            .fold(0.0_f32, |a, t| a.max(t.abs()));
        if swim.beat > 0.99 {
            kicking += 1;
        } else if swim.beat < 0.01 {
            gliding += 1;
            assert!(bend < 0.02, "straight in the glide: bent by {bend} rad");
        }
    }
    // 6 s at dt = 0.02 s: a kick of 0.1 s about every half second.
    assert!(kicking >= 20, "steps in kicks: {kicking}");
    assert!(gliding >= 100, "steps gliding straight: {gliding}");
}
