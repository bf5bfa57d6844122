//! What one fish senses in one step: per sensed tag, counts, nearest, sums for schooling,
//! threat vectors and fear terms, gathered in a single pass over its grid neighbours.

use std::borrow::Cow;

use glam::Vec3;

use super::prey::score_prey;
use super::zones::ZoneSense;

/// Most tags one species may pay attention to (bits of a `u8` mask).
pub const MAX_SLOTS: usize = 8;

/// The slots of `sees` that `tags` name, as a bitmask.
#[must_use]
pub fn mask(sees: &[String], tags: &[String]) -> u8 {
    tags.iter()
        .filter_map(|t| sees.iter().position(|s| s == t))
        .fold(0, |m, i| m | (1 << i))
}

/// Which groups of a slot's sums something of a species reads: the scan makes those only,
/// and leaves the others as [`SlotSense::EMPTY`] has them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Sums(u8);

/// The fraction of its schooling spacing within which a mate crowds a fish in full.
pub const FULL_CROWDING: f32 = 0.8;

/// How much a mate `distance` away crowds a fish of schooling `spacing`: nothing at the
/// spacing, rising linearly to all at [`FULL_CROWDING`] of it. A mate that crowded in
/// full the moment it came inside the spacing switched separation on and off at the
/// step's own rhythm, so a finer step made another school.
#[must_use]
#[inline]
pub fn crowding_weight(distance: f32, spacing: f32) -> f32 {
    ((1.0 - distance / spacing) / (1.0 - FULL_CROWDING)).clamp(0.0, 1.0)
}

/// How strongly separation acts on a fish whose crowding sum has length `crowding`: in
/// full once one mate crowds it in full (at [`FULL_CROWDING`] of the `spacing`), less
/// for mates only just inside the spacing, so that it grows continuously.
#[must_use]
#[inline]
pub fn crowded(crowding: f32, spacing: f32) -> f32 {
    (crowding * spacing * FULL_CROWDING).min(1.0)
}

impl Sums {
    /// Nothing beyond the count (and the nearest, where read).
    pub const NONE: Self = Self(0);
    /// Positions, velocities and crowding: what schooling reads.
    pub const SCHOOL: Self = Self(1);
    /// The way out: what fleeing reads.
    pub const AWAY: Self = Self(2);
    /// The two fear terms.
    pub const FEAR: Self = Self(4);
    /// Every sum.
    pub const ALL: Self = Self(7);

    /// Both sets.
    #[must_use]
    pub const fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// Whether any of `other` is in the set.
    #[must_use]
    pub const fn has(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }
}

/// Sums over the visible fish carrying one sensed tag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotSense {
    /// How many are visible.
    pub count: u32,
    /// Distance to the nearest.
    pub nearest: f32,
    /// Index of the nearest.
    pub nearest_index: u32,
    /// Σ positions.
    pub sum_pos: Vec3,
    /// Σ velocities.
    pub sum_vel: Vec3,
    /// Σ w(d)·(p − pⱼ)/d² over those closer than its state's spacing
    /// ([`Senses::spacing`]), w the [`crowding_weight`].
    pub crowding: Vec3,
    /// Σ (p − pⱼ)/d² over all of them: the way out.
    pub away: Vec3,
    /// Σ 1/d over those not hunting.
    pub inv_d_calm: f32,
    /// Σ 1/d over those hunting.
    pub inv_d_hunting: f32,
}

impl SlotSense {
    /// Nothing seen.
    pub const EMPTY: Self = Self {
        count: 0,
        nearest: f32::INFINITY,
        nearest_index: u32::MAX,
        sum_pos: Vec3::ZERO,
        sum_vel: Vec3::ZERO,
        crowding: Vec3::ZERO,
        away: Vec3::ZERO,
        inv_d_calm: 0.0,
        inv_d_hunting: 0.0,
    };

