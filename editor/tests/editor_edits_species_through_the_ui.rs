//! The editor driven through `egui_kittest` by widget labels: creating a species, editing
//! the graph and a weight while every other byte of the file stays, undo restoring the
//! file exactly, the dolphin's active state changing live as a shark approaches, and a
//! snapshot of the window.

use std::path::Path;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shoal_editor::EditorApp;

mod common;
use common::scratch;

fn harness(root: &Path, scene: &str) -> Harness<'static, EditorApp> {
    harness_sized(root, scene, 900.0)
}

fn harness_sized(root: &Path, scene: &str, height: f32) -> Harness<'static, EditorApp> {
    common::editor(&root.join(scene), height)
}

/// The editor on the scratch copy's default scene, the preview paused.
fn paused(root: &Path) -> Harness<'static, EditorApp> {
    let mut h = harness(root, "species/scenes/default.toml");
    pause(&mut h);
    h
}

fn pause(h: &mut Harness<'_, EditorApp>) {
    h.state_mut().preview.playing = false;
    h.run_steps(2);
}

#[test]
fn a_species_created_in_the_ui_saves_and_validates() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    h.get_by_label("Name").focus();
    h.run_steps(1);
    h.get_by_label("Name").type_text("glass_catfish");
    h.run_steps(2);
    h.get_by_label("Create species").click();
    h.run_steps(3);
    let path = root.join("species/glass_catfish.toml");
    assert!(path.exists(), "status: {}", h.state().status);
    // Change a body number and the tags in the forms, then save.
    h.get_by_label("Tags").focus();
    h.run_steps(1);
    h.key_press(egui::Key::End);
    h.run_steps(1);
    h.get_by_label("Tags").type_text(", catfish");
    h.run_steps(3);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(
        text.contains("name = \"glass_catfish\"")
            && text.contains("display_name = \"Glass Catfish\"")
    );
    assert!(
        text.contains("\"catfish\""),
        "tags typed in the form were saved:\n{text}"
    );
    let template = std::fs::read_to_string(&h.state().docs[0].path).expect("template");
    let comments: Vec<&str> = template.lines().filter(|l| l.starts_with("# ")).collect();
    assert!(
        !comments.is_empty() && comments.iter().all(|c| text.contains(c)),
        "the template's comments survive"
    );
    let (report, species) = shoal_schema::parse_species(&path, &text);
    assert!(
        species.is_some(),
        "the saved file validates:\n{}",
        report.render(false)
    );
    assert!(
        h.state().preview.species_index("glass_catfish").is_some(),
        "the new fish swim in the preview"
    );
}

#[test]
fn graph_edits_keep_every_other_byte_and_undo_restores_the_file() {
    let tmp = scratch();
    let root = tmp.path();
    let path = root.join("species/neon_tetra.toml");
    let original = std::fs::read_to_string(&path).expect("tetra");
    let mut h = paused(root);
    assert_eq!(h.state().doc().stem(), "neon_tetra");

    // Add a state, select it, add a transition into it, and change a weight.
    h.get_by_label("New state").focus();
    h.run_steps(1);
    h.get_by_label("New state").type_text("rest");
    h.run_steps(2);
    h.get_by_label("Add state").click();
    h.run_steps(3);
    h.get_by_label("+ cruise").click();
    h.run_steps(3);
    h.get_by_label("to wander").click();
    h.run_steps(3);
    h.state_mut().apply(&shoal_editor::Edit::AddTransition {
        from: "wander".into(),
        to: "rest".into(),
        when: "time_in_state > 30".into(),
    });
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let edited = std::fs::read_to_string(&path).expect("saved");
    assert!(edited.contains("[states.rest]") && edited.contains("cruise = 1.0"));
    assert!(edited.contains("from = \"rest\"") && edited.contains("to = \"rest\""));
    // Every line of the original is still there, unchanged and in order.
    let mut lines = edited.lines();
    for line in original.lines() {
        assert!(
            lines.any(|l| l == line),
            "lost or changed: {line:?}\n---\n{edited}"
        );
    }
    assert!(
        shoal_schema::parse_species(&path, &edited).1.is_some(),
        "still valid"
    );

    // Undo every edit: the file is back to the byte.
    while h.state().doc().can_undo() {
        h.get_by_label("Undo").click();
        h.run_steps(2);
    }
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert_eq!(std::fs::read_to_string(&path).expect("saved"), original);
}

#[test]
fn a_weight_slider_changes_one_number_and_undo_restores_it() {
    let tmp = scratch();
    let root = tmp.path();
    let path = root.join("species/neon_tetra.toml");
    let original = std::fs::read_to_string(&path).expect("tetra");
    let mut h = paused(root);
    h.state_mut().graph.selected_state = Some("school".into());
    h.run_steps(2);
    h.state_mut().apply(&shoal_editor::Edit::SetWeight {
        state: "school".into(),
        behaviour: "cruise".into(),
        weight: 0.4,
    });
    h.run_steps(2);
    assert!(
        h.query_by_label("weight of cruise").is_some(),
        "the slider is on screen"
    );
    h.get_by_label("Save").click();
    h.run_steps(2);
    let edited = std::fs::read_to_string(&path).expect("saved");
    assert_eq!(
        edited,
        original.replace(
            "behaviours = { school = 1.0, cruise = 0.15 }",
            "behaviours = { school = 1.0, cruise = 0.4 }"
        )
    );
    h.get_by_label("Undo").click();
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert_eq!(std::fs::read_to_string(&path).expect("saved"), original);
}

