//! A fish keeps one number per motivation (the food for hunger, the value for fear); the
//! values read back are the ones set, the ones declared for a fresh fish, and the fear
//! the fish felt in its last step.

mod common;

use glam::Vec3;

#[test]
fn motivations_read_back_as_set_and_as_felt() {
    let (tetra, shark, dolphin) = (
        common::species("neon_tetra"),
        common::species("bull_shark"),
        common::species("dolphin"),
    );
    let mut world = common::open_world(Vec3::new(60.0, 12.0, 60.0), &[tetra, shark, dolphin], 3);
    let beside = world.spawn(0, Vec3::new(0.0, 6.0, 0.0), Vec3::X);
    let across = world.spawn(0, Vec3::new(25.0, 6.0, 25.0), Vec3::X);
    let shark = world.spawn(1, Vec3::new(0.0, 6.0, 1.5), Vec3::X * 2.0);
    let dolphin = world.spawn(2, Vec3::new(-25.0, 6.0, -25.0), Vec3::Z);

    // Fresh: as declared (the shark's hunger starts at 0.5), fear at nothing.
    let hunger = |w: &shoal_runtime::World, f| w.motivation_named(f, "hunger").expect("hunger");
    let fear = |w: &shoal_runtime::World, f| w.motivation_named(f, "fear").expect("fear");
    assert!((hunger(&world, shark) - 0.5).abs() < 1e-6);
    assert!(fear(&world, beside).abs() < f32::EPSILON);
    assert_eq!(world.motivation_named(beside, "hunger"), None);

    // Set: read back as set, each of the dolphin's two on its own.
    world
        .set_motivation(dolphin, "hunger", 0.8)
        .expect("dolphin hunger");
    world
        .set_motivation(dolphin, "fear", 0.3)
        .expect("dolphin fear");
    assert!((hunger(&world, dolphin) - 0.8).abs() < 1e-6);
    assert!((fear(&world, dolphin) - 0.3).abs() < 1e-6);

    // Felt: the tetra with the shark beside it (in view) fears it, the one across the tank does not; hunger
    // digests.
    world.step(1.0 / 60.0);
    assert!(fear(&world, beside) > 0.4, "{}", fear(&world, beside));
    assert!(fear(&world, beside) <= 1.0);
    assert!(fear(&world, across).abs() < f32::EPSILON);
    assert!(hunger(&world, shark) > 0.5);
    assert!(
        fear(&world, dolphin).abs() < f32::EPSILON,
        "no shark near the dolphin"
    );
}

#[test]
fn a_fear_set_from_outside_says_it_lasts_one_step_and_hunger_does_not() {
    let species = [common::species("dolphin")];
    let mut world = common::open_world(Vec3::new(60.0, 12.0, 60.0), &species, 3);
    let dolphin = world.spawn(0, Vec3::new(0.0, 6.0, 0.0), Vec3::Z);
    let why = world
        .motivation_recomputed(dolphin, "fear")
        .expect("the dolphin fears");
    assert!(
        why.is_some_and(|w| w.contains("recomputed every step")),
        "{why:?}"
    );
    assert_eq!(
        world.motivation_recomputed(dolphin, "hunger").ok(),
        Some(None)
    );
    assert!(world.motivation_recomputed(dolphin, "boredom").is_err());
    // As said: the fear set goes at the next step (no shark in view), the hunger stays.
    world.set_motivation(dolphin, "fear", 0.9).expect("fear");
    world
        .set_motivation(dolphin, "hunger", 0.9)
        .expect("hunger");
    world.step(1.0 / 60.0);
    let value = |name| world.motivation_named(dolphin, name).expect(name);
    assert!(value("fear").abs() < f32::EPSILON, "fear recomputed");
    assert!(value("hunger") > 0.85, "hunger kept: {}", value("hunger"));
}
