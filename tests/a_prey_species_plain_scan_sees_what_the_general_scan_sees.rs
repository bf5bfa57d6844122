//! The neon tetra eats nothing, reads no nearest fish and sees each kind in one slot, so
//! the runtime scans its neighbours with a plain scan that leaves out the prey, nearest
//! and several-slot tests. The same tetra with one more way out that reads
//! `nearest(predator)` (and can never be taken: no distance is below zero) runs the
//! general scan. Both must run the same, to the bit, through schooling, a hunt and
//! flight.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// The shipped tetra with a way out that reads the nearest predator and is never taken.
fn tetra_reading_the_nearest_predator() -> Species {
    let path = common::repo("species/neon_tetra.toml");
    let text = std::fs::read_to_string(&path).expect("the shipped tetra");
    let text = format!(
        "{text}\n[[transitions]]\nfrom = \"wander\"\nto = \"school\"\nwhen = \"nearest(predator) < 0\"\n"
    );
    let (report, species) = shoal_schema::parse_species(&path, &text);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// Sixty tetras and a starving shark heading for them, stepped for `seconds`; with the
/// states the tetras were seen in.
fn run(tetra: Species, seconds: f32) -> (World, Vec<String>) {
    let shark = common::species("bull_shark");
    let mut world = common::open_world(Vec3::new(40.0, 12.0, 40.0), &[tetra, shark], 5);
    let tetras = common::spawn_ball(&mut world, 0, 60, Vec3::new(0.0, 6.0, 0.0), 3.0);
    let hunter = world.spawn(1, Vec3::new(-8.0, 6.0, 0.0), Vec3::X * 4.0);
    world.set_motivation(hunter, "hunger", 1.0).expect("hunger");
    let mut seen = Vec::new();
    common::run(&mut world, seconds, |w| {
        for &id in &tetras {
            let state = w.state_name(id);
            if !seen.iter().any(|s| s == state) {
                seen.push(state.to_owned());
            }
        }
    });
    (world, seen)
}

#[test]
fn the_plain_and_the_general_scan_give_the_same_run() {
    let (plain, seen) = run(common::species("neon_tetra"), 12.0);
    let (general, _) = run(tetra_reading_the_nearest_predator(), 12.0);
    // The run goes through all the scan feeds: schooling (mates' sums) and flight (the
    // threat's).
    for state in ["school", "flee"] {
        assert!(
            seen.iter().any(|s| s == state),
            "tetras in `{state}`: {seen:?}"
        );
    }
    let bits = |w: &World, id: usize| {
        let f = w.fish.get(id);
        (
            f.pos.to_array().map(f32::to_bits),
            f.vel.to_array().map(f32::to_bits),
            f.state,
            f.alive,
            f.motivation_stock[0].to_bits(),
        )
    };
    assert_eq!(plain.fish.len(), general.fish.len());
    for id in 0..plain.fish.len() {
        assert_eq!(bits(&plain, id), bits(&general, id), "fish {id}");
    }
}
