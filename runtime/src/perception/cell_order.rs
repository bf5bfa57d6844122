//! The order the grid keeps records in: a stable counting sort by cell, and the table
//! from each record's id to its slot, rebuilt in parallel without atomics or `unsafe`
//! (each thread owns a range of ids and writes only its own entries).

use rayon::prelude::*;

/// The bucket of a record left out of the index (after every cell).
pub const NOT_INDEXED: u32 = u32::MAX;

/// Below this many records one thread places the ids: waking others would cost more.
const PAR_MIN: usize = 16_384;

/// Per new slot, the record it holds, and where each cell's slots start.
#[derive(Debug, Clone, Default)]
pub struct CellOrder {
    /// `starts[c]..starts[c + 1]` is cell `c`'s range of slots.
    starts: Vec<u32>,
    /// Per new slot: the old index of the record it holds.
    src: Vec<u32>,
    /// How many slots are indexed (they come first).
    indexed: usize,
    /// Per thread, the ids it places (one spare entry takes the others' writes).
    scratch: Vec<Vec<u32>>,
}

impl CellOrder {
    /// Sorts records by cell (`cells[i]` below `buckets`, or [`NOT_INDEXED`]): indexed
    /// records first in cell order, then the rest, each group in its previous order.
    /// Reuses its buffers: no allocation in steady state.
    ///
    /// One thread: split between threads, each would still read every record's cell to
    /// find its own (measured: no faster on two threads).
    pub fn sort(&mut self, cells: &[u32], buckets: usize) {
        let n = cells.len();
        self.starts.clear();
        self.starts.resize(buckets + 2, 0);
        for &c in cells {
            self.starts[bucket(c, buckets) + 1] += 1;
        }
        for c in 0..=buckets {
            self.starts[c + 1] += self.starts[c];
        }
        self.indexed = self.starts[buckets] as usize;
        self.src.resize(n, 0);
        for (old, &c) in cells.iter().enumerate() {
            let cursor = &mut self.starts[bucket(c, buckets)];
            #[expect(clippy::cast_possible_truncation, reason = "record counts fit in u32")]
            {
                self.src[*cursor as usize] = old as u32;
            }
            *cursor += 1;
        }
        // The cursors ended where the next bucket starts: shift them back.
        for c in (1..=buckets + 1).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
    }

    /// Per new slot, the index of the record it holds.
    #[must_use]
    pub fn old_index(&self) -> &[u32] {
        &self.src
    }

    /// The first slot of each cell (and one past the last slot of the last).
    #[must_use]
    pub fn starts(&self) -> &[u32] {
        &self.starts
    }

    /// How many slots are indexed (the first ones).
    #[must_use]
    pub fn indexed(&self) -> usize {
        self.indexed
    }

    /// Writes `slot_of[id] = slot` for the id of every slot, in parallel: each thread
    /// takes a range of ids, reads every slot's id and keeps its own, writing the
    /// others' into a spare entry instead of branching on them (ids come in no order,
    /// so that branch would go either way).
    pub fn place_ids(&mut self, ids: &[u32], slot_of: &mut [u32]) {
        let parts = if ids.len() < PAR_MIN {
            1
        } else {
            rayon::current_num_threads().clamp(1, 64)
        };
        let chunk = slot_of.len().div_ceil(parts).max(1);
        self.scratch.resize_with(parts, Vec::new);
        slot_of
            .par_chunks_mut(chunk)
            .zip(self.scratch.par_iter_mut())
            .enumerate()
            .for_each(|(k, (mine, scratch))| {
                let first = k * chunk;
                scratch.clear();
                scratch.extend_from_slice(mine);
                scratch.push(0);
                let spare = mine.len();
                for (slot, &id) in ids.iter().enumerate() {
                    let at = (id as usize).wrapping_sub(first).min(spare);
                    #[expect(clippy::cast_possible_truncation, reason = "counts fit in u32")]
                    {
                        scratch[at] = slot as u32;
                    }
                }
                // Ids that no slot holds keep what they had.
                for (s, &placed) in mine.iter_mut().zip(&scratch[..spare]) {
                    *s = placed;
                }
            });
    }

    /// Bytes held.
    #[must_use]
    pub fn bytes(&self) -> usize {
        (self.starts.capacity()
            + self.src.capacity()
            + self.scratch.iter().map(Vec::capacity).sum::<usize>())
            * 4
    }
}

/// The counting sort's bucket for a cell: records left out go after every cell.
fn bucket(c: u32, cells: usize) -> usize {
    if c == NOT_INDEXED { cells } else { c as usize }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain serial stable counting sort, to compare with.
    fn serial(cells: &[u32], buckets: usize) -> (Vec<u32>, Vec<u32>) {
        let mut order: Vec<u32> = (0..u32::try_from(cells.len()).expect("few")).collect();
        order.sort_by_key(|&i| bucket(cells[i as usize], buckets));
        let mut starts = vec![0_u32; buckets + 2];
        for &c in cells {
            starts[bucket(c, buckets) + 1] += 1;
        }
        for c in 0..=buckets {
            starts[c + 1] += starts[c];
        }
        (order, starts)
    }

    #[test]
    fn sort_and_parallel_placement_match_a_plain_sort_on_any_thread_count() {
        let (n, buckets) = (60_000_usize, 5_000_usize);
        let mut rng = crate::random::fish_stream(0x9e37_79b9, 0);
        let mut next = || rand_core::Rng::next_u32(&mut rng);
        // Mostly in order, as a step leaves them; some moved, some not indexed.
        let mut cells: Vec<u32> = (0..n)
            .map(|i| u32::try_from(i * buckets / n).expect("small"))
            .collect();
        for c in &mut cells {
            match next() % 50 {
                0 => *c = next() % u32::try_from(buckets).expect("small"),
                1 => *c = NOT_INDEXED,
                _ => {}
            }
        }
        let (want_src, want_starts) = serial(&cells, buckets);
        let ids: Vec<u32> = want_src.iter().map(|&old| old ^ 0x55).collect();
        for threads in [1, 2, 3, 7] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            pool.install(|| {
                let mut order = CellOrder::default();
                // Twice: the buffers are reused.
                for _ in 0..2 {
                    order.sort(&cells, buckets);
                    assert_eq!(order.old_index(), &want_src[..], "{threads} threads");
                    assert_eq!(order.starts(), &want_starts[..], "{threads} threads");
                }
                let indexed = cells.iter().filter(|&&c| c != NOT_INDEXED).count();
                assert_eq!(order.indexed(), indexed);
                let mut slot_of = vec![u32::MAX; n + 100];
                order.place_ids(&ids, &mut slot_of);
                for (slot, &id) in ids.iter().enumerate() {
                    assert_eq!(slot_of[id as usize] as usize, slot, "{threads} threads");
                }
            });
        }
    }
}
