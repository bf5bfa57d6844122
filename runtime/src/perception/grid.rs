//! A uniform-grid spatial index rebuilt every step by counting sort, so a neighbour query
//! touches only nearby cells: a step costs O(n·k), not the paper's O(n²).

use glam::Vec3;
use rayon::prelude::*;

/// One indexed fish: where it is, which it is, and what a neighbour scan needs of it,
/// stored together in cell order so a scan reads memory sequentially.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Entry<T> {
    /// Position.
    pub pos: Vec3,
    /// Fish index.
    pub index: u32,
    /// What the caller stored with it.
    pub data: T,
}

/// Fish bucketed by cell, cells in x-fastest order, each with a payload `T`.
#[derive(Debug, Clone)]
pub struct Grid<T> {
    origin: Vec3,
    inv_cell: f32,
    cell: f32,
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` is cell `c`'s range in `entries`.
    starts: Vec<u32>,
    /// Fish sorted by cell (and by index within a cell: the sort is stable).
    entries: Vec<Entry<T>>,
    /// Per fish: its cell while building, then its place in `entries` (`u32::MAX` if
    /// not indexed).
    cell_of: Vec<u32>,
}

/// Fish per parallel job in the rebuild's simple loops.
const PAR_MIN: usize = 4096;

impl<T> Default for Grid<T> {
    fn default() -> Self {
        Self {
            origin: Vec3::ZERO,
            inv_cell: 0.0,
            cell: 0.0,
            dims: [0; 3],
            starts: Vec::new(),
            entries: Vec::new(),
            cell_of: Vec::new(),
        }
    }
}

impl<T: Copy + Default + Send + Sync> Grid<T> {
    /// Side of one cell.
    #[must_use]
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// Rebuilds the index over the fish whose `alive` flag is set, storing `data(i)` with
    /// fish `i`. Reuses its buffers: no allocation in steady state. The cells are found
    /// in parallel; the counting sort and its scatter run in fish order.
    pub fn rebuild(
        &mut self,
        min: Vec3,
        max: Vec3,
        cell: f32,
        positions: &[Vec3],
        alive: &[bool],
        data: impl Fn(usize) -> T + Sync,
    ) where
        T: Send + Sync,
    {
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
        let cells = dims[0] * dims[1] * dims[2];
        let n = positions.len().min(alive.len());
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        cell_of.resize(n, u32::MAX);
        {
            let grid = &*self;
            cell_of
                .par_iter_mut()
                .zip(positions.par_iter().zip(alive.par_iter()))
                .with_min_len(PAR_MIN)
                .for_each(|(c, (p, &live))| {
                    *c = if live { grid.cell_index(*p) } else { u32::MAX };
                });
        }
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        for &c in &cell_of {
            if c != u32::MAX {
                self.starts[c as usize + 1] += 1;
            }
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        let total = self.starts[cells] as usize;
        // Each fish's place, with a running cursor per cell (the sort is stable);
        // `starts` is restored afterwards.
        for c in &mut cell_of {
            if *c == u32::MAX {
                continue;
            }
            let slot = self.starts[*c as usize];
            self.starts[*c as usize] += 1;
            *c = slot;
        }
        for c in (1..=cells).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
        self.cell_of = cell_of;
        // Scatter in fish order: the fish arrays are read in order and each entry is
        // written once, which costs far less than gathering from scattered fish.
        self.entries.clear();
        self.entries.resize(total, Entry::default());
        for (i, &slot) in self.cell_of.iter().enumerate() {
            if slot != u32::MAX {
                #[expect(clippy::cast_possible_truncation, reason = "fish counts fit in u32")]
                {
                    self.entries[slot as usize] = Entry {
                        pos: positions[i],
                        index: i as u32,
                        data: data(i),
                    };
                }
            }
        }
    }

    /// Every indexed fish, in cell order: nearby fish are near each other here.
    #[must_use]
    pub fn entries(&self) -> &[Entry<T>] {
        &self.entries
    }

    /// Where fish `i` is in [`Grid::entries`], if it was indexed.
    #[must_use]
    pub fn slot(&self, i: usize) -> Option<usize> {
        match self.cell_of.get(i) {
            Some(&s) if s != u32::MAX => Some(s as usize),
            _ => None,
        }
    }

    fn coords(&self, p: Vec3) -> [usize; 3] {
        let f = (p - self.origin) * self.inv_cell;
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "clamped to the grid"
        )]
        let clamp = |v: f32, n: usize| (v.max(0.0) as usize).min(n - 1);
        [
            clamp(f.x, self.dims[0]),
            clamp(f.y, self.dims[1]),
            clamp(f.z, self.dims[2]),
        ]
    }

    fn cell_index(&self, p: Vec3) -> u32 {
        let [x, y, z] = self.coords(p);
        #[expect(clippy::cast_possible_truncation, reason = "cell counts fit in u32")]
        {
            ((z * self.dims[1] + y) * self.dims[0] + x) as u32
        }
    }

    /// Calls `visit` with each run of entries in the cells overlapping the cube of
    /// half-side `radius` around `p`, in a fixed order (cell, then fish index). Cells of
    /// one row are contiguous, so each run is one x-span of the cube.
    #[inline]
    pub fn rows_near(&self, p: Vec3, radius: f32, mut visit: impl FnMut(&[Entry<T>])) {
        if self.dims[0] == 0 {
            return;
        }
        let lo = self.coords(p - Vec3::splat(radius));
        let hi = self.coords(p + Vec3::splat(radius));
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let start = self.starts[row + lo[0]] as usize;
                let end = self.starts[row + hi[0] + 1] as usize;
                visit(&self.entries[start..end]);
            }
        }
    }

    /// Calls `visit` for every entry in the cells overlapping the cube of half-side
    /// `radius` around `p`, in a fixed order (cell, then fish index).
    pub fn for_each_near(&self, p: Vec3, radius: f32, mut visit: impl FnMut(&Entry<T>)) {
        self.rows_near(p, radius, |row| row.iter().for_each(&mut visit));
    }

    /// Bytes held by the index.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.starts.capacity() * 4
            + self.entries.capacity() * std::mem::size_of::<Entry<T>>()
            + self.cell_of.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_fish_a_brute_force_scan_finds() {
        let mut state = 12_345_u32;
        let mut rand = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            #[expect(clippy::cast_precision_loss, reason = "test data")]
            let v = state as f32 / u32::MAX as f32;
            v
        };
        let positions: Vec<Vec3> = (0..500)
            .map(|_| Vec3::new(rand() * 20.0 - 10.0, rand() * 8.0, rand() * 20.0 - 10.0))
            .collect();
        let alive: Vec<bool> = (0..500).map(|i| i % 7 != 0).collect();
        let mut grid = Grid::<()>::default();
        grid.rebuild(
            Vec3::new(-10.0, 0.0, -10.0),
            Vec3::new(10.0, 8.0, 10.0),
            1.5,
            &positions,
            &alive,
            |_| (),
        );
        for probe in positions.iter().step_by(37) {
            let r = 2.5;
            let mut found = Vec::new();
            grid.for_each_near(*probe, r, |e| {
                if e.pos.distance(*probe) <= r {
                    found.push(e.index);
                }
            });
            found.sort_unstable();
            let brute: Vec<u32> = (0..500u32)
                .filter(|&i| alive[i as usize] && positions[i as usize].distance(*probe) <= r)
                .collect();
            assert_eq!(found, brute);
        }
    }
}
