//! Individuals in the editor: the species form shows a number written as a distribution
//! as its distribution, and the selected fish's panel shows what that fish drew.
//! Species are found by name, not by file name.

use egui_kittest::kittest::Queryable;

mod common;

#[test]
fn the_form_shows_the_distribution_and_the_selected_fish_its_own_value() {
    let dir = common::scratch();
    let scene = dir
        .path()
        .join("species/schooling/scenes/spatial_sorting.toml");
    let mut h = common::editor(&scene, 900.0);
    h.state_mut().preview.playing = false;
    h.state_mut().select_species("varied");
    h.run_steps(2);
    // A species whose file is named otherwise (`varied.toml`, `couzin_varied`) is
    // still found in the preview: its state counts all its fish.
    h.get_by_label("60 fish");
    // The form: the speed as its distribution, not as a number field.
    h.get_by_label("~ { mean = 3, sd = 0.4 }");
    h.get_by_label("~ { median = 0.2, log_sd = 0.15 }");
    // A fish picked in the preview: its own values beside their distributions.
    h.state_mut().preview.select(Some(7));
    h.run_steps(2);
    h.get_by_label_contains("Individual: fish 7 of couzin_varied");
    let drawn = h.state().preview.world.drawn(7);
    assert_eq!(drawn.len(), 2, "speed and size vary");
    for (key, value) in &drawn {
        h.get_by_label(key);
        h.get_by_label(&format!("{value:.4}"));
    }
    let others = h.state().preview.world.drawn(8);
    assert_ne!(drawn, others, "another fish drew other values");
}
