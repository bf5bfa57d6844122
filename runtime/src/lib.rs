//! The Shoal runtime: a generic interpreter that makes species files swim, school, hunt
//! and flee. Nothing in it knows any particular species: everything comes from the files.
//!
//! Each fixed [`World::step`] runs, for every fish, perceive → update motivations →
//! evaluate transitions in priority order → blend the active state's weighted steering
//! forces plus always-on avoidance → integrate the point mass (docs/model.md).
//!
//! ```
//! use std::path::Path;
//! use glam::Vec3;
//! use shoal_runtime::{Tank, World};
//!
//! let text = r#"
//! name = "guppy"
//! body = { radius = 0.1, mass = 1.0, max_force = 2.0, max_speed = 2.0, cruise_speed = 1.0, min_speed = 0.3 }
//! perception = { range = 3.0, fov = 270, sees = ["kin"] }
//! initial_state = "alone"
//! behaviours.cruise = { kind = "wander" }
//! behaviours.flock = { kind = "school" }
//! states.alone = { behaviours = { cruise = 1.0 } }
//! states.together = { behaviours = { flock = 1.0, cruise = 0.2 } }
//! [[transitions]]
//! from = "alone"
//! to = "together"
//! when = "visible(kin) > 0"
//! "#;
//! let (report, species) = shoal_schema::parse_species(Path::new("guppy.toml"), text);
//! let species = species.expect("valid species");
//! let mut world = World::empty(Tank::open(Vec3::new(10.0, 5.0, 10.0)), &[species], 1).expect("fits");
//! let a = world.spawn(0, Vec3::new(0.0, 2.0, 0.0), Vec3::X);
//! world.spawn(0, Vec3::new(1.0, 2.0, 0.0), Vec3::X);
//! world.step(1.0 / 60.0);
//! assert_eq!(world.state_name(a), "together");
//! ```

pub mod body;
pub mod metrics;
pub mod mind;
pub mod perception;
pub mod random;
pub mod tank;
pub mod world;

pub use tank::{Heightfield, Rock, Tank};
pub use world::{Event, Fish, FishStore, NO_FISH, Probe, Respawn, Stats, World, WorldError};
