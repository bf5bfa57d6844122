//! What a fish shows the others: the part of its record a neighbour scan reads, stored
//! in the grid beside its position.

use glam::Vec3;

/// What a neighbour scan reads of each fish beside its position.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Appearance {
    /// Velocity last step.
    pub vel: Vec3,
    /// Its *kind*, `species · 2 + hunting`: who it is and whether it is hunting, the two
    /// things an observer's tables are indexed by (see [`Appearance::kind_of`]).
    pub kind: u16,
    /// Visible kin last step: how schooled it is, for hunters' target choice.
    pub crowd: u16,
    /// Its body radius: its own, where it was drawn as an individual, so that a
    /// neighbour feels and catches it at its own size rather than its species'.
    pub radius: f32,
}

impl Appearance {
    /// The kind of a fish of species `species`, hunting or not.
    #[must_use]
    pub fn kind_of(species: u16, hunting: bool) -> u16 {
        species * 2 + u16::from(hunting)
    }

    /// Whether a fish of `kind` is hunting.
    #[must_use]
    pub fn hunting(kind: u16) -> bool {
        kind & 1 == 1
    }

    /// The species of a fish of `kind`.
    #[must_use]
    pub fn species(kind: u16) -> usize {
        usize::from(kind / 2)
    }
}
