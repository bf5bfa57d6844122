//! A body the host moves (`body.motion = "host"`) is where the host puts it after every
//! step, the tetras flee it as a predator, a hungry shark that eats its tags leaves it
//! alone unless its file says `edible = true`, and the same drive gives the same run.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// A diver that also carries the shark's prey tag, edible or not.
fn tasty_diver(edible: bool) -> Species {
    let mut diver = common::species("diver");
    diver.file.tags.push("prey".to_owned());
    diver.file.body.edible = edible;
    diver
}

/// Where the host moves the diver at step `k`: across the tank at 2 m/s.
fn diver_at(k: usize) -> (Vec3, Vec3) {
    #[expect(clippy::cast_precision_loss, reason = "step counts")]
    let t = k as f32 / 60.0;
    (Vec3::new(-12.0 + 2.0 * t, 6.0, 0.0), Vec3::X * 2.0)
}

/// Steps `world` for `steps` at 60 Hz, driving fish `diver` where `path` says before
/// each step (given the world and the step), calling `each` after it.
fn drive(
    world: &mut World,
    diver: usize,
    steps: usize,
    mut path: impl FnMut(&World, usize) -> (Vec3, Vec3),
    mut each: impl FnMut(&World),
) {
    for k in 0..steps {
        let (pos, vel) = path(world, k);
        world
            .drive(diver, pos, vel)
            .expect("the diver is host-moved");
        world.step(1.0 / 60.0);
        assert_eq!(
            world.fish.pos(diver),
            pos,
            "the step left the diver where it was put"
        );
        each(world);
    }
}

#[test]
fn tetras_flee_a_driven_diver_and_a_swimming_fish_cannot_be_driven() {
    let species = [common::species("neon_tetra"), common::species("diver")];
    let mut world = common::open_world(Vec3::new(40.0, 12.0, 40.0), &species, 3);
    let tetras = common::spawn_ball(&mut world, 0, 60, Vec3::new(0.0, 6.0, 0.0), 3.0);
    let diver = world.spawn(1, diver_at(0).0, Vec3::ZERO);
    assert!(world.is_driven(diver) && !world.is_driven(tetras[0]));
    assert!(world.drive(tetras[0], Vec3::ZERO, Vec3::ZERO).is_err());
    // The host swims the diver at 2 m/s into the school wherever it has drifted (a
    // straight path across the tank missed it by 3 m, which frightened no one).
    let mut at = diver_at(0).0;
    let into_the_school = |w: &World, _| {
        #[expect(clippy::cast_precision_loss, reason = "60 tetras")]
        let school = tetras.iter().map(|&i| w.fish.pos(i)).sum::<Vec3>() / tetras.len() as f32;
        let vel = (school - at).normalize_or_zero() * 2.0;
        at += vel / 60.0;
        (at, vel)
    };
    let mut most_fled = 0;
    drive(&mut world, diver, 9 * 60, into_the_school, |w| {
        let fleeing = tetras
            .iter()
            .filter(|&&i| w.state_name(i) == "flee")
            .count();
        most_fled = most_fled.max(fleeing);
    });
    assert!(
        most_fled * 2 > tetras.len(),
        "most tetras fled the diver swimming into their school: {most_fled} of {}",
        tetras.len()
    );
}

/// Runs a starving shark beside the diver for ten seconds; whether it ate the diver.
fn shark_beside(diver_species: Species) -> (bool, Vec<Vec3>) {
    let species = [common::species("bull_shark"), diver_species];
    let mut world = common::open_world(Vec3::new(40.0, 12.0, 40.0), &species, 5);
    let shark = world.spawn(0, Vec3::new(-14.0, 6.0, 0.0), Vec3::X * 3.0);
    world.set_motivation(shark, "hunger", 1.0).expect("hunger");
    let diver = world.spawn(1, diver_at(0).0, Vec3::ZERO);
    let mut eaten = false;
    let mut path = Vec::new();
    for k in 0..600 {
        let (pos, vel) = diver_at(k / 4);
        world.drive(diver, pos, vel).expect("host-moved");
        world.step(1.0 / 60.0);
        eaten |= !world.fish.alive(diver);
        path.push(world.fish.pos(shark));
    }
    (eaten, path)
}

#[test]
fn a_shark_takes_a_driven_body_only_when_its_file_says_edible() {
    let (eaten, path) = shark_beside(tasty_diver(false));
    assert!(!eaten, "a host-moved body is not prey unless edible");
    let (eaten_edible, _) = shark_beside(tasty_diver(true));
    assert!(eaten_edible, "an edible host-moved body is caught");
    let (_, again) = shark_beside(tasty_diver(false));
    assert_eq!(
        path, again,
        "the same drive gives the same run, bit for bit"
    );
}