    /// Adds one neighbour in view, making the `sums` something reads, and keeping the
    /// nearest where the species reads it (`NEAREST` and `me.nearest`).
    #[inline]
    fn add<const NEAREST: bool>(&mut self, n: &Neighbour, me: &Observer, sums: Sums) {
        let inv_d = n.inv_distance;
        self.count += 1;
        if NEAREST && me.nearest {
            let nearer = n.distance < self.nearest;
            self.nearest = if nearer { n.distance } else { self.nearest };
            self.nearest_index = if nearer { n.index } else { self.nearest_index };
        }
        // Which sums a slot makes is the same for every neighbour: these branches predict.
        let push = -n.offset * (inv_d * inv_d);
        if sums.has(Sums::SCHOOL) {
            // Weighted in rather than branched on: whether a mate is close is a coin toss
            // per neighbour, and a mispredicted branch costs more than the arithmetic.
            let close = crowding_weight(n.distance, me.spacing);
            self.sum_pos += me.pos + n.offset;
            self.sum_vel += n.velocity;
            self.crowding += push * close;
        }
        // A threat's sums: one test leaves them out for a mate.
        if sums.has(Sums::AWAY.with(Sums::FEAR)) {
            if sums.has(Sums::AWAY) {
                self.away += push;
            }
            if sums.has(Sums::FEAR) {
                let hunting = f32::from(u8::from(n.hunting));
                self.inv_d_hunting += inv_d * hunting;
                self.inv_d_calm += inv_d * (1.0 - hunting);
            }
        }
    }
}

/// Everything one fish perceived this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Senses {
    /// One entry per tag of `perception.sees`.
    pub slots: [SlotSense; MAX_SLOTS],
    /// Personal-space push away from fish about to touch (seen or not: lateral line).
    pub touching: Vec3,
    /// Best-scoring prey, if any.
    pub best_prey: u32,
    /// Its score.
    pub best_score: f32,
    /// Score of the current target, if it is still in view.
    pub target_score: Option<f32>,
    /// Mates by zone, for a species whose school uses the zone model.
    pub zones: ZoneSense,
    /// The nearest food item in view, `(index, position)`, for a species that senses
    /// food.
    pub food: Option<(u32, Vec3)>,
    /// The schooling spacing it weighed crowding by: its state's (a school steers by the
    /// same one).
    pub spacing: f32,
}

impl Default for Senses {
    fn default() -> Self {
        Self {
            slots: [SlotSense::EMPTY; MAX_SLOTS],
            touching: Vec3::ZERO,
            best_prey: u32::MAX,
            best_score: f32::INFINITY,
            target_score: None,
            zones: ZoneSense::EMPTY,
            food: None,
            spacing: 1.0,
        }
    }
}

/// What [`Senses::see`] needs of the fish that sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer {
    /// Where it is.
    pub pos: Vec3,
    /// Its schooling spacing: closer mates crowd it.
    pub spacing: f32,
    /// Whether its species reads the nearest fish of a tag at all (evade, mob,
    /// `nearest(tag)`); when not, the nearest is not kept, which saves a branch that goes
    /// either way from one neighbour to the next.
    pub nearest: bool,
    /// Per slot, the sums its species reads of it.
    pub sums: [Sums; MAX_SLOTS],
}

/// One neighbour as the pass sees it.
#[derive(Debug, Clone, Copy)]
pub struct Neighbour {
    /// Its index.
    pub index: u32,
    /// Offset from the observer to it.
    pub offset: Vec3,
    /// Its distance.
    pub distance: f32,
    /// 1 / distance.
    pub inv_distance: f32,
    /// Its velocity.
    pub velocity: Vec3,
    /// Whether it is in a hunting state.
    pub hunting: bool,
    /// Its kin count last step (how schooled it is).
    pub crowd: u16,
}

