//! Behaviours (docs/model.md, "Behaviours"): steering
//! primitives, each producing one force.
//!
//! A new kind is a variant of [`Behaviour`] with its parameter type (each optional key
//! with its serde `default`, the one place a default is written: the schema, the
//! reference and the editor's template read it), a runtime module, and one registration
//! there; [`BehaviourKind`] and every list of kinds derive from the enum.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One named behaviour under `[behaviours.NAME]`, an instance of a built-in steering
/// primitive chosen by `kind`. States blend behaviours by name with weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, strum::EnumDiscriminants)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[strum_discriminants(
    name(BehaviourKind),
    doc = "The kind of a [`Behaviour`], as written after `kind =`.",
    derive(
        strum::EnumIter,
        strum::IntoStaticStr,
        strum::EnumString,
        strum::Display
    ),
    strum(serialize_all = "snake_case")
)]
pub enum Behaviour {
    /// Reynolds' wander: a jittered point on a sphere projected ahead of the fish.
    Wander(Wander),
    /// Reynolds' boids: separation, alignment and cohesion over visible school mates.
    School(School),
    /// Pursuit of the predicted prey position `p + r·d·v`; eats on contact.
    Hunt(Hunt),
    /// Steer straight away from the nearest visible threats at full speed.
    Flee(Flee),
    /// Steer away from where the threats will be (`p + r·d·v`).
    Evade(Evade),
    /// Approach a threat, circle it at a distance and harass it.
    Mob(Mob),
    /// Steer towards a fixed point at full speed.
    Seek(Seek),
    /// Steer towards a fixed point, slowing down inside a radius.
    Arrive(Arrive),
    /// Extra avoidance of obstacles, walls, terrain and other fish, on top of the
    /// always-on avoidance every fish has.
    Avoid(Avoid),
    /// Seek the nearest food item in view (the scene's `[[food]]`) and eat it on
    /// contact, topping up `decay_topup` motivations by its value. Needs `food` in
    /// `perception.sees`.
    Forage(Forage),
    /// Steer away from where an event last came from (the nearest fish that emitted it
    /// to this one: flee from the alarm's origin), or towards it.
    Source(Source),
    /// The heading change at a burst-and-coast kick, as Calovi et al. (2018) measured it
    /// in rummy-nose tetras: repulsion from the tank's wall, attraction to and alignment
    /// with the nearest mate, each a function of distance and angles, plus noise. The
    /// fish swims the new heading; for a species with a `burst_coast` gait.
    KickTurn(KickTurn),
}

/// Parameters of `kick_turn` (Calovi et al. 2018, "PLOS Computational Biology" 14: e1005933), in
/// radians per kick and metres. With `d` the distance to the nearest mate, `ψ` the angle
/// at which the fish sees it, `Δφ` their heading difference, `r_w` the distance to the
/// wall and `θ_w` the heading against the wall's normal, the kick turns the heading by
///
/// ```text
/// δφ = γ_R (1 − α f_w/γ_w) g + f_w(r_w) O_w(θ_w)
///    + F_Att(d) O_Att(ψ) E_Att(Δφ) + F_Ali(d) O_Ali(Δφ) E_Ali(ψ)
/// f_w = γ_w e^(−(r_w/l_w)²),   F_Att = γ_Att (d − d₀)/d₀ / (1 + (d/l_Att)²),
/// F_Ali = γ_Ali (1 + d/d₀′) e^(−(d/l_Ali)²)
/// ```
///
/// with `g` a standard normal draw. Each angular function is a short Fourier series
/// whose coefficients are keys, scaled so that its mean square over the circle is 1:
/// `O_w ∝ sin θ (1 + a₁ cos θ + a₂ cos 2θ)`, `O_Att ∝ sin ψ (1 + a₁ cos ψ + a₂ cos 2ψ)`,
/// `E_Att ∝ 1 + b₁ cos Δφ + b₂ cos 2Δφ`, `O_Ali ∝ sin Δφ (1 + a₁ cos Δφ + a₂ cos 2Δφ)`,
/// `E_Ali ∝ 1 + b₁ cos ψ + b₂ cos 2ψ`. The defaults are the published values for a pair
/// of fish 3 cm long in a tank 25 cm in radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct KickTurn {
    /// `γ_R`: the noise's standard deviation far from the wall, radians per kick.
    #[serde(default = "kick_noise")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub noise: f32,
    /// α: how much of the noise the wall takes away right at it (0 to 1).
    #[serde(default = "kick_noise_at_wall")]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub noise_at_wall: f32,
    /// `γ_w`: the wall's repulsion right at it, radians per kick.
    #[serde(default = "kick_wall")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub wall: f32,
    /// `l_w`: how far from the wall its repulsion reaches, in metres.
    #[serde(default = "kick_wall_range")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub wall_range: f32,
    /// `[a₁, a₂]` of the wall's angular function `O_w(θ_w)`.
    #[serde(default = "kick_wall_angle")]
    pub wall_angle: [f32; 2],
    /// `γ_Att`: the attraction to the nearest mate, radians per kick.
    #[serde(default = "kick_attraction")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub attraction: f32,
    /// d₀: the distance at which attraction turns into repulsion, in metres.
    #[serde(default = "kick_mate_distance")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub attraction_distance: f32,
    /// `l_Att`: the distance over which attraction fades, in metres.
    #[serde(default = "kick_mate_range")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub attraction_range: f32,
    /// `[a₁, a₂]` of `O_Att(ψ)`, the attraction's dependence on where the mate is seen.
    #[serde(default = "kick_attraction_view")]
    pub attraction_view: [f32; 2],
    /// `[b₁, b₂]` of `E_Att(Δφ)`, its dependence on the heading difference.
    #[serde(default = "kick_attraction_heading")]
    pub attraction_heading: [f32; 2],
    /// `γ_Ali`: the alignment with the nearest mate, radians per kick.
    #[serde(default = "kick_alignment")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub alignment: f32,
    /// d₀′: the distance scale of the alignment's growth, in metres.
    #[serde(default = "kick_mate_distance")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub alignment_distance: f32,
    /// `l_Ali`: the distance over which alignment fades, in metres.
    #[serde(default = "kick_mate_range")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub alignment_range: f32,
    /// `[a₁, a₂]` of `O_Ali(Δφ)`, the alignment's dependence on the heading difference.
    #[serde(default = "kick_alignment_heading")]
    pub alignment_heading: [f32; 2],
    /// `[b₁, b₂]` of `E_Ali(ψ)`, its dependence on where the mate is seen.
    #[serde(default = "kick_alignment_view")]
    pub alignment_view: [f32; 2],
    /// Tags of the mates it reacts to; empty means `kin` (its own species).
    #[serde(default)]
    pub with: Vec<String>,
}

