//! A uniform-grid spatial index, rebuilt every step by counting sort, so a neighbour
//! query touches only nearby cells: a step costs O(n·k), not the paper's O(n²).
//!
//! The grid orders the caller's records by cell (a stable sort, so the order of fish
//! within a cell, and with it every sum a scan makes, is fixed by the previous order
//! alone), and keeps what a neighbour scan reads as flat arrays in that order: positions
//! one axis per array, so the range test runs on whole lanes at once, and a small
//! payload `T`. Fish move little in a step, so a caller that keeps its records in the
//! last step's order reads them nearly in order when it follows the new one.

use std::ops::Range;

use glam::Vec3;
use rayon::prelude::*;
use wide::f32x8;

use super::cell_order::CellOrder;

/// Records per parallel job in the rebuild's loops.
const PAR_MIN: usize = 2048;

/// Padding after the position arrays, so a scan may load whole lanes past the end.
pub const LANES: usize = 8;

/// Slots in range a scan gathers before it works out their distances (it goes on
/// after, from an empty list).
const HITS: usize = 64;

/// Per bitmask of a lane's slots in range: the positions of its set bits, lowest first
/// (the rest zero).
const SET_BITS: [[u8; LANES]; 1 << LANES] = {
    let mut table = [[0; LANES]; 1 << LANES];
    let mut mask = 0;
    while mask < 1 << LANES {
        let (mut k, mut n) = (0, 0);
        while k < LANES {
            if mask >> k & 1 == 1 {
                #[expect(clippy::cast_possible_truncation, reason = "k < 8")]
                {
                    table[mask][n] = k as u8;
                }
                n += 1;
            }
            k += 1;
        }
        mask += 1;
    }
    table
};

/// Fish bucketed by cell, cells in x-fastest order, each with a payload `T`.
#[derive(Debug, Clone)]
pub struct Grid<T> {
    origin: Vec3,
    inv_cell: f32,
    cell: f32,
    dims: [usize; 3],
    /// The order of the slots: which record each holds, where each cell starts.
    order: CellOrder,
    /// Per slot: x, y and z of its position (`LANES` NaNs of padding at the end).
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    /// Per indexed slot: the payload.
    data: Vec<T>,
    /// Per slot (indexed or not): the record's id.
    ids: Vec<u32>,
}

impl<T> Default for Grid<T> {
    fn default() -> Self {
        Self {
            origin: Vec3::ZERO,
            inv_cell: 0.0,
            cell: 0.0,
            dims: [0; 3],
            order: CellOrder::default(),
            xs: Vec::new(),
            ys: Vec::new(),
            zs: Vec::new(),
            data: Vec::new(),
            ids: Vec::new(),
        }
    }
}

/// One fish found by [`Grid::for_each_in_range`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Near {
    /// Its slot.
    pub slot: usize,
    /// From the point asked about to it.
    pub offset: Vec3,
    /// Squared distance.
    pub d2: f32,
    /// Distance.
    pub distance: f32,
    /// 1 / distance.
    pub inv_distance: f32,
    /// `offset · heading`: how far ahead it is.
    pub ahead: f32,
}

/// One job's share of the scan arrays: x, y, z, payload and id.
type Lanes<'a, T> = (
    &'a mut [f32],
    &'a mut [f32],
    &'a mut [f32],
    &'a mut [T],
    &'a mut [u32],
);

pub use super::cell_order::NOT_INDEXED;

/// What [`Grid::fill`] needs to know of one record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// The record's id, below the length of the `slot_of` table.
    pub id: u32,
    /// Where it is (read only for the records the sort indexed).
    pub pos: Vec3,
}

impl<T: Copy + Default + Send + Sync> Grid<T> {
    /// Sorts slots into cell order, by counting sort, given each record's cell (from
    /// [`Grid::cell_of`], or [`NOT_INDEXED`]): indexed records first, in cell order, then
    /// the rest, each group in its previous order. [`Grid::old_index`] then gives, per new
    /// slot, the record it holds. Reuses its buffers: no allocation in steady state.
    pub fn sort(&mut self, cells: &[u32]) {
        let buckets = self.dims[0] * self.dims[1] * self.dims[2];
        self.order.sort(cells, buckets);
    }

