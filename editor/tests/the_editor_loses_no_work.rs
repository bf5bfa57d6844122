//! Nothing typed or edited is lost: to a number field on its way through an invalid
//! value, to another program writing the file, to a scene that cannot be written, or to
//! the editor being killed.

use std::io::BufRead as _;
use std::path::Path;
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shoal_editor::{Edit, EditorApp};

mod common;
use common::scratch;

fn harness(scene: &Path) -> Harness<'static, EditorApp> {
    let mut h = common::editor(scene, 900.0);
    h.state_mut().preview.playing = false;
    h.run_steps(2);
    h
}

/// Runs frames until `done` holds (the file watcher reports changes a moment later).
fn run_until(h: &mut Harness<'_, EditorApp>, what: &str, done: impl Fn(&EditorApp) -> bool) {
    let start = Instant::now();
    while !done(h.state()) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "waited in vain for {what}"
        );
        std::thread::sleep(Duration::from_millis(50));
        h.run_steps(1);
    }
}

#[test]
fn a_number_typed_key_by_key_is_kept_until_enter() {
    let tmp = scratch();
    let path = tmp.path().join("species/neon_tetra.toml");
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    h.get_by_label("radius").click();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    let before = h.state().doc().text().to_owned();
    for key in ["0", ".", "7"] {
        h.get_by_label("radius").type_text(key);
        h.run_steps(2);
        assert_eq!(
            h.state().doc().text(),
            before,
            "nothing applied after `{key}`"
        );
        assert!(!h.state().doc().is_dirty());
    }
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    assert!(
        h.state().doc().text().contains("radius = 0.7"),
        "the field ends at what was typed:\n{}",
        h.state().doc().text()
    );
    assert!(
        std::fs::read_to_string(&path)
            .expect("tetra")
            .contains("radius = 0.15"),
        "and nothing was saved on the way"
    );
}

#[test]
fn a_disk_change_merges_with_unsaved_edits_and_a_clash_waits_for_a_choice() {
    let tmp = scratch();
    let path = tmp.path().join("species/neon_tetra.toml");
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    // Another program changes the neighbouring key.
    let disk = std::fs::read_to_string(&path).expect("tetra");
    std::fs::write(&path, disk.replace("mass = 1.0", "mass = 1.5")).expect("write");
    run_until(&mut h, "the merge", |app| {
        app.doc().text().contains("mass = 1.5")
    });
    assert!(h.state().doc().conflict.is_none());
    h.get_by_label("Save").click();
    h.run_steps(2);
    let saved = std::fs::read_to_string(&path).expect("saved");
    assert!(
        saved.contains("max_speed = 5.0") && saved.contains("mass = 1.5"),
        "{saved}"
    );

    // Both change the same key: nothing is saved until the user chooses.
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.mass".into(),
        number: 2.0,
    });
    let theirs = saved
        .replace("mass = 1.5", "mass = 3.0")
        .replace("max_force = 8.0", "max_force = 9.0");
    std::fs::write(&path, &theirs).expect("write");
    run_until(&mut h, "the clash", |app| app.doc().conflict.is_some());
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert_eq!(
        std::fs::read_to_string(&path).expect("read"),
        theirs,
        "a clash is never saved over"
    );
    assert!(
        h.state().status.contains("could not save"),
        "{}",
        h.state().status
    );
    h.get_by_label("Keep mine in every clash").click();
    h.run_steps(2);
    let status = h.state().status.clone();
    assert!(
        status.contains("settled the clash") && !status.contains("could not save"),
        "the status says what is true now: {status}"
    );
    h.get_by_label("Save").click();
    h.run_steps(2);
    let saved = std::fs::read_to_string(&path).expect("saved");
    assert!(saved.contains("mass = 2.0"), "mine in the clash:\n{saved}");
    assert!(
        saved.contains("max_force = 9.0"),
        "the disk's elsewhere:\n{saved}"
    );
}

#[test]
fn a_species_made_while_the_scene_cannot_be_written_waits_in_the_scene_unsaved() {
    let tmp = scratch();
    let scene = tmp.path().join("species/scenes/default.toml");
    let mut h = harness(&scene);
    let good = std::fs::read_to_string(&scene).expect("scene");
    // Someone else is half way through editing the scene.
    std::fs::write(&scene, "[[population]\n").expect("break");
    h.get_by_label("Name").focus();
    h.run_steps(1);
    h.get_by_label("Name").type_text("glass_catfish");
    h.run_steps(2);
    h.get_by_label("Create species").click();
    h.run_steps(3);
    assert!(tmp.path().join("species/glass_catfish.toml").exists());
    assert_eq!(
        h.state().scene_pending.len(),
        1,
        "status: {}",
        h.state().status
    );
    assert!(h.state().unsaved().contains(&"default.toml".to_owned()));
    assert!(
        h.query_by_label_contains("Scene: default.toml (unsaved)")
            .is_some()
    );
    std::fs::write(&scene, &good).expect("mend");
    h.get_by_label("Save scene").click();
    h.run_steps(3);
    let written = std::fs::read_to_string(&scene).expect("scene");
    assert!(written.contains("glass_catfish.toml"), "{written}");
    assert!(h.state().scene_pending.is_empty());
    assert!(h.state().preview.species_index("glass_catfish").is_some());
}

