//! What a fish sees: the fish entity marked `WatchPerception` carries, after every step,
//! what it sensed, its motivations as its guards read them and its exits explained; when
//! it changes state, the exit marked fired is the transition the message names, with
//! the guard `last_transition` gives. States compare through typed handles.

mod common;

use bevy_app::{App, FixedPostUpdate};
use bevy_ecs::prelude::*;
use bevy_shoal::{
    Fish, FishChangedState, FishSpecies, FishState, Perception, Shoal, ShoalError, WatchPerception,
};

/// Each state change of a fish and the perception read in the same step.
#[derive(Resource, Default)]
struct Seen(Vec<(FishChangedState, Perception)>);

fn note(
    mut seen: ResMut<Seen>,
    mut changed: MessageReader<FishChangedState>,
    watched: Query<&Perception, With<WatchPerception>>,
) {
    for c in changed.read() {
        if let Ok(p) = watched.get(c.fish) {
            seen.0.push((c.clone(), p.clone()));
        }
    }
}

fn tetra(app: &mut App) -> (Entity, u32) {
    let mut q = app.world_mut().query::<(Entity, &Fish, &FishSpecies)>();
    q.iter(app.world())
        .find(|(_, _, s)| &*s.name == "neon_tetra")
        .map(|(e, f, _)| (e, f.id))
        .expect("a tetra")
}

#[test]
fn a_watched_tetra_explains_each_transition_it_takes() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    // After the plugin's systems: the perception inserted in the step is applied.
    app.init_resource::<Seen>()
        .add_systems(FixedPostUpdate, note);
    common::until_running(&mut app);
    common::step(&mut app, 1);
    let (entity, id) = tetra(&mut app);
    app.world_mut().entity_mut(entity).insert(WatchPerception);
    common::step(&mut app, 2);
    {
        let world = app.world().resource::<Shoal>().world().expect("running");
        let p = app.world().get::<Perception>(entity).expect("perceived");
        assert_eq!(p.step, world.steps(), "written after the last step");
        let sees = &world.plan(0).species.file.perception.sees;
        let tags: Vec<&String> = p.sensed.iter().map(|s| &s.tag).collect();
        assert_eq!(
            tags,
            sees.iter().collect::<Vec<_>>(),
            "one entry per sensed tag"
        );
        let felt: Vec<f32> = world
            .motivation_values(world.fish.get(id as usize))
            .collect();
        let read: Vec<f32> = p.motivations.iter().map(|(_, v)| *v).collect();
        assert_eq!(read, felt, "its motivations as they are");
        assert!(!p.exits.is_empty(), "its state's exits");
        assert!(
            p.why().contains(&p.exits[0].guard),
            "the why names the guards"
        );
    }

    // Run until the watched tetra has changed state a few times.
    common::update_until(&mut app, 120, "the watched tetra to change state", |app| {
        app.world().resource::<Seen>().0.len() >= 3
    });
    let shoal = app.world().resource::<Shoal>();
    for (changed, p) in &app.world().resource::<Seen>().0 {
        let fired: Vec<_> = p.exits.iter().filter(|e| e.fired).collect();
        assert_eq!(fired.len(), 1, "one exit fired: {}", p.why());
        // As written: from the state left, or from `any`.
        let written = [
            format!("{} -> {}", changed.from, changed.to),
            format!("any -> {}", changed.to),
        ];
        assert!(
            written.contains(&fired[0].label),
            "the fired exit {} is the transition taken ({} -> {})",
            fired[0].label,
            changed.from,
            changed.to
        );
        assert_eq!(*changed.guard, fired[0].guard, "the message's guard fired");
    }
    let (last, _) = app.world().resource::<Seen>().0.last().expect("seen");
    let remembered = shoal.last_transition(id).expect("it took one");
    assert_eq!(
        (&remembered.from, &remembered.to, &remembered.guard),
        (&last.from, &last.to, &last.guard)
    );
}

#[test]
fn states_compare_through_handles_resolved_once() {
    let mut app = common::app(&common::repo(), "species/scenes/default.toml", false);
    common::until_running(&mut app);
    common::step(&mut app, 200);
    let shoal = app.world().resource::<Shoal>();
    let flee = shoal
        .state_handle("neon_tetra", "flee")
        .expect("a tetra state");
    let wander = shoal
        .state_handle("neon_tetra", "wander")
        .expect("a tetra state");
    match shoal.state_handle("neon_tetra", "dance") {
        Err(ShoalError::UnknownState { known, .. }) => {
            assert!(
                known.iter().any(|s| s == "flee"),
                "it lists the states: {known:?}"
            );
        }
        other => panic!("an unknown state is an error: {other:?}"),
    }
    assert!(matches!(
        shoal.state_handle("guppy", "flee"),
        Err(ShoalError::UnknownSpecies { .. })
    ));
    let mut q = app.world_mut().query::<(&FishState, &FishSpecies)>();
    let mut tetras = 0;
    for (state, species) in q.iter(app.world()) {
        let tetra = &*species.name == "neon_tetra";
        assert_eq!(state.is(&flee), tetra && &*state.name == "flee");
        assert_eq!(state.is(&wander), tetra && &*state.name == "wander");
        tetras += usize::from(tetra);
    }
    assert!(tetras > 0);
}