    /// Writes, for every slot, `slot_of[id] = slot` where `id` is the slot's record id
    /// (after [`Grid::fill`]; ids at least `slot_of.len()` are skipped), in parallel.
    pub fn place_ids(&mut self, slot_of: &mut [u32]) {
        self.order.place_ids(&self.ids, slot_of);
    }

    /// Per new slot, the index of the record it holds (after [`Grid::sort`]).
    #[must_use]
    pub fn old_index(&self) -> &[u32] {
        self.order.old_index()
    }

    /// Writes the scan's arrays from `records` (in their order before the sort), in
    /// parallel: for each new slot, its record's id, position and `payload`.
    pub fn fill<R: Sync>(
        &mut self,
        records: &[R],
        key: impl Fn(&R) -> Key + Sync,
        payload: impl Fn(&R) -> T + Sync,
    ) {
        let n = records.len().min(self.order.old_index().len());
        let indexed = self.order.indexed();
        self.xs.resize(n + LANES, f32::NAN);
        self.ys.resize(n + LANES, f32::NAN);
        self.zs.resize(n + LANES, f32::NAN);
        self.data.resize(n, T::default());
        self.ids.resize(n, 0);
        let src = self.order.old_index();
        let work = |(c, (xs, ys, zs, data, ids)): (usize, Lanes<'_, T>)| {
            let base = c * PAR_MIN;
            for k in 0..ids.len() {
                let slot = base + k;
                let r = &records[src[slot] as usize];
                let key = key(r);
                ids[k] = key.id;
                let p = if slot < indexed {
                    data[k] = payload(r);
                    key.pos
                } else {
                    Vec3::NAN
                };
                (xs[k], ys[k], zs[k]) = (p.x, p.y, p.z);
            }
        };
        let (xs, ys, zs) = (&mut self.xs[..n], &mut self.ys[..n], &mut self.zs[..n]);
        if n <= PAR_MIN {
            // One job: waking a thread for it would cost more than the job.
            work((0, (xs, ys, zs, &mut self.data[..], &mut self.ids[..])));
        } else {
            (
                xs.par_chunks_mut(PAR_MIN),
                ys.par_chunks_mut(PAR_MIN),
                zs.par_chunks_mut(PAR_MIN),
                self.data.par_chunks_mut(PAR_MIN),
                self.ids.par_chunks_mut(PAR_MIN),
            )
                .into_par_iter()
                .enumerate()
                .for_each(work);
        }
        for v in [&mut self.xs, &mut self.ys, &mut self.zs] {
            v[n..].fill(f32::NAN);
        }
    }

