//! A species compiled for the runtime: tags resolved to scene-wide bitmasks, behaviour and
//! motivation parameters in flat form.

use shoal_schema::species::{Behaviour, KIN_TAG, Motivation};
use shoal_schema::{Machine, Species, SwimParams};

use crate::body::locomotion::Limits;

/// Most tags one species may pay attention to (bits of a `u8` mask).
pub const MAX_SLOTS: usize = 8;
/// Most motivations one species may declare.
pub const MAX_MOTIVATIONS: usize = 8;

/// Why a species cannot run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// Too many sensed tags.
    #[error(
        "species `{species}`: `perception.sees` lists {count} tags; the runtime supports at most {MAX_SLOTS}"
    )]
    TooManyTags {
        /// The species.
        species: String,
        /// How many.
        count: usize,
    },
    /// Too many motivations.
    #[error(
        "species `{species}` declares {count} motivations; the runtime supports at most {MAX_MOTIVATIONS}"
    )]
    TooManyMotivations {
        /// The species.
        species: String,
        /// How many.
        count: usize,
    },
}

/// A motivation model with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotivationPlan {
    /// Hunger: decay and top-up.
    DecayTopup {
        /// Fraction digested per second.
        digest_rate: f32,
        /// Food at which the value is 0.
        appetite: f32,
    },
    /// Fear: proximity of feared fish.
    Proximity {
        /// Comfort zone in metres.
        comfort_zone: f32,
        /// Multiplier for a hunting feared fish.
        feeding_multiplier: f32,
        /// Sensed-tag slots that cause it.
        slots: u8,
    },
}

impl MotivationPlan {
    /// The value of this motivation given what a fish keeps of it ([`Fish::drive`]).
    ///
    /// [`Fish::drive`]: crate::world::Fish::drive
    #[must_use]
    pub fn value(&self, drive: f32) -> f32 {
        match *self {
            Self::DecayTopup { appetite, .. } => crate::mind::motivation::hunger(drive, appetite),
            Self::Proximity { .. } => drive,
        }
    }

    /// The model of a declared motivation, its tags turned into slots of `sees`.
    #[must_use]
    pub fn new(m: &Motivation, sees: &[String]) -> Self {
        match m {
            Motivation::DecayTopup(d) => Self::DecayTopup {
                digest_rate: d.digest_rate,
                appetite: d.appetite,
            },
            Motivation::Proximity(p) => Self::Proximity {
                comfort_zone: p.comfort_zone,
                feeding_multiplier: p.feeding_multiplier,
                slots: mask(sees, &p.fears),
            },
        }
    }
}

/// A behaviour with its tag lists turned into slot masks.
#[derive(Debug, Clone, PartialEq)]
pub struct BehaviourPlan {
    /// The primitive and its parameters, as written.
    pub behaviour: Behaviour,
    /// Slots of the tags it acts on (school mates, prey, threats, mob targets).
    pub slots: u8,
}

/// One species as the runtime runs it.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeciesPlan {
    /// The validated species.
    pub species: Species,
    /// Scene-wide tag bits this species carries.
    pub tag_bits: u64,
    /// Scene-wide tag bits per sensed slot; `kin` is handled by species identity.
    pub slot_bits: Vec<u64>,
    /// Which slot, if any, is `kin`.
    pub kin_slot: Option<usize>,
    /// Motivations in declaration order.
    pub motivations: Vec<MotivationPlan>,
    /// Behaviours in declaration order.
    pub behaviours: Vec<BehaviourPlan>,
    /// Per state: does it hunt (for the feeding multiplier of others' fear)?
    pub hunting_states: Vec<bool>,
    /// Per state, the transitions that can leave it, in priority order.
    pub exits: Vec<Vec<u16>>,
    /// Every transition's guard, in the runtime's form.
    pub guards: Vec<crate::mind::guard::Guard>,
    /// Cosine of half the field of view (−1 for all round).
    pub cos_half_fov: f32,
    /// Largest separation spacing of its school behaviours.
    pub spacing: f32,
    /// Slots that school behaviours school with.
    pub school_slots: u8,
    /// Slots it eats.
    pub eats_slots: u8,
    /// The first hunt behaviour's `straggler_bias` (0 without one).
    pub straggler_bias: f32,
    /// The first hunt behaviour's `switch_ratio` (1 without one).
    pub switch_ratio: f32,
    /// Swim parameters.
    pub swim: SwimParams,
    /// Whether anything reads the nearest fish of a slot (evade, mob, `nearest(tag)`).
    pub reads_nearest: bool,
    /// The body's limits, for the integrator.
    pub limits: Limits,
    /// Its steering gain (see [`crate::body::steering::Agent::gain`]).
    pub steer_gain: f32,
}

/// Scene-wide tag names, each a bit.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TagTable {
    names: Vec<String>,
}

