//! A probe on one fish: what its guards read when it chose its transition in the last
//! step, exactly as the pass saw it, for tools that explain why a transition fired or did
//! not (the editor's "why (not)").

use shoal_schema::expr::GuardInputs;
use shoal_schema::species::MAX_STATE_DEPTH;

use super::plan::{in_chain, time_in_chain};
use crate::mind::motivation::MAX_MOTIVATIONS;
use crate::perception::senses::MAX_SLOTS;

/// What one fish's guards read in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// The step it was taken in (the world's step count after it).
    pub step: u64,
    /// The fish.
    pub fish: u32,
    /// The leaf state it was in when its transitions were tried.
    pub state: u16,
    /// That state and its ancestors, innermost first, padded with `u16::MAX`.
    pub chain: [u16; MAX_STATE_DEPTH],
    /// This step's motivation values, in declaration order.
    pub motivations: [f32; MAX_MOTIVATIONS],
    /// Per sensed slot: how many were in view.
    pub visible: [f32; MAX_SLOTS],
    /// Per sensed slot: distance to the nearest in view.
    pub nearest: [f32; MAX_SLOTS],
    /// Seconds in its state.
    pub time_in_state: f32,
    /// Its ancestors' clocks, by depth.
    pub clocks: [f32; MAX_STATE_DEPTH - 1],
    /// Its speed.
    pub speed: f32,
    /// Its body length.
    pub size: f32,
    /// Per event of its species: the distance to where it last came from (infinity when
    /// it never has, or the species does not heed it).
    pub heard: [f32; 32],
    /// The events it had received.
    pub inbox: u32,
}

impl GuardInputs for Probe {
    fn motivation(&self, index: usize) -> f32 {
        self.motivations.get(index).copied().unwrap_or(0.0)
    }
    fn visible(&self, slot: usize) -> f32 {
        self.visible.get(slot).copied().unwrap_or(0.0)
    }
    fn nearest(&self, slot: usize) -> f32 {
        self.nearest.get(slot).copied().unwrap_or(f32::INFINITY)
    }
    fn time_in_state(&self) -> f32 {
        self.time_in_state
    }
    fn speed(&self) -> f32 {
        self.speed
    }
    fn size(&self) -> f32 {
        self.size
    }
    fn heard(&self, event: usize) -> f32 {
        self.heard.get(event).copied().unwrap_or(f32::INFINITY)
    }
    fn in_state(&self, state: usize) -> bool {
        in_chain(self.chain, state)
    }
    fn time_in(&self, state: usize) -> f32 {
        time_in_chain(self.chain, self.clocks, self.time_in_state, state)
    }
}
