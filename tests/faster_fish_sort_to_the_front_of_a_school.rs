//! Spatial sorting (Couzin et al. 2002): in a zone-model school whose fish each swim at
//! their own speed (drawn from the species' distribution), the faster fish sit nearer the
//! front: the correlation of a fish's speed with its place along the group's heading is
//! positive, seed after seed.

mod common;

use glam::Vec3;
use shoal_runtime::World;

/// Pearson's correlation of two equally long samples.
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    #[expect(clippy::cast_precision_loss, reason = "tens of fish")]
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let cov: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

/// After a minute of schooling: each fish's drawn cruise speed against how far ahead of
/// the centroid it is along the mean heading.
fn speed_against_place(seed: u64) -> f64 {
    let scene = common::scene("species/schooling/scenes/spatial_sorting.toml");
    let mut world = World::from_scene_with_seed(&scene, seed).expect("world");
    for _ in 0..600 {
        world.step(scene.file.dt);
    }
    let n = world.fish_count();
    #[expect(clippy::cast_precision_loss, reason = "tens of fish")]
    let centroid = (0..n).map(|i| world.fish.pos(i)).sum::<Vec3>() / n as f32;
    let heading = (0..n)
        .map(|i| world.fish.vel(i).normalize_or_zero())
        .sum::<Vec3>()
        .normalize_or_zero();
    let speeds: Vec<f64> = (0..n)
        .map(|i| f64::from(world.individual_species(i).file.body.cruise_speed))
        .collect();
    let ahead: Vec<f64> = (0..n)
        .map(|i| f64::from((world.fish.pos(i) - centroid).dot(heading)))
        .collect();
    correlation(&speeds, &ahead)
}

#[test]
fn faster_fish_sit_nearer_the_front() {
    let r: Vec<f64> = (1..=4).map(speed_against_place).collect();
    eprintln!("speed against place ahead, seeds 1 to 4: {r:?}");
    assert!(
        r.iter().all(|&c| c > 0.0),
        "speed and place ahead correlate positively on every seed: {r:?}"
    );
    #[expect(clippy::cast_precision_loss, reason = "four seeds")]
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    assert!(mean > 0.3, "and clearly so on average: {mean} ({r:?})");
}
