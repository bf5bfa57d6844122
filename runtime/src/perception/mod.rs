//! Perception (MODEL.md §6): a uniform grid for neighbour lookup and one pass per fish
//! that gathers what it can honestly see.

pub mod cell_order;
pub mod grid;
pub mod senses;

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
