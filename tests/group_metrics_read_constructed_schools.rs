//! The group measures are right on worlds built to have a known answer: fish all
//! heading one way have polarisation 1 and no rotation; fish on a circle moving along it
//! have rotation 1 and no polarisation; groups split where the gap exceeds the link;
//! the nearest-neighbour mean holds for a crowd far above the old 2,000-fish cap.

mod common;

use glam::Vec3;
use shoal_runtime::metrics::{self, GroupStats};

fn world() -> shoal_runtime::World {
    common::open_world(
        Vec3::new(200.0, 60.0, 200.0),
        &[common::species("neon_tetra")],
        1,
    )
}

#[test]
fn fish_all_heading_one_way_are_polarised_and_do_not_rotate() {
    let mut w = world();
    let fish: Vec<usize> = (0..50)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let x = k as f32;
            w.spawn(
                0,
                Vec3::new(x * 0.5 - 12.0, 10.0 + (x * 0.7) % 3.0, (x * 1.3) % 4.0),
                Vec3::X * 2.0,
            )
        })
        .collect();
    let g = GroupStats::of(&w, &fish, 5.0);
    assert!((g.polarisation - 1.0).abs() < 1e-5, "{g:?}");
    assert!(g.rotation < 0.2, "{g:?}");
    assert_eq!((g.groups, g.largest), (1, 50), "{g:?}");
}

#[test]
fn fish_circling_their_centre_rotate_and_are_not_polarised() {
    let mut w = world();
    let fish: Vec<usize> = (0..64)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let a = k as f32 / 64.0 * std::f32::consts::TAU;
            let r = Vec3::new(a.cos(), 0.0, a.sin());
            let tangent = Vec3::new(-a.sin(), 0.0, a.cos());
            w.spawn(0, Vec3::new(0.0, 20.0, 0.0) + r * 8.0, tangent * 2.0)
        })
        .collect();
    let g = GroupStats::of(&w, &fish, 2.0);
    assert!((g.rotation - 1.0).abs() < 1e-4, "{g:?}");
    assert!(g.polarisation < 1e-3, "{g:?}");
    assert!((metrics::rotation(&w, &fish) - g.largest_rotation).abs() < 1e-6);
}

#[test]
fn groups_split_at_gaps_wider_than_the_link() {
    let mut w = world();
    let mut fish = Vec::new();
    for (centre, count) in [(-40.0, 30), (0.0, 20), (40.0, 10)] {
        for k in 0..count {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let x = centre + k as f32 * 0.5;
            fish.push(w.spawn(0, Vec3::new(x, 15.0, 0.0), Vec3::Z));
        }
    }
    let g = GroupStats::of(&w, &fish, 2.0);
    assert_eq!((g.groups, g.largest), (3, 30), "{g:?}");
    assert!((g.nearest_neighbour - 0.5).abs() < 1e-4, "{g:?}");
}

#[test]
fn nearest_neighbour_needs_no_cap_on_the_crowd() {
    let mut w = common::open_world(
        Vec3::new(400.0, 100.0, 400.0),
        &[common::species("neon_tetra")],
        2,
    );
    // A 20 × 10 × 20 lattice of 4,000 fish 1.5 m apart: every nearest neighbour is 1.5 m.
    let fish: Vec<usize> = (0..4000)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let (x, y, z) = ((k % 20) as f32, ((k / 20) % 10) as f32, (k / 200) as f32);
            w.spawn(0, Vec3::new(x, y + 20.0, z) * 1.5, Vec3::X)
        })
        .collect();
    let nn = metrics::mean_nearest_neighbour(&w, &fish);
    assert!((nn - 1.5).abs() < 1e-3, "{nn}");
}
