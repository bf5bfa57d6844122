//! A sweep (and a fit, which sets keys the same way) takes a species written with
//! `extends`, at any depth: the key is set on the merged species, whose inherited
//! transitions are not merged in twice and whose model, written beside a parent in
//! another folder, is still found.

mod common;

use std::path::Path;

use shoal_study::keys::{Setting, configured};

#[test]
fn a_sweep_over_the_wary_tetras_flee_weight_runs() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("sweep");
    let (code, _, err) = common::shoal(
        Path::new(common::ROOT),
        &[
            "sweep",
            "species/evasion/scenes/predator_attack.toml",
            "--vary",
            "wary_tetra.states.flee.behaviours.escape=1,3",
            "--vary",
            "hunting_shark.body.max_speed=5,6",
            "--steps",
            "30",
            "--out",
            out.to_str().expect("a UTF-8 path"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    assert_eq!(
        csv.lines().count(),
        1 + 2 * 2,
        "a header and four runs:\n{csv}"
    );
}

/// Three files deep, the model named by the grandparent in another folder.
#[test]
fn a_key_set_three_extends_deep_keeps_the_machine_and_the_model() {
    let project = common::scratch_project();
    let variants = project.path().join("species/variants");
    std::fs::create_dir_all(variants.join("scenes")).expect("folders");
    std::fs::write(
        variants.join("great_cardinal.toml"),
        "extends = \"../cardinal_tetra.toml\"\nname = \"great_cardinal\"\n\n[body]\nmax_speed = 4.0\n",
    )
    .expect("a variant");
    let scene_path = variants.join("scenes/great.toml");
    std::fs::write(
        &scene_path,
        "name = \"great\"\nseed = 3\n\n[world]\nsize = [10.0, 10.0, 10.0]\n\n[[population]]\nspecies = \"../great_cardinal.toml\"\ncount = 5\n",
    )
    .expect("a scene");
    let scene = shoal_schema::load_scene(&scene_path).expect("the scene loads");
    let set = configured(
        &scene,
        &[Setting {
            key: "great_cardinal.states.flee.behaviours.escape".into(),
            value: 3.5,
        }],
    )
    .expect("the key is set on a species three files deep");
    let (before, after) = (&scene.species[0], &set.species[0]);
    assert_eq!(
        after.file.transitions.len(),
        before.file.transitions.len(),
        "inherited transitions are not merged in twice"
    );
    assert_eq!(after.model, before.model, "the model is the cardinal's");
    assert!(after.model.is_some(), "the cardinal names a model");
    assert_eq!(after.parent, before.parent);
    assert!(
        (after.file.body.max_speed - 4.0).abs() < 1e-6,
        "its own key kept"
    );
    let escape = after.file.states["flee"].behaviours["escape"];
    assert!((escape - 3.5).abs() < 1e-6, "the key set: {escape}");
}