fn kick_noise() -> f32 {
    0.45
}
fn kick_noise_at_wall() -> f32 {
    2.0 / 3.0
}
fn kick_wall() -> f32 {
    0.15
}
fn kick_wall_range() -> f32 {
    0.06
}
fn kick_wall_angle() -> [f32; 2] {
    [0.0, 0.7]
}
fn kick_attraction() -> f32 {
    0.12
}
fn kick_mate_distance() -> f32 {
    0.03
}
fn kick_mate_range() -> f32 {
    0.2
}
fn kick_attraction_view() -> [f32; 2] {
    [-0.33, 0.0]
}
fn kick_attraction_heading() -> [f32; 2] {
    [-0.48, -0.31]
}
fn kick_alignment() -> f32 {
    0.045
}
fn kick_alignment_heading() -> [f32; 2] {
    [0.0, 0.3]
}
fn kick_alignment_view() -> [f32; 2] {
    [0.6, -0.32]
}

/// Parameters of `source`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Source {
    /// The event whose origin the fish heeds: one emitted with an `emit` action (or the
    /// built-in `kin_eaten`, which comes from where the kin was caught). The fish hears
    /// it from any fish within the emitter's range, whether or not a transition waits
    /// for it, and remembers where the nearest emitter was when it last heard it.
    pub event: String,
    /// Away from the origin at full speed (`true`), or towards it at cruise speed.
    #[serde(default = "yes")]
    pub away: bool,
}

/// Parameters of `forage`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Forage {
    /// Within this many metres of its food the fish slows down to pick it up.
    #[serde(default = "half")]
    #[schemars(range(min = 0.0, max = 100.0))]
    pub slowing_radius: f32,
}

/// Parameters of `wander`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Wander {
    /// Radius of the large sphere the wander target lives on, in metres.
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub radius: f32,
    /// How far ahead of the fish that sphere is projected, in metres.
    #[serde(default = "two")]
    #[schemars(range(min = 0.0))]
    pub distance: f32,
    /// Radius of the small sphere of random displacement added each second.
    #[serde(default = "half")]
    #[schemars(range(min = 0.0))]
    pub jitter: f32,
}

