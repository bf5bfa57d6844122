//! The body (docs/model.md, "Locomotion" and "Swimming"): point-mass movement, the
//! steering behaviours, and the swimming animation. Above perception and the mind (a
//! behaviour reads what the fish sensed), below the world.

pub mod lanes;
pub mod locomotion;
pub mod steering;
pub mod swim;