#[test]
fn the_dolphins_active_state_changes_on_the_graph_as_a_shark_approaches() {
    let tmp = scratch();
    let root = tmp.path();
    std::fs::write(
        root.join("species/scenes/dolphin_meets_shark.toml"),
        r#"name = "dolphin_meets_shark"
seed = 5
[world]
size = [24.0, 8.0, 24.0]
[[population]]
species = "../dolphin.toml"
count = 1
[[population]]
species = "../bull_shark.toml"
count = 2
"#,
    )
    .expect("scene");
    let mut h = harness(root, "species/scenes/dolphin_meets_shark.toml");
    pause(&mut h);
    h.state_mut().select_species("dolphin");
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("▶").is_some(),
        "the selected dolphin's active state is highlighted"
    );
    assert!(
        h.query_by_label("▶ flee").is_none(),
        "it is not fleeing yet"
    );
    let mut seen_flee = false;
    for _ in 0..300 {
        for _ in 0..10 {
            h.state_mut().preview.step_once();
        }
        h.run_steps(1);
        if h.query_by_label("▶ flee").is_some() {
            seen_flee = true;
            break;
        }
    }
    assert!(seen_flee, "the graph showed the dolphin fleeing");
}

#[test]
fn the_editor_window_snapshot() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    for _ in 0..120 {
        h.state_mut().preview.step_once();
    }
    h.state_mut().graph.selected_state = Some("flee".into());
    h.run_steps(4);
    // Software Vulkan and software GL rasterise a few dozen edge pixels of the 3D preview
    // differently; the layout and every widget must still match.
    let options = egui_kittest::SnapshotOptions::new().max_failed_pixels(200);
    h.snapshot_options("editor", &options);
}

/// Types into the field with this label (after focusing it, at the end of its text).
fn type_into(h: &mut Harness<'_, EditorApp>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run_steps(1);
    h.key_press(egui::Key::End);
    h.get_by_label(label).type_text(text);
    h.run_steps(2);
}

#[test]
fn a_predator_and_prey_species_is_built_from_the_tetra_in_the_editor() {
    let tmp = scratch();
    let root = tmp.path();
    // Tall enough that every form of the species panel is on screen at once.
    let mut h = harness_sized(root, "species/scenes/default.toml", 2000.0);
    pause(&mut h);
    // Story 4: start from the tetra (fear, school, flee) and add hunger and a hunt.
    h.state_mut().select_species("neon_tetra");
    h.run_steps(1);
    let tetra = h
        .state()
        .docs
        .iter()
        .position(|d| d.stem() == "neon_tetra")
        .expect("tetra");
    h.state_mut().create_species("porpoise", tetra);
    h.run_steps(2);
    for section in ["motivations", "behaviours", "perception"] {
        h.get_by_label(section).click();
        h.run_steps(2);
    }
    type_into(&mut h, "Motivation name", "hunger");
    h.get_by_label("Add motivation").click();
    h.run_steps(2);
    type_into(&mut h, "Behaviour name", "chase");
    h.get_by_label("kind").click();
    h.run_steps(1);
    h.get_by_label("hunt").click();
    h.run_steps(1);
    h.get_by_label("Add behaviour").click();
    h.run_steps(2);
    type_into(&mut h, "eats", "tetra");
    type_into(&mut h, "sees", ", tetra");
    type_into(&mut h, "New state", "hunt");
    h.get_by_label("Add state").click();
    h.run_steps(2);
    h.get_by_label("+ chase").click();
    h.run_steps(2);
    h.get_by_label("to school").click();
    h.run_steps(2);
    h.state_mut().apply(&shoal_editor::Edit::AddTransition {
        from: "school".into(),
        to: "hunt".into(),
        when: "hunger > 0.3 and visible(tetra) > 0".into(),
    });
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let path = root.join("species/porpoise.toml");
    let text = std::fs::read_to_string(&path).expect("saved");
    let (report, species) = shoal_schema::parse_species(&path, &text);
    let species = species
        .unwrap_or_else(|| panic!("the porpoise validates:\n{}\n{text}", report.render(false)));
    assert!(
        species.file.motivations.contains_key("hunger")
            && species.file.motivations.contains_key("fear"),
        "both hunger and fear"
    );
    assert!(
        matches!(species.file.behaviours.get("chase"), Some(shoal_schema::species::Behaviour::Hunt(h)) if h.eats == ["tetra"])
    );
    // In the preview it hunts tetras (and still flees predators, from the tetra).
    let mut hunted = false;
    for _ in 0..40 {
        for _ in 0..30 {
            h.state_mut().preview.step_once();
        }
        h.run_steps(1);
        hunted |= h.state().state_counts().get("hunt").copied().unwrap_or(0) > 0;
        if hunted {
            break;
        }
    }
    assert!(hunted, "some porpoise went hunting in the preview");
}