/// Parameters of `school`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct School {
    /// Weight of separation: steer away from mates that are too close. Low → tight school.
    #[serde(default = "one")]
    #[schemars(range(min = 0.0))]
    pub separation: f32,
    /// Weight of alignment: match the mates' heading. Low → a loose shoal.
    #[serde(default = "one")]
    #[schemars(range(min = 0.0))]
    pub alignment: f32,
    /// Weight of cohesion: steer towards the mates' centre.
    #[serde(default = "one")]
    #[schemars(range(min = 0.0))]
    pub cohesion: f32,
    /// Mates closer than this, in metres, push apart: one just inside a little, one within
    /// 0.8 of it in full. A state that blends several schools crowds by the widest.
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub spacing: f32,
    /// Tags of the fish to school with; empty means `kin` (its own species).
    #[serde(default)]
    pub with: Vec<String>,
    /// How the school is steered: `boids` (the weights above, Reynolds) or `zones`
    /// (Couzin et al. 2002: repulsion, orientation and attraction zones around the fish,
    /// the field of view as its blind angle; the weights above are then unused).
    #[serde(default)]
    pub model: SchoolModel,
    /// Zone model: radius `r_r` of the zone of repulsion, in metres. Mates inside it are
    /// avoided, and nothing else counts while any is there.
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub repulsion: f32,
    /// Zone model: width `Δr_o` of the zone of orientation beyond `repulsion`, in metres:
    /// the fish aligns with mates in it.
    #[serde(default = "two")]
    #[schemars(range(min = 0.0))]
    pub orientation: f32,
    /// Zone model: width `Δr_a` of the zone of attraction beyond the zone of
    /// orientation, in metres: the fish heads for mates in it. The three zones together
    /// should lie within `perception.range`, since nothing farther is seen.
    #[serde(default = "ten")]
    #[schemars(range(min = 0.0))]
    pub attraction: f32,
    /// Zone model: angular noise as a rate, in radians per √second: at each decision
    /// the desired direction turns by a random angle of standard deviation
    /// `noise_rate · √t` about a random axis across it (t the seconds since the last
    /// decision), so that the variance it adds over a second does not depend on the step. Default 0.158, Couzin et al.'s
    /// σ = 0.05 rad at their step τ = 0.1 s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub noise_rate: Option<f32>,
    /// Zone model, the older form of `noise_rate`: `σ` in radians *per step*, which made
    /// the same fish another animal at another `dt`. Still read: a scene converts it at
    /// its own `dt` to `noise_rate = σ / √dt` and warns with that value (a species used
    /// outside a scene is read at τ = 0.1 s). Write `noise_rate` instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 3.2))]
    pub noise: Option<f32>,
    /// Zone model: seconds between the fish's decisions, Couzin et al.'s τ (default
    /// 0.1). At each decision the fish reads its zones, takes its desired direction
    /// turned by the noise gathered since the last one, and holds it until the next,
    /// turning towards it meanwhile: so a step finer than τ films the same animal more
    /// often instead of making another. A step of τ or more decides every step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 10.0))]
    pub decision_interval: Option<f32>,
}

impl School {
    /// The step at which a per-step `noise` is read when no scene gave its own: Couzin et
    /// al.'s τ, in seconds.
    pub const NOISE_REFERENCE_DT: f32 = 0.1;

    /// The default `noise_rate`: σ = 0.05 rad at τ = 0.1 s, in radians per √second.
    pub const DEFAULT_NOISE_RATE: f32 = 0.158_113_88;

    /// Seconds between a zone-model fish's decisions: `decision_interval`, else
    /// [`School::NOISE_REFERENCE_DT`].
    #[must_use]
    pub fn decision_interval(&self) -> f32 {
        self.decision_interval.unwrap_or(Self::NOISE_REFERENCE_DT)
    }

    /// The heading's rotational noise in radians per √second: `noise_rate`, else the
    /// per-step `noise` read at a step of `dt` seconds, else the default.
    #[must_use]
    pub fn noise_rate_at(&self, dt: f32) -> f32 {
        match (self.noise_rate, self.noise) {
            (Some(rate), _) => rate,
            (None, Some(per_step)) => per_step / dt.sqrt(),
            (None, None) => Self::DEFAULT_NOISE_RATE,
        }
    }
}

/// How `school` steers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SchoolModel {
    /// Weighted separation, alignment and cohesion over every mate in view (Reynolds).
    #[default]
    Boids,
    /// Zones of repulsion, orientation and attraction (Couzin et al. 2002).
    Zones,
}

/// Parameters of `hunt`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Hunt {
    /// Tags of the fish it hunts and eats (each must be in `perception.sees`).
    pub eats: Vec<String>,
    /// The prediction ratio `r` of `p' = p + r·d·v`: 0 chases where the prey is.
    #[serde(default = "tenth")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub prediction: f32,
    /// How much a prey's isolation (stragglers, odd ones out) counts against its distance
    /// when choosing a target; 0 always takes the nearest.
    #[serde(default = "half")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub straggler_bias: f32,
    /// Switch to another prey only when it scores better by this factor, so the hunter
    /// does not dither between two.
    #[serde(default = "switch_ratio")]
    #[schemars(range(min = 1.0, max = 10.0))]
    pub switch_ratio: f32,
}

/// Parameters of `flee`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Flee {
    /// Tags of the fish to get away from (each must be in `perception.sees`).
    pub from: Vec<String>,
    /// Ignored by `flee` (it steers away from where threats are); accepted so that a
    /// table can switch between `flee` and `evade` by its `kind` alone.
    #[serde(default = "tenth")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub prediction: f32,
}

