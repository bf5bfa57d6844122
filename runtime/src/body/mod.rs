//! The body (MODEL.md §5): point-mass movement and the swimming animation.

pub mod lanes;
pub mod locomotion;
pub mod steering;
pub mod swim;
