//! Individuals that differ in size are caught at their own size: a hungry shark takes an
//! edible, host-held body whose radius is drawn per fish (0.1–1.5 m) in the first step
//! that starts with the two within 1.1 × their two radii, the drawn one, not its
//! species' typical 0.8 m.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// Where the host holds the body, and where the shark starts, heading for it.
const HELD: Vec3 = Vec3::new(0.0, 6.0, 0.0);
const SHARK_START: Vec3 = Vec3::new(-8.0, 6.0, 0.0);

/// The diver, as prey a shark may eat, its radius drawn per fish.
fn prey_of_varying_size() -> Species {
    let species = common::species_edited(
        "diver",
        &[
            ("tags = [\"predator\", \"diver\"]", "tags = [\"prey\"]"),
            ("edible = false ", "edible = true "),
            ("radius = 0.5\n", "radius = { min = 0.1, max = 1.5 }\n"),
        ],
    );
    assert_eq!(species.variation.len(), 1, "the radius varies");
    assert!(species.file.body.edible);
    assert!(
        (species.file.body.radius - 0.8).abs() < 1e-6,
        "typical radius"
    );
    species
}

/// For a world of seed `seed`: the reach of the two (1.1 × their radii), and the
/// distance between them at the start of the step in which the shark ate the prey.
fn caught_at(prey: &Species, seed: u64) -> (f32, f32) {
    let species = [common::species("bull_shark"), prey.clone()];
    let mut world: World = common::open_world(Vec3::new(40.0, 12.0, 40.0), &species, seed);
    let shark = world.spawn(0, SHARK_START, Vec3::X * 3.0);
    world.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let held = world.spawn(1, HELD, Vec3::ZERO);
    let radius = |w: &World, f: usize| w.individual_species(f).file.body.radius;
    let reach = 1.1 * (radius(&world, shark) + radius(&world, held));
    for _ in 0..1200 {
        world.drive(held, HELD, Vec3::ZERO).expect("host-held");
        let apart = world.fish.pos(shark).distance(HELD);
        world.step(1.0 / 60.0);
        if !world.fish.alive(held) {
            return (reach, apart);
        }
    }
    panic!("seed {seed}: the shark never caught the held prey (reach {reach} m)");
}

#[test]
fn a_shark_catches_held_prey_as_soon_as_their_own_sizes_come_within_reach() {
    let prey = prey_of_varying_size();
    let (mut near, mut far) = (f32::INFINITY, 0.0_f32);
    for seed in 0..12 {
        let (reach, apart) = caught_at(&prey, seed);
        // Within reach at the start of the step it was caught, and only just: the shark
        // closes in by well under 0.2 m a step.
        assert!(
            apart <= reach && apart > reach - 0.2,
            "seed {seed}: caught {apart} m apart with a reach of {reach} m"
        );
        (near, far) = (near.min(apart), far.max(apart));
    }
    assert!(
        far - near > 0.5,
        "the drawn sizes gave catches from {near} m to {far} m apart: not spread enough to tell"
    );
}
