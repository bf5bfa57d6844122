//! What one fish makes of another, resolved once per world: per observing species and
//! neighbour *kind* (its species, and whether it is in a hunting state), the slots it
//! fills and the distance at which the two touch. The neighbour scan then reads two small
//! flat tables instead of following the species plans.

use super::plan::SpeciesPlan;
use crate::body::steering::PERSONAL_SPACE;
use crate::perception::Appearance;

/// Flat per-(observer species, neighbour kind) tables.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Kinds {
    /// Number of kinds: two per species.
    count: usize,
    /// `masks[a * count + k]`: the slots of species `a` that a fish of kind `k` fills.
    masks: Vec<u8>,
    /// `touch[a * count + k]`: the distance under which they feel each other.
    touch: Vec<f32>,
    /// `prey[a * count + k]`: the slots of species `a` in which a fish of kind `k` is
    /// prey it may catch (none for a host-moved body that is not `edible`).
    prey: Vec<u8>,
}

impl Kinds {
    /// Resolves the tables for a scene's species.
    #[must_use]
    pub fn new(plans: &[SpeciesPlan]) -> Self {
        let count = plans.len() * 2;
        let mut masks = vec![0; plans.len() * count];
        let mut touch = vec![0.0; plans.len() * count];
        let mut prey = vec![0; plans.len() * count];
        for (a, pa) in plans.iter().enumerate() {
            for k in 0..count {
                let b = k / 2;
                let pb = &plans[b];
                masks[a * count + k] = pa.slots_for(a, pb, b);
                if pb.species.file.body.catchable() {
                    prey[a * count + k] = masks[a * count + k] & pa.eats_slots;
                }
                touch[a * count + k] =
                    pa.species.file.body.radius + pb.species.file.body.radius + PERSONAL_SPACE;
            }
        }
        Self {
            count,
            masks,
            touch,
            prey,
        }
    }

    /// The kind of a fish of `species` in `state`.
    #[must_use]
    pub fn of(plans: &[SpeciesPlan], species: u16, state: u16) -> u16 {
        let hunting = plans[usize::from(species)].hunting_states[usize::from(state)];
        Appearance::kind_of(species, hunting)
    }

    /// The row of slot masks of observer species `a`, indexed by kind.
    #[must_use]
    pub fn masks(&self, a: usize) -> &[u8] {
        &self.masks[a * self.count..(a + 1) * self.count]
    }

    /// The row of prey slots of observer species `a`, indexed by kind.
    #[must_use]
    pub fn prey(&self, a: usize) -> &[u8] {
        &self.prey[a * self.count..(a + 1) * self.count]
    }

    /// The row of touch distances of observer species `a`, indexed by kind.
    #[must_use]
    pub fn touch(&self, a: usize) -> &[f32] {
        &self.touch[a * self.count..(a + 1) * self.count]
    }
}