    /// Sets the box from `min` to `max` and the cell side `cell` (before
    /// [`Grid::cell_of`] and [`Grid::sort`]).
    pub fn set_bounds(&mut self, min: Vec3, max: Vec3, cell: f32) {
        let cell = cell.max(1e-3);
        let size = (max - min).max(Vec3::splat(cell));
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "the box is finite and positive, checked at load"
        )]
        let dims = [
            ((size.x / cell).ceil() as usize).max(1),
            ((size.y / cell).ceil() as usize).max(1),
            ((size.z / cell).ceil() as usize).max(1),
        ];
        self.origin = min;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.dims = dims;
    }

    /// How many slots are indexed (the first ones).
    #[must_use]
    pub fn indexed(&self) -> usize {
        self.order.indexed()
    }

    /// Position of slot `slot` when the index was built.
    #[must_use]
    pub fn pos(&self, slot: usize) -> Vec3 {
        Vec3::new(self.xs[slot], self.ys[slot], self.zs[slot])
    }

    /// Payload of each indexed slot.
    #[must_use]
    pub fn payloads(&self) -> &[T] {
        &self.data
    }

    /// Id of each slot's record.
    #[must_use]
    pub fn ids(&self) -> &[u32] {
        &self.ids
    }

    fn coords(&self, p: Vec3) -> [usize; 3] {
        let f = (p - self.origin) * self.inv_cell;
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "clamped to the grid"
        )]
        // Through `u32`: the saturating float conversion to 32 bits is a few instructions
        // shorter than to 64, and cell counts fit.
        let clamp = |v: f32, n: usize| (v.max(0.0) as u32 as usize).min(n - 1);
        [
            clamp(f.x, self.dims[0]),
            clamp(f.y, self.dims[1]),
            clamp(f.z, self.dims[2]),
        ]
    }

    /// The cell holding `p` (points outside the box go to the nearest cell).
    #[must_use]
    pub fn cell_of(&self, p: Vec3) -> u32 {
        let [x, y, z] = self.coords(p);
        #[expect(clippy::cast_possible_truncation, reason = "cell counts fit in u32")]
        {
            ((z * self.dims[1] + y) * self.dims[0] + x) as u32
        }
    }

    /// Calls `visit` with each run of slots in the cells overlapping the cube of
    /// half-side `radius` around `p`, in a fixed order. Cells of one row are contiguous,
    /// so each run is one x-span of the cube.
    #[inline]
    fn rows_near(&self, p: Vec3, radius: f32, mut visit: impl FnMut(Range<usize>)) {
        if self.dims[0] == 0 || self.order.indexed() == 0 {
            return;
        }
        let lo = self.coords(p - Vec3::splat(radius));
        let hi = self.coords(p + Vec3::splat(radius));
        let starts = self.order.starts();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let start = starts[row + lo[0]] as usize;
                let end = starts[row + hi[0] + 1] as usize;
                if start < end {
                    visit(start..end);
                }
            }
        }
    }

    /// Calls `visit` for every indexed fish within `radius` of `at` (and not at `at`
    /// itself), in a fixed order, with its offset, distance, inverse distance and how far
    /// ahead of `at` along `heading` it is.
    ///
    /// Two passes, both without a branch per slot: the range test runs a lane of eight
    /// slots at a time and appends the slots in range to a list (through a table of where
    /// each lane's set bits are); the square roots and divisions then run on that list,
    /// eight fish in range at a time. A fish has a few neighbours in range among some fifty
    /// candidates, so this is about one lane of roots instead of one per candidate lane.
    pub fn for_each_in_range(
        &self,
        at: Vec3,
        radius: f32,
        heading: Vec3,
        mut visit: impl FnMut(&Near),
    ) {
        let r2 = f32x8::splat(radius * radius);
        let (px, py, pz) = (f32x8::splat(at.x), f32x8::splat(at.y), f32x8::splat(at.z));
        let tiny = f32x8::splat(1e-12);
        let (xs, ys, zs) = (&self.xs[..], &self.ys[..], &self.zs[..]);
        let mut hits = [0_u32; HITS];
        let mut n = 0;
        self.rows_near(at, radius, |row| {
            let mut base = row.start;
            while base < row.end {
                if n > HITS - LANES {
                    self.visit_hits(&hits[..n], at, heading, &mut visit);
                    n = 0;
                }
                let dx = lane(&xs[base..]) - px;
                let dy = lane(&ys[base..]) - py;
                let dz = lane(&zs[base..]) - pz;
                let d2 = dx * dx + dy * dy + dz * dz;
                // NaN padding and the slots of dead fish compare false; lanes past the
                // row belong to other cells.
                let near = (d2.simd_le(r2) & d2.simd_ge(tiny)).to_bitmask()
                    & ((1 << (row.end - base).min(LANES)) - 1);
                // All eight written, the count moved by the lanes in range: the entries
                // past it are overwritten by the next lane.
                let at_bits = &SET_BITS[near as usize];
                #[expect(clippy::cast_possible_truncation, reason = "slot counts fit in u32")]
                let first = base as u32;
                for (h, &k) in hits[n..n + LANES].iter_mut().zip(at_bits) {
                    *h = first + u32::from(k);
                }
                n += near.count_ones() as usize;
                base += LANES;
            }
        });
        self.visit_hits(&hits[..n], at, heading, &mut visit);
    }

    /// Visits the slots of `hits` (all in range of `at`) in order, their distances, inverse
    /// distances and how far ahead they are worked out eight at a time. The arithmetic is
    /// the range test's, operation for operation, so the offsets and squared distances are
    /// the ones it tested.
    #[inline]
    fn visit_hits(&self, hits: &[u32], at: Vec3, heading: Vec3, visit: &mut impl FnMut(&Near)) {
        let (px, py, pz) = (f32x8::splat(at.x), f32x8::splat(at.y), f32x8::splat(at.z));
        let (hx, hy, hz) = (
            f32x8::splat(heading.x),
            f32x8::splat(heading.y),
            f32x8::splat(heading.z),
        );
        let one = f32x8::splat(1.0);
        // Cut to one length, so that one bounds check covers a slot's x, y and z.
        let len = self.xs.len();
        let (xs, ys, zs) = (&self.xs[..], &self.ys[..len], &self.zs[..len]);
        for group in hits.chunks(LANES) {
            // A short group repeats its last slot in the spare lanes.
            let (mut x, mut y, mut z) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for j in 0..LANES {
                let s = group[j.min(group.len() - 1)] as usize;
                (x[j], y[j], z[j]) = (xs[s], ys[s], zs[s]);
            }
            let dx = f32x8::new(x) - px;
            let dy = f32x8::new(y) - py;
            let dz = f32x8::new(z) - pz;
            let d2 = dx * dx + dy * dy + dz * dz;
            let d = d2.sqrt();
            let (inv, ahead) = (one / d, dx * hx + dy * hy + dz * hz);
            let (dx, dy, dz) = (dx.to_array(), dy.to_array(), dz.to_array());
            let (d2, d, inv, ahead) = (
                d2.to_array(),
                d.to_array(),
                inv.to_array(),
                ahead.to_array(),
            );
            for (j, &s) in group.iter().enumerate() {
                visit(&Near {
                    slot: s as usize,
                    offset: Vec3::new(dx[j], dy[j], dz[j]),
                    d2: d2[j],
                    distance: d[j],
                    inv_distance: inv[j],
                    ahead: ahead[j],
                });
            }
        }
    }

    /// Calls `visit` with every slot in the cells overlapping the cube of half-side
    /// `radius` around `p`, in a fixed order (the tests' plain scan, which the range scan
    /// must agree with).
    #[cfg(test)]
    fn for_each_near(&self, p: Vec3, radius: f32, mut visit: impl FnMut(usize)) {
        self.rows_near(p, radius, |row| row.for_each(&mut visit));
    }

    /// Bytes held by the index.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.order.bytes()
            + (self.xs.capacity() + self.ys.capacity() + self.zs.capacity() + self.ids.capacity())
                * 4
            + self.data.capacity() * std::mem::size_of::<T>()
    }
}