/// The test this process runs as the editor that is killed, when it is one.
const CHILD: &str = "SHOAL_EDITOR_KILLED_CHILD";
const CRASH_TEST: &str = "a_killed_editor_leaves_a_journal_that_recovers_or_is_discarded";

/// In the child: open the editor, make an edit, wait until it is journaled, say so,
/// and wait to be killed.
fn edit_and_wait_to_be_killed(root: &Path) {
    let mut h = harness(&root.join("species/scenes/default.toml"));
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    let journal = shoal_editor::journal_path(&root.join("species/neon_tetra.toml"));
    run_until(&mut h, "the journal", |_| journal.exists());
    println!("journaled");
    loop {
        std::thread::sleep(Duration::from_millis(100));
        h.run_steps(1);
    }
}

/// Starts this test binary as an editor on `root`, and kills it with SIGKILL once it
/// has journaled an edit.
fn kill_an_editor_with_an_edit(root: &Path) {
    let mut child = std::process::Command::new(std::env::current_exe().expect("test binary"))
        .args(["--exact", CRASH_TEST, "--nocapture", "--test-threads=1"])
        .env(CHILD, root)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the editor starts");
    let out = std::io::BufReader::new(child.stdout.take().expect("stdout"));
    let journaled = out
        .lines()
        .map_while(Result::ok)
        .any(|l| l.contains("journaled"));
    child.kill().expect("SIGKILL");
    child.wait().expect("gone");
    assert!(journaled, "the editor never journaled its edit");
}

#[test]
fn a_killed_editor_leaves_a_journal_that_recovers_or_is_discarded() {
    if let Some(root) = std::env::var_os(CHILD) {
        edit_and_wait_to_be_killed(Path::new(&root));
        return;
    }
    for recover in [true, false] {
        let tmp = scratch();
        let path = tmp.path().join("species/neon_tetra.toml");
        let original = std::fs::read_to_string(&path).expect("tetra");
        kill_an_editor_with_an_edit(tmp.path());
        assert_eq!(
            std::fs::read_to_string(&path).expect("tetra"),
            original,
            "the file untouched"
        );
        // Started again, the editor offers the edit back.
        let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
        assert!(
            h.query_by_label("Recover unsaved edits?").is_some(),
            "no recovery offered"
        );
        assert!(
            h.query_by_label_contains("max_speed = 5.0").is_some(),
            "what differs is shown"
        );
        if recover {
            h.get_by_label("Recover").click();
            h.run_steps(2);
            assert_eq!(
                std::fs::read_to_string(&path).expect("tetra"),
                original,
                "not before a save"
            );
            h.get_by_label("Save").click();
            h.run_steps(2);
            let saved = std::fs::read_to_string(&path).expect("saved");
            assert_eq!(
                saved,
                original.replace("max_speed = 4.2", "max_speed = 5.0")
            );
        } else {
            h.get_by_label("Discard").click();
            h.run_steps(2);
            assert_eq!(std::fs::read_to_string(&path).expect("tetra"), original);
        }
        assert!(
            !shoal_editor::journal_path(&path).exists(),
            "the journal is gone"
        );
    }
}

/// Runs frames for `millis` of wall time.
fn run_for(h: &mut Harness<'_, EditorApp>, millis: u64) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_millis(millis) {
        std::thread::sleep(Duration::from_millis(50));
        h.run_steps(1);
    }
}

/// An edit to the shown species (the tetra), journaled.
fn journaled_edit(h: &mut Harness<'_, EditorApp>, root: &Path) -> std::path::PathBuf {
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    let journal = shoal_editor::journal_path(&root.join("species/neon_tetra.toml"));
    run_until(h, "the journal", |_| journal.exists());
    journal
}

#[test]
fn discard_and_close_leaves_no_journal_to_offer_next_time() {
    let tmp = scratch();
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    let journal = journaled_edit(&mut h, tmp.path());
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.run_steps(2);
    h.get_by_label("Discard and close").click();
    // The frames before the window goes, longer than the journal's wait between writes.
    run_for(&mut h, 1500);
    assert!(
        !journal.exists(),
        "the discarded edit is not journaled again before the window closes"
    );
}

