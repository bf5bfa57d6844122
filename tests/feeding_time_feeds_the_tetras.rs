//! Food: in the feeding-time scene, pellets drop at the surface and sink; the tetras,
//! hungry, feed on them and their hunger falls after each drop, while the sharks, which do
//! not sense food, never eat a pellet. A scene without food is the same run as before.

mod common;

use shoal_runtime::World;

fn mean_hunger(world: &World, species: usize) -> f32 {
    let members = world.members(species);
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = members.len().max(1) as f32;
    members
        .iter()
        .map(|&i| world.motivation_named(i, "hunger").expect("hunger"))
        .sum::<f32>()
        / n
}

#[test]
fn tetras_feed_when_the_pellets_drop_and_sharks_do_not() {
    let scene = common::scene("species/scenes/feeding_time.toml");
    let mut world = World::from_scene(&scene).expect("world");
    // The same tank with no food: hunger only grows there.
    let mut starved = scene.clone();
    starved.file.food.clear();
    let mut hungry = World::from_scene(&starved).expect("world");
    let tetra = world.species_index("neon_tetra_feeding").expect("tetras");
    let shark = world.species_index("bull_shark").expect("sharks");
    let drops = match &scene.file.food[0] {
        shoal_schema::Food::Drop(d) => d.at.clone(),
        shoal_schema::Food::Patch(_) => panic!("a feeding"),
    };
    let steps_to = |t: f32| {
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "seconds"
        )]
        let s = (t / scene.file.dt).round() as u64;
        s
    };
    let shark_hunger = |w: &World| mean_hunger(w, shark);
    let mut feeding_steps = 0;
    for &at in &drops[..2] {
        while world.steps() < steps_to(at) {
            world.step(scene.file.dt);
            hungry.step(scene.file.dt);
        }
        let eaten_before = world.food_eaten();
        assert!(
            world.food().iter().filter(|f| f.present).count() >= 60,
            "the pellets dropped"
        );
        while world.steps() < steps_to(at + 35.0) {
            let (sharks_before, kills_before) = (shark_hunger(&world), world.stats().kills[shark]);
            world.step(scene.file.dt);
            hungry.step(scene.file.dt);
            // Sharks only ever get less hungry by a kill: pellets do nothing for them.
            assert!(
                shark_hunger(&world) >= sharks_before || world.stats().kills[shark] > kills_before,
                "a shark's hunger fell without a kill"
            );
            feeding_steps += world
                .members(tetra)
                .iter()
                .filter(|&&i| world.state_name(i) == "feed")
                .count();
        }
        let eaten = world.food_eaten() - eaten_before;
        let (fed, unfed) = (mean_hunger(&world, tetra), mean_hunger(&hungry, tetra));
        assert!(
            eaten >= 30,
            "pellets were eaten after the drop at {at} s: {eaten}"
        );
        assert!(
            fed < unfed - 0.05,
            "after the drop at {at} s tetras are less hungry than in a tank without food: {fed} vs {unfed}"
        );
    }
    assert!(
        feeding_steps > 1000,
        "tetras spent time in `feed`: {feeding_steps}"
    );
    // Food eaten is counted for its eater's species, as fish eaten are.
    let food = &world.stats().food;
    assert_eq!(
        food[tetra],
        world.food_eaten(),
        "every pellet is the tetras'"
    );
    assert_eq!(food[shark], 0, "sharks ate no pellet");
}

/// The summary says how much food each species ate, beside the fish it ate: feeding
/// tetras are not left reading `ate 0`. 40 s: the pellets drop at 5 s, and the school
/// takes some 20 s to find them.
#[test]
fn the_summary_counts_food_eaten() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (code, text, err) = common::shoal(
        std::path::Path::new(common::ROOT),
        &[
            "simulate",
            "species/scenes/feeding_time.toml",
            "--steps",
            "2400",
            "--out",
            dir.path().to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let tetras = text
        .lines()
        .find(|l| l.trim_start().starts_with("neon_tetra_feeding"))
        .unwrap_or_else(|| panic!("a tetra line: {text}"));
    let food: u64 = tetras
        .split(" fish, ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("ate N fish, M food: {tetras}"));
    assert!(food > 0, "the tetras ate food: {tetras}");
    let summary: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.path().join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    let json_food = summary["species"]
        .as_array()
        .and_then(|all| all.iter().find(|s| s["species"] == "neon_tetra_feeding"))
        .and_then(|s| s["ate_food"].as_u64());
    assert_eq!(json_food, Some(food), "summary.json says the same");
}

#[test]
fn a_scene_without_food_runs_as_before() {
    // The default scene's digest, unchanged by food, events and nested states (it moved
    // only with graded crowding at each state's own spacing, which made schooling the
    // same at any step).
    let scene = common::scene("species/scenes/default.toml");
    let digest = shoal_bench::digest(&scene, 600).expect("digest");
    assert_eq!(format!("{digest:016x}"), "d20fa8471be8771a");
}
