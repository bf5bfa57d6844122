//! Fish as plain data. Each fish's whole state is one [`Fish`] record; the records are
//! kept in the spatial grid's cell order (re-sorted every step, living fish first), so
//! a step reads and writes them in order, and a fish's neighbours are its neighbours in
//! memory. A fish's *id* never changes: [`FishStore::get`] finds its record.

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;

use shoal_schema::species::{MAX_HISTORY_STATES, MAX_STATE_DEPTH};

use crate::body::gait::Bout;
use crate::mind::motivation::MAX_MOTIVATIONS;

/// "No fish": an unused target or a missing neighbour.
pub const NO_FISH: u32 = u32::MAX;

/// "No transition fired this step."
pub(crate) const NO_TRANSITION: u16 = u16::MAX;

/// One fish's state. Laid out in declaration order, with what the index reads of every
/// fish each step (id to velocity) together at the front: one or two cache lines of
/// each fish read for it, not three.
#[derive(Debug, Clone, PartialEq)]
#[repr(C)]
pub struct Fish {
    /// Its id: its index in spawn order, for the whole run.
    pub id: u32,
    /// Index of its species in the scene's population.
    pub species: u16,
    /// Active state.
    pub state: u16,
    /// Whether the fish is in the water (an eaten fish waits, dead, to respawn).
    pub alive: bool,
    /// Bitmask of sensed slots that had something in view last step.
    pub seen: u8,
    /// Visible kin last step: how schooled it is, for hunters' target choice.
    pub crowd: u16,
    /// Position.
    pub pos: Vec3,
    /// Velocity.
    pub vel: Vec3,
    /// Banked up vector.
    pub up: Vec3,
    /// Wander vector (Reynolds' wander).
    pub wander: Vec3,
    /// Seconds in the active state.
    pub time_in_state: f32,
    /// Seconds in each active ancestor of the active state, by the ancestor's depth
    /// (index 0 is the outermost), for `time_in(NAME)`.
    pub clocks: [f32; MAX_STATE_DEPTH - 1],
    /// Per history parent of its species (`history = true`, by its slot): the child that
    /// was active when the fish last left it, as its place among the parent's children
    /// plus one (0 before the fish ever has): a byte each keeps the record small.
    pub history: [u8; MAX_HISTORY_STATES],
    /// The events the fish receives this step, as scene-wide bits: what it emitted
    /// or suffered in the last step and what others emitted to it.
    pub inbox: u32,
    /// Swim wave phase.
    pub phase: f32,
    /// Seconds until respawn, for dead fish.
    pub respawn_in: f32,
    /// Current hunt target (a fish id), or [`NO_FISH`].
    pub target: u32,
    /// Per motivation, in the species' declaration order, its *stock*: what the model
    /// keeps from one step to the next (the food in the gut for hunger, whose value
    /// follows from it; the value itself for fear). [`crate::World::motivation`] gives
    /// the values.
    pub motivation_stock: [f32; MAX_MOTIVATIONS],
    /// Its random stream.
    pub rng: Xoshiro128PlusPlus,
    /// Where it is in its bout, for a burst-and-coast gait; for a zone-model school
    /// without one, its heading decision held until the next (untouched otherwise).
    pub bout: Bout,
}

/// Where a fish last heard the events it heeds from: the nearest fish that emitted one to
/// it (or the place a kin was caught), in the last step it heard any. Kept beside the
/// fish records, by id, and only for scenes whose species heed an event's origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Heard {
    /// Where the event came from.
    pub from: Vec3,
    /// The events heard from there in that step, as scene-wide bits (0: none yet).
    pub events: u32,
    /// The step they were heard in.
    pub step: u64,
}

impl Heard {
    /// Takes event `bit` from `from` heard by a fish at `at` in step `step`: the first of a
    /// step replaces what was kept, a nearer origin in the same step wins.
    pub(crate) fn hear(&mut self, from: Vec3, at: Vec3, bit: u32, step: u64) {
        if self.events == 0 || self.step != step {
            *self = Self {
                from,
                events: bit,
                step,
            };
        } else {
            if from.distance_squared(at) < self.from.distance_squared(at) {
                self.from = from;
            }
            self.events |= bit;
        }
    }
}

/// What one step did to a fish, gathered by its job after the parallel pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Outcome {
    /// Index of the transition that fired, or [`NO_TRANSITION`].
    pub transition: u16,
    /// The state it was in before.
    pub from: u16,
    /// Slots newly in view.
    pub sighted: u8,
    /// The prey it caught, or [`NO_FISH`].
    pub eat: u32,
    /// The food item it reached, or [`NO_FISH`].
    pub eat_food: u32,
    /// The events it emitted, as scene-wide bits.
    pub emitted: u32,
}

impl Outcome {
    pub(crate) const NONE: Self = Self {
        transition: NO_TRANSITION,
        from: 0,
        sighted: 0,
        eat: NO_FISH,
        eat_food: NO_FISH,
        emitted: 0,
    };

