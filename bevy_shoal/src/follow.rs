//! Builds the world when the scene asset loads, and follows it when it is saved again:
//! a changed species is swapped into the running world (fish keep their places and,
//! where it still exists, their states); a changed scene builds the world afresh.

use bevy_asset::{AssetEvent, AssetServer, Assets};
use bevy_ecs::entity::Entity;
use bevy_ecs::message::MessageReader;
use bevy_ecs::query::With;
use bevy_ecs::system::{Commands, Query, Res, ResMut};
use bevy_log::{error, info};
use bevy_time::{Fixed, Time};
use shoal_runtime::World;
use shoal_schema::Scene;

use crate::assets::ShoalScene;
use crate::components::{DrivenFish, Fish};
use crate::shoal::{Names, Running, Shoal};

/// Asks the asset server for the scene (at startup).
pub(crate) fn request_scene(mut shoal: ResMut<Shoal>, server: Res<AssetServer>) {
    if shoal.handle.is_none() {
        let path = shoal.path.clone();
        shoal.handle = Some(server.load(path));
    }
}

/// Builds or updates the world from the scene asset's load and reload events.
pub(crate) fn follow_scene(
    mut shoal: ResMut<Shoal>,
    scenes: Res<Assets<ShoalScene>>,
    mut loads: MessageReader<AssetEvent<ShoalScene>>,
    mut time: ResMut<Time<Fixed>>,
    mut commands: Commands,
    mirrored: Query<Entity, With<Fish>>,
    bodies: Query<Entity, With<DrivenFish>>,
) {
    let Some(handle) = shoal.handle.clone() else {
        return;
    };
    let changed = loads.read().any(|e| match e {
        AssetEvent::LoadedWithDependencies { id } | AssetEvent::Modified { id } => {
            *id == handle.id()
        }
        _ => false,
    });
    let Some(ShoalScene(scene)) = changed.then(|| scenes.get(&handle)).flatten() else {
        return;
    };
    let rebuild = match &mut shoal.running {
        Some(running) if running.scene == *scene => false,
        Some(running) if running.scene.file == scene.file => {
            reload_species(running, scene);
            false
        }
        _ => true,
    };
    if !rebuild {
        return;
    }
    let world = match World::from_scene(scene) {
        Ok(world) => world,
        Err(e) => {
            error!("scene `{}` cannot run: {e}", shoal.path);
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
    shoal.running = Some(Running {
        names: Names::of(&world),
        entities: Vec::new(),
        departed: Vec::new(),
        staged: Vec::new(),
        told_recomputed: std::collections::HashSet::new(),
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
}
