//! The preview as a debugger: the recorded run can be scrubbed and stepped back, and what
//! it shows is the run itself, bit for bit; an edit made while rewound replays from there
//! with the edit; a breakpoint stops the run at the first step its event happens, the
//! same step a fresh run of the runtime finds.

use std::path::Path;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use shoal_editor::EditorApp;
use shoal_editor::breakpoints::{Breakpoint, Trigger};
use shoal_runtime::{Event, World};

fn harness(scene: &Path) -> Harness<'static, EditorApp> {
    common::editor(scene, 900.0)
}

mod common;

thread_local! {
    /// The scratch copies a test made, removed when its thread ends.
    static SCRATCH: std::cell::RefCell<Vec<tempfile::TempDir>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The default scene in a scratch copy of the project: edits made in a test (and their
/// recovery journals) never touch the repository, nor another test's files.
fn default_scene() -> std::path::PathBuf {
    let dir = common::scratch();
    let scene = dir.path().join("species/scenes/default.toml");
    SCRATCH.with(|s| s.borrow_mut().push(dir));
    scene
}

/// Every fish's place, motion, state and drives, as bits.
fn bits(world: &World) -> Vec<u32> {
    let mut out = vec![u32::try_from(world.steps()).expect("few steps")];
    for i in 0..world.fish_count() {
        let f = world.fish.get(i);
        for v in [f.pos, f.vel, f.up, f.wander] {
            out.extend(v.to_array().map(f32::to_bits));
        }
        out.extend(f.motivation_stock.map(f32::to_bits));
        out.extend([
            u32::from(f.state),
            u32::from(f.alive),
            f.time_in_state.to_bits(),
        ]);
    }
    out
}

/// A fresh run of the scene to `steps`.
fn fresh(steps: u64) -> World {
    let scene = shoal_schema::load_scene(&default_scene()).expect("scene");
    let mut world = World::from_scene(&scene).expect("world");
    while world.steps() < steps {
        world.step(scene.file.dt);
    }
    world
}

fn paused(scene: &Path) -> Harness<'static, EditorApp> {
    let mut h = harness(scene);
    h.state_mut().preview.playing = false;
    h.run_steps(2);
    h
}

#[test]
fn scrubbing_back_and_forth_shows_the_run_itself() {
    let mut h = paused(&default_scene());
    while h.state().preview.world.steps() < 200 {
        h.state_mut().preview.step_once();
    }
    h.run_steps(1);
    let end = bits(&h.state().preview.world);
    assert!(end == bits(&fresh(200)), "the live run is the runtime's");
    h.state_mut().preview.seek(120);
    h.run_steps(1);
    assert!(
        bits(&h.state().preview.world) == bits(&fresh(120)),
        "scrubbed to step 120"
    );
    assert!(
        h.query_by_label_contains("step 120 ·").is_some(),
        "the clock shows the step"
    );
    h.get_by_label("Step back").click();
    h.run_steps(2);
    assert!(
        bits(&h.state().preview.world) == bits(&fresh(119)),
        "one step back"
    );
    h.get_by_label("To end").click();
    h.run_steps(2);
    assert!(
        bits(&h.state().preview.world) == end,
        "back to the end, bit for bit"
    );
    // Stepping on from a rewound point replays the same run.
    h.state_mut().preview.seek(50);
    for _ in 0..70 {
        h.state_mut().preview.step_once();
    }
    assert!(
        bits(&h.state().preview.world) == bits(&fresh(120)),
        "the same world, bit for bit"
    );
}

#[test]
fn an_edit_made_while_rewound_replays_from_there_with_it() {
    let mut h = paused(&default_scene());
    while h.state().preview.world.steps() < 150 {
        h.state_mut().preview.step_once();
    }
    h.state_mut().preview.seek(100);
    h.state_mut().select_species("neon_tetra");
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "body.max_speed".into(),
        number: 3.0,
    });
    assert_eq!(
        h.state().preview.timeline.end(),
        100,
        "the old future is dropped"
    );
    for _ in 0..50 {
        h.state_mut().preview.step_once();
    }
    // The same edit made at step 100 of a fresh run.
    let mut expected = fresh(100);
    let edited = h.state().doc().species.clone().expect("valid");
    expected.replace_species(0, &edited).expect("fits");
    while expected.steps() < 150 {
        expected.step(1.0 / 60.0);
    }
    assert!(
        bits(&h.state().preview.world) == bits(&expected),
        "the same world, bit for bit"
    );
    // And scrubbing over the edit replays it where it was made.
    h.state_mut().preview.seek(130);
    let mut at_130 = fresh(100);
    at_130.replace_species(0, &edited).expect("fits");
    while at_130.steps() < 130 {
        at_130.step(1.0 / 60.0);
    }
    assert!(
        bits(&h.state().preview.world) == bits(&at_130),
        "the same world, bit for bit"
    );
}

