//! Predator evasion, measured around each attack in the shipped `predator_attack` scene:
//! a school that flees flashes apart as the shark strikes (its spread grows fast) and
//! comes together again afterwards; the same school without its flight does neither,
//! and loses more fish to each attack.

mod common;

use rayon::prelude::*;
use shoal_runtime::World;
use shoal_schema::Scene;
use shoal_study::{Evasion, EvasionSummary};

const SCENE: &str = "species/evasion/scenes/predator_attack.toml";

/// Five minutes of the scene at `seed`, summed up for the prey (species 0).
fn attacks(scene: &Scene, seed: u64) -> EvasionSummary {
    let mut world = World::from_scene_with_seed(scene, seed).expect("world");
    let mut evasion = Evasion::new(&world);
    assert_eq!(evasion.prey_species(), [0], "the tetras are the prey");
    for _ in 0..18_000 {
        world.step(scene.file.dt);
        evasion.observe(&world);
    }
    evasion.summary(0).expect("the sharks attacked")
}

/// The scene with its tetras' flight (the `escape` behaviour of their `flee` state) taken
/// out: they still huddle when afraid.
fn without_flight() -> Scene {
    let mut scene = common::scene(SCENE);
    let text = "extends = \"wary_tetra.toml\"\nname = \"still_tetra\"\n\n[states.flee]\nbehaviours = { escape = 0.0 }\n";
    let (report, still) =
        shoal_schema::parse_species(&common::repo("species/evasion/still_tetra.toml"), text);
    scene.species[0] = still.unwrap_or_else(|| panic!("{}", report.render(false)));
    scene
}

#[test]
fn fleeing_schools_flash_apart_and_regroup_and_still_ones_do_neither() {
    // Eight independent runs, one per thread.
    let (fleeing, still): (Vec<EvasionSummary>, Vec<EvasionSummary>) = rayon::join(
        || {
            (1..=4)
                .into_par_iter()
                .map(|s| attacks(&common::scene(SCENE), s))
                .collect()
        },
        || {
            (1..=4)
                .into_par_iter()
                .map(|s| attacks(&without_flight(), s))
                .collect()
        },
    );
    for (seed, (f, s)) in (1..).zip(fleeing.iter().zip(&still)) {
        eprintln!("seed {seed}: fleeing {f:?}\n        still {s:?}");
        assert!(
            f.expansion_rate > 0.2,
            "seed {seed}: fleeing, the school flashes apart: {f:?}"
        );
        assert!(
            s.expansion_rate < 0.1,
            "seed {seed}: still, it does not: {s:?}"
        );
        assert_eq!(
            s.regrouped, 0,
            "seed {seed}: still, nothing regroups: {s:?}"
        );
    }
    let regrouped: usize = fleeing.iter().map(|f| f.regrouped).sum();
    assert!(
        regrouped >= 3,
        "fleeing schools split by an attack come together again: {regrouped}"
    );
    let catches = |runs: &[EvasionSummary]| runs.iter().map(|r| r.catches_per_attack).sum::<f64>();
    assert!(
        catches(&still) > catches(&fleeing),
        "flight saves fish: {} against {} caught per attack over the seeds",
        catches(&still),
        catches(&fleeing)
    );
}