impl Senses {
    /// Forgets everything the next fish will read, for reuse: the first `slots` slots
    /// (its species' own); any beyond keep what an earlier fish saw, unread.
    pub fn reset(&mut self, slots: usize) {
        for s in &mut self.slots[..slots.min(MAX_SLOTS)] {
            *s = SlotSense::EMPTY;
        }
        self.touching = Vec3::ZERO;
        self.best_prey = u32::MAX;
        self.best_score = f32::INFINITY;
        self.target_score = None;
    }

    /// Adds one neighbour in view that fills the one slot `slot`, making the `sums` of
    /// it something reads (`me.sums[slot]`, looked up once per kind by the caller).
    /// With `NEAREST` false, the nearest is not kept whatever `me.nearest` says: the scan
    /// of a species that reads none is built without the test.
    #[inline]
    pub fn see_one<const NEAREST: bool>(
        &mut self,
        n: &Neighbour,
        slot: u8,
        sums: Sums,
        me: &Observer,
    ) {
        self.slots[usize::from(slot) % MAX_SLOTS].add::<NEAREST>(n, me, sums);
    }

    /// Adds one neighbour in view that fills the slots in `mask` (`NEAREST` as for
    /// [`Senses::see_one`]).
    #[inline]
    pub fn see<const NEAREST: bool>(&mut self, n: &Neighbour, mask: u8, me: &Observer) {
        let mut bits = mask;
        while bits != 0 {
            let s = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            self.slots[s].add::<NEAREST>(n, me, me.sums[s]);
        }
    }

    /// Considers a neighbour as prey for a hunter with `bias` towards stragglers.
    pub(crate) fn consider_prey(&mut self, n: &Neighbour, bias: f32, current_target: u32) {
        let score = score_prey(n.distance, n.crowd, bias);
        if score < self.best_score {
            self.best_score = score;
            self.best_prey = n.index;
        }
        if n.index == current_target {
            self.target_score = Some(score);
        }
    }

