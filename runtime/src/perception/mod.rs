//! Perception (docs/model.md, "Perception"): a uniform
//! grid for neighbour lookup and one pass per fish that gathers what it can honestly see.
//! Below the mind and the body, which read what it gathered; above the tank only.

mod appearance;
mod cell_order;
pub mod grid;
pub mod prey;
pub mod senses;
pub mod zones;

pub use appearance::Appearance;

use glam::Vec3;

use grid::Grid;

/// The step's index as the body reads it: where any fish was at the start of the step.
#[derive(Debug, Clone, Copy)]
pub struct Index<'a> {
    /// The grid, in this step's cell order.
    pub grid: &'a Grid<Appearance>,
    /// Per fish id, its slot in the grid.
    pub slot_of: &'a [u32],
}

impl Index<'_> {
    /// Position, velocity and body radius of fish `id` at the start of the step, if it
    /// is in the index (alive).
    #[must_use]
    pub fn fish(&self, id: u32) -> Option<(Vec3, Vec3, f32)> {
        let slot = *self.slot_of.get(id as usize)? as usize;
        (slot < self.grid.indexed()).then(|| {
            let seen = &self.grid.payloads()[slot];
            (self.grid.pos(slot), seen.vel, seen.radius)
        })
    }
}

/// Cosine of half a field of view of `fov_degrees` (clamped to 0–360°; −1, all round,
/// at 360°): a neighbour at offset `o` and distance `d` is in view when
/// `o · heading >= cos_half_fov · d`.
#[must_use]
pub fn cos_half_fov(fov_degrees: f32) -> f32 {
    let fov = fov_degrees.clamp(0.0, 360.0);
    if fov >= 360.0 {
        -1.0
    } else {
        (fov.to_radians() / 2.0).cos()
    }
}
