//! The scene file: which species, how many of each, the world box, terrain and obstacles.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A scene as written in its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "Shoal scene file")]
pub struct SceneFile {
    /// Name of the scene.
    pub name: String,
    /// A sentence about what the scene shows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Seed of every random choice: the same scene and seed give the same run, bit for bit.
    #[serde(default)]
    pub seed: u64,
    /// Fixed simulation step in seconds.
    #[serde(default = "default_dt")]
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 1.0))]
    pub dt: f32,
    /// The tank: an axis-aligned box no fish ever leaves.
    pub world: WorldBox,
    /// An optional sandy floor, a heightfield over the box's floor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain: Option<Terrain>,
    /// Spherical rocks the fish swim around.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Which species live here and how many of each.
    pub population: Vec<Population>,
}

fn default_dt() -> f32 {
    1.0 / 60.0
}

/// The world box, centred on the origin in x and z, from `y = 0` up to `size[1]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct WorldBox {
    /// Width, height and depth in metres, each greater than 0 and at most 10,000 (and at
    /// least four times the largest fish's body radius).
    pub size: [f32; 3],
}

/// A procedural heightfield: smooth sandy dunes, the same for the same seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Terrain {
    /// Grid cells along each horizontal side.
    #[serde(default = "default_resolution")]
    #[schemars(range(min = 2, max = 1024))]
    pub resolution: u32,
    /// Mean height of the sand above the floor, in metres.
    #[serde(default)]
    #[schemars(range(min = 0.0))]
    pub base: f32,
    /// Height of the dunes above and below the mean, in metres.
    #[serde(default = "default_amplitude")]
    #[schemars(range(min = 0.0))]
    pub amplitude: f32,
    /// Dunes across the tank: higher is bumpier.
    #[serde(default = "default_dunes")]
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 64.0))]
    pub dunes: f32,
}

fn default_resolution() -> u32 {
    64
}
fn default_amplitude() -> f32 {
    0.5
}
fn default_dunes() -> f32 {
    3.0
}

/// A spherical obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Obstacle {
    /// Centre in world coordinates, metres.
    pub center: [f32; 3],
    /// Radius in metres.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub radius: f32,
}

/// One species in the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Population {
    /// Path of the species file, relative to this scene file.
    pub species: String,
    /// How many fish of it start in the tank (all entries together at most 10,000,000).
    #[schemars(range(max = 10_000_000))]
    pub count: u32,
    /// When true, an eaten fish is replaced after `respawn_delay` seconds, so long runs
    /// do not empty the tank.
    #[serde(default)]
    pub respawn: bool,
    /// Seconds before an eaten fish is replaced, when `respawn` is on.
    #[serde(default = "default_respawn_delay")]
    #[schemars(range(min = 0.0))]
    pub respawn_delay: f32,
    /// Where the fish start: anywhere in the box when absent, else at random inside this
    /// ball (for experiments that start a group together in open water).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<StartBall>,
}

/// A ball the fish of one population start in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StartBall {
    /// Its centre, in world coordinates (x and z from the box's centre, y up from the floor).
    pub center: [f32; 3],
    /// Its radius in metres.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub radius: f32,
}

fn default_respawn_delay() -> f32 {
    10.0
}