    /// The sums of the slots in `mask` added up, in one pass (a fish in two slots counts
    /// twice); each total is made as a sum of that field alone would make it (counts
    /// from 0, distances from −0, vectors from zero), so it is the same to the bit. The
    /// nearest is no sum: read it with [`Senses::nearest`].
    #[must_use]
    #[inline]
    pub fn over(&self, mask: u8) -> Cow<'_, SlotSense> {
        if mask.is_power_of_two() {
            // One slot (nearly every behaviour's): its sums as they are, not copied.
            // (Adding them to zero would change nothing: a sum that starts at +0 never
            // becomes −0.)
            return Cow::Borrowed(&self.slots[mask.trailing_zeros() as usize % MAX_SLOTS]);
        }
        Cow::Owned(self.sum_of(mask))
    }

    /// The sums of the several slots in `mask` (out of line: few behaviours read more
    /// than one tag).
    #[inline(never)]
    fn sum_of(&self, mask: u8) -> SlotSense {
        let mut sum = SlotSense {
            inv_d_calm: -0.0,
            inv_d_hunting: -0.0,
            ..SlotSense::EMPTY
        };
        let mut rest = mask;
        while rest != 0 {
            let slot = &self.slots[rest.trailing_zeros() as usize];
            rest &= rest - 1;
            sum.count += slot.count;
            sum.sum_pos += slot.sum_pos;
            sum.sum_vel += slot.sum_vel;
            sum.crowding += slot.crowding;
            sum.away += slot.away;
            sum.inv_d_calm += slot.inv_d_calm;
            sum.inv_d_hunting += slot.inv_d_hunting;
        }
        sum
    }

    /// Nearest `(distance, index)` over the slots in `mask`.
    #[must_use]
    pub fn nearest(&self, mask: u8) -> Option<(f32, u32)> {
        Self::bits(mask)
            .map(|s| (self.slots[s].nearest, self.slots[s].nearest_index))
            .filter(|(_, i)| *i != u32::MAX)
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The set bits of `mask`, lowest first: one step per slot in the mask, not one per
    /// slot there could be.
    fn bits(mask: u8) -> impl Iterator<Item = usize> {
        let mut rest = mask;
        std::iter::from_fn(move || {
            (rest != 0).then(|| {
                let s = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                s
            })
        })
    }

    /// Bitmask of the first `slots` slots with anything visible.
    #[must_use]
    pub(crate) fn seen_mask(&self, slots: usize) -> u8 {
        // Bits set without a branch: whether a slot saw anything goes either way.
        self.slots[..slots.min(MAX_SLOTS)]
            .iter()
            .enumerate()
            .fold(0, |m, (i, s)| m | (u8::from(s.count > 0) << i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ME: Observer = Observer {
        pos: Vec3::ZERO,
        spacing: 1.0,
        nearest: true,
        sums: [Sums::ALL; MAX_SLOTS],
    };

    fn neighbour(index: u32, offset: Vec3, hunting: bool) -> Neighbour {
        Neighbour {
            index,
            offset,
            distance: offset.length(),
            inv_distance: 1.0 / offset.length(),
            velocity: Vec3::X,
            hunting,
            crowd: 0,
        }
    }

    #[test]
    fn slots_accumulate_counts_nearest_and_fear_terms() {
        let mut s = Senses::default();
        s.see::<true>(&neighbour(4, Vec3::new(2.0, 0.0, 0.0), false), 0b01, &ME);
        s.see::<true>(&neighbour(7, Vec3::new(0.0, 0.5, 0.0), true), 0b11, &ME);
        assert_eq!(s.slots[0].count, 2);
        assert_eq!(s.slots[1].count, 1);
        assert_eq!(s.nearest(0b01), Some((0.5, 7)));
        assert!((s.slots[0].inv_d_calm - 0.5).abs() < 1e-6);
        assert!((s.slots[0].inv_d_hunting - 2.0).abs() < 1e-6);
        // Only the close one crowds; both push away.
        assert!(s.slots[0].crowding.y < 0.0 && s.slots[0].crowding.x == 0.0);
        assert!(s.slots[0].away.x < 0.0);
        assert_eq!(s.seen_mask(MAX_SLOTS), 0b11);
    }

    #[test]
    fn sums_over_slots_are_the_sums_of_each_field_to_the_bit() {
        let mut s = Senses::default();
        s.see::<true>(&neighbour(1, Vec3::new(0.3, -0.2, 0.1), false), 0b011, &ME);
        s.see::<true>(&neighbour(2, Vec3::new(-1.5, 0.7, 2.0), true), 0b110, &ME);
        s.see::<true>(&neighbour(3, Vec3::new(0.0, 4.0, -0.5), false), 0b100, &ME);
        for mask in [0b001, 0b011, 0b110, 0b111, 0] {
            let o = s.over(mask);
            let slots = || {
                (0..3)
                    .filter(move |k| mask >> k & 1 == 1)
                    .map(|k| &s.slots[k])
            };
            let f = |g: fn(&SlotSense) -> f32| slots().map(g).sum::<f32>().to_bits();
            let v = |g: fn(&SlotSense) -> Vec3| slots().map(g).sum::<Vec3>();
            assert_eq!(o.count, slots().map(|x| x.count).sum::<u32>());
            assert_eq!(o.inv_d_calm.to_bits(), f(|x| x.inv_d_calm));
            assert_eq!(o.inv_d_hunting.to_bits(), f(|x| x.inv_d_hunting));
            for (a, b) in [
                (o.sum_pos, v(|x| x.sum_pos)),
                (o.sum_vel, v(|x| x.sum_vel)),
                (o.crowding, v(|x| x.crowding)),
                (o.away, v(|x| x.away)),
            ] {
                assert_eq!(
                    a.to_array().map(f32::to_bits),
                    b.to_array().map(f32::to_bits)
                );
            }
        }
    }
}