/// The first step at which a dolphin enters `flee` in a fresh run of the default scene.
fn first_dolphin_flee() -> (u64, Vec<u32>) {
    let mut world = fresh(0);
    let dolphin = world.species_index("dolphin").expect("dolphins");
    let flee = world
        .plan(dolphin)
        .species
        .machine
        .state("flee")
        .expect("flee");
    for _ in 0..30_000 {
        world.step(1.0 / 60.0);
        let fish: Vec<u32> = world
            .events()
            .iter()
            .filter_map(|e| match *e {
                Event::StateChanged { fish, to, .. }
                    if world.fish.species(fish as usize) == dolphin && usize::from(to) == flee =>
                {
                    Some(fish)
                }
                _ => None,
            })
            .collect();
        if !fish.is_empty() {
            return (world.steps(), fish);
        }
    }
    panic!("no dolphin fled in 500 s");
}

#[test]
fn a_breakpoint_on_the_dolphins_flee_stops_at_the_first_flee() {
    let (expected, fleeing) = first_dolphin_flee();
    let mut h = paused(&default_scene());
    h.state_mut().preview.breakpoints.push(Breakpoint {
        species: "dolphin".into(),
        trigger: Trigger::Enter("flee".into()),
        selected_only: false,
        enabled: true,
    });
    h.state_mut().preview.playing = true;
    let mut guard = 0;
    while h.state().preview.hit.is_none() {
        h.state_mut().preview.step_once();
        guard += 1;
        assert!(guard < 30_000, "the breakpoint never stopped the run");
    }
    let hit = h.state().preview.hit.clone().expect("a hit");
    assert_eq!(
        hit.step, expected,
        "stopped at the step a fresh run first flees"
    );
    assert!(
        fleeing.contains(&u32::try_from(hit.fish).expect("id")),
        "{hit:?}"
    );
    assert!(hit.what.contains("-> flee"), "{}", hit.what);
    assert!(!h.state().preview.playing, "paused");
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("paused by a breakpoint")
            .is_some(),
        "the pause names the fish and step"
    );
}

#[test]
fn a_condition_breakpoint_stops_when_it_becomes_true() {
    let mut h = paused(&default_scene());
    h.state_mut().preview.breakpoints.push(Breakpoint {
        species: "bull_shark".into(),
        trigger: Trigger::When("hunger > 0.6".into()),
        selected_only: false,
        enabled: true,
    });
    let mut guard = 0;
    while h.state().preview.hit.is_none() {
        h.state_mut().preview.step_once();
        guard += 1;
        assert!(guard < 30_000, "the condition never became true");
    }
    let hit = h.state().preview.hit.clone().expect("a hit");
    let world = &h.state().preview.world;
    assert!(world.motivation_named(hit.fish, "hunger").expect("hunger") > 0.6);
    let before = fresh(hit.step - 1);
    assert!(
        before.motivation_named(hit.fish, "hunger").expect("hunger") <= 0.6,
        "it was false one step before"
    );
}

#[test]
fn breakpoints_are_kept_beside_the_species_not_in_it() {
    let dir = tempfile::tempdir().expect("temp");
    let path = dir.path().join("dolphin.toml");
    std::fs::write(&path, "name = \"dolphin\"\n").expect("file");
    let list = vec![Breakpoint {
        species: "dolphin".into(),
        trigger: Trigger::Fire(3),
        selected_only: true,
        enabled: true,
    }];
    shoal_editor::breakpoints::save(&path, &list).expect("saved");
    assert_eq!(shoal_editor::breakpoints::load(&path), list);
    assert_eq!(
        std::fs::read_to_string(&path).expect("species"),
        "name = \"dolphin\"\n"
    );
}

