//! `shoal bench --sizes` takes sizes separated by spaces, as its help shows, or by commas;
//! and a tank flatter than it is wide grows in width and depth only, the bench saying so.

use std::process::Command;

use shoal_bench::{Scaling, scaled_by};

/// The lines `shoal bench` prints about how it grew the tank, for `sizes` as given.
fn how_it_grew(sizes: &[&str]) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["bench", "--steps", "1", "--sizes"])
        .args(sizes)
        .output()
        .expect("shoal runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "shoal bench failed: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
        .lines()
        .filter(|l| l.contains("fish: the tank's"))
        .map(str::to_owned)
        .collect()
}

#[test]
fn sizes_separated_by_spaces_or_commas_are_the_same_sizes() {
    let spaced = how_it_grew(&["200", "400"]);
    assert_eq!(spaced.len(), 2, "{spaced:?}");
    assert_eq!(spaced, how_it_grew(&["200,400"]));
    // The default scene's tank (40 × 14 × 40 m) is flatter than it is wide.
    assert!(spaced[1].contains("height kept"), "{spaced:?}");
}

#[test]
fn a_flat_tank_keeps_its_height_and_a_tall_one_its_proportions() {
    let mut scene = shoal_schema::load_scene(std::path::Path::new("species/scenes/default.toml"))
        .expect("scene");
    let grown = scaled_by(&scene, 100_000, Scaling::Auto);
    assert_eq!(grown.scaling, Scaling::Area);
    let [w, h, d] = grown.scene.file.world.size;
    assert!((h - 14.0).abs() < 1e-4, "the height is kept: {h}");
    // As many fish per unit of area as before, so as many per unit of volume.
    let fish: u32 = grown.scene.file.population.iter().map(|p| p.count).sum();
    let before: u32 = scene.file.population.iter().map(|p| p.count).sum();
    let density = |n: u32, [w, h, d]: [f32; 3]| f64::from(n) / f64::from(w * h * d);
    let ratio = density(fish, [w, h, d]) / density(before, scene.file.world.size);
    assert!((ratio - 1.0).abs() < 0.01, "density changed by {ratio}");

    // A tank taller than it is wide grows on every side alike.
    scene.file.world.size = [10.0, 30.0, 10.0];
    let tall = scaled_by(&scene, 100_000, Scaling::Auto);
    assert_eq!(tall.scaling, Scaling::Volume);
    let [w, h, _] = tall.scene.file.world.size;
    assert!((h / w - 3.0).abs() < 1e-3, "proportions kept: {w} × {h}");
}
