//! The mind (MODEL.md §7): motivations and the state machine that selects behaviours.

pub mod guard;
pub mod machine;
pub mod motivation;
