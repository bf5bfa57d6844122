//! `extends`: the cardinal tetra, written as a dozen lines over the neon tetra, is the
//! neon with those lines changed, and nothing else; a wrong value in a parent is reported
//! in the parent's file at its line; cycles and missing parents are located errors.

mod common;

use shoal_schema::{Loader, line_col};

#[test]
fn the_cardinal_is_the_neon_with_its_overrides() {
    let (neon, cardinal) = (
        common::species("neon_tetra"),
        common::species("cardinal_tetra"),
    );
    let mut expected = neon.file.clone();
    expected.extends = Some("neon_tetra.toml".into());
    expected.name = "cardinal_tetra".into();
    expected.display_name = Some("Cardinal tetra".into());
    expected.description = cardinal.file.description.clone();
    expected.body.radius = 0.17;
    expected.look.model = Some("../assets/cardinal_tetra.glb".into());
    expected.look.belly = shoal_schema::Color::parse("#e0203a").expect("colour");
    expected.look.rear_belly = Some(shoal_schema::Color::parse("#c8102e").expect("colour"));
    expected
        .guards
        .insert("scared".into(), "fear > 0.55".into());
    assert_eq!(cardinal.file, expected);
    // Compiled alike: the same states, behaviours and transitions.
    assert_eq!(cardinal.machine.states, neon.machine.states);
    assert_eq!(
        cardinal.machine.transitions.len(),
        neon.machine.transitions.len()
    );
    assert_eq!(
        cardinal.parent.as_deref(),
        Some(common::repo("species/neon_tetra.toml").as_path())
    );
    assert_ne!(
        cardinal.model, neon.model,
        "its own model, baked in its colours"
    );
}

/// Writes `files` into a scratch project and loads `load` with one loader.
fn load(files: &[(&str, &str)], load: &str) -> (bool, Vec<shoal_schema::FileReport>) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("shoal.toml"), "").expect("marker");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write");
    }
    let mut loader = Loader::new();
    let ok = loader.species(&dir.path().join(load)).is_ok();
    (ok, loader.reports().to_vec())
}

const PARENT: &str = r#"name = "parent"
initial_state = "swim"
perception = { range = 4.0, fov = 300, sees = [] }
behaviours.cruise = { kind = "wander" }
states.swim = { behaviours = { cruise = 1.0 } }

[body]
radius = -1.0
mass = 1.0
max_force = 5.0
max_speed = 3.0
cruise_speed = 1.0
min_speed = 0.2
"#;

#[test]
fn a_wrong_value_in_the_parent_is_reported_at_the_parents_line() {
    let child = "extends = \"parent.toml\"\nname = \"child\"\n";
    let (ok, reports) = load(
        &[("parent.toml", PARENT), ("child.toml", child)],
        "child.toml",
    );
    assert!(!ok);
    let parent = reports
        .iter()
        .find(|r| r.path.ends_with("parent.toml"))
        .expect("the parent's own report");
    let wrong = parent
        .diagnostics
        .iter()
        .find(|d| d.key == "body.radius")
        .expect("the radius is wrong");
    let at = line_col(&parent.source, wrong.span.clone().expect("located").start);
    assert_eq!(
        (at.line, at.column),
        (8, 10),
        "at `radius = -1.0` in parent.toml"
    );
    let child = reports
        .iter()
        .find(|r| r.path.ends_with("child.toml"))
        .expect("child");
    let d = &child.diagnostics[0];
    assert_eq!(d.code, "invalid-parent");
    assert!(d.message.contains("parent.toml:8:10"), "{}", d.message);
    assert_eq!(
        line_col(&child.source, d.span.clone().expect("at extends").start).line,
        1
    );
}

#[test]
fn a_wrong_override_is_reported_in_the_child() {
    let good = PARENT.replace("radius = -1.0", "radius = 0.1");
    let child = "extends = \"parent.toml\"\nname = \"child\"\n\n[body]\nmass = -2.0\n";
    let (ok, reports) = load(
        &[("parent.toml", &good), ("child.toml", child)],
        "child.toml",
    );
    assert!(!ok);
    let child = reports
        .iter()
        .find(|r| r.path.ends_with("child.toml"))
        .expect("child");
    let d = child
        .diagnostics
        .iter()
        .find(|d| d.key == "body.mass")
        .expect("mass");
    assert_eq!(
        line_col(&child.source, d.span.clone().expect("located").start).line,
        5
    );
}

#[test]
fn cycles_and_missing_parents_are_located_errors() {
    let a = "extends = \"b.toml\"\nname = \"a\"\n";
    let b = "extends = \"a.toml\"\nname = \"b\"\n";
    let (ok, reports) = load(&[("a.toml", a), ("b.toml", b)], "a.toml");
    assert!(!ok);
    let codes: Vec<&str> = reports
        .iter()
        .flat_map(|r| &r.diagnostics)
        .map(|d| d.code)
        .collect();
    assert!(codes.contains(&"extends-cycle"), "{codes:?}");
    let (ok, reports) = load(
        &[("a.toml", "extends = \"gone.toml\"\nname = \"a\"\n")],
        "a.toml",
    );
    assert!(!ok);
    let d = &reports.last().expect("a report").diagnostics[0];
    assert_eq!(d.code, "missing-species");
    assert!(d.span.is_some());
    let (ok, reports) = load(
        &[("a.toml", "extends = \"../../etc/passwd\"\nname = \"a\"\n")],
        "a.toml",
    );
    assert!(!ok);
    assert_eq!(
        reports.last().expect("a report").diagnostics[0].code,
        "asset-path"
    );
}
