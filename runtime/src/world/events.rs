//! The event log: state changes, sightings, kills, events emitted and heard, and births,
//! read by the CLI and editor.

use serde::Serialize;

/// Something that happened during one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// A fish changed state through a transition.
    StateChanged {
        /// The fish.
        fish: u32,
        /// State left.
        from: u16,
        /// State entered.
        to: u16,
        /// Index of the `[[transitions]]` entry that fired.
        transition: u16,
    },
    /// A fish first saw something with one of its sensed tags.
    Sighted {
        /// The fish.
        fish: u32,
        /// The slot of `perception.sees`.
        slot: u8,
    },
    /// A fish ate another.
    Ate {
        /// The eater.
        predator: u32,
        /// The eaten.
        prey: u32,
    },
    /// A fish ate an item of food.
    AteFood {
        /// The fish.
        fish: u32,
        /// Where the item was.
        at: [f32; 3],
    },
    /// A fish emitted events (its actions' `emit`), heard next step by those in range.
    Emitted {
        /// The fish.
        fish: u32,
        /// The events, as bits of [`crate::World::event_names`] (bit `i` is name `i`).
        events: u32,
    },
    /// A fish heard an event, emitted in the step before (or, for `kin_eaten`, the
    /// catch of a fish of its species in this one).
    Heard {
        /// The hearer.
        fish: u32,
        /// The fish the event came from (the eaten one, for `kin_eaten`).
        emitter: u32,
        /// The event, as one bit of [`crate::World::event_names`].
        events: u32,
    },
    /// An eaten fish came back.
    Respawned {
        /// The fish.
        fish: u32,
    },
}
