//! A species compiled for the runtime: tags resolved to scene-wide bitmasks, behaviour and
//! motivation parameters in flat form.

use shoal_schema::species::{Behaviour, KIN_TAG};
use shoal_schema::{Machine, Species, SwimParams};

use crate::body::locomotion::Limits;
use crate::body::steering::{self, Agent, Needs};
use crate::mind::guard::Guard;
use crate::mind::machine;
use crate::mind::motivation::{MAX_MOTIVATIONS, Model};
use crate::perception::cos_half_fov;
use crate::perception::senses::{MAX_SLOTS, mask};
use crate::perception::zones::Zones;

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
    /// Too many states or transitions for the fish record's 16-bit state.
    #[error(
        "species `{species}` has {states} states and {transitions} transitions; the runtime supports at most 65,534 of each"
    )]
    TooLargeMachine {
        /// The species.
        species: String,
        /// How many states.
        states: usize,
        /// How many transitions.
        transitions: usize,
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
    pub motivations: Vec<Model>,
    /// Behaviours in declaration order.
    pub behaviours: Vec<BehaviourPlan>,
    /// Per state: does it hunt (for the feeding multiplier of others' fear)?
    pub hunting_states: Vec<bool>,
    /// Per state, the transitions that can leave it, in priority order.
    pub exits: Vec<Vec<u16>>,
    /// Every transition's guard, in the runtime's form.
    pub guards: Vec<Guard>,
    /// Cosine of half the field of view (−1 for all round).
    pub cos_half_fov: f32,
    /// Largest separation spacing of its school behaviours.
    pub spacing: f32,
    /// Slots it eats.
    pub eats_slots: u8,
    /// The first hunt behaviour's `straggler_bias` (0 without one).
    pub straggler_bias: f32,
    /// The first hunt behaviour's `switch_ratio` (1 without one).
    pub switch_ratio: f32,
    /// Swim parameters.
    pub swim: SwimParams,
    /// The zones of the first school that uses the zone model, and the slots it schools
    /// with.
    pub zones: Option<(Zones, u8)>,
    /// Whether anything reads the nearest fish of a slot (evade, mob, `nearest(tag)`).
    pub reads_nearest: bool,
    /// The body's limits, for the integrator.
    pub limits: Limits,
    /// Its steering gain (see [`Agent::gain`]).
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

impl SpeciesPlan {
    /// Compiles a species against the scene's tag table.
    ///
    /// # Errors
    /// More sensed tags or motivations than the runtime's fixed-size buffers hold.
    pub fn new(species: &Species, tags: &mut TagTable) -> Result<Self, PlanError> {
        let file = &species.file;
        check_limits(species)?;
        let sees = &file.perception.sees;
        let kin_slot = sees.iter().position(|t| t == KIN_TAG);
        let behaviours = behaviour_plans(species, kin_slot);
        let machine: &Machine = &species.machine;
        let needs: Vec<Needs> = behaviours
            .iter()
            .map(|b| steering::needs(&b.behaviour))
            .collect();
        let hunting_states = machine
            .states
            .iter()
            .map(|s| {
                s.behaviours
                    .iter()
                    .any(|&(b, w)| w > 0.0 && needs[b].prey.is_some())
            })
            .collect();
        let slots_where = |f: fn(&Needs) -> bool| {
            behaviours
                .iter()
                .zip(&needs)
                .filter(|(_, n)| f(n))
                .fold(0, |m, (b, _)| m | b.slots)
        };
        let prey = needs.iter().find_map(|n| n.prey);
        let zones = needs
            .iter()
            .zip(&behaviours)
            .find_map(|(n, b)| n.zones.map(|z| (z, b.slots)));
        Ok(Self {
            tag_bits: file.tags.iter().fold(0, |m, t| m | tags.bit(t)),
            slot_bits: sees
                .iter()
                .map(|t| if t == KIN_TAG { 0 } else { tags.bit(t) })
                .collect(),
            kin_slot,
            motivations: file
                .motivations
                .values()
                .map(|m| Model::new(m, sees))
                .collect(),
            hunting_states,
            exits: machine::exits(machine),
            guards: machine::guards(machine),
            cos_half_fov: cos_half_fov(file.perception.fov),
            spacing: needs.iter().filter_map(|n| n.spacing).fold(0.0, f32::max),
            eats_slots: slots_where(|n| n.prey.is_some()),
            reads_nearest: needs.iter().any(|n| n.nearest) || guards_read_nearest(machine),
            zones,
            straggler_bias: prey.map_or(0.0, |p| p.straggler_bias),
            switch_ratio: prey.map_or(1.0, |p| p.switch_ratio),
            swim: species.swim,
            limits: Limits::of(&file.body),
            steer_gain: Agent::steer_gain(file.body.max_force, file.body.max_speed),
            behaviours,
            species: species.clone(),
        })
    }

    /// Which of this species' sensed slots a fish of `other` (index `other_index`) fills.
    #[must_use]
    pub(crate) fn slots_for(
        &self,
        own_index: usize,
        other: &SpeciesPlan,
        other_index: usize,
    ) -> u8 {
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

/// Refuses a species the runtime's fixed-size buffers cannot hold.
fn check_limits(species: &Species) -> Result<(), PlanError> {
    let file = &species.file;
    if file.perception.sees.len() > MAX_SLOTS {
        return Err(PlanError::TooManyTags {
            species: file.name.clone(),
            count: file.perception.sees.len(),
        });
    }
    let (states, transitions) = (
        species.machine.states.len(),
        species.machine.transitions.len(),
    );
    if states >= usize::from(u16::MAX) || transitions >= usize::from(u16::MAX) {
        return Err(PlanError::TooLargeMachine {
            species: file.name.clone(),
            states,
            transitions,
        });
    }
    if file.motivations.len() > MAX_MOTIVATIONS {
        return Err(PlanError::TooManyMotivations {
            species: file.name.clone(),
            count: file.motivations.len(),
        });
    }
    Ok(())
}

/// The species' behaviours with their tags as slots: a school without `with` schools
/// with its own kind.
fn behaviour_plans(species: &Species, kin_slot: Option<usize>) -> Vec<BehaviourPlan> {
    let sees = &species.file.perception.sees;
    species
        .file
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
        .collect()
}

/// Whether any guard asks for `nearest(tag)`.
fn guards_read_nearest(machine: &Machine) -> bool {
    machine
        .transitions
        .iter()
        .flat_map(|t| &t.guard.ops)
        .any(|op| matches!(op, shoal_schema::expr::Op::Nearest(_)))
}
