//! Builds the world when the scene asset loads, and follows it when it is saved again:
//! a changed species is swapped into the running world (fish keep their places and,
//! where it still exists, their states); a changed scene builds the world afresh.

use bevy_asset::{AssetEvent, AssetLoadFailedEvent, AssetServer, Assets};
use bevy_ecs::entity::Entity;
use bevy_ecs::message::{MessageReader, MessageWriter};
use bevy_ecs::query::With;
use bevy_ecs::system::{Commands, Query, Res, ResMut};
use bevy_log::{error, info};
use bevy_time::{Fixed, Time};
use shoal_runtime::World;
use shoal_schema::Scene;

use crate::assets::ShoalScene;
use crate::components::{DrivenFish, Fish};
use crate::messages::{SceneFailed, SceneReady};
use crate::plugin::LoadFailures;
use crate::shoal::{Names, Running, Shoal};

/// Asks the asset server for the scene wanted, when it changes. With no world (none
/// wanted, or a `Shoal` put in place of the last), fish entities left over are
/// despawned: they mirror nothing.
pub(crate) fn request_scene(
    mut shoal: ResMut<Shoal>,
    server: Res<AssetServer>,
    mut commands: Commands,
    mirrored: Query<Entity, With<Fish>>,
    bodies: Query<Entity, With<DrivenFish>>,
) {
    if shoal.running.is_none() {
        for e in &mirrored {
            commands.entity(e).despawn();
        }
        for e in &bodies {
            commands.entity(e).remove::<DrivenFish>();
        }
    }
    if shoal.handle.is_none()
        && let Some(path) = shoal.path.clone()
    {
        shoal.handle = Some(server.load(path));
    }
}

/// The asset's events about the scene: whether it (re)loaded, and the last failure.
fn scene_news(
    shoal: &Shoal,
    loads: &mut MessageReader<AssetEvent<ShoalScene>>,
    failed: &mut MessageReader<AssetLoadFailedEvent<ShoalScene>>,
    failures: &LoadFailures,
) -> (bool, Option<Vec<String>>) {
    let Some(handle) = &shoal.handle else {
        loads.clear();
        failed.clear();
        return (false, None);
    };
    let loaded = loads.read().any(|e| match e {
        AssetEvent::LoadedWithDependencies { id } | AssetEvent::Modified { id } => {
            *id == handle.id()
        }
        _ => false,
    });
    let failure = failed
        .read()
        .filter(|f| f.id == handle.id())
        .last()
        .map(|f| {
            failures
                .0
                .of(&f.path.to_string())
                .unwrap_or_else(|| vec![f.error.to_string()])
        });
    (loaded, failure)
}

/// Builds or updates the world from the scene asset's load and reload events, and says
/// so ([`SceneReady`], [`SceneFailed`]).
#[expect(clippy::too_many_arguments, reason = "a system's parameters")]
pub(crate) fn follow_scene(
    mut shoal: ResMut<Shoal>,
    scenes: Res<Assets<ShoalScene>>,
    (mut loads, mut failed): (
        MessageReader<AssetEvent<ShoalScene>>,
        MessageReader<AssetLoadFailedEvent<ShoalScene>>,
    ),
    failures: Res<LoadFailures>,
    (mut ready, mut failing): (MessageWriter<SceneReady>, MessageWriter<SceneFailed>),
    mut time: ResMut<Time<Fixed>>,
    mut commands: Commands,
    (mirrored, bodies): (Query<Entity, With<Fish>>, Query<Entity, With<DrivenFish>>),
) {
    let (loaded, failure) = scene_news(&shoal, &mut loads, &mut failed, &failures);
    let path = shoal.path.clone().unwrap_or_default();
    if let Some(diagnostics) = failure
        && shoal.last_failure.as_ref() != Some(&diagnostics)
    {
        shoal.last_failure = Some(diagnostics.clone());
        failing.write(SceneFailed {
            scene: path.clone(),
            diagnostics,
        });
    }
    let handle = shoal.handle.clone();
    let Some(ShoalScene(scene)) = loaded
        .then(|| handle.and_then(|h| scenes.get(&h)))
        .flatten()
    else {
        return;
    };
    shoal.last_failure = None;
    let fresh = std::mem::take(&mut shoal.fresh);
    let rebuild = match &mut shoal.running {
        _ if fresh => true,
        Some(running) if running.scene == *scene => false,
        Some(running) if running.scene.file == scene.file => {
            reload_species(running, scene);
            false
        }
        _ => true,
    };
    if !rebuild {
        if let Some(running) = &shoal.running {
            ready.write(SceneReady {
                scene: path,
                name: scene.file.name.clone(),
                fish: running.world.fish_count(),
                fresh: false,
            });
        }
        return;
    }
    let world = match World::from_scene(scene) {
        Ok(world) => world,
        Err(e) => {
            let said = format!("scene `{path}` cannot run: {e}");
            error!("shoal: {said}");
            failing.write(SceneFailed {
                scene: path,
                diagnostics: vec![said],
            });
            return;
        }
    };
    // A new world: the old one's entities go, bodies claim fish of the new one.
    for e in &mirrored {
        commands.entity(e).despawn();
    }
    for e in &bodies {
        commands.entity(e).remove::<DrivenFish>();
    }
    time.set_timestep_seconds(f64::from(scene.file.dt));
    info!(
        "shoal: running `{}` ({} fish, dt {} s)",
        scene.file.name,
        world.fish_count(),
        scene.file.dt
    );
    ready.write(SceneReady {
        scene: path,
        name: scene.file.name.clone(),
        fish: world.fish_count(),
        fresh: true,
    });
    shoal.running = Some(Running {
        names: Names::of(&world),
        entities: Vec::new(),
        departed: Vec::new(),
        staged: Vec::new(),
        previous: Vec::new(),
        told_recomputed: std::collections::HashSet::new(),
        transitions: Vec::new(),
        sizes: Vec::new(),
        generation: 0,
        watched: None,
        world,
        scene: scene.clone(),
    });
}

/// Swaps each species that changed into the running world.
fn reload_species(running: &mut Running, scene: &Scene) {
    for (i, (old, new)) in running.scene.species.iter().zip(&scene.species).enumerate() {
        if old == new {
            continue;
        }
        match running.world.replace_species(i, new) {
            Ok(()) => info!("shoal: reloaded species `{}`", new.name()),
            Err(e) => error!(
                "shoal: species `{}` cannot run, kept the last version: {e}",
                new.name()
            ),
        }
    }
    running.scene = scene.clone();
    running.names = Names::of(&running.world);
    running.sizes.clear();
    running.generation += 1;
}
