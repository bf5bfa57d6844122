//! Individuals that differ in size look it: a tetra whose body radius is drawn per fish
//! is drawn at its own length, so of two fish seen from the same place the larger
//! covers more of the picture, by about the square of their lengths' ratio.

use std::path::{Path, PathBuf};

use glam::Vec3;
use shoal_render::{Camera, Gpu, Overlays, Renderer, snapshot};
use shoal_runtime::{Tank, World};
use shoal_schema::Species;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

/// The shipped tetra with its body radius drawn per fish, from about half its size to
/// twice it.
fn tetra_of_varying_size() -> Species {
    let path = repo("species/neon_tetra.toml");
    let text = std::fs::read_to_string(&path).expect("the shipped tetra");
    let text = text.replace("radius = 0.15 ", "radius = { min = 0.08, max = 0.3 } ");
    let (report, species) = shoal_schema::parse_species(&path, &text);
    let species = species.unwrap_or_else(|| panic!("{}", report.render(false)));
    assert_eq!(species.variation.len(), 1, "the radius varies");
    species
}

/// A world of seed `seed` with one tetra in the middle, heading +x.
fn one_tetra(tetra: &Species, seed: u64) -> (World, usize) {
    let mut world = World::empty(
        Tank::open(Vec3::splat(20.0)),
        std::slice::from_ref(tetra),
        seed,
    )
    .expect("the tetra fits the runtime");
    let fish = world.spawn(0, Vec3::splat(10.0), Vec3::X);
    (world, fish)
}

/// How many pixels the fish covers, seen from 1.5 m: those that change when it leaves.
fn covered(gpu: &Gpu, world: &mut World, fish: usize) -> usize {
    let mut renderer =
        Renderer::new(&gpu.device, &gpu.caps, shoal_render::Frame::COLOR, world).expect("renderer");
    let camera = Camera::follow(world, fish, 1.5);
    let flat = Overlays {
        flat: true,
        ..Overlays::default()
    };
    let with = snapshot(gpu, &mut renderer, world, &camera, &flat, 640, 360).expect("renders");
    world.retire(fish);
    let without = snapshot(gpu, &mut renderer, world, &camera, &flat, 640, 360).expect("renders");
    with.pixels()
        .zip(without.pixels())
        .filter(|(a, b)| a != b)
        .count()
}

#[test]
fn of_two_tetras_drawn_at_different_sizes_the_larger_covers_more_of_the_picture() {
    let gpu = Gpu::headless().expect("a graphics adapter (CI installs Mesa's lavapipe)");
    let tetra = tetra_of_varying_size();
    let mut drawn: Vec<(f32, u64)> = (0..40)
        .map(|seed| {
            let (world, fish) = one_tetra(&tetra, seed);
            (world.individual_species(fish).file.body.radius, seed)
        })
        .collect();
    drawn.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ((small, small_seed), (large, large_seed)) = (drawn[0], drawn[drawn.len() - 1]);
    assert!(
        large > 2.5 * small,
        "draws {small} m and {large} m apart enough"
    );
    let area = |seed| {
        let (mut world, fish) = one_tetra(&tetra, seed);
        covered(&gpu, &mut world, fish)
    };
    let (a_small, a_large) = (area(small_seed), area(large_seed));
    eprintln!("radii {small} m and {large} m cover {a_small} and {a_large} pixels");
    assert!(a_small > 50, "the small fish shows: {a_small} pixels");
    #[expect(clippy::cast_precision_loss, reason = "pixel counts")]
    let ratio = a_large as f32 / a_small as f32;
    let expected = (large / small).powi(2);
    assert!(
        ratio > 0.5 * expected && ratio < 2.0 * expected,
        "radii {small} m and {large} m cover {a_small} and {a_large} pixels: {ratio:.2}×, \
         where their lengths' ratio squared is {expected:.2}×"
    );
}
