//! The mind (docs/model.md, "Motivations" and "Behaviour selection"): motivations and
//! the state machine that selects behaviours. Above perception (it reads what the fish
//! sensed), below the body and the world.

pub mod guard;
pub mod machine;
pub mod motivation;