#[test]
fn a_variant_shows_what_it_inherits_and_writes_only_its_overrides() {
    let tmp = scratch();
    let root = tmp.path();
    let path = root.join("species/cardinal_tetra.toml");
    let original = std::fs::read_to_string(&path).expect("cardinal");
    let mut h = harness(root, "species/scenes/guppies.toml");
    pause(&mut h);
    h.state_mut().select_species("cardinal_tetra");
    h.run_steps(3);
    // The graph and forms show the neon's states and numbers, marked as inherited.
    let states = h.state().graph_states();
    for state in ["wander", "school", "flee"] {
        assert!(
            states.contains(&state.to_owned()),
            "{state} on the graph: {states:?}"
        );
    }
    assert!(h.state().doc().is_inherited(&["body", "mass"]));
    assert!(
        !h.state().doc().is_inherited(&["body", "radius"]),
        "written in the variant"
    );
    assert!(
        h.query_by_label("mass (inherited)").is_some(),
        "an inherited number is labelled so"
    );
    // Changing an inherited number and removing an inherited weight write overrides here.
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "body.mass".into(),
        number: 1.4,
    });
    h.state_mut().apply(&shoal_editor::Edit::RemoveWeight {
        state: "school".into(),
        behaviour: "cruise".into(),
    });
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let saved = std::fs::read_to_string(&path).expect("saved");
    assert!(saved.starts_with(&original[..original.find("[body]").expect("body")]));
    assert!(saved.contains("mass = 1.4"), "{saved}");
    assert!(
        saved.contains("cruise = 0"),
        "a removed inherited weight is a 0 here: {saved}"
    );
    let neon = std::fs::read_to_string(root.join("species/neon_tetra.toml")).expect("neon");
    assert_eq!(
        neon,
        std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/neon_tetra.toml")
        )
        .expect("repo neon"),
        "the parent is never written"
    );
    let species = shoal_schema::load_species(&path).expect("the variant still validates");
    assert!((species.file.body.mass - 1.4).abs() < 1e-6);
    // An inherited transition cannot be changed from the variant: it says why.
    let inherited = h
        .state()
        .doc()
        .species
        .as_ref()
        .map_or(0, |s| s.machine.transitions.len())
        - 1;
    h.state_mut().apply(&shoal_editor::Edit::SetGuard {
        index: inherited,
        when: "true".into(),
    });
    assert!(
        h.state().status.contains("inherited"),
        "status: {}",
        h.state().status
    );
}

/// Asks the window to close, as the window manager's close button does.
fn request_close(h: &mut Harness<'_, EditorApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.run_steps(2);
}

#[test]
fn closing_with_unsaved_edits_asks_and_cancel_keeps_the_edit() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "body.mass".into(),
        number: 1.25,
    });
    h.run_steps(1);
    request_close(&mut h);
    assert!(h.state().closing, "the prompt is up");
    assert!(h.query_by_label("Unsaved changes").is_some());
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(!h.state().closing);
    assert!(h.state().doc().is_dirty(), "the edit is still there");
    assert!(h.state().doc().text().contains("mass = 1.25"));
    // Save all and close writes it.
    request_close(&mut h);
    h.get_by_label("Save all and close").click();
    h.run_steps(2);
    let text = std::fs::read_to_string(root.join("species/neon_tetra.toml")).expect("saved");
    assert!(text.contains("mass = 1.25"), "saved on close");
}

#[test]
fn a_moved_node_is_unsaved_until_saved_and_reloads_where_it_was() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    h.run_steps(2);
    assert!(
        !h.state().doc().is_dirty(),
        "placing nodes at first is no edit"
    );
    // Move the `flee` node: the graph puts it where the layout says, and reports it
    // moved.
    let current = h.state().current;
    let before = h.state().docs[current].layout.clone();
    h.state_mut().docs[current]
        .layout
        .insert("flee".into(), [321.0, -45.0]);
    h.state_mut().graph = shoal_editor::GraphView::default();
    h.run_steps(1);
    h.state_mut().docs[current].layout_moved(before, false);
    assert!(
        h.state().doc().is_dirty(),
        "a moved node is an unsaved edit"
    );
    assert!(!h.state().unsaved().is_empty());
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert!(!h.state().doc().is_dirty());
    let again =
        shoal_editor::SpeciesDoc::open(&root.join("species/neon_tetra.toml")).expect("opens");
    assert_eq!(again.layout.get("flee"), Some(&[321.0, -45.0]));
}

