//! Motivations (docs/model.md, "Motivations"):
//! continuous values in [0, 1] that drive behaviour selection.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One motivation, chosen by its `model`. A species declares any number of them under
/// `[motivations.NAME]`; guards read them by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, strum::EnumDiscriminants)]
#[serde(tag = "model", rename_all = "snake_case")]
#[strum_discriminants(
    name(MotivationModel),
    doc = "The model of a [`Motivation`], as written after `model =`.",
    derive(
        strum::EnumIter,
        strum::IntoStaticStr,
        strum::EnumString,
        strum::Display
    ),
    strum(serialize_all = "snake_case")
)]
pub enum Motivation {
    /// Hunger, the paper's decay-and-top-up model: food decays each step
    /// (`food -= digest_rate · dt · food`), eating adds the prey's `food_value` up to
    /// `appetite`, and the value is `1 − food / appetite`.
    DecayTopup(DecayTopup),
    /// Fear, the paper's proximity model: `min(Σ comfort_zone / distance, 1)` over the
    /// feared fish in view, with a larger zone for a feeding predator.
    Proximity(Proximity),
    /// Any other drive, in data: a level whose rate of change per second is an
    /// expression in the guard language over the species' motivations, perception and
    /// state (`"0.02 * (1 - hunger)"`, `"in(flee) * 0.3 - 0.1"`), clamped to [0, 1].
    Level(Level),
}

/// Parameters of the `level` model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Level {
    /// Rate of change per second, an expression in the guard language. It reads the
    /// motivations as they were at the end of the last step.
    pub rate: String,
    /// The value when the fish is spawned.
    #[serde(default)]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub initial: f32,
}

/// Parameters of the `decay_topup` (hunger) model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct DecayTopup {
    /// Fraction of the food in the gut digested per second.
    #[schemars(range(min = 0.0, max = 10.0))]
    pub digest_rate: f32,
    /// How much food fills the fish; the motivation is 0 when food reaches it.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub appetite: f32,
    /// The motivation's value when the fish is spawned, 0 (full) to 1 (starving).
    #[serde(default = "default_initial")]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub initial: f32,
}

fn default_initial() -> f32 {
    0.5
}

/// Parameters of the `proximity` (fear) model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Proximity {
    /// Distance in metres at which one feared fish alone brings the value to 1.
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub comfort_zone: f32,
    /// The comfort zone is multiplied by this while the feared fish is hunting.
    #[serde(default = "default_feeding_multiplier")]
    #[schemars(range(min = 1.0, max = 100.0))]
    pub feeding_multiplier: f32,
    /// Tags of the fish that cause this fear (each must be in `perception.sees`).
    #[serde(default)]
    pub fears: Vec<String>,
}

fn default_feeding_multiplier() -> f32 {
    2.0
}

impl Motivation {
    /// The `model` name as written in files.
    #[must_use]
    pub fn model(&self) -> &'static str {
        MotivationModel::from(self).into()
    }

    /// A motivation of `model` with starting values (feared tags empty): what the editor
    /// inserts for a new motivation.
    #[must_use]
    pub fn template(model: MotivationModel) -> Self {
        match model {
            MotivationModel::DecayTopup => Self::DecayTopup(DecayTopup {
                digest_rate: 0.03,
                appetite: 1.0,
                initial: default_initial(),
            }),
            MotivationModel::Proximity => Self::Proximity(Proximity {
                comfort_zone: 1.0,
                feeding_multiplier: default_feeding_multiplier(),
                fears: Vec::new(),
            }),
            MotivationModel::Level => Self::Level(Level {
                rate: "0.01".into(),
                initial: 0.0,
            }),
        }
    }

    /// The tags this motivation reads, for validation.
    #[must_use]
    pub fn tags(&self) -> &[String] {
        match self {
            Self::DecayTopup(_) | Self::Level(_) => &[],
            Self::Proximity(p) => &p.fears,
        }
    }
}