/// Parameters of `evade`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Evade {
    /// Tags of the fish to get away from (each must be in `perception.sees`).
    pub from: Vec<String>,
    /// Prediction ratio `r`: evade the threat's position `p + r·d·v`.
    #[serde(default = "tenth")]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub prediction: f32,
}

/// Parameters of `mob`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Mob {
    /// Tags of the fish to harass (each must be in `perception.sees`).
    pub targets: Vec<String>,
    /// Distance in metres at which to circle the target.
    #[serde(default = "two")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub distance: f32,
}

/// Parameters of `seek`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Seek {
    /// The point to swim to, in world coordinates (metres).
    pub point: [f32; 3],
}

/// Parameters of `arrive`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Arrive {
    /// The point to swim to, in world coordinates (metres).
    pub point: [f32; 3],
    /// Inside this radius the fish slows down, in metres.
    #[serde(default = "two")]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub slowing_radius: f32,
}

/// Parameters of `avoid`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "each switch is a separate, user-facing key"
)]
pub struct Avoid {
    /// Avoid spherical obstacles.
    #[serde(default = "yes")]
    pub obstacles: bool,
    /// Avoid the six walls of the world box.
    #[serde(default = "yes")]
    pub walls: bool,
    /// Avoid the terrain heightfield.
    #[serde(default = "yes")]
    pub terrain: bool,
    /// Avoid bumping into other fish.
    #[serde(default = "yes")]
    pub fish: bool,
}

fn one() -> f32 {
    1.0
}
fn two() -> f32 {
    2.0
}
fn half() -> f32 {
    0.5
}
fn ten() -> f32 {
    10.0
}
fn tenth() -> f32 {
    0.1
}
fn switch_ratio() -> f32 {
    1.5
}
fn yes() -> bool {
    true
}

impl Behaviour {
    /// The key this behaviour's tag list lives under and the tags, for validation.
    #[must_use]
    pub fn tags(&self) -> Option<(&'static str, &[String])> {
        match self {
            Self::School(s) => Some(("with", &s.with)),
            Self::Hunt(h) => Some(("eats", &h.eats)),
            Self::Flee(f) => Some(("from", &f.from)),
            Self::Evade(e) => Some(("from", &e.from)),
            Self::Mob(m) => Some(("targets", &m.targets)),
            Self::KickTurn(k) => Some(("with", &k.with)),
            Self::Wander(_)
            | Self::Seek(_)
            | Self::Arrive(_)
            | Self::Avoid(_)
            | Self::Forage(_)
            | Self::Source(_) => None,
        }
    }

    /// Whether an empty tag list means its own kind (`kin`): a school's and a kick
    /// turn's mates, rather than nothing to act on.
    #[must_use]
    pub fn untagged_means_kin(&self) -> bool {
        matches!(self, Self::School(_) | Self::KickTurn(_))
    }

    /// The `kind` name as written in files.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        BehaviourKind::from(self).into()
    }

    /// A behaviour of `kind` with every key at its default (tag lists empty, points at
    /// the tank's middle height): what the editor inserts for a new behaviour. The
    /// defaults are serde's (the `default` of each field): only the keys a file must
    /// write are given here.
    ///
    /// # Panics
    /// Never: every kind's required keys are given (a test builds every kind's).
    #[must_use]
    pub fn template(kind: BehaviourKind) -> Self {
        let mut table = toml::Table::new();
        let name: &'static str = kind.into();
        table.insert("kind".into(), name.into());
        // The keys some kind requires; a kind ignores those it does not have.
        table.insert("eats".into(), toml::Value::Array(Vec::new()));
        table.insert("from".into(), toml::Value::Array(Vec::new()));
        table.insert("targets".into(), toml::Value::Array(Vec::new()));
        let middle = vec![0.0.into(), 2.0.into(), 0.0.into()];
        table.insert("point".into(), toml::Value::Array(middle));
        table.insert("event".into(), "alarm".into());
        Self::deserialize(toml::Value::Table(table))
            .expect("every kind's required keys are given above (tested)")
    }
}

#[cfg(test)]
mod tests {
    use strum::IntoEnumIterator as _;

    use super::*;

    #[test]
    fn every_kind_has_a_template_of_its_kind_with_serdes_defaults() {
        for kind in BehaviourKind::iter() {
            let template = Behaviour::template(kind);
            assert_eq!(BehaviourKind::from(&template), kind);
        }
        let Behaviour::School(school) = Behaviour::template(BehaviourKind::School) else {
            panic!("a school");
        };
        let written: Behaviour =
            toml::from_str("kind = \"school\"").expect("defaults fill the rest");
        assert_eq!(Behaviour::School(school), written);
    }
}
