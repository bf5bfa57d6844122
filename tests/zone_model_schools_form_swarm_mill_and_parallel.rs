//! The zone model of Couzin et al. (2002), written as species files alone, reaches the
//! three collective states of the literature from a random start, for several seeds:
//! classified as Tunstrøm et al. (2013) do, from polarisation P and rotation M averaged
//! over the last half of 3,000 steps (300 s at τ = 0.1 s) — swarm P < 0.35 and M < 0.35,
//! mill M > 0.65 and P < 0.35, parallel P > 0.65 and M < 0.35.

mod common;

use shoal_runtime::World;
use shoal_runtime::metrics;

/// Mean P and M of the scene's fish over the second half of 3,000 steps.
fn measured(scene: &str, seed: u64) -> (f32, f32) {
    let scene = common::scene(scene);
    let mut world = World::from_scene_with_seed(&scene, seed).expect("world");
    let (mut p, mut m, mut samples) = (0.0, 0.0, 0.0);
    for step in 0..3000 {
        world.step(scene.file.dt);
        if step >= 1500 && step % 10 == 0 {
            let fish = world.members(0);
            p += metrics::polarisation(&world, &fish);
            m += metrics::rotation(&world, &fish);
            samples += 1.0;
        }
    }
    (p / samples, m / samples)
}

#[test]
fn no_orientation_zone_gives_a_swarm() {
    for seed in [1, 2, 3] {
        let (p, m) = measured("species/schooling/scenes/swarm.toml", seed);
        assert!(p < 0.35 && m < 0.35, "seed {seed}: P {p:.2}, M {m:.2}");
    }
}

#[test]
fn a_narrow_orientation_zone_gives_a_mill() {
    for seed in [1, 2, 3] {
        let (p, m) = measured("species/schooling/scenes/mill.toml", seed);
        assert!(m > 0.65 && p < 0.35, "seed {seed}: P {p:.2}, M {m:.2}");
    }
}

#[test]
fn a_wide_orientation_zone_gives_a_polarised_school() {
    for seed in [1, 2, 3] {
        let (p, m) = measured("species/schooling/scenes/parallel.toml", seed);
        assert!(p > 0.65 && m < 0.35, "seed {seed}: P {p:.2}, M {m:.2}");
    }
}
