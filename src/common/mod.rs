//! What several commands share, below them: loading a scene, reading tracks and the
//! tables data and a model are printed with. Commands import from here, never from
//! each other.

pub mod scene;
pub mod tracks;
