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
    /// Food in the tank: patches that regrow, and feedings that drop sinking pellets.
    /// Species sense it with `food` in `perception.sees` and eat it with `forage`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub food: Vec<Food>,
}

/// One source of food, chosen by `kind`, a `[[food]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Food {
    /// A patch of food items that stay where they grow: an eaten item grows back after
    /// `regrow` seconds (algae on a rock, a bed of worms).
    Patch(Patch),
    /// Feeding times: at each of `at`, `count` pellets drop in a disc at the surface and
    /// sink, going stale (gone) `stale_after` seconds after they drop.
    Drop(Feeding),
}

/// Parameters of a food `patch`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Patch {
    /// Centre of the patch, in world coordinates.
    pub center: [f32; 3],
    /// Radius of the ball the items grow in, metres.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub radius: f32,
    /// How many items the patch holds.
    #[schemars(range(min = 1, max = 100_000))]
    pub items: u32,
    /// Food value of one item: what eating it adds to a `decay_topup` motivation's gut.
    #[serde(default = "default_food_value")]
    #[schemars(range(min = 0.0))]
    pub value: f32,
    /// Seconds an eaten item takes to grow back.
    #[serde(default = "default_regrow")]
    #[schemars(range(min = 0.0))]
    pub regrow: f32,
}

/// Parameters of a feeding `drop`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Feeding {
    /// Times of the feedings, seconds from the start.
    pub at: Vec<f32>,
    /// Where the pellets fall: the centre of a disc at the surface, x and z.
    pub center: [f32; 2],
    /// Radius of that disc, metres.
    #[serde(default = "default_drop_radius")]
    #[schemars(range(min = 0.0))]
    pub radius: f32,
    /// Pellets per feeding.
    #[schemars(range(min = 1, max = 100_000))]
    pub count: u32,
    /// Food value of one pellet.
    #[serde(default = "default_food_value")]
    #[schemars(range(min = 0.0))]
    pub value: f32,
    /// Sinking speed, metres per second.
    #[serde(default = "default_sink")]
    #[schemars(range(min = 0.0))]
    pub sink: f32,
    /// Seconds after a pellet drops that it goes stale and is gone.
    #[serde(default = "default_stale")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub stale_after: f32,
}

impl Feeding {
    /// A feeding of `count` pellets the host drops itself (no schedule), in a disc of half
    /// a metre about `center` (x, z), with the defaults a file's feeding has.
    #[must_use]
    pub fn by_host(center: [f32; 2], count: u32) -> Self {
        Self {
            at: Vec::new(),
            center,
            radius: 0.5,
            count,
            value: default_food_value(),
            sink: default_sink(),
            stale_after: default_stale(),
        }
    }
}

fn default_food_value() -> f32 {
    0.2
}
fn default_regrow() -> f32 {
    30.0
}
fn default_drop_radius() -> f32 {
    1.0
}
fn default_sink() -> f32 {
    0.05
}
fn default_stale() -> f32 {
    60.0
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
    /// The tank's shape inside that box: the box itself, or the round tank labs film
    /// fish in (a `cylinder` of radius `size[0] / 2` and depth `size[1]`, standing on the
    /// floor; `size[0]` and `size[2]` must then be equal).
    #[serde(default, skip_serializing_if = "TankShape::is_box")]
    pub shape: TankShape,
}

/// The shape of the water inside the world box.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TankShape {
    /// The whole box.
    #[default]
    Box,
    /// A vertical cylinder inscribed in the box: round walls, a flat floor and surface.
    Cylinder,
}

impl TankShape {
    /// Whether this is the default, the box.
    #[must_use]
    pub fn is_box(&self) -> bool {
        *self == Self::Box
    }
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
    /// Which way the fish head at the start: a random way (nearly level) when absent,
    /// else as an experiment sets them off: aligned, at random in three dimensions, or
    /// milling round the start ball's vertical axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading: Option<StartHeading>,
}

/// How the fish of one population head at the start, at their species' cruise speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StartHeading {
    /// Every fish heads along `direction`, each turned from it by a random angle of up
    /// to `spread` degrees: a polarised school (Couzin's parallel group).
    Aligned {
        /// The direction, in world axes (y up); need not be of unit length.
        direction: [f32; 3],
        /// The largest angle, in degrees, by which a fish is turned from `direction`.
        #[serde(default)]
        #[schemars(range(min = 0.0, max = 180.0))]
        spread: f32,
    },
    /// Each fish heads a random way in three dimensions: an unordered swarm.
    Random,
    /// Every fish swims level round the vertical axis through the start ball's centre
    /// (the tank's centre without a ball), turned by up to `spread` degrees: a torus.
    Mill {
        /// Clockwise seen from above, instead of anticlockwise.
        #[serde(default)]
        clockwise: bool,
        /// The largest angle, in degrees, by which a fish is turned from the tangent.
        #[serde(default)]
        #[schemars(range(min = 0.0, max = 180.0))]
        spread: f32,
    },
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
