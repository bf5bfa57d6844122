//! Fish as plain data, structure of arrays: one vector per field, indexed by fish.

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;

/// "No fish": an unused target or a missing neighbour.
pub const NO_FISH: u32 = u32::MAX;

/// Every fish's state. A fish's index is its identity for the whole run: an eaten fish
/// keeps its slot (dead) until it respawns there.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FishStore {
    /// Whether the fish is in the water.
    pub alive: Vec<bool>,
    /// Index of its species in the scene's population.
    pub species: Vec<u16>,
    /// Position.
    pub pos: Vec<Vec3>,
    /// Velocity.
    pub vel: Vec<Vec3>,
    /// Banked up vector.
    pub up: Vec<Vec3>,
    /// Wander vector (Reynolds' wander).
    pub wander: Vec<Vec3>,
    /// Active state.
    pub state: Vec<u16>,
    /// Seconds in the active state.
    pub time_in_state: Vec<f32>,
    /// Motivation values, `stride` per fish.
    pub motivation: Vec<f32>,
    /// Motivation internal state (food for hunger), `stride` per fish.
    pub food: Vec<f32>,
    /// Current hunt target.
    pub target: Vec<u32>,
    /// Visible kin last step: how schooled it is, for hunters' target choice.
    pub crowd: Vec<u16>,
    /// Bitmask of sensed slots that had something in view last step.
    pub seen: Vec<u8>,
    /// Swim wave phase.
    pub phase: Vec<f32>,
    /// Seconds until respawn, for dead fish.
    pub respawn_in: Vec<f32>,
    /// Per-fish random stream.
    pub rng: Vec<Xoshiro128PlusPlus>,
    /// Motivations per fish in `motivation` and `food`.
    pub stride: usize,
}

impl FishStore {
    /// How many slots (alive or dead).
    #[must_use]
    pub fn len(&self) -> usize {
        self.alive.len()
    }

    /// Whether there are no fish at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.alive.is_empty()
    }

    /// Bytes held per fish slot, counting capacity.
    #[must_use]
    pub fn bytes(&self) -> usize {
        let n = |v: usize, size: usize| v * size;
        n(self.alive.capacity(), 1)
            + n(self.species.capacity(), 2)
            + n(
                self.pos.capacity()
                    + self.vel.capacity()
                    + self.up.capacity()
                    + self.wander.capacity(),
                12,
            )
            + n(self.state.capacity(), 2)
            + n(self.time_in_state.capacity(), 4)
            + n(self.motivation.capacity() + self.food.capacity(), 4)
            + n(self.target.capacity(), 4)
            + n(self.crowd.capacity(), 2)
            + n(self.seen.capacity(), 1)
            + n(self.phase.capacity() + self.respawn_in.capacity(), 4)
            + n(
                self.rng.capacity(),
                std::mem::size_of::<Xoshiro128PlusPlus>(),
            )
    }
}