#[test]
fn the_why_not_panel_reads_what_the_runtime_read() {
    let mut h = paused(&default_scene());
    let world = &h.state().preview.world;
    let dolphin = world.species_index("dolphin").expect("dolphins");
    let fish = world.members(dolphin)[0];
    h.state_mut().select_species("dolphin");
    h.state_mut().preview.select(Some(fish));
    let (mut steps, mut fired, mut named) = (0, 0, 0);
    for _ in 0..3000 {
        h.state_mut().preview.step_once();
        let world = &h.state().preview.world;
        if !world.fish.alive(fish) {
            break;
        }
        let probe = *world.probed().expect("the selected fish is probed");
        assert_eq!((probe.fish as usize, probe.step), (fish, world.steps()));
        let exits = shoal_runtime::world::why::exits(world, &probe);
        assert!(!exits.is_empty(), "a dolphin always has a way out");
        // The transition the panel says fired is the one the runtime took this step.
        let machine = &world.plan(dolphin).species.machine;
        let taken = world.events().iter().find_map(|e| match *e {
            Event::StateChanged {
                fish: f,
                transition,
                ..
            } if f as usize == fish => {
                Some(machine.transitions[usize::from(transition)].source_index)
            }
            _ => None,
        });
        let said = exits.iter().find(|e| e.fired).map(|e| e.source_index);
        assert_eq!(said, taken, "at step {}", world.steps());
        // A guard that is a conjunction holds exactly when all its parts do.
        for e in exits
            .iter()
            .filter(|e| e.guard.contains(" and ") && !e.guard.contains(" or "))
        {
            let all = e.parts.iter().all(|p| p.value != 0.0 && !p.value.is_nan());
            assert_eq!(all, e.value != 0.0, "{}: {:?}", e.guard, e.parts);
        }
        // A named guard is opened, its parts with their values: `scared = fear > 0.5:
        // 0.12 > 0.5`.
        let guards = &world.plan(dolphin).species.file.guards;
        for p in exits.iter().flat_map(|e| &e.parts) {
            if let Some(text) = guards.get(&p.text) {
                let detail = p.detail.as_deref().unwrap_or_default();
                assert!(
                    detail.starts_with(&format!("{} = {text}: ", p.text)),
                    "{detail}"
                );
                named += 1;
            }
        }
        steps += 1;
        fired += usize::from(taken.is_some());
    }
    assert!(
        steps > 300 && fired > 0 && named > 0,
        "{steps} steps, {fired} transitions, {named} named guards checked"
    );
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("Why (not), at step").is_some(),
        "the panel is on screen"
    );
}

#[test]
fn the_motivation_plot_ends_at_the_scrubbed_step_with_the_runs_values() {
    let mut h = paused(&default_scene());
    let fish = 3;
    h.state_mut().preview.select(Some(fish));
    // Selected, the fish's steps since the keyframe before are replayed for the plot
    // at once.
    let now = h.state().preview.world.steps();
    let from = h
        .state()
        .preview
        .trace
        .keys()
        .next()
        .copied()
        .expect("a trace");
    assert_eq!(h.state().preview.trace.keys().last(), Some(&now));
    assert!(
        h.state().preview.world.probed().is_some(),
        "Why (not) at once"
    );
    let from = from - 1;
    while h.state().preview.world.steps() < 200 {
        h.state_mut().preview.step_once();
    }
    h.state_mut().preview.seek(120);
    h.run_steps(1);
    let then = fresh(120);
    let p = &h.state().preview;
    let plotted: Vec<&(f64, Vec<f32>)> = p.plotted().collect();
    let (time, values) = plotted.last().expect("points up to the step shown");
    assert!(
        (time - then.time()).abs() < 1e-9,
        "the plot ends at step 120"
    );
    let n = then.plan(then.fish.species(fish)).motivations.len();
    let expected: Vec<f32> = (0..n).map(|m| then.motivation(fish, m)).collect();
    assert_eq!(values, &expected, "the run's motivations at step 120");
    let watched = usize::try_from(120 - from).expect("steps");
    assert_eq!(
        plotted.len(),
        watched,
        "a point a step watched, none after the one shown"
    );
    h.state_mut().preview.to_end();
    assert_eq!(
        h.state().preview.plotted().count(),
        watched + 80,
        "and back at the end, the rest"
    );
}

#[test]
fn the_timeline_strip_marks_the_first_dolphin_flee_and_the_events_fish_received() {
    let (expected, fleeing) = first_dolphin_flee();
    let mut h = paused(&default_scene());
    let fish = fleeing[0] as usize;
    h.state_mut().preview.select(Some(fish));
    while h.state().preview.world.steps() < expected {
        h.state_mut().preview.step_once();
    }
    let p = &h.state().preview;
    let marks = shoal_editor::strip::marks(&p.timeline, &p.world, Some(fish), None);
    let first_flee = marks
        .iter()
        .filter(|m| m.transition && m.text.ends_with("-> flee"))
        .map(|m| m.step)
        .min();
    assert_eq!(first_flee, Some(expected), "{marks:?}");
    // With no fish selected: the events each species' fish received (a hunter's
    // `ate` and `caught`), a mark a step, each one the timeline recorded.
    let mut named = Vec::new();
    for species in 0..p.world.species().len() {
        let mut steps: Vec<u64> = p
            .timeline
            .signals()
            .iter()
            .filter(|s| p.world.fish.species(s.fish as usize) == species)
            .map(|s| s.step)
            .collect();
        steps.dedup();
        let marks = shoal_editor::strip::marks(&p.timeline, &p.world, None, Some(species));
        assert_eq!(marks.iter().map(|m| m.step).collect::<Vec<_>>(), steps);
        named.extend(marks.into_iter().map(|m| m.text));
    }
    assert!(
        named.iter().any(|t| t.contains("received ate, caught")),
        "a hunter caught a fish before a dolphin fled: {named:?}"
    );
}

