//! What one fish makes of another, resolved once per world: per observing species and
//! neighbour *kind* (its species, and whether it is in a hunting state), the slots it
//! fills and the sums the observer makes of them. The neighbour scan then reads one small
//! record per neighbour instead of following the species plans. (Where two fish touch is
//! not a kind's: each fish's radius is its own, an individual's drawn.)

use super::plan::SpeciesPlan;
use crate::perception::senses::{MAX_SLOTS, Sums};

/// What a fish of one species makes of a neighbour of one kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindView {
    /// The observer's slots the neighbour fills.
    pub mask: u8,
    /// The slots in which it is prey the observer may catch (none for a host-moved body
    /// that is not `edible`).
    pub prey: u8,
    /// The one slot it fills, when it fills exactly one (most do: kin, or a threat), or
    /// [`KindView::SEVERAL`].
    pub slot: u8,
    /// The sums the observer reads of that one slot.
    pub sums: Sums,
    /// −∞ for a kind in a slot, +∞ for a kind of no interest: the least cosine of half
    /// the field of view the scan tests with, so that one test, `ahead < max(this, the
    /// fish's own cosine) · d`, leaves out both those out of view and those.
    pub cos_fov_floor: f32,
}

impl KindView {
    /// [`KindView::slot`] of a neighbour in no slot or in more than one.
    pub const SEVERAL: u8 = u8::MAX;

    fn new(mask: u8, prey: u8, sums: [Sums; MAX_SLOTS]) -> Self {
        #[expect(clippy::cast_possible_truncation, reason = "a bit of a u8")]
        let slot = if mask.is_power_of_two() {
            mask.trailing_zeros() as u8
        } else {
            Self::SEVERAL
        };
        Self {
            mask,
            prey,
            slot,
            sums: sums.get(usize::from(slot)).copied().unwrap_or(Sums::NONE),
            cos_fov_floor: if mask == 0 {
                f32::INFINITY
            } else {
                f32::NEG_INFINITY
            },
        }
    }
}

/// Flat per-(observer species, neighbour kind) records.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Kinds {
    /// Number of kinds: two per species.
    count: usize,
    /// `views[a * count + k]`: what species `a` makes of a fish of kind `k`.
    views: Vec<KindView>,
    /// Per observer species, whether its scan can do without the prey, nearest and
    /// several-slot tests (see [`Kinds::plain`]).
    plain: Vec<bool>,
}

impl Kinds {
    /// Resolves the records for a scene's species.
    #[must_use]
    pub fn new(plans: &[SpeciesPlan]) -> Self {
        let count = plans.len() * 2;
        let mut views = Vec::with_capacity(plans.len() * count);
        for (a, pa) in plans.iter().enumerate() {
            for k in 0..count {
                let b = k / 2;
                let pb = &plans[b];
                let mask = pa.slots_for(a, pb, b);
                let prey = if pb.species.file.body.catchable() {
                    mask & pa.eats_slots
                } else {
                    0
                };
                views.push(KindView::new(mask, prey, pa.slot_sums));
            }
        }
        let plain = plans
            .iter()
            .zip(views.chunks(count.max(1)))
            .map(|(p, row)| {
                p.eats_slots == 0
                    && !p.reads_nearest
                    && p.zones.is_none()
                    && row.iter().all(|v| v.mask.count_ones() <= 1)
            })
            .collect();
        Self {
            count,
            views,
            plain,
        }
    }

    /// Whether observer species `a` eats none, reads no nearest fish, has no zone model
    /// and sees every kind in at most one slot: the commonest prey species, whose scan
    /// then leaves out the tests of all four.
    #[must_use]
    pub fn plain(&self, a: usize) -> bool {
        self.plain.get(a).copied().unwrap_or(false)
    }

    /// The row of observer species `a`, indexed by kind.
    #[must_use]
    pub fn views(&self, a: usize) -> &[KindView] {
        &self.views[a * self.count..(a + 1) * self.count]
    }
}
