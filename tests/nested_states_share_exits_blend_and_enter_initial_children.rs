//! Nested states, measured from the running world: entering a parent lands on its
//! initial child; a transition declared on the parent fires from every child; a child's
//! weights replace its parent's; the parent's clock runs on across its children.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

/// A fish whose danger is set from outside (a `level` with no rate keeps what it is
/// set to), with a `threatened` parent over `flee` and `hide`.
const NESTED: &str = r#"
name = "nested"
initial_state = "calm"
body = { radius = 0.1, mass = 1.0, max_force = 5.0, max_speed = 3.0, cruise_speed = 1.0, min_speed = 0.2 }
perception = { range = 4.0, fov = 300, sees = ["kin"] }
motivations.danger = { model = "level", rate = "0" }

[behaviours.cruise]
kind = "wander"
[behaviours.school]
kind = "school"
[behaviours.escape]
kind = "seek"
point = [5.0, 5.0, 5.0]

[states.calm]
behaviours = { cruise = 1.0 }

[states.threatened]
initial = "flee"
behaviours = { school = 2.0, cruise = 0.5 }

[states.flee]
parent = "threatened"
behaviours = { escape = 3.0, school = 0.5 }

[states.hide]
parent = "threatened"
behaviours = { cruise = 0 }

[[transitions]]
from = "calm"
to = "threatened"
when = "danger > 0.5"

[[transitions]]
from = "flee"
to = "hide"
when = "time_in_state > 1"

# The parent's exit: from `flee` and from `hide` alike.
[[transitions]]
from = "threatened"
to = "calm"
when = "danger < 0.5"
"#;

fn nested() -> Species {
    let path = common::repo("tests/nested.toml");
    let (report, species) = shoal_schema::parse_species(&path, NESTED);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

fn world() -> (World, usize) {
    let mut world = common::open_world(Vec3::splat(20.0), &[nested()], 1);
    let fish = world.spawn(0, Vec3::new(0.0, 10.0, 0.0), Vec3::X);
    (world, fish)
}

fn step(world: &mut World) {
    world.step(1.0 / 60.0);
}

#[test]
fn entering_a_parent_lands_on_its_initial_child() {
    let (mut world, fish) = world();
    step(&mut world);
    assert_eq!(world.state_name(fish), "calm");
    world.set_motivation(fish, "danger", 1.0).expect("danger");
    step(&mut world);
    assert_eq!(
        world.state_name(fish),
        "flee",
        "threatened is entered by `flee`"
    );
}

#[test]
fn the_parents_exit_fires_from_every_child() {
    for child in ["flee", "hide"] {
        let (mut world, fish) = world();
        world.set_motivation(fish, "danger", 1.0).expect("danger");
        let mut guard = 0;
        while world.state_name(fish) != child {
            step(&mut world);
            guard += 1;
            assert!(guard < 600, "never reached `{child}`");
        }
        world.set_motivation(fish, "danger", 0.0).expect("danger");
        step(&mut world);
        assert_eq!(
            world.state_name(fish),
            "calm",
            "left `{child}` by the parent's exit"
        );
    }
}

#[test]
fn the_parents_clock_runs_on_across_its_children() {
    let (mut world, fish) = world();
    world.set_motivation(fish, "danger", 1.0).expect("danger");
    step(&mut world);
    let machine = &world.species().next().expect("one").machine.clone();
    let threatened = machine.state("threatened").expect("parent");
    while world.state_name(fish) != "hide" {
        step(&mut world);
    }
    let leaf = world.time_in(fish, machine.state("hide").expect("hide"));
    let parent = world.time_in(fish, threatened);
    assert!(leaf < 0.02, "hide was just entered: {leaf}");
    assert!(parent > 1.0, "threatened has run since flee: {parent}");
}

#[test]
fn a_childs_weights_replace_its_parents() {
    let species = nested();
    let m = &species.machine;
    let names = |state: &str| -> Vec<(String, f32)> {
        m.states[m.state(state).expect("state")]
            .behaviours
            .iter()
            .map(|&(b, w)| {
                (
                    species.file.behaviours.get_index(b).expect("b").0.clone(),
                    w,
                )
            })
            .collect()
    };
    // flee: the parent's school replaced by the leaf's weight, its cruise kept, escape added.
    assert_eq!(
        names("flee"),
        [
            ("school".into(), 0.5),
            ("cruise".into(), 0.5),
            ("escape".into(), 3.0)
        ]
    );
    // hide: a weight of 0 removes the inherited cruise.
    assert_eq!(names("hide"), [("school".into(), 2.0)]);

    // And the running fish steers by the blend: in flee it heads for the seek point.
    let (mut world, fish) = world();
    world.set_motivation(fish, "danger", 1.0).expect("danger");
    let start = world.fish.pos(fish).distance(Vec3::splat(5.0));
    for _ in 0..40 {
        step(&mut world);
    }
    assert_eq!(world.state_name(fish), "flee");
    let now = world.fish.pos(fish).distance(Vec3::splat(5.0));
    assert!(
        now < start - 0.5,
        "fleeing towards the seek point: {start} → {now}"
    );
}
