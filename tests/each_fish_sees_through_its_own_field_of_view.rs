//! Individuals that differ in what they see: a tetra whose field of view is drawn per
//! fish (`fov = { min = 40, max = 340 }`, so the species itself stands for 190°) sees a
//! mate 120° off its heading exactly when its own field of view is wider than 240°,
//! whatever the species' typical fish would see.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// The shipped tetra with its field of view drawn per fish.
fn tetra_of_varying_view() -> Species {
    let species = common::species_edited(
        "neon_tetra",
        &[("fov = 300 ", "fov = { min = 40, max = 340 } ")],
    );
    assert_eq!(species.variation.len(), 1, "the field of view varies");
    species
}

/// For a world of seed `seed`: the observer's own field of view, and how many fish it
/// saw in its first step with one mate 1 m away, 120° off its heading.
fn sight(tetra: &Species, seed: u64) -> (f32, f32) {
    let mut world: World = common::open_world(Vec3::splat(20.0), std::slice::from_ref(tetra), seed);
    let centre = Vec3::splat(10.0);
    let observer = world.spawn(0, centre, Vec3::X);
    let off = 120f32.to_radians();
    world.spawn(0, centre + Vec3::new(off.cos(), off.sin(), 0.0), Vec3::X);
    world.set_probe(Some(observer));
    world.step(1.0 / 60.0);
    let fov = world.individual_species(observer).file.perception.fov;
    let probe = world.probed().expect("the observer was probed");
    (fov, probe.visible.iter().sum())
}

#[test]
fn a_fish_sees_a_mate_behind_it_only_through_a_wide_enough_view_of_its_own() {
    let tetra = tetra_of_varying_view();
    assert!((tetra.file.perception.fov - 190.0).abs() < 1e-3);
    let (mut narrow, mut wide) = (0, 0);
    for seed in 0..40 {
        let (fov, seen) = sight(&tetra, seed);
        // Clear of the edge, where rounding could go either way.
        if (fov - 240.0).abs() < 2.0 {
            continue;
        }
        let wants = if fov > 240.0 { 1.0 } else { 0.0 };
        assert!(
            (seen - wants).abs() < f32::EPSILON,
            "seed {seed}: a fish of {fov}° saw {seen} mates 120° off its heading"
        );
        if fov > 240.0 {
            wide += 1;
        } else {
            narrow += 1;
        }
    }
    assert!(
        narrow >= 5 && wide >= 5,
        "draws on both sides of 240°: {narrow} narrow, {wide} wide"
    );
}
