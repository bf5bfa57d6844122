//! Force maps (Katz et al. 2011; Herbert-Read et al. 2011): around a focal fish, in its
//! own frame (ahead, to its left), how often a neighbour sits in each cell, and the focal
//! fish's mean turning and speeding-up acceleration when one does; symmetrised left for
//! right.

use glam::DVec3;

use super::motion::{Focal, plane_cross};

/// A grid of cells around the focal fish, `front` (ahead positive) by `side` (left
/// positive), each `cell` body lengths square, reaching `reach` body lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceMap {
    /// How far the map reaches each way, body lengths.
    pub reach: f64,
    /// A cell's side, body lengths.
    pub cell: f64,
    /// Cells per side.
    pub cells: usize,
    /// Neighbours seen in each cell (front-major: `front * cells + side`).
    pub count: Vec<u64>,
    /// Sum of the focal fish's turning acceleration (BL/s², positive to its left).
    pub turning: Vec<f64>,
    /// Sum of its speeding-up acceleration (BL/s²).
    pub speeding: Vec<f64>,
}

impl ForceMap {
    /// An empty map.
    #[must_use]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a small cell count"
    )]
    pub fn new(reach: f64, cell: f64) -> Self {
        let cells = ((2.0 * reach / cell).ceil().max(1.0) as usize).min(400);
        Self {
            reach,
            cell,
            cells,
            count: vec![0; cells * cells],
            turning: vec![0.0; cells * cells],
            speeding: vec![0.0; cells * cells],
        }
    }

    /// Adds the neighbours in `here` (the focal fish among them, skipped) of `focal`,
    /// each also mirrored left for right (its side and the turning negated), as Katz et
    /// al. do: a group milling one way and its mirror image give one map.
    pub(crate) fn add(&mut self, focal: &Focal, here: &[DVec3]) {
        for q in here {
            let r = DVec3::new(q.x - focal.position.x, 0.0, q.z - focal.position.z);
            if r.length_squared() < 1e-18 {
                continue;
            }
            let front = r.dot(focal.heading);
            let side = plane_cross(focal.heading, r);
            for (side, turning) in [(side, focal.turning), (-side, -focal.turning)] {
                if let Some(k) = self.index(front, side) {
                    self.count[k] += 1;
                    self.turning[k] += turning;
                    self.speeding[k] += focal.speeding;
                }
            }
        }
    }

    /// The cell of a neighbour `front` ahead and `side` to the left.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "inside the map"
    )]
    fn index(&self, front: f64, side: f64) -> Option<usize> {
        let at = |v: f64| {
            let k = ((v + self.reach) / self.cell).floor();
            (k >= 0.0 && (k as usize) < self.cells).then_some(k as usize)
        };
        Some(at(front)? * self.cells + at(side)?)
    }

    /// The centre of cell `k`: (front, side), body lengths.
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "a small cell count")]
    pub fn centre(&self, k: usize) -> (f64, f64) {
        let c = |i: usize| -self.reach + (i as f64 + 0.5) * self.cell;
        (c(k / self.cells), c(k % self.cells))
    }

    /// Cell `k`'s mean turning and speeding acceleration, if a neighbour was ever there.
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "counts")]
    pub fn mean(&self, k: usize) -> Option<(f64, f64)> {
        let n = self.count[k];
        (n > 0).then(|| (self.turning[k] / n as f64, self.speeding[k] / n as f64))
    }
}
