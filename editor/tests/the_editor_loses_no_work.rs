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
    h.get_by_label("Keep mine in every clash").click();
    h.run_steps(2);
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
