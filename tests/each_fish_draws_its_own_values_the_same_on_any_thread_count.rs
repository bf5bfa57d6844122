//! Individuals: a number written as a distribution is drawn once per fish. The fish
//! differ, each runs on its own values, and the same seed draws the same individuals and
//! gives the same run on one thread and on two. A distribution written wrong, or at a
//! key that cannot vary, is a located error.

mod common;

use shoal_runtime::World;
use shoal_schema::Scene;

/// The spatial-sorting scene with `count` fish in a tank small enough to crowd them.
fn crowd(count: u32) -> Scene {
    let mut scene = common::scene("species/schooling/scenes/spatial_sorting.toml");
    scene.file.population[0].count = count;
    scene.file.world.size = [60.0, 60.0, 60.0];
    scene.file.population[0].start = None;
    scene
}

/// Every fish's drawn values and, after `steps` steps, its position and velocity bits.
fn run(threads: usize, steps: usize) -> (Vec<Vec<(String, f64)>>, Vec<u32>) {
    let scene = crowd(3000);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut world = World::from_scene(&scene).expect("world");
        for _ in 0..steps {
            world.step(scene.file.dt);
        }
        let drawn = (0..world.fish_count()).map(|i| world.drawn(i)).collect();
        let bits = (0..world.fish_count())
            .flat_map(|i| {
                let f = world.fish.get(i);
                [f.pos, f.vel]
                    .into_iter()
                    .flat_map(|v| v.to_array().map(f32::to_bits))
            })
            .collect();
        (drawn, bits)
    })
}

#[test]
fn the_fish_differ_and_each_runs_on_its_own_values() {
    let scene = crowd(200);
    let species = &scene.species[0];
    let keys: Vec<String> = species
        .variation
        .iter()
        .map(|v| v.key.to_string())
        .collect();
    assert_eq!(keys, ["body.cruise_speed", "body.radius"]);
    // The species itself is the typical fish: the distributions' central values.
    assert!((species.file.body.cruise_speed - 3.0).abs() < 1e-6);
    assert!((species.file.body.radius - 0.2).abs() < 1e-6);
    let world = World::from_scene(&scene).expect("world");
    let speeds: Vec<f32> = (0..200)
        .map(|i| world.individual_species(i).file.body.cruise_speed)
        .collect();
    for (i, &speed) in speeds.iter().enumerate() {
        let drawn = world.drawn(i);
        #[expect(clippy::cast_possible_truncation, reason = "the key is an f32")]
        let want = drawn[0].1 as f32;
        assert!(
            (speed - want).abs() < 1e-6,
            "fish {i} runs at its own speed"
        );
    }
    let (lo, hi) = speeds
        .iter()
        .fold((f32::MAX, f32::MIN), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    assert!(
        hi - lo > 1.0,
        "200 draws of sd 0.4 spread widely: {lo}..{hi}"
    );
}

#[test]
fn the_same_seed_draws_the_same_individuals_on_one_and_two_threads() {
    let (one_drawn, one_bits) = run(1, 30);
    let (two_drawn, two_bits) = run(2, 30);
    assert_eq!(one_drawn, two_drawn, "the same individuals");
    assert!(one_bits == two_bits, "and the same run, bit for bit");
}

/// The diagnostics of the spatial-sorting species with `body` replaced.
fn findings(body: &str) -> Vec<(String, String, String)> {
    let path = common::repo("species/schooling/bad_varied.toml");
    let text = format!("extends = \"parallel.toml\"\nname = \"bad\"\n\n[body]\n{body}\n");
    let (report, _) = shoal_schema::parse_species(&path, &text);
    report
        .diagnostics
        .iter()
        .map(|d| {
            let at = report
                .start_of(d)
                .map(|lc| format!("{}:{}", lc.line, lc.column))
                .unwrap_or_default();
            (d.code.to_owned(), d.key.clone(), at)
        })
        .collect()
}

#[test]
fn distributions_written_wrong_are_located_errors() {
    let bad = |body: &str, key: &str| {
        let found = findings(body);
        assert!(
            found
                .iter()
                .any(|(code, k, at)| code == "bad-distribution" && k == key && at == "5:16"),
            "{body}: {found:?}"
        );
    };
    bad("cruise_speed = { mean = 3.0 }", "body.cruise_speed");
    bad(
        "cruise_speed = { mean = 3.0, sd = -1 }",
        "body.cruise_speed",
    );
    bad(
        "cruise_speed = { min = 4.0, max = 2.0 }",
        "body.cruise_speed",
    );
    // A uniform must stay inside the key's range (banking is 0 to 1).
    let found = findings("banking = { min = 0.5, max = 2.0 }");
    assert!(
        found
            .iter()
            .any(|(code, k, _)| code == "bad-distribution" && k == "body.banking"),
        "{found:?}"
    );
    // The central value is validated as the key is.
    let found = findings("banking = { mean = 3.0, sd = 0.1 }");
    assert!(
        found
            .iter()
            .any(|(code, k, _)| code == "out-of-range" && k == "body.banking"),
        "{found:?}"
    );
}

#[test]
fn only_a_fish_s_own_numbers_may_vary() {
    let path = common::repo("species/schooling/bad_look.toml");
    let text = "extends = \"parallel.toml\"\nname = \"bad\"\n\n[look.shape]\nheight = { mean = 0.2, sd = 0.01 }\n";
    let (report, species) = shoal_schema::parse_species(&path, text);
    assert!(species.is_none());
    let d = report
        .diagnostics
        .iter()
        .find(|d| d.code == "bad-distribution")
        .unwrap_or_else(|| panic!("{}", report.render(false)));
    assert_eq!(d.key, "look.shape.height");
    assert!(d.message.contains("same for every fish"), "{}", d.message);
}

#[test]
fn a_guard_reads_the_fish_s_own_size() {
    let path = common::repo("species/schooling/sized.toml");
    let text = r#"
extends = "varied.toml"
name = "sized"
require_exits = false

[states.big]
behaviours = { school = 1.0 }

[[transitions]]
from = "school"
to = "big"
when = "size > 0.4"
"#;
    let (report, species) = shoal_schema::parse_species(&path, text);
    let species = species.unwrap_or_else(|| panic!("{}", report.render(false)));
    let mut scene = crowd(200);
    scene.species[0] = species;
    let mut world = World::from_scene(&scene).expect("world");
    world.step(scene.file.dt);
    let (mut big, mut small) = (0, 0);
    for i in 0..world.fish_count() {
        let length = 2.0 * world.individual_species(i).file.body.radius;
        let is_big = world.state_name(i) == "big";
        assert_eq!(is_big, length > 0.4, "fish {i}, {length} m long");
        if is_big { big += 1 } else { small += 1 }
    }
    assert!(
        big > 50 && small > 50,
        "sizes straddle the median: {big} big, {small} small"
    );
}
