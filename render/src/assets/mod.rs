//! The shipped fish models: skinned glTF binaries generated from each species' `look`
//! (there is no internet to download models, and a user without a modelling tool gets
//! the same body as a fallback). `shoal assets` writes them; a test checks they are fresh.

mod glb;
mod mesh;

pub use glb::{WriteError, encode};
pub use mesh::{FishMesh, weights_at};

use shoal_schema::SpeciesFile;

/// The model file a species ships with, generated from its look and swim parameters.
///
/// # Errors
/// Only if the generated glTF fails validation.
pub fn generate(species: &SpeciesFile) -> Result<Vec<u8>, WriteError> {
    let mesh = FishMesh::build(&species.look, species.swim.resolve().bones);
    encode(&mesh, &species.name)
}
