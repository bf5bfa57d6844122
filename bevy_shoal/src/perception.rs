//! What a fish sees and why it does what it does: the [`Perception`] of the fish entity
//! marked [`WatchPerception`], and each fish's last transition with the guard that fired
//! (the text the editor's Why panel shows).

use std::sync::Arc;

use bevy_ecs::component::Component;
use bevy_ecs::entity::Entity;
use bevy_ecs::query::With;
use bevy_ecs::system::{Commands, Local, Query, ResMut};
use bevy_log::warn;
use shoal_runtime::Event;
use shoal_runtime::world::why::{self, Exit};

use crate::components::{Fish, WatchPerception};
use crate::shoal::{Running, Shoal};

/// What the watched fish perceived in the last step, and how its guards read it.
#[derive(Component, Debug, Clone, PartialEq)]
pub struct Perception {
    /// The world's step count after the step it describes.
    pub step: u64,
    /// The state whose transitions it tried.
    pub state: Arc<str>,
    /// Per tag of its species' `perception.sees`, in that order: what it saw.
    pub sensed: Vec<Sensed>,
    /// Its motivations, in declaration order, as its guards read them.
    pub motivations: Vec<(String, f32)>,
    /// Its state's transitions in the order tried, each guard explained part by part;
    /// the first that holds (with its event) is the one that fired.
    pub exits: Vec<Exit>,
}

/// What a fish saw of one sensed tag.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensed {
    /// The tag (`predator`, `kin`, `food`…).
    pub tag: String,
    /// How many it had in view.
    pub in_view: f32,
    /// The distance to the nearest in view, metres (infinite for none).
    pub nearest: f32,
}

impl Perception {
    /// What it saw of `tag`, if its species senses it.
    #[must_use]
    pub fn sensed(&self, tag: &str) -> Option<&Sensed> {
        self.sensed.iter().find(|s| s.tag == tag)
    }

    /// The distance to the nearest `tag` in view (the nearest threat is
    /// `nearest("predator")`), if it saw one.
    #[must_use]
    pub fn nearest(&self, tag: &str) -> Option<f32> {
        self.sensed(tag)
            .map(|s| s.nearest)
            .filter(|d| d.is_finite())
    }

    /// The exits explained, one block each, as the editor's Why panel shows them.
    #[must_use]
    pub fn why(&self) -> String {
        let blocks: Vec<String> = self.exits.iter().map(Exit::text).collect();
        blocks.join("\n")
    }
}

/// A fish's last transition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LastTransition {
    /// The state it left.
    pub from: Arc<str>,
    /// The state it entered.
    pub to: Arc<str>,
    /// The guard that fired, as written (`when`).
    pub guard: Arc<str>,
    /// Index of the `[[transitions]]` entry in its species' file.
    pub transition: usize,
    /// The world's step count after the step it was taken in.
    pub step: u64,
}

/// Per fish id, its last transition: (from, to, `[[transitions]]` index, step).
pub(crate) type Transitions = Vec<Option<(u16, u16, u16, u64)>>;

/// Records the last step's transitions, fish by fish.
pub(crate) fn record_transitions(running: &mut Running) {
    let step = running.world.steps();
    for event in running.world.events() {
        if let Event::StateChanged {
            fish,
            from,
            to,
            transition,
        } = *event
        {
            let id = fish as usize;
            if running.transitions.len() <= id {
                running.transitions.resize(id + 1, None);
            }
            running.transitions[id] = Some((from, to, transition, step));
        }
    }
}

impl Running {
    /// Fish `id`'s last transition, if it took one.
    pub(crate) fn last_transition(&self, id: usize) -> Option<LastTransition> {
        let (from, to, transition, step) = (*self.transitions.get(id)?)?;
        let species = self.world.fish.species(id);
        let states = &self.names.states[species];
        Some(LastTransition {
            from: states.get(usize::from(from))?.clone(),
            to: states.get(usize::from(to))?.clone(),
            guard: self.names.guards[species]
                .get(usize::from(transition))?
                .clone(),
            transition: usize::from(transition),
            step,
        })
    }
}

/// Before the step: asks the world to record what the watched fish's guards read.
pub(crate) fn watch(
    mut shoal: ResMut<Shoal>,
    watched: Query<&Fish, With<WatchPerception>>,
    mut told: Local<bool>,
) {
    let Some(running) = shoal.running.as_mut() else {
        return;
    };
    let mut marked = watched.iter();
    let first = marked.next().map(|f| f.id as usize);
    if marked.next().is_some() && !std::mem::replace(&mut *told, true) {
        warn!(
            "shoal: several fish entities carry `WatchPerception`; the runtime explains one \
             fish at a time, so only fish {first:?} is watched (said once)"
        );
    }
    if running.watched != first {
        running.world.set_probe(first);
        running.watched = first;
    }
}

/// After the step: writes the watched fish's [`Perception`].
pub(crate) fn write_perception(
    shoal: bevy_ecs::system::Res<Shoal>,
    watched: Query<(Entity, &Fish), With<WatchPerception>>,
    mut commands: Commands,
) {
    let Some(running) = shoal.running.as_ref() else {
        return;
    };
    let world = &running.world;
    let Some(probe) = world.probed() else {
        return;
    };
    let Some((entity, _)) = watched.iter().find(|(_, f)| f.id == probe.fish) else {
        return;
    };
    let species = world.fish.species(probe.fish as usize);
    let file = &world.plan(species).species.file;
    let sensed = file
        .perception
        .sees
        .iter()
        .zip(probe.visible.iter().zip(&probe.nearest))
        .map(|(tag, (&in_view, &nearest))| Sensed {
            tag: tag.clone(),
            in_view,
            nearest,
        })
        .collect();
    let motivations = file
        .motivations
        .keys()
        .cloned()
        .zip(probe.motivations)
        .collect();
    commands.entity(entity).insert(Perception {
        step: probe.step,
        state: running.names.states[species][usize::from(probe.state)].clone(),
        sensed,
        motivations,
        exits: why::exits(world, probe),
    });
}
