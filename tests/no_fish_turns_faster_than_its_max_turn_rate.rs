//! A body's `max_turn_rate` holds for every fish at every step, whatever its behaviours
//! ask for: measured from consecutive velocities of tetras fleeing, schooling and
//! wandering, against the same species without the limit, which turns faster.

mod common;

use glam::Vec3;
use shoal_runtime::World;

/// The tetra with `max_turn_rate` (degrees per second) added to its body, or not.
fn tetra(rate: Option<f32>) -> shoal_schema::Species {
    let text = std::fs::read_to_string(common::repo("species/neon_tetra.toml")).expect("read");
    let text = match rate {
        Some(r) => text.replacen("[body]\n", &format!("[body]\nmax_turn_rate = {r}\n"), 1),
        None => text,
    };
    let (report, species) =
        shoal_schema::parse_species(&common::repo("species/turning.toml"), &text);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// The largest turn, in degrees per second, of any fish away from the walls over `steps`.
fn fastest_turn(species: shoal_schema::Species, steps: usize) -> f32 {
    let size = Vec3::new(120.0, 40.0, 120.0);
    let mut world = common::open_world(size, &[species], 5);
    for _ in 0..150 {
        world.spawn_random(0);
    }
    let dt = 1.0 / 60.0;
    let clear = |w: &World, i: usize| {
        let p = w.fish.pos(i);
        (p - w.tank.min).min_element() > 3.0 && (w.tank.max - p).min_element() > 3.0
    };
    let mut fastest = 0.0_f32;
    for _ in 0..steps {
        let before: Vec<Vec3> = (0..world.fish_count()).map(|i| world.fish.vel(i)).collect();
        world.step(dt);
        for (i, v0) in before.iter().enumerate() {
            let v1 = world.fish.vel(i);
            if clear(&world, i) {
                let angle = v0.normalize().dot(v1.normalize()).clamp(-1.0, 1.0).acos();
                fastest = fastest.max(angle.to_degrees() / dt);
            }
        }
    }
    fastest
}

#[test]
fn the_turning_rate_limit_holds_for_every_fish() {
    let free = fastest_turn(tetra(None), 600);
    let limited = fastest_turn(tetra(Some(90.0)), 600);
    assert!(free > 180.0, "without a limit tetras turn fast: {free} °/s");
    assert!(
        limited <= 90.0 * 1.001,
        "fastest turn {limited} °/s with a 90 °/s limit"
    );
}
