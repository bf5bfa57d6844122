//! Behaviour selection (docs/model.md, "Behaviour selection"): states that blend
//! behaviours, and guarded transitions.

use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::color::Color;

/// The name a transition's `from` takes to leave any state.
pub const ANY_STATE: &str = "any";

/// One state of the species' state machine, under `[states.NAME]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
pub struct State {
    /// Behaviours active in this state, by name, with their weights: the steering force is
    /// the weighted sum ("flee + school = fleeing school"). Avoidance is always on besides.
    #[serde(default)]
    pub behaviours: IndexMap<String, f32>,
    /// Colour of fish in this state in the editor's debug overlay.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<Color>,
    /// What this state is for, shown in the editor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// A guarded transition between two states, one `[[transitions]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Transition {
    /// State the transition leaves, or `any` to leave every state but `to`.
    pub from: String,
    /// State the transition enters.
    pub to: String,
    /// Guard expression, e.g. `"scared"` or `"hunger > 0.7 and visible(prey) > 0"`; the
    /// transition fires when it is non-zero.
    pub when: String,
    /// Higher fires first when several guards hold in the same step (fear before hunger).
    #[serde(default)]
    pub priority: i32,
}