#[test]
fn a_species_created_in_the_ui_joins_the_scene_and_has_fish_after_reload() {
    let tmp = scratch();
    let root = tmp.path();
    let scene = "species/scenes/default.toml";
    let mut h = harness(root, scene);
    pause(&mut h);
    h.state_mut().create_species("glass_catfish", 0);
    h.run_steps(2);
    let text = std::fs::read_to_string(root.join(scene)).expect("scene");
    assert!(
        text.contains("species = \"../glass_catfish.toml\""),
        "{text}"
    );
    assert!(
        text.contains("The default scene"),
        "the scene's comments are kept"
    );
    let loaded = shoal_schema::load_scene(&root.join(scene)).expect("the scene still loads");
    assert!(loaded.species.iter().any(|s| s.name() == "glass_catfish"));
    assert_eq!(
        h.state().doc().stem(),
        "glass_catfish",
        "the graph shows the new species"
    );
    // A fresh editor on the scene has its fish, and Reset keeps them.
    let mut again = harness(root, scene);
    pause(&mut again);
    let s = again
        .state()
        .preview
        .species_index("glass_catfish")
        .expect("in the world");
    assert_eq!(again.state().preview.world.members(s).len(), 20);
    again.state_mut().preview.reset();
    assert_eq!(again.state().preview.world.members(s).len(), 20);
}

#[test]
fn renaming_a_state_in_the_form_moves_every_transition_and_keeps_comments() {
    let tmp = scratch();
    let root = tmp.path();
    let path = root.join("species/neon_tetra.toml");
    let mut h = paused(root);
    h.state_mut().graph.selected_state = Some("flee".into());
    h.run_steps(2);
    let place = h.state().doc().layout.get("flee").copied();
    assert!(place.is_some(), "flee has a place on the graph");
    type_into(&mut h, "Rename to", "bolt");
    h.get_by_label("Rename").click();
    h.run_steps(2);
    assert_eq!(
        h.state().doc().layout.get("bolt").copied(),
        place,
        "the renamed state stays where it was"
    );
    // No node was moved: the places the graph chose itself are not saved.
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert!(
        !root.join("species/neon_tetra.layout.json").exists(),
        "saving wrote a layout file though no node was moved"
    );
    let current = h.state().current;
    let before = h.state().docs[current].layout.clone();
    h.state_mut().docs[current].layout_moved(before, false);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let layout = std::fs::read_to_string(root.join("species/neon_tetra.layout.json"))
        .expect("a layout with a moved node is saved");
    assert!(
        layout.contains("\"bolt\"") && !layout.contains("\"flee\""),
        "the saved layout has the new name only: {layout}"
    );
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(text.contains("[states.bolt]") && !text.contains("[states.flee]"));
    assert!(
        !text.contains("to = \"flee\"") && !text.contains("from = \"flee\""),
        "no transition names the old state"
    );
    assert!(text.contains("# Fear before everything"), "comments kept");
    assert_eq!(h.state().graph.selected_state.as_deref(), Some("bolt"));
    shoal_schema::load_species(&path).expect("the renamed file validates");
    // A name that is not snake_case is refused.
    type_into(&mut h, "Rename to", "Bad Name!");
    h.get_by_label("Rename").click();
    h.run_steps(2);
    assert!(
        h.state().status.contains("snake_case"),
        "{}",
        h.state().status
    );
}

#[test]
fn picking_a_fish_of_another_species_shows_its_graph_and_a_new_transition_waits() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let world = &h.state().preview.world;
    let shark = world.members(world.species_index("bull_shark").expect("sharks"))[0];
    h.state_mut().preview.select(Some(shark));
    h.run_steps(2);
    assert_eq!(h.state().doc().stem(), "bull_shark", "the shark's graph");
    assert_eq!(
        h.state().preview.selected,
        Some(shark),
        "the fish stays selected"
    );
    // A transition drawn now starts as `false`: it moves no fish until its guard is written.
    h.state_mut().graph.selected_state = Some("wander".into());
    h.run_steps(2);
    h.get_by_label("to hunt").click();
    h.run_steps(2);
    let doc = h.state().doc();
    assert!(doc.text().contains("when = \"false\""), "{}", doc.text());
    assert!(
        doc.report
            .diagnostics
            .iter()
            .any(|d| d.code == "never-fires"),
        "shown as unfinished"
    );
}

#[test]
fn a_bad_value_is_marked_at_its_field_and_the_findings_stay_in_sight() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = harness_sized(root, "species/scenes/default.toml", 650.0);
    pause(&mut h);
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "body.radius".into(),
        number: -1.0,
    });
    h.state_mut().apply(&shoal_editor::Edit::SetGuard {
        index: 2,
        when: "calm and not sees_matez".into(),
    });
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("⚠ `body.radius` is -1").is_some(),
        "the finding is written at its field"
    );
    assert!(
        h.query_by_label("Diagnostics").is_some(),
        "the list is on screen at 650 px"
    );
    assert!(
        h.query_by_label_contains("wander (initial)").is_some(),
        "the initial state is still shown while the file has errors"
    );
    // Clicking the finding about transitions[2] opens its source state's form.
    h.get_by_label_contains("transitions[2].when").click();
    h.run_steps(2);
    assert_eq!(h.state().graph.selected_state.as_deref(), Some("flee"));
}

