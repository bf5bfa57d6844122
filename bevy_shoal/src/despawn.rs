//! The game owns the fish entities: despawning one, or removing its [`Fish`], takes its
//! fish out of the water for good, as [`crate::ShoalCommands::despawn_fish`] does.

use bevy_ecs::lifecycle::Remove;
use bevy_ecs::observer::On;
use bevy_ecs::system::{Query, ResMut};

use crate::components::Fish;
use crate::shoal::Shoal;

/// Retires the fish of an entity that lost its [`Fish`] (despawned or not), unless the
/// plugin had already let the entity go itself: an eaten fish's, whose fish respawns by
/// its species' rules.
pub(crate) fn retire_removed(
    remove: On<Remove, Fish>,
    fish: Query<&Fish>,
    mut shoal: ResMut<Shoal>,
) {
    // The component is still there while its removal is observed.
    let Ok(&Fish { id }) = fish.get(remove.entity) else {
        return;
    };
    let Some(running) = shoal.running.as_mut() else {
        return;
    };
    let id = id as usize;
    if running.entities.get(id) == Some(&remove.entity) {
        running.retire(id);
    }
}
