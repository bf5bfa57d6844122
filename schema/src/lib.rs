//! Species and scene files for Shoal: the serde types,
//! the guard expression language, and validation that reports every problem with its
//! file, key, line and column.
//!
//! A species is one TOML file and no code:
//!
//! ```
//! use std::path::Path;
//!
//! let text = r#"
//! name = "guppy"
//! tags = ["prey"]
//! body = { radius = 0.1, mass = 1.0, max_force = 2.0, max_speed = 2.0, cruise_speed = 1.0, min_speed = 0.3 }
//! perception = { range = 3.0, fov = 270, sees = ["predator"] }
//! initial_state = "calm"
//!
//! [motivations.fear]
//! model = "proximity"
//! comfort_zone = 1.0
//! fears = ["predator"]
//!
//! [behaviours.cruise]
//! kind = "wander"
//!
//! [behaviours.escape]
//! kind = "flee"
//! from = ["predator"]
//!
//! [states.calm]
//! behaviours = { cruise = 1.0 }
//!
//! [states.fleeing]
//! behaviours = { escape = 2.0, cruise = 0.2 }
//!
//! [[transitions]]
//! from = "any"
//! to = "fleeing"
//! when = "fear > 0.5"
//!
//! [[transitions]]
//! from = "fleeing"
//! to = "calm"
//! when = "fear < 0.1 and time_in_state > 2"
//! "#;
//! let (report, species) = shoal_schema::parse_species(Path::new("guppy.toml"), text);
//! assert!(!report.has_errors(), "{}", report.render(false));
//! let species = species.expect("valid");
//! assert_eq!(species.machine.states.len(), 2);
//! assert_eq!(species.machine.transitions[0].to, 1);
//! ```

pub mod codes;
mod color;
mod compiled;
mod diagnostic;
pub mod expr;
mod inherit;
mod json_schema;
mod load;
mod read;
pub mod reference;
mod scene;
pub mod source;
pub mod species;
pub mod validate;
mod variation;
mod write;

pub use color::Color;
pub use compiled::{CompiledAction, CompiledState, CompiledTransition, Machine, Movement, Species};
pub use diagnostic::{Diagnostic, FileReport, JsonDiagnostic, LineCol, Severity, line_col};
pub use inherit::MAX_EXTENDS;
pub use inherit::{TransitionOrigins, merged_species_file, merged_view};
pub use json_schema::{FileKind, key_schema, scene_schema, species_schema};
pub use load::{
    LoadError, Loader, Scene, detect_kind, load_scene, load_species, parse_scene_file,
    parse_species,
};
pub use read::{MAX_FILE_BYTES, read_capped, relative_path};
pub use scene::{
    Feeding, Food, Obstacle, Patch, Population, SceneFile, StartBall, StartHeading, TankShape,
    Terrain, WorldBox,
};
pub use species::{SpeciesFile, SwimParams};
pub use variation::{Bounds, DISTRIBUTION_KEYS, Distribution, VARYING_TABLES, Varying};
pub use write::{permissions_for, write_atomic};