#[test]
fn a_journal_that_cannot_be_written_is_said_once_and_tried_again_later() {
    let tmp = scratch();
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    // A folder where the journal goes: every write of it fails, as on a full disk.
    let journal = shoal_editor::journal_path(&tmp.path().join("species/neon_tetra.toml"));
    std::fs::create_dir(&journal).expect("a folder in the journal's place");
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    run_until(&mut h, "the journal's failure", |app| {
        app.status.contains("could not keep a recovery journal")
    });
    // Another message (a failed save's, say) stays on screen while the journal keeps
    // failing: the failure is said once, and the write is not retried every frame.
    h.state_mut().status = "could not save neon_tetra.toml: no space left".into();
    run_for(&mut h, 2500);
    assert_eq!(
        h.state().status,
        "could not save neon_tetra.toml: no space left",
        "the save's message was not overwritten"
    );
    assert!(
        h.query_by_label_contains("could not save neon_tetra.toml")
            .is_some(),
        "and it is on screen"
    );
}

#[test]
fn a_ctrl_z_tapped_within_one_frame_undoes() {
    let tmp = scratch();
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    let before = h.state().doc().text().to_owned();
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    h.run_steps(1);
    assert_ne!(h.state().doc().text(), before, "edited");
    // Ctrl and Z down and up within one frame: only the key events carry Ctrl (the
    // frame ends with no modifier held).
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::Key {
            key: egui::Key::Z,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: egui::Modifiers::COMMAND,
        });
    }
    h.run_steps(1);
    assert_eq!(h.state().doc().text(), before, "the tap undid the edit");
}

#[test]
fn recovered_edits_saved_write_no_layout_when_no_node_moved() {
    let tmp = scratch();
    let scene = tmp.path().join("species/scenes/default.toml");
    let species = tmp.path().join("species/neon_tetra.toml");
    {
        // An editor that goes without saving or discarding (as if it were killed).
        let mut h = harness(&scene);
        journaled_edit(&mut h, tmp.path());
    }
    let mut h = harness(&scene);
    h.get_by_label("Recover").click();
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let saved = std::fs::read_to_string(&species).expect("saved");
    assert!(
        saved.contains("max_speed = 5.0"),
        "the recovered edit saved"
    );
    assert!(
        !species.with_extension("layout.json").exists(),
        "no node moved: no layout file"
    );
}

#[test]
fn an_auto_layout_that_moves_nothing_leaves_the_species_saved() {
    let tmp = scratch();
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    h.get_by_label("Auto-layout").click();
    h.run_steps(3);
    h.get_by_label("Save").click();
    h.run_steps(3);
    assert!(!h.state().doc().is_dirty(), "saved");
    h.get_by_label("Auto-layout").click();
    h.run_steps(3);
    assert!(
        !h.state().doc().is_dirty(),
        "laying the same graph out again moves nothing and changes nothing"
    );
}

#[test]
fn a_species_the_scene_does_not_list_says_where_its_preview_fish_came_from() {
    let tmp = scratch();
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    let scene_before =
        std::fs::read_to_string(tmp.path().join("species/scenes/default.toml")).expect("scene");
    // The cardinal tetra is in the folder, not in the default scene.
    h.state_mut().select_species("cardinal_tetra");
    h.run_steps(2);
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 5.0,
    });
    h.run_steps(2);
    let status = h.state().status.clone();
    assert!(
        status.contains("`cardinal_tetra` is not in the scene")
            && status.contains(&shoal_editor::UNLISTED_FISH.to_string()),
        "the fish that appeared are explained: {status}"
    );
    assert!(
        h.query_by_label_contains("is not in the scene").is_some(),
        "on screen"
    );
    let scene_after =
        std::fs::read_to_string(tmp.path().join("species/scenes/default.toml")).expect("scene");
    assert_eq!(scene_before, scene_after, "the scene file is not changed");
}

#[test]
fn a_clash_floats_over_the_panels_and_moves_none_of_them() {
    let tmp = scratch();
    let path = tmp.path().join("species/neon_tetra.toml");
    let mut h = harness(&tmp.path().join("species/scenes/default.toml"));
    let widgets = ["Save", "Fit", "Auto-layout", "Display name", "Step back"];
    let at = |h: &Harness<'_, EditorApp>| -> Vec<egui::Rect> {
        widgets.iter().map(|w| h.get_by_label(w).rect()).collect()
    };
    let before = at(&h);
    h.state_mut().apply(&Edit::SetNumber {
        key: "body.mass".into(),
        number: 2.0,
    });
    let disk = std::fs::read_to_string(&path).expect("tetra");
    std::fs::write(&path, disk.replace("mass = 1.0", "mass = 3.0")).expect("write");
    run_until(&mut h, "the clash", |app| app.doc().conflict.is_some());
    h.run_steps(2);
    h.get_by_label("Keep mine in every clash");
    assert_eq!(
        at(&h),
        before,
        "{widgets:?} stay put while the clash is shown"
    );
}
