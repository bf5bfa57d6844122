//! History states: re-entering a parent with `history = true` resumes the child the fish
//! left it from; without it, the fish lands on the initial child again.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// A `threatened` parent over `flee` (initial) and `hide` (entered after a second), left
/// and re-entered as `danger` (set from outside) falls and rises. `HISTORY` is replaced
/// by `true` or `false`.
const NESTED: &str = r#"
name = "nested"
initial_state = "calm"
body = { radius = 0.1, mass = 1.0, max_force = 5.0, max_speed = 3.0, cruise_speed = 1.0, min_speed = 0.2 }
perception = { range = 4.0, fov = 300, sees = ["kin"] }
motivations.danger = { model = "level", rate = "0" }

[behaviours.cruise]
kind = "wander"

[states.calm]
behaviours = { cruise = 1.0 }

[states.threatened]
initial = "flee"
history = HISTORY
behaviours = { cruise = 1.0 }

[states.flee]
parent = "threatened"

[states.hide]
parent = "threatened"

[[transitions]]
from = "calm"
to = "threatened"
when = "danger > 0.5"

[[transitions]]
from = "flee"
to = "hide"
when = "time_in_state > 1"

[[transitions]]
from = "threatened"
to = "calm"
when = "danger < 0.5"
"#;

fn species(history: bool) -> Species {
    let path = common::repo("tests/history.toml");
    let text = NESTED.replace("HISTORY", &history.to_string());
    let (report, species) = shoal_schema::parse_species(&path, &text);
    assert!(report.diagnostics.is_empty(), "{}", report.render(false));
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// The state the fish lands on when it re-enters `threatened` after leaving it from
/// `hide`.
fn state_on_reentry(history: bool) -> String {
    let mut world: World = common::open_world(Vec3::splat(20.0), &[species(history)], 1);
    let fish = world.spawn(0, Vec3::new(0.0, 10.0, 0.0), Vec3::X);
    let step = |world: &mut World| world.step(1.0 / 60.0);
    world.set_motivation(fish, "danger", 1.0).expect("danger");
    let mut guard = 0;
    while world.state_name(fish) != "hide" {
        step(&mut world);
        guard += 1;
        assert!(guard < 600, "never reached `hide`");
    }
    world.set_motivation(fish, "danger", 0.0).expect("danger");
    step(&mut world);
    assert_eq!(world.state_name(fish), "calm", "left the parent");
    world.set_motivation(fish, "danger", 1.0).expect("danger");
    step(&mut world);
    world.state_name(fish).to_owned()
}

#[test]
fn with_history_the_parent_resumes_the_last_active_child() {
    assert_eq!(state_on_reentry(true), "hide");
}

#[test]
fn without_history_the_parent_enters_its_initial_child() {
    assert_eq!(state_on_reentry(false), "flee");
}

#[test]
fn history_on_a_leaf_is_a_warning_at_its_key() {
    let text = NESTED
        .replace("HISTORY", "true")
        .replace("[states.hide]\n", "[states.hide]\nhistory = true\n");
    let (report, species) = shoal_schema::parse_species(&common::repo("tests/h.toml"), &text);
    assert!(species.is_some(), "a warning only");
    let found = report
        .diagnostics
        .iter()
        .find(|d| d.code == "history-on-leaf")
        .unwrap_or_else(|| panic!("no history-on-leaf in {}", report.render(false)));
    assert_eq!(found.key, "states.hide.history");
}