#[test]
fn a_population_count_set_in_the_scene_form_is_written_and_the_preview_restarts_with_it() {
    let tmp = scratch();
    let root = tmp.path();
    let scene = "species/scenes/default.toml";
    let before = std::fs::read_to_string(root.join(scene)).expect("scene");
    let mut h = harness(root, scene);
    pause(&mut h);
    h.get_by_label("Scene: default.toml").click();
    h.run_steps(2);
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "neon_tetra")
        .click();
    h.run_steps(2);
    // Focused, the count is a text field: its digits replaced by typing.
    h.key_press(egui::Key::End);
    for _ in 0..3 {
        h.key_press(egui::Key::Backspace);
    }
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "neon_tetra")
        .type_text("45");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    let after = std::fs::read_to_string(root.join(scene)).expect("scene");
    assert_eq!(
        after,
        before.replacen("count = 120", "count = 45", 1),
        "only the number changed, every comment kept"
    );
    let tetra = h
        .state()
        .preview
        .species_index("neon_tetra")
        .expect("tetras");
    assert_eq!(h.state().preview.world.members(tetra).len(), 45);
}

/// Where on screen a state's title is (`▶ TITLE` while the selected fish is in it): the
/// graph's widgets report graph coordinates.
fn title_on_screen(h: &Harness<'_, EditorApp>, title: &str) -> egui::Pos2 {
    let active = format!("▶ {title}");
    let at = h
        .query_by_label(title)
        .or_else(|| h.query_by_label(&active))
        .map(|n| n.rect().center())
        .expect("the state's title");
    h.state().graph.to_screen() * at
}

/// A press or release of a mouse button at `pos`.
fn button(button: egui::PointerButton, pressed: bool, pos: egui::Pos2) -> egui::Event {
    egui::Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: egui::Modifiers::default(),
    }
}

/// Drags with the primary button from `from` to `to`, a frame at each of five steps.
fn drag(h: &mut Harness<'_, EditorApp>, from: egui::Pos2, to: egui::Pos2) {
    let primary = egui::PointerButton::Primary;
    h.hover_at(from);
    h.run_steps(1);
    h.event(button(primary, true, from));
    h.run_steps(1);
    for k in 1..=5_u8 {
        h.hover_at(from + (to - from) * f32::from(k) / 5.0);
        h.run_steps(1);
    }
    h.event(button(primary, false, to));
}

#[test]
fn a_states_menu_opens_from_its_title() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let at = title_on_screen(&h, "wander (initial)");
    h.hover_at(at);
    for pressed in [true, false] {
        h.event(button(egui::PointerButton::Secondary, pressed, at));
    }
    h.run_steps(2);
    h.get_by_label("Duplicate").click();
    h.run_steps(3);
    assert!(
        h.state().graph_states().contains(&"wander_2".to_owned()),
        "{:?}",
        h.state().graph_states()
    );
}

#[test]
fn clicking_a_finding_in_a_closed_section_opens_it_at_the_field() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = harness_sized(root, "species/scenes/default.toml", 650.0);
    pause(&mut h);
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "perception.range".into(),
        number: -2.0,
    });
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("⚠ `perception.range`").is_none(),
        "the perception section starts closed"
    );
    h.get_by_label_contains("perception.range:").click();
    h.run_steps(3);
    assert!(
        h.query_by_label_contains("⚠ `perception.range`").is_some(),
        "its section opened, the finding written at the field"
    );
}

#[test]
fn the_selected_fish_is_ringed_in_the_preview() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    // A fish in the picture: the first alive one that the preview marks.
    let mut at = None;
    for fish in 0..h.state().preview.world.fish_count() {
        h.state_mut().preview.select(Some(fish));
        h.run_steps(2);
        if let Some(p) = h.state().preview.marked {
            at = Some(p);
            break;
        }
    }
    let at = at.expect("some fish is in the picture");
    let yellow_on_ring = |h: &mut Harness<'_, EditorApp>| {
        let image = h.render().expect("a picture of the window");
        let scale = h.ctx.pixels_per_point();
        let mut count = 0;
        for dy in -14_i16..=14 {
            for dx in -14_i16..=14 {
                let radius = f32::from(dx).hypot(f32::from(dy));
                if !(9.0..=13.0).contains(&radius) {
                    continue;
                }
                #[expect(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    reason = "a point on screen as a pixel"
                )]
                let (px, py) = (
                    ((at.x + f32::from(dx)) * scale) as u32,
                    ((at.y + f32::from(dy)) * scale) as u32,
                );
                let [red, green, blue, _] = image.get_pixel(px, py).0;
                count += usize::from(red > 200 && green > 170 && blue < 120);
            }
        }
        count
    };
    let ringed = yellow_on_ring(&mut h);
    assert!(
        ringed >= 20,
        "the ring's yellow around the fish: {ringed} pixels"
    );
    h.state_mut().preview.select(None);
    h.run_steps(2);
    let bare = yellow_on_ring(&mut h);
    assert!(
        bare < ringed / 4,
        "no ring without a selection: {bare} pixels"
    );
    assert!(
        h.state().preview.marked.is_none(),
        "no ring without a selection"
    );
}

