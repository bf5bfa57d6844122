//! Individuals that differ in size: a tetra whose body radius is drawn per fish
//! (`radius = { min = 0.05, max = 0.45 }`, so the species itself stands for 0.25 m)
//! feels a mate in its blind spot (the lateral line) exactly when the two drawn radii and
//! the personal space between them reach across the gap, whatever two typical fish
//! would feel.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_runtime::body::steering::PERSONAL_SPACE;
use shoal_schema::Species;

/// The gap between the two fish: two typical tetras (0.25 m each) do not feel each other
/// across it, two large enough draws do.
const GAP: f32 = 0.7;

/// The shipped tetra with its body radius drawn per fish.
fn tetra_of_varying_size() -> Species {
    let species = common::species_edited(
        "neon_tetra",
        &[("radius = 0.15 ", "radius = { min = 0.05, max = 0.45 } ")],
    );
    assert_eq!(species.variation.len(), 1, "the radius varies");
    species
}

/// For a world of seed `seed` with a mate `behind` m straight behind the observer (in its
/// blind spot): the two fish's radii and the observer's velocity after one step.
fn first_step(tetra: &Species, seed: u64, behind: f32) -> (f32, f32, Vec3) {
    let mut world: World = common::open_world(Vec3::splat(20.0), std::slice::from_ref(tetra), seed);
    let centre = Vec3::splat(10.0);
    let observer = world.spawn(0, centre, Vec3::X);
    let mate = world.spawn(0, centre - Vec3::X * behind, Vec3::X);
    world.step(1.0 / 60.0);
    let radius = |f: usize| world.individual_species(f).file.body.radius;
    (radius(observer), radius(mate), world.fish.vel(observer))
}

#[test]
fn a_fish_feels_a_mate_behind_it_only_when_their_own_sizes_reach_across_the_gap() {
    let tetra = tetra_of_varying_size();
    let typical = tetra.file.body.radius;
    assert!((typical - 0.25).abs() < 1e-6, "typical radius {typical}");
    assert!(
        2.0 * typical + PERSONAL_SPACE < GAP,
        "two typical fish do not touch"
    );
    let (mut apart, mut touching) = (0, 0);
    for seed in 0..60 {
        let (mine, its, near) = first_step(&tetra, seed, GAP);
        // The same world with the mate well out of reach: only the lateral line differs.
        let (_, _, far) = first_step(&tetra, seed, 3.0);
        let reach = mine + its + PERSONAL_SPACE;
        // Clear of the edge, where rounding could go either way.
        if (reach - GAP).abs() < 0.01 {
            continue;
        }
        let felt = near.x - far.x;
        if reach > GAP {
            assert!(
                felt > 1e-4,
                "seed {seed}: radii {mine} and {its} reach {reach} m across {GAP} m, but the fish was pushed {felt} forward"
            );
            touching += 1;
        } else {
            assert!(
                felt.abs() < 1e-6,
                "seed {seed}: radii {mine} and {its} reach {reach} m, short of {GAP} m, yet the fish was pushed {felt}"
            );
            apart += 1;
        }
    }
    assert!(
        apart >= 5 && touching >= 5,
        "draws on both sides of the gap: {apart} apart, {touching} touching"
    );
}