    /// Whether the fish did anything a tally records beyond its time in its state: ate,
    /// emitted, changed state, or (when events are recorded) sighted something new.
    #[inline]
    #[expect(
        clippy::needless_bitwise_bool,
        reason = "four cheap tests taken at once: one branch, which rarely goes the other way"
    )]
    pub(crate) fn eventful(&self, record_events: bool) -> bool {
        // Neither eaten is `NO_FISH`'s all ones exactly when both are.
        ((self.eat & self.eat_food) != NO_FISH)
            | (self.transition != NO_TRANSITION)
            | (self.emitted != 0)
            | (record_events & (self.sighted != 0))
    }

    /// Nothing happened to fish `f` (a host-moved body's step).
    pub(crate) fn unchanged(f: &Fish) -> Self {
        Self {
            from: f.state,
            ..Self::NONE
        }
    }
}

/// Every fish, in storage order, and where each id is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FishStore {
    /// The records in storage order: living fish in cell order, then the dead.
    pub(crate) fish: Vec<Fish>,
    /// The buffer the step's sort gathers into (then swaps with `fish`).
    pub(crate) spare: Vec<Fish>,
    /// Per id: its place in `fish`.
    pub(crate) slot_of: Vec<u32>,
    /// Per place in `fish`: its grid cell, found as the last step moved it. Emptied when
    /// fish are changed from outside a step, so the next step finds them all again.
    pub(crate) cells: Vec<u32>,
    /// The cells the step being taken writes.
    pub(crate) next_cells: Vec<u32>,
}

impl FishStore {
    /// How many fish (alive or dead); ids are `0..len()`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.fish.len()
    }

    /// Whether there are no fish at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.fish.is_empty()
    }

    /// The fish with id `id`.
    ///
    /// # Panics
    /// `id` is not below [`FishStore::len`].
    #[must_use]
    pub fn get(&self, id: usize) -> &Fish {
        &self.fish[self.slot_of[id] as usize]
    }

    /// The fish with id `id`, to change. Changes take effect from the next step.
    ///
    /// # Panics
    /// `id` is not below [`FishStore::len`].
    #[must_use]
    pub fn get_mut(&mut self, id: usize) -> &mut Fish {
        self.cells.clear();
        &mut self.fish[self.slot_of[id] as usize]
    }

    /// The fish with id `id`, for a change that keeps it where it is (and as alive as
    /// it is), or whose cell the caller sets itself: unlike [`FishStore::get_mut`], the
    /// next step does not look up every fish's cell again.
    pub(crate) fn get_mut_in_place(&mut self, id: usize) -> &mut Fish {
        &mut self.fish[self.slot_of[id] as usize]
    }

    /// Sets the grid cell of fish `id` after a change of place or life.
    pub(crate) fn set_cell(&mut self, id: usize, cell: u32) {
        let slot = self.slot_of[id] as usize;
        if let Some(c) = self.cells.get_mut(slot) {
            *c = cell;
        }
    }

    /// Where fish `id`'s record is in [`FishStore::records`].
    #[must_use]
    pub fn slot(&self, id: usize) -> usize {
        self.slot_of[id] as usize
    }

    /// Every record, in storage order (not id order: see [`Fish::id`]), to read all fish
    /// in sequence or in parallel.
    #[must_use]
    pub fn records(&self) -> &[Fish] {
        &self.fish
    }

    /// Every fish, in storage order (not id order: see [`Fish::id`]).
    #[must_use]
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &Fish> {
        self.fish.iter()
    }

    /// Position of fish `id`.
    #[must_use]
    pub fn pos(&self, id: usize) -> Vec3 {
        self.get(id).pos
    }

    /// Velocity of fish `id`.
    #[must_use]
    pub fn vel(&self, id: usize) -> Vec3 {
        self.get(id).vel
    }

    /// Whether fish `id` is in the water.
    #[must_use]
    pub fn alive(&self, id: usize) -> bool {
        self.get(id).alive
    }

    /// Species index of fish `id`.
    #[must_use]
    pub fn species(&self, id: usize) -> usize {
        usize::from(self.get(id).species)
    }

    /// Active state of fish `id`.
    #[must_use]
    pub fn state(&self, id: usize) -> usize {
        usize::from(self.get(id).state)
    }

    /// Adds a fish at the end; its id must be `len()`.
    pub(crate) fn push(&mut self, fish: Fish) {
        debug_assert_eq!(fish.id as usize, self.fish.len());
        #[expect(clippy::cast_possible_truncation, reason = "fish counts fit in u32")]
        self.slot_of.push(self.fish.len() as u32);
        self.fish.push(fish);
        self.cells.clear();
    }

    /// Bytes held per fish, counting capacity.
    #[must_use]
    pub fn bytes(&self) -> usize {
        (self.fish.capacity() + self.spare.capacity()) * std::mem::size_of::<Fish>()
            + (self.slot_of.capacity() + self.cells.capacity() + self.next_cells.capacity()) * 4
    }
}