#[test]
fn removing_a_transition_from_the_graph_says_so_and_undo_brings_it_back() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let before = h.state().doc().text().to_owned();
    h.state_mut()
        .apply(&shoal_editor::Edit::RemoveTransition(0));
    h.run_steps(1);
    let status = h.state().status.clone();
    assert!(
        status.starts_with("removed the transition any -> flee"),
        "{status}"
    );
    h.state_mut().undo();
    assert_eq!(h.state().doc().text(), before);
}

#[test]
fn a_new_transition_dropped_on_a_states_title_connects_to_it() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let rows =
        |h: &Harness<'_, EditorApp>| h.state().doc().text().matches("[[transitions]]").count();
    let before = rows(&h);
    // School's pins: one per transition it has, then the "new transition" pin.
    let school_rows = h.state().doc().text().matches("from = \"school\"").count();
    let from = h
        .state()
        .graph
        .output_pin("school", school_rows)
        .expect("school's new-transition pin");
    let to = title_on_screen(&h, "wander (initial)");
    drag(&mut h, from, to);
    h.run_steps(3);
    assert_eq!(rows(&h), before + 1, "one transition more");
    let text = h.state().doc().text();
    assert!(
        text.contains("from = \"school\"\nto = \"wander\"\nwhen = \"false\""),
        "school -> wander, unfinished: {text}"
    );
}

/// The point of the canvas farthest from every state (the empty canvas to drop on).
fn empty_canvas(h: &Harness<'_, EditorApp>) -> egui::Pos2 {
    let graph = &h.state().graph;
    let canvas = graph.canvas().shrink(30.0);
    let states: Vec<egui::Rect> = graph
        .state_names()
        .iter()
        .filter_map(|s| graph.state_rect(s))
        .collect();
    let clearance = |p: egui::Pos2| {
        states
            .iter()
            .map(|r| r.distance_to_pos(p))
            .fold(f32::INFINITY, f32::min)
    };
    (0..=20_u8)
        .flat_map(|i| (0..=20_u8).map(move |j| (i, j)))
        .map(|(i, j)| canvas.min + canvas.size() * egui::vec2(f32::from(i), f32::from(j)) / 20.0)
        .max_by(|a, b| clearance(*a).total_cmp(&clearance(*b)))
        .expect("points on the canvas")
}

#[test]
fn a_new_transition_dropped_on_empty_canvas_asks_for_its_target_and_makes_nothing_until_then() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let before = h.state().doc().text().to_owned();
    let school_rows = before.matches("from = \"school\"").count();
    let from = h
        .state()
        .graph
        .output_pin("school", school_rows)
        .expect("school's new-transition pin");
    let to = empty_canvas(&h);
    drag(&mut h, from, to);
    h.run_steps(4);
    assert_eq!(
        h.state().doc().text(),
        before,
        "nothing made before a target is chosen"
    );
    assert!(!h.state().doc().is_dirty(), "nothing to save yet");
    h.get_by_label("Transition to");
    // The menu lists the states; choosing one makes the transition.
    h.get_by_label("wander").click();
    h.run_steps(3);
    let text = h.state().doc().text();
    assert!(
        text.contains("from = \"school\"\nto = \"wander\"\nwhen = \"false\""),
        "school -> wander, chosen from the menu: {text}"
    );
    assert_eq!(
        text.matches("[[transitions]]").count(),
        before.matches("[[transitions]]").count() + 1
    );
}

#[test]
fn auto_layout_is_undone_and_redone_like_any_edit() {
    let tmp = scratch();
    let mut h = harness(tmp.path(), "species/scenes/default.toml");
    pause(&mut h);
    h.state_mut().select_species("dolphin");
    h.run_steps(3);
    let current = h.state().current;
    // The user's own places first: every node somewhere else.
    let before = h.state().docs[current].layout.clone();
    let mine: shoal_editor::Layout = before
        .iter()
        .enumerate()
        .map(|(i, (name, _))| {
            #[expect(clippy::cast_precision_loss, reason = "a handful of states")]
            let at = [i as f32 * 500.0, -300.0];
            (name.clone(), at)
        })
        .collect();
    h.state_mut().docs[current].layout_moved(before, false);
    h.state_mut().docs[current].layout.clone_from(&mine);
    h.state_mut().graph = shoal_editor::GraphView::default();
    h.run_steps(2);
    h.get_by_label("Auto-layout").click();
    h.run_steps(3);
    let laid = h.state().doc().layout.clone();
    assert_ne!(laid, mine, "auto-layout moved the nodes");
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert_eq!(h.state().doc().layout, mine, "undo puts them back");
    h.get_by_label("Redo").click();
    h.run_steps(3);
    assert_eq!(h.state().doc().layout, laid, "redo lays them out again");
}