/// Eight consecutive floats as one SIMD value.
#[inline]
fn lane(v: &[f32]) -> f32x8 {
    let mut a = [f32::NAN; LANES];
    a.copy_from_slice(&v[..LANES]);
    f32x8::new(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq)]
    struct Rec {
        id: u32,
        pos: Vec3,
        alive: bool,
    }

    fn key(r: &Rec) -> Key {
        Key {
            id: r.id,
            pos: r.pos,
        }
    }

    /// Sorts `records` (the living) into the grid and fills its arrays, ids as payload.
    fn index(grid: &mut Grid<u32>, records: &[Rec]) {
        let cells: Vec<u32> = records
            .iter()
            .map(|r| {
                if r.alive {
                    grid.cell_of(r.pos)
                } else {
                    NOT_INDEXED
                }
            })
            .collect();
        grid.sort(&cells);
        grid.fill(records, key, |r| r.id);
    }

    /// A stream of floats in 0..1.
    fn uniform(seed: u32) -> impl FnMut() -> f32 {
        let mut rng = crate::random::fish_stream(u64::from(seed), 0);
        move || crate::random::unit(&mut rng)
    }

    #[test]
    fn range_scan_visits_every_fish_in_range_once_with_its_exact_geometry() {
        // Dense enough that some scans find more fish than the list of hits holds.
        let mut rand = uniform(987_654);
        let records: Vec<Rec> = (0..3000)
            .map(|i| Rec {
                id: i,
                pos: Vec3::new(rand() * 12.0 - 6.0, rand() * 6.0, rand() * 12.0 - 6.0),
                alive: i % 11 != 0,
            })
            .collect();
        let mut grid = Grid::<u32>::default();
        grid.set_bounds(Vec3::new(-6.0, 0.0, -6.0), Vec3::new(6.0, 6.0, 6.0), 3.0);
        index(&mut grid, &records);
        let (radius, heading) = (2.5, Vec3::new(0.6, 0.0, 0.8));
        let mut most = 0;
        for probe in records.iter().step_by(29) {
            let mut found = Vec::new();
            grid.for_each_in_range(probe.pos, radius, heading, |near| {
                let offset = grid.pos(near.slot) - probe.pos;
                let d2 = offset.x * offset.x + offset.y * offset.y + offset.z * offset.z;
                let ahead = offset.x * heading.x + offset.y * heading.y + offset.z * heading.z;
                assert_eq!(near.offset, offset);
                assert_eq!(near.d2.to_bits(), d2.to_bits());
                assert_eq!(near.distance.to_bits(), d2.sqrt().to_bits());
                assert_eq!(near.inv_distance.to_bits(), (1.0 / d2.sqrt()).to_bits());
                assert_eq!(near.ahead.to_bits(), ahead.to_bits());
                found.push(grid.payloads()[near.slot]);
            });
            most = most.max(found.len());
            found.sort_unstable();
            let brute: Vec<u32> = records
                .iter()
                .filter(|q| {
                    let d2 = q.pos.distance_squared(probe.pos);
                    q.alive && d2 <= radius * radius && d2 >= 1e-12
                })
                .map(|q| q.id)
                .collect();
            assert_eq!(found, brute, "around fish {}", probe.id);
        }
        assert!(most > HITS, "some scan overflowed the list of hits: {most}");
    }

    #[test]
    fn finds_exactly_the_fish_a_brute_force_scan_finds() {
        let mut rand = uniform(12_345);
        let mut records: Vec<Rec> = (0..500)
            .map(|i| Rec {
                id: i,
                pos: Vec3::new(rand() * 20.0 - 10.0, rand() * 8.0, rand() * 20.0 - 10.0),
                alive: i % 7 != 0,
            })
            .collect();
        let original = records.clone();
        let mut grid = Grid::<u32>::default();
        let mut slot_of = vec![0; 500];
        grid.set_bounds(
            Vec3::new(-10.0, 0.0, -10.0),
            Vec3::new(10.0, 8.0, 10.0),
            1.5,
        );
        for _ in 0..2 {
            index(&mut grid, &records);
            records = grid
                .old_index()
                .iter()
                .map(|&k| records[k as usize].clone())
                .collect();
            for (slot, &id) in grid.ids().iter().enumerate() {
                slot_of[id as usize] = u32::try_from(slot).expect("few records");
            }
        }
        // Every record is kept, and found by its id.
        for r in &original {
            assert_eq!(&records[slot_of[r.id as usize] as usize], r);
        }
        assert_eq!(grid.indexed(), original.iter().filter(|r| r.alive).count());
        assert!(records[grid.indexed()..].iter().all(|r| !r.alive));
        for probe in original.iter().step_by(37) {
            let r = 2.5;
            let mut found = Vec::new();
            grid.for_each_near(probe.pos, r, |slot| {
                if grid.pos(slot).distance(probe.pos) <= r {
                    found.push(grid.payloads()[slot]);
                }
            });
            found.sort_unstable();
            let brute: Vec<u32> = original
                .iter()
                .filter(|q| q.alive && q.pos.distance(probe.pos) <= r)
                .map(|q| q.id)
                .collect();
            assert_eq!(found, brute);
        }
    }
}