#[test]
fn breakpoints_stay_in_sight_while_the_species_file_has_errors() {
    let mut h = paused(&default_scene());
    h.state_mut().select_species("neon_tetra");
    h.state_mut().apply(&shoal_editor::Edit::SetNumber {
        key: "body.radius".into(),
        number: -1.0,
    });
    h.run_steps(2);
    assert!(h.state().doc().report.has_errors(), "the file has an error");
    assert!(
        h.query_by_label("Breakpoints").is_some(),
        "the breakpoints are still offered, on the version the preview runs"
    );
}

#[test]
fn the_step_can_be_aimed_with_keys_and_a_field() {
    let mut h = paused(&default_scene());
    while h.state().preview.world.steps() < 200 {
        h.state_mut().preview.step_once();
    }
    h.run_steps(1);
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(2);
    assert_eq!(h.state().preview.world.steps(), 199, "left: one step back");
    h.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::ArrowLeft);
    h.run_steps(2);
    assert_eq!(
        h.state().preview.world.steps(),
        139,
        "shift-left: sixty back"
    );
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(2);
    assert_eq!(h.state().preview.world.steps(), 140, "right: one on");
    assert!(
        bits(&h.state().preview.world) == bits(&fresh(140)),
        "the step reached is the run itself"
    );
    assert!(
        h.query_all_by_label_contains("step 140").count() >= 2,
        "the step field shows it, beside the clock"
    );
}

#[test]
fn a_breakpoint_in_a_live_run_at_four_times_speed_stops_on_its_step_with_its_fish() {
    let (expected, fleeing) = first_dolphin_flee();
    for speed in [1.0, 4.0] {
        let mut h = paused(&default_scene());
        h.state_mut().preview.breakpoints.push(Breakpoint {
            species: "dolphin".into(),
            trigger: Trigger::Enter("flee".into()),
            selected_only: false,
            enabled: true,
        });
        h.state_mut().preview.speed = speed;
        h.state_mut().preview.playing = true;
        let mut frames = 0;
        // Frames of a 60 Hz display: several steps a frame at ×4.
        while h.state().preview.hit.is_none() {
            h.state_mut().preview.advance(1.0 / 60.0);
            frames += 1;
            assert!(frames < 30_000, "the breakpoint never stopped the run");
        }
        let preview = &h.state().preview;
        let hit = preview.hit.clone().expect("a hit");
        assert_eq!(
            hit.step, expected,
            "×{speed}: the step a fresh run first flees"
        );
        assert_eq!(
            preview.world.steps(),
            hit.step,
            "×{speed}: the world shown is that step"
        );
        assert!(
            bits(&preview.world) == bits(&fresh(hit.step)),
            "×{speed}: the run itself"
        );
        assert_eq!(
            preview.selected,
            Some(hit.fish),
            "×{speed}: its fish is selected"
        );
        assert!(fleeing.contains(&u32::try_from(hit.fish).expect("id")));
    }
}

#[test]
fn breakpoints_kept_from_the_last_session_come_back_off_and_pause_nothing() {
    let tmp = common::scratch();
    let tetra = tmp.path().join("species/neon_tetra.toml");
    // Entered by some tetra within the first steps of the default scene.
    let list = vec![Breakpoint {
        species: "neon_tetra".into(),
        trigger: Trigger::Enter("school".into()),
        selected_only: false,
        enabled: true,
    }];
    shoal_editor::breakpoints::save(&tetra, &list).expect("saved");
    let mut h = common::editor(&tmp.path().join("species/scenes/default.toml"), 900.0);
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.preview.breakpoints.len(), 1, "the breakpoint came back");
    assert!(!app.preview.breakpoints[0].enabled, "off");
    assert!(
        app.status
            .contains("1 breakpoint(s) kept from the last session are off"),
        "and the status says so: {}",
        app.status
    );
    for _ in 0..120 {
        h.state_mut().preview.step_once();
    }
    assert!(
        h.state().preview.hit.is_none(),
        "nothing paused the preview"
    );
    // Turned on, it pauses at the next entry.
    h.state_mut().preview.breakpoints[0].enabled = true;
    h.state_mut().preview.breakpoints_changed();
    let mut hit = false;
    for _ in 0..1200 {
        h.state_mut().preview.step_once();
        if h.state().preview.hit.is_some() {
            hit = true;
            break;
        }
    }
    assert!(hit, "turned on, it pauses");
}