#[test]
fn the_plus_and_minus_keys_zoom_the_graph() {
    let tmp = scratch();
    let mut h = harness(tmp.path(), "species/scenes/default.toml");
    pause(&mut h);
    h.run_steps(3);
    let scale = |h: &Harness<'_, EditorApp>| h.state().graph.to_screen().scaling;
    let before = scale(&h);
    for (key, want) in [
        (egui::Key::Plus, shoal_editor::ZOOM_STEP),
        (egui::Key::Minus, 1.0),
        (egui::Key::Equals, shoal_editor::ZOOM_STEP),
    ] {
        h.key_press(key);
        h.run_steps(2);
        let ratio = scale(&h) / before;
        assert!(
            (ratio - want).abs() < 1e-3,
            "after {key:?} the graph is at {ratio} of its size, not {want}"
        );
    }
}

#[test]
fn a_parent_counts_its_children_s_fish_and_marks_its_initial_child() {
    let tmp = scratch();
    let mut h = harness(tmp.path(), "species/scenes/guppies.toml");
    pause(&mut h);
    h.state_mut().select_species("guppy");
    for _ in 0..300 {
        h.state_mut().preview.step_once();
    }
    h.run_steps(3);
    let counts = h.state().state_counts();
    let calm: usize = ["shoal", "feed", "court"]
        .iter()
        .map(|c| counts.get(*c).copied().unwrap_or(0))
        .sum();
    let threatened: usize = ["flee", "freeze"]
        .iter()
        .map(|c| counts.get(*c).copied().unwrap_or(0))
        .sum();
    assert!(calm + threatened > 0, "guppies in the preview: {counts:?}");
    assert_eq!(counts.get("calm").copied().unwrap_or(0), calm, "{counts:?}");
    assert_eq!(
        counts.get("threatened").copied().unwrap_or(0),
        threatened,
        "{counts:?}"
    );
    for child in ["shoal (initial)", "flee (initial)"] {
        assert!(
            h.query_by_label_contains(child).is_some(),
            "the initial child is marked: {child}"
        );
    }
}

/// The text the last frame put on the clipboard, if it put any.
fn copied(h: &Harness<'_, EditorApp>) -> Option<String> {
    h.output()
        .platform_output
        .commands
        .iter()
        .find_map(|c| match c {
            egui::OutputCommand::CopyText(t) => Some(t.clone()),
            _ => None,
        })
}

#[test]
fn a_parent_copied_from_one_species_pastes_into_another_valid_and_undo_gives_its_bytes_back() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    h.state_mut().select_species("guppy");
    h.run_steps(2);
    h.state_mut().graph.selected_state = Some("threatened".into());
    h.run_steps(1);
    h.event(egui::Event::Copy);
    h.step();
    let copy = copied(&h).expect("the platform's Copy put the states on the clipboard");
    assert!(
        copy.contains("[states.threatened]") && copy.contains("[states.freeze]"),
        "{copy}"
    );
    h.run_steps(1);
    assert!(
        h.state().status.contains("copied threatened, flee, freeze"),
        "{}",
        h.state().status
    );
    h.state_mut().select_species("neon_tetra");
    h.run_steps(2);
    let before = h.state().doc().text().to_owned();
    h.event(egui::Event::Paste(copy));
    h.run_steps(2);
    let doc = h.state().doc();
    assert!(doc.text().contains("[states.flee_2]"), "{}", doc.text());
    assert!(
        doc.species.is_some() && !doc.report.has_errors(),
        "the paste validates: {:#?}",
        doc.report.diagnostics
    );
    let status = &h.state().status;
    assert!(
        status.contains("renamed flee as flee_2") && status.contains("threatened -> calm"),
        "the paste says what it renamed and left out: {status}"
    );
    assert!(h.state().graph.state_names().contains(&"freeze".to_owned()));
    // One undo step takes the whole paste back, to the byte.
    tap(&mut h, egui::Modifiers::COMMAND, egui::Key::Z);
    assert_eq!(h.state().doc().text(), before);
}

