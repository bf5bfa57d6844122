//! Each statistic on tracks whose answer is known: fish on a circle at constant speed
//! (turning rate speed / radius, M = 1, P = 0 when spread around it) and a still
//! lattice (nearest neighbour = the lattice's spacing).

use std::f64::consts::TAU;

use glam::DVec3;
use shoal_tracks::{Options, Space, Stats, Summary, Tracks, ks_distance, wasserstein_distance};

/// `fish` fish spread evenly around a circle of `radius`, all swimming counterclockwise
/// at `speed`, filmed at `fps` for `frames` frames.
#[expect(clippy::cast_precision_loss, reason = "small counts")]
fn circle(fish: usize, radius: f64, speed: f64, fps: f64, frames: usize) -> Tracks {
    let omega = speed / radius;
    let mut positions = Vec::new();
    for f in 0..frames {
        let t = f as f64 / fps;
        for i in 0..fish {
            let angle = TAU * i as f64 / fish as f64 + omega * t;
            positions.push(DVec3::new(radius * angle.cos(), 0.0, radius * angle.sin()));
        }
    }
    let ids = (0..fish).map(|i| i.to_string()).collect();
    Tracks::new(fps, 0, ids, Space::Plane, positions).expect("tracks")
}

#[test]
fn fish_on_a_circle_turn_at_speed_over_radius_and_mill() {
    let (radius, speed, fps) = (5.0, 2.0, 50.0);
    let stats = Stats::of(&circle(12, radius, speed, fps, 200), &Options::default());
    let turning = Summary::of(&stats.turning);
    let want = speed / radius;
    assert!(
        (turning.median - want).abs() < 1e-3 * want,
        "turning {turning:?}, want {want}"
    );
    // The chord is a hair shorter than the arc.
    let s = Summary::of(&stats.speed);
    assert!((s.median - speed).abs() < 1e-3 * speed, "speed {s:?}");
    for m in &stats.order {
        assert!((m.rotation - 1.0).abs() < 1e-3, "M {}", m.rotation);
        assert!(m.polarisation < 1e-3, "P {}", m.polarisation);
    }
    let d = Summary::of(&stats.centroid_distance);
    assert!(
        (d.median - radius).abs() < 1e-9 && (d.q3 - d.q1).abs() < 1e-9,
        "{d:?}"
    );
}

#[test]
fn a_still_lattice_has_its_spacing_as_nearest_neighbour() {
    let spacing = 1.5;
    let mut positions = Vec::new();
    let frames = 5;
    for _ in 0..frames {
        for row in 0..4 {
            for col in 0..5 {
                positions.push(DVec3::new(
                    f64::from(col) * spacing,
                    0.0,
                    f64::from(row) * spacing,
                ));
            }
        }
    }
    let ids = (0..20).map(|i: i32| i.to_string()).collect();
    let tracks = Tracks::new(10.0, 0, ids, Space::Plane, positions).expect("tracks");
    let stats = Stats::of(&tracks, &Options::default());
    assert_eq!(stats.nearest_neighbour.len(), 20 * frames);
    assert!(
        stats
            .nearest_neighbour
            .iter()
            .all(|d| (d - spacing).abs() < 1e-12)
    );
    // Still fish have no heading: no speed samples above zero, no turning, no P or M.
    assert!(stats.speed.iter().all(|v| *v == 0.0));
    assert!(stats.turning.is_empty() && stats.order.is_empty());
}

#[test]
fn parallel_swimmers_are_polarised_and_their_neighbours_sit_beside_them() {
    // Two fish side by side, swimming along +x: the left one is at +z.
    let mut positions = Vec::new();
    for f in 0..20 {
        let x = f64::from(f) * 0.1;
        positions.push(DVec3::new(x, 0.0, 0.0));
        positions.push(DVec3::new(x, 0.0, 1.0));
    }
    let tracks = Tracks::new(
        10.0,
        0,
        vec!["a".into(), "b".into()],
        Space::Plane,
        positions,
    )
    .expect("tracks");
    let stats = Stats::of(&tracks, &Options::default());
    assert!(
        stats
            .order
            .iter()
            .all(|m| (m.polarisation - 1.0).abs() < 1e-12)
    );
    let map = &stats.map;
    let seen: Vec<(f64, f64)> = (0..map.count.len())
        .filter(|&k| map.count[k] > 0)
        .map(|k| map.centre(k))
        .collect();
    assert_eq!(seen.len(), 2, "one cell to each side: {seen:?}");
    // Each cell holds a neighbour level with the fish (front 0) one body length aside.
    let half = map.cell / 2.0 + 1e-9;
    assert!(
        seen.iter()
            .all(|(front, side)| front.abs() <= half && (side.abs() - 1.0).abs() <= half),
        "{seen:?}"
    );
    assert!(
        seen.iter().any(|(_, side)| *side > 0.0) && seen.iter().any(|(_, side)| *side < 0.0),
        "one to the left, one to the right: {seen:?}"
    );
}

#[test]
fn the_distances_between_samples_are_the_textbook_ones() {
    let a = [0.0, 1.0, 2.0, 3.0];
    let shifted: Vec<f64> = a.iter().map(|v| v + 0.5).collect();
    // Moving every value by 0.5 costs 0.5; the CDFs differ by at most 1/4.
    assert!((wasserstein_distance(&a, &shifted) - 0.5).abs() < 1e-12);
    assert!((ks_distance(&a, &shifted) - 0.25).abs() < 1e-12);
    assert!(ks_distance(&a, &a).abs() < 1e-15);
    assert!((ks_distance(&[0.0, 1.0], &[5.0, 6.0]) - 1.0).abs() < 1e-12);
    assert!((wasserstein_distance(&[0.0], &[5.0]) - 5.0).abs() < 1e-12);
}
