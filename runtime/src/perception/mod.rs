//! Perception (MODEL.md §6): a uniform grid for neighbour lookup and one pass per fish
//! that gathers what it can honestly see.

pub mod cell_order;
pub mod grid;
pub mod senses;
