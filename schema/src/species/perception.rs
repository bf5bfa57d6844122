//! What a fish can sense (docs/model.md, "Perception"): vision with sensory honesty.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Vision: a fish sees only inside its range and field of view.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Perception {
    /// How far the fish sees, in metres; also how far ahead it predicts collisions.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub range: f32,
    /// Field of view in degrees, centred on the heading (360 sees all around).
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 360.0))]
    pub fov: f32,
    /// The tags this fish pays attention to. Guards (`visible(prey)`), behaviours and
    /// motivations may only name tags listed here; `kin` means fish of its own species.
    #[serde(default)]
    pub sees: Vec<String>,
}