#[test]
fn two_states_shift_clicked_duplicate_with_the_transitions_between_them_and_cut_undoes() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    pick(&mut h, &["wander", "school"]);
    assert_eq!(h.state().graph.picked(), ["wander", "school"]);
    h.input_mut().events.push(egui::Event::Key {
        key: egui::Key::D,
        physical_key: None,
        pressed: true,
        repeat: false,
        modifiers: egui::Modifiers::COMMAND,
    });
    h.run_steps(2);
    let text = h.state().doc().text().to_owned();
    for wire in [
        "from = \"wander_2\"\nto = \"school_2\"",
        "from = \"school_2\"\nto = \"wander_2\"",
    ] {
        assert!(text.contains(wire), "the duplicates keep `{wire}`: {text}");
    }
    // What the validator says of them is only true: nothing leads into the copies yet.
    let said: Vec<String> = h
        .state()
        .doc()
        .report
        .diagnostics
        .iter()
        .map(|d| d.message.clone())
        .collect();
    assert_eq!(
        said,
        [
            "state `wander_2` can never be entered from `wander`",
            "state `school_2` can never be entered from `wander`"
        ]
    );
    // Cut the copies (picked by hand): the file is as it was before the duplicate.
    h.state_mut().graph.selected_state = Some("wander_2".into());
    h.run_steps(1);
    h.event(egui::Event::Cut);
    h.step();
    let copy = copied(&h);
    h.run_steps(2);
    let cut = h.state().doc().text().to_owned();
    assert!(
        !cut.contains("wander_2") && cut.contains("school_2"),
        "{cut}"
    );
    assert!(
        copy.is_some_and(|c| c.contains("[states.wander_2]")),
        "a cut is a copy too"
    );
    // One undo step brings the cut state and its transitions back.
    tap(&mut h, egui::Modifiers::COMMAND, egui::Key::Z);
    assert_eq!(h.state().doc().text(), text);
}

/// Shift-clicks each state on its body (by the bottom left corner, clear of its rows),
/// as a user picks several.
fn pick(h: &mut Harness<'_, EditorApp>, states: &[&str]) {
    for state in states {
        let rect = h.state().graph.state_rect(state).expect("drawn");
        let at = egui::pos2(rect.min.x + 12.0, rect.max.y - 5.0);
        h.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
        h.hover_at(at);
        h.run_steps(1);
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::SHIFT,
            });
            h.run_steps(1);
        }
    }
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.run_steps(1);
}

/// Presses `key` with `modifiers`, down and up within one frame.
fn tap(h: &mut Harness<'_, EditorApp>, modifiers: egui::Modifiers, key: egui::Key) {
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers,
        });
    }
    h.run_steps(2);
}

#[test]
fn states_grouped_into_a_new_parent_and_ungrouped_give_the_bytes_back() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let before = h.state().doc().text().to_owned();
    pick(&mut h, &["wander", "school"]);
    tap(&mut h, egui::Modifiers::COMMAND, egui::Key::G);
    let grouped = h.state().doc().text().to_owned();
    assert!(grouped.contains("[states.group_1]"), "{grouped}");
    assert_eq!(
        grouped.matches("parent = \"group_1\"").count(),
        2,
        "{grouped}"
    );
    assert!(
        !h.state().doc().report.has_errors(),
        "{:#?}",
        h.state().doc().report.diagnostics
    );
    h.state_mut().graph.selected_state = Some("group_1".into());
    h.run_steps(1);
    tap(
        &mut h,
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::G,
    );
    assert_eq!(h.state().doc().text(), before, "ungrouped, byte for byte");
    // Each was one undo step.
    tap(&mut h, egui::Modifiers::COMMAND, egui::Key::Z);
    assert_eq!(h.state().doc().text(), grouped);
}

#[test]
fn ctrl_f_finds_a_state_or_a_guard_selects_it_and_brings_it_to_the_middle() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    h.state_mut().select_species("guppy");
    h.run_steps(3);
    for (query, state) in [("freeze", "freeze"), ("time_in(threatened)", "threatened")] {
        tap(&mut h, egui::Modifiers::COMMAND, egui::Key::F);
        // Ctrl+F put the keyboard in the search field.
        h.event(egui::Event::Text(query.into()));
        h.run_steps(2);
        h.key_press(egui::Key::Enter);
        h.run_steps(3);
        let graph = &h.state().graph;
        assert_eq!(graph.selected_state.as_deref(), Some(state), "{query}");
        let middle = graph.canvas().center();
        let rect = graph.state_rect(state).expect("drawn");
        assert!(
            rect.center().distance(middle) < 4.0 && graph.canvas().contains_rect(rect),
            "{query}: {state} at {rect:?}, the canvas' middle {middle:?}"
        );
    }
}

#[test]
fn a_note_typed_on_a_state_is_saved_as_comments_above_it_and_shown_on_the_canvas() {
    let tmp = scratch();
    let root = tmp.path();
    let mut h = paused(root);
    let before = h.state().doc().text().to_owned();
    h.state_mut().graph.selected_state = Some("school".into());
    h.run_steps(2);
    h.get_by_label("Note").focus();
    h.run_steps(1);
    h.get_by_label("Note").type_text("tighter with the shark");
    h.run_steps(3);
    let text = h.state().doc().text().to_owned();
    assert!(
        text.contains("# note: tighter with the shark\n[states.school]"),
        "{text}"
    );
    assert_eq!(
        h.state().graph.note("school"),
        Some("tighter with the shark")
    );
    h.get_by_label("Save").click();
    h.run_steps(2);
    // Opened again, the note is on the canvas, from the file.
    let mut again = harness(root, "species/scenes/default.toml");
    again.run_steps(2);
    assert_eq!(
        again.state().graph.note("school"),
        Some("tighter with the shark")
    );
    // The typing was one undo step.
    h.state_mut().undo();
    h.run_steps(1);
    assert_eq!(h.state().doc().text(), before);
}
