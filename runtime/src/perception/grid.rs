//! A uniform-grid spatial index rebuilt every step by counting sort, so a neighbour query
//! touches only nearby cells: a step costs O(n·k), not the paper's O(n²).

use glam::Vec3;

/// Fish indices bucketed by cell, cells in x-fastest order.
#[derive(Debug, Clone, Default)]
pub struct Grid {
    origin: Vec3,
    inv_cell: f32,
    cell: f32,
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` is cell `c`'s range in `entries`.
    starts: Vec<u32>,
    /// Fish indices sorted by cell (and by index within a cell: the sort is stable).
    entries: Vec<u32>,
    /// Positions in the same order as `entries`, for cache-friendly scans.
    positions: Vec<Vec3>,
    cell_of: Vec<u32>,
}

impl Grid {
    /// Side of one cell.
    #[must_use]
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// Rebuilds the index over the fish whose `alive` flag is set. Reuses its buffers:
    /// no allocation in steady state.
    pub fn rebuild(&mut self, min: Vec3, max: Vec3, cell: f32, positions: &[Vec3], alive: &[bool]) {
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
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        self.cell_of.clear();
        for (p, &live) in positions.iter().zip(alive) {
            let c = if live { self.cell_index(*p) } else { u32::MAX };
            self.cell_of.push(c);
            if live {
                self.starts[c as usize + 1] += 1;
            }
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        let total = self.starts[cells] as usize;
        self.entries.clear();
        self.entries.resize(total, 0);
        self.positions.clear();
        self.positions.resize(total, Vec3::ZERO);
        // Scatter with a running cursor per cell; `starts` is restored afterwards.
        for (i, &c) in self.cell_of.iter().enumerate() {
            if c == u32::MAX {
                continue;
            }
            let slot = self.starts[c as usize] as usize;
            self.starts[c as usize] += 1;
            #[expect(clippy::cast_possible_truncation, reason = "fish counts fit in u32")]
            {
                self.entries[slot] = i as u32;
            }
            self.positions[slot] = positions[i];
        }
        for c in (1..=cells).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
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

    /// Calls `visit(index, position)` for every fish in the cells overlapping the cube of
    /// half-side `radius` around `p`, in a fixed order (cell, then fish index).
    pub fn for_each_near(&self, p: Vec3, radius: f32, mut visit: impl FnMut(u32, Vec3)) {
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
                // Cells of one row are contiguous, so the whole x-span is one slice.
                for k in start..end {
                    visit(self.entries[k], self.positions[k]);
                }
            }
        }
    }

    /// Bytes held by the index.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.starts.capacity() * 4
            + self.entries.capacity() * 4
            + self.positions.capacity() * 12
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
        let mut grid = Grid::default();
        grid.rebuild(
            Vec3::new(-10.0, 0.0, -10.0),
            Vec3::new(10.0, 8.0, 10.0),
            1.5,
            &positions,
            &alive,
        );
        for probe in positions.iter().step_by(37) {
            let r = 2.5;
            let mut found = Vec::new();
            grid.for_each_near(*probe, r, |i, p| {
                if p.distance(*probe) <= r {
                    found.push(i);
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