impl TagTable {
    /// The bit of a tag, adding it if new (up to 64 tags per scene).
    pub fn bit(&mut self, tag: &str) -> u64 {
        let i = self.names.iter().position(|t| t == tag).unwrap_or_else(|| {
            self.names.push(tag.to_owned());
            self.names.len() - 1
        });
        if i < 64 { 1 << i } else { 0 }
    }
}

fn mask(sees: &[String], tags: &[String]) -> u8 {
    tags.iter()
        .filter_map(|t| sees.iter().position(|s| s == t))
        .fold(0, |m, i| m | (1 << i))
}

impl SpeciesPlan {
    /// Compiles a species against the scene's tag table.
    ///
    /// # Errors
    /// More sensed tags or motivations than the runtime's fixed-size buffers hold.
    #[expect(
        clippy::too_many_lines,
        reason = "one pass over the species file, in its order"
    )]
    pub fn new(species: &Species, tags: &mut TagTable) -> Result<Self, PlanError> {
        let file = &species.file;
        let sees = &file.perception.sees;
        if sees.len() > MAX_SLOTS {
            return Err(PlanError::TooManyTags {
                species: file.name.clone(),
                count: sees.len(),
            });
        }
        if file.motivations.len() > MAX_MOTIVATIONS {
            return Err(PlanError::TooManyMotivations {
                species: file.name.clone(),
                count: file.motivations.len(),
            });
        }
        let tag_bits = file.tags.iter().fold(0, |m, t| m | tags.bit(t));
        let slot_bits = sees
            .iter()
            .map(|t| if t == KIN_TAG { 0 } else { tags.bit(t) })
            .collect();
        let motivations = file
            .motivations
            .values()
            .map(|m| MotivationPlan::new(m, sees))
            .collect();
        let kin_slot = sees.iter().position(|t| t == KIN_TAG);
        let behaviours: Vec<BehaviourPlan> = file
            .behaviours
            .values()
            .map(|b| {
                let slots = match b {
                    Behaviour::School(s) if s.with.is_empty() => kin_slot.map_or(0, |k| 1 << k),
                    _ => b.tags().map_or(0, |(_, tags)| mask(sees, tags)),
                };
                BehaviourPlan {
                    behaviour: b.clone(),
                    slots,
                }
            })
            .collect();
        let machine: &Machine = &species.machine;
        let hunting_states = machine
            .states
            .iter()
            .map(|s| {
                s.behaviours
                    .iter()
                    .any(|&(b, w)| w > 0.0 && matches!(behaviours[b].behaviour, Behaviour::Hunt(_)))
            })
            .collect();
        let spacing = behaviours
            .iter()
            .filter_map(|b| match &b.behaviour {
                Behaviour::School(s) => Some(s.spacing),
                _ => None,
            })
            .fold(0.0, f32::max);
        let slots_of = |f: fn(&Behaviour) -> bool| {
            behaviours
                .iter()
                .filter(|b| f(&b.behaviour))
                .fold(0, |m, b| m | b.slots)
        };
        let school_slots = slots_of(|b| matches!(b, Behaviour::School(_)));
        let eats_slots = slots_of(|b| matches!(b, Behaviour::Hunt(_)));
        let reads_nearest = behaviours
            .iter()
            .any(|b| matches!(b.behaviour, Behaviour::Evade(_) | Behaviour::Mob(_)))
            || machine
                .transitions
                .iter()
                .flat_map(|t| &t.guard.ops)
                .any(|op| matches!(op, shoal_schema::expr::Op::Nearest(_)));
        let hunt = behaviours.iter().find_map(|b| match &b.behaviour {
            Behaviour::Hunt(h) => Some(h),
            _ => None,
        });
        let straggler_bias = hunt.map_or(0.0, |h| h.straggler_bias);
        let switch_ratio = hunt.map_or(1.0, |h| h.switch_ratio);
        let cos_half_fov = crate::perception::cos_half_fov(file.perception.fov);
        Ok(Self {
            species: species.clone(),
            tag_bits,
            slot_bits,
            kin_slot,
            motivations,
            behaviours,
            hunting_states,
            exits: crate::mind::machine::exits(machine),
            guards: crate::mind::machine::guards(machine),
            cos_half_fov,
            spacing,
            school_slots,
            eats_slots,
            reads_nearest,
            straggler_bias,
            switch_ratio,
            swim: species.swim,
            limits: Limits::of(&file.body),
            steer_gain: crate::body::steering::Agent::steer_gain(
                file.body.max_force,
                file.body.max_speed,
            ),
        })
    }

    /// Which of this species' sensed slots a fish of `other` (index `other_index`) fills.
    #[must_use]
    pub fn slots_for(&self, own_index: usize, other: &SpeciesPlan, other_index: usize) -> u8 {
        let mut m = 0_u8;
        for (s, bits) in self.slot_bits.iter().enumerate() {
            let hit = if Some(s) == self.kin_slot {
                own_index == other_index
            } else {
                bits & other.tag_bits != 0
            };
            if hit {
                m |= 1 << s;
            }
        }
        m
    }
}
