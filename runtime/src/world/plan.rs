//! A species compiled for the runtime: tags resolved to scene-wide bitmasks, behaviour and
//! motivation parameters in flat form.

use shoal_schema::species::{Behaviour, BuiltinEvent, FOOD_TAG, KIN_TAG, MAX_STATE_DEPTH};
use shoal_schema::{CompiledAction, Machine, Species, SwimParams};

use crate::body::gait::{self, BurstCoastPlan};
use crate::body::locomotion::Limits;
use crate::body::steering::{self, Agent, Needs};
use crate::mind::machine;
use crate::mind::motivation::{MAX_MOTIVATIONS, Model, Motive};
use crate::perception::cos_half_fov;
use crate::perception::senses::{MAX_SLOTS, Sums, mask};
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
    /// More events in the scene than the fish record's inbox holds.
    #[error(
        "the scene's species use {count} different events (built-in and emitted); the runtime supports at most 32"
    )]
    TooManyEvents {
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

/// A behaviour with its tag lists turned into slot masks.
#[derive(Debug, Clone, PartialEq)]
pub struct BehaviourPlan {
    /// The primitive and its parameters, as written.
    pub behaviour: Behaviour,
    /// Slots of the tags it acts on (school mates, prey, threats, mob targets).
    pub slots: u8,
    /// The scene-wide bit of the event it heeds (a `source`'s), else 0.
    pub event: u32,
}

/// One species as the runtime runs it.
#[derive(Debug, Clone, PartialEq)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "independent facts about a species, each read where its feature runs"
)]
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
    /// Per state, what a fish's step in it reads: how it moves, what it steers by, its
    /// ways out, whether it hunts or forages.
    pub states: Vec<StatePlan>,
    /// Per state, the transitions that can leave it, in priority order.
    pub exits: Vec<Vec<u16>>,
    /// Cosine of half the field of view (−1 for all round).
    pub cos_half_fov: f32,
    /// Slots it eats.
    pub eats_slots: u8,
    /// The first hunt behaviour's `straggler_bias` (0 without one).
    pub straggler_bias: f32,
    /// The first hunt behaviour's `switch_ratio` (1 without one).
    pub switch_ratio: f32,
    /// Swim parameters.
    pub swim: SwimParams,
    /// Its burst-and-coast gait, or `None` for the continuous one.
    pub gait: Option<BurstCoastPlan>,
    /// The zones of the first school that uses the zone model, and the slots it schools
    /// with.
    pub zones: Option<(Zones, u8)>,
    /// Whether anything reads the nearest fish of a slot (evade, mob, `nearest(tag)`).
    pub reads_nearest: bool,
    /// Per slot, the sums its behaviours and motivations read of it.
    pub slot_sums: [Sums; MAX_SLOTS],
    /// Per state: the state, then its ancestors, innermost first, padded with
    /// [`NO_STATE`].
    pub chains: Vec<[u16; MAX_STATE_DEPTH]>,
    /// Whether any state is nested (so fish keep their ancestors' clocks).
    pub nested: bool,
    /// Whether any parent keeps a history (so a transition into a parent may resume a
    /// child rather than land on its compiled entry).
    pub histories: bool,
    /// Per state, its children in file order (what a fish's history counts in).
    pub children: Vec<Vec<u16>>,
    /// Per event of the species' machine: its scene-wide bit.
    pub event_bits: Vec<u32>,
    /// The events it listens for, as bits: those it waits for and those it heeds.
    pub listens: u32,
    /// The events whose origin it keeps (for `source` behaviours and `heard(event)`), as
    /// bits.
    pub heeds: u32,
    /// The events it emits, as `(bit, farthest range)`.
    pub emits: Vec<(u32, f32)>,
    /// Whether any state or transition has actions.
    pub acts: bool,
    /// Whether any motivation is a `level`, whose rate reads the others.
    pub levels: bool,
    /// The slot of `food` in `perception.sees`, when it senses food.
    pub food_slot: Option<usize>,
    /// Whether the host moves it (`body.motion = "host"`): it neither thinks nor is
    /// integrated; [`crate::World::drive`] sets where it is.
    pub driven: bool,
}

/// "No state": the padding of a state's chain of ancestors.
pub const NO_STATE: u16 = u16::MAX;

/// Whether `state` is in `chain` (a leaf and its ancestors): active, for `in(state)`.
pub(crate) fn in_chain(chain: [u16; MAX_STATE_DEPTH], state: usize) -> bool {
    chain.iter().any(|&s| usize::from(s) == state)
}

/// Seconds since `state` was entered, for a fish in the leaf of `chain` with its
/// ancestors' `clocks` (by depth) and `time_in_state`; 0 when it is not active.
pub(crate) fn time_in_chain(
    chain: [u16; MAX_STATE_DEPTH],
    clocks: [f32; MAX_STATE_DEPTH - 1],
    time_in_state: f32,
    state: usize,
) -> f32 {
    let Some(level) = chain.iter().position(|&s| usize::from(s) == state) else {
        return 0.0;
    };
    let depth = chain.iter().take_while(|&&s| s != NO_STATE).count() - 1;
    match depth - level {
        d if d == depth => time_in_state,
        d => clocks[d],
    }
}

/// One state as a fish's step runs it, in one record: a step reads its state once.
#[derive(Debug, Clone, PartialEq)]
#[expect(
    clippy::struct_excessive_bools,
    reason = "what a state does, read once per fish per step: flags, not a state machine"
)]
pub struct StatePlan {
    /// The body as the state moves it.
    pub moves: StateMoves,
    /// Its blend: each of its behaviours with its weight, in the machine's order.
    pub blend: Box<[(BehaviourPlan, f32)]>,
    /// Its ways out as the pass tries them: [`SpeciesPlan::exits`] with each one's
    /// guard, event and target beside it.
    pub ways_out: Box<[machine::Exit]>,
    /// Whether it hunts (for the feeding multiplier of others' fear, and catching).
    pub hunting: bool,
    /// Whether it forages (eats food on contact).
    pub foraging: bool,
    /// Whether it steers its heading only, at its cruise speed (it blends a zone-model
    /// school): whatever pushes it (its avoidance too) turns it, and its speed relaxes to
    /// its cruise speed.
    pub steers_heading: bool,
    /// Whether its blend is the heading to take at each kick of a burst-and-coast gait
    /// (it blends a `kick_turn`), not a push.
    pub aims_kicks: bool,
    /// The spacing its fish weigh crowding by (see
    /// [`crowding_weight`](crate::perception::senses::crowding_weight)): the widest of the
    /// schools it blends, or of the species' schools where it blends none.
    pub spacing: f32,
}

/// How one state moves the body: limits for the integrator, and the agent's cruise speed,
/// top speed, force and gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateMoves {
    /// The integrator's limits.
    pub limits: Limits,
    /// Cruise speed.
    pub cruise_speed: f32,
    /// Top speed.
    pub max_speed: f32,
    /// Largest force.
    pub max_force: f32,
    /// Steering gain.
    pub gain: f32,
    /// How it scales a burst-and-coast gait.
    pub gait: gait::Scale,
}

/// The bit of a built-in event in a fish's inbox: its place in [`BuiltinEvent`].
const fn bit(event: BuiltinEvent) -> u32 {
    1 << event as u32
}

/// The bit of the built-in event `ate`.
pub const ATE: u32 = bit(BuiltinEvent::Ate);
/// The bit of `caught`.
pub const CAUGHT: u32 = bit(BuiltinEvent::Caught);
/// The bit of `kin_eaten`.
pub const KIN_EATEN: u32 = bit(BuiltinEvent::KinEaten);
/// The bit of `lost_target`.
pub const LOST_TARGET: u32 = bit(BuiltinEvent::LostTarget);
/// The bit of `hit_obstacle`.
pub const HIT_OBSTACLE: u32 = bit(BuiltinEvent::HitObstacle);

/// Scene-wide event names, each a bit of a fish's inbox: the built-in events first,
/// then those species emit or wait for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EventTable {
    names: Vec<String>,
}

impl Default for EventTable {
    fn default() -> Self {
        Self {
            names: BuiltinEvent::all().map(|e| e.name().to_owned()).collect(),
        }
    }
}

impl EventTable {
    /// The names, in bit order.
    #[must_use]
    pub fn into_names(self) -> Vec<String> {
        self.names
    }

    /// The bit of an event, adding it if new.
    ///
    /// # Errors
    /// More than 32 events in the scene.
    pub fn bit(&mut self, event: &str) -> Result<u32, PlanError> {
        let i = self
            .names
            .iter()
            .position(|e| e == event)
            .unwrap_or_else(|| {
                self.names.push(event.to_owned());
                self.names.len() - 1
            });
        u32::try_from(i)
            .ok()
            .and_then(|i| 1_u32.checked_shl(i))
            .ok_or(PlanError::TooManyEvents {
                count: self.names.len(),
            })
    }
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
    pub fn new(
        species: &Species,
        tags: &mut TagTable,
        events: &mut EventTable,
    ) -> Result<Self, PlanError> {
        let file = &species.file;
        check_limits(species)?;
        let sees = &file.perception.sees;
        let kin_slot = sees.iter().position(|t| t == KIN_TAG);
        let mut behaviours = behaviour_plans(species, kin_slot);
        for b in &mut behaviours {
            if let Behaviour::Source(s) = &b.behaviour {
                b.event = events.bit(&s.event)?;
            }
        }
        let machine: &Machine = &species.machine;
        let needs: Vec<Needs> = behaviours
            .iter()
            .map(|b| steering::needs(&b.behaviour))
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
        let event_bits = machine
            .events
            .iter()
            .map(|e| events.bit(e))
            .collect::<Result<Vec<_>, _>>()?;
        let waits: Vec<u32> = machine
            .transitions
            .iter()
            .map(|t| t.on.map_or(0, |e| event_bits[e]))
            .collect();
        let heeds =
            behaviours.iter().fold(0, |m, b| m | b.event) | heard_in_guards(machine, &event_bits);
        let widest = needs.iter().filter_map(|n| n.spacing).fold(0.0, f32::max);
        let states = machine::ways_out(machine, &waits)
            .into_iter()
            .zip(state_moves(species))
            .zip(&machine.states)
            .map(|((ways_out, moves), s)| {
                let steers = |f: fn(&Needs) -> bool| {
                    s.behaviours.iter().any(|&(b, w)| w > 0.0 && f(&needs[b]))
                };
                StatePlan {
                    moves,
                    blend: s
                        .behaviours
                        .iter()
                        .map(|&(b, w)| (behaviours[b].clone(), w))
                        .collect(),
                    ways_out,
                    hunting: steers(|n| n.prey.is_some()),
                    foraging: steers(|n| n.food),
                    steers_heading: steers(|n| n.zones.is_some()),
                    aims_kicks: steers(|n| n.aims),
                    spacing: state_spacing(&s.behaviours, &needs).unwrap_or(widest),
                }
            })
            .collect();
        let motivations = models(species);
        let slot_sums = sums_by_slot(&behaviours, &needs, &motivations);
        Ok(Self {
            slot_sums,
            states,
            chains: chains(machine),
            nested: machine.states.iter().any(|s| s.parent.is_some()),
            histories: machine.states.iter().any(|s| s.history.is_some()),
            children: children(machine),
            listens: waits.iter().fold(heeds, |m, w| m | w),
            heeds,
            emits: emits(machine, &event_bits),
            event_bits,
            acts: acts(machine),
            levels: machine.rates.iter().any(Option::is_some),
            food_slot: sees.iter().position(|t| t == FOOD_TAG),
            driven: file.body.motion == shoal_schema::species::Motion::Host,
            tag_bits: file.tags.iter().fold(0, |m, t| m | tags.bit(t)),
            slot_bits: sees
                .iter()
                .map(|t| if t == KIN_TAG { 0 } else { tags.bit(t) })
                .collect(),
            kin_slot,
            motivations,
            exits: machine::exits(machine),
            cos_half_fov: cos_half_fov(file.perception.fov),
            eats_slots: slots_where(|n| n.prey.is_some()),
            reads_nearest: needs.iter().any(|n| n.nearest) || guards_read_nearest(machine),
            zones,
            straggler_bias: prey.map_or(0.0, |p| p.straggler_bias),
            switch_ratio: prey.map_or(1.0, |p| p.switch_ratio),
            swim: species.swim,
            gait: BurstCoastPlan::of(species),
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

/// The species' motivation models, in declaration order.
fn models(species: &Species) -> Vec<Model> {
    let file = &species.file;
    file.motivations
        .values()
        .zip(&species.machine.rates)
        .map(|(m, rate)| Model::new(m, &file.perception.sees, rate.as_ref()))
        .collect()
}

/// Per slot, the sums its behaviours (with their `needs`) and motivations read of it.
fn sums_by_slot(
    behaviours: &[BehaviourPlan],
    needs: &[Needs],
    motivations: &[Model],
) -> [Sums; MAX_SLOTS] {
    let reads = behaviours
        .iter()
        .zip(needs)
        .map(|(b, n)| (b.slots, n.sums))
        .chain(motivations.iter().map(Motive::reads));
    let mut by_slot = [Sums::NONE; MAX_SLOTS];
    for (slots, sums) in reads {
        for (s, slot) in by_slot.iter_mut().enumerate() {
            if slots & (1 << s) != 0 {
                *slot = slot.with(sums);
            }
        }
    }
    by_slot
}

/// Per state, how it moves the body: the body's limits scaled by the state's movement.
fn state_moves(species: &Species) -> Vec<StateMoves> {
    let body = &species.file.body;
    species
        .machine
        .states
        .iter()
        .map(|s| {
            let m = s.movement;
            let (max_speed, max_force) = (body.max_speed * m.max_speed, body.max_force * m.force);
            StateMoves {
                limits: Limits {
                    max_speed,
                    max_force,
                    // A state that slows the cruise slows the slowest speed with it.
                    min_speed: body.min_speed * m.speed.min(1.0),
                    ..Limits::of(body)
                },
                cruise_speed: body.cruise_speed * m.speed,
                max_speed,
                max_force,
                gain: Agent::steer_gain(max_force, max_speed),
                gait: gait::Scale {
                    kick_speed: m.speed,
                    interval: m.kick_interval,
                },
            }
        })
        .collect()
}

/// The widest `spacing` of the schools a state blends with a weight, if it blends any:
/// a fleeing state's tighter `huddle` keeps its own spacing.
fn state_spacing(blend: &[(usize, f32)], needs: &[Needs]) -> Option<f32> {
    blend
        .iter()
        .filter(|&&(_, w)| w > 0.0)
        .filter_map(|&(b, _)| needs[b].spacing)
        .reduce(f32::max)
}

/// Per state, the state and its ancestors, innermost first.
fn chains(machine: &Machine) -> Vec<[u16; MAX_STATE_DEPTH]> {
    (0..machine.states.len())
        .map(|s| {
            let mut chain = [NO_STATE; MAX_STATE_DEPTH];
            for (slot, state) in chain.iter_mut().zip(machine.chain(s)) {
                *slot = u16::try_from(state).unwrap_or(NO_STATE);
            }
            chain
        })
        .collect()
}

/// The events a machine emits, each with the farthest range it is emitted at.
fn emits(machine: &Machine, event_bits: &[u32]) -> Vec<(u32, f32)> {
    let mut out: Vec<(u32, f32)> = Vec::new();
    let actions = machine
        .states
        .iter()
        .flat_map(|s| s.on_enter.iter().chain(&s.on_exit))
        .chain(machine.transitions.iter().flat_map(|t| &t.actions));
    for action in actions {
        if let CompiledAction::Emit { event, range } = *action {
            let bit = event_bits[event];
            match out.iter_mut().find(|(b, _)| *b == bit) {
                Some((_, r)) => *r = r.max(range),
                None => out.push((bit, range)),
            }
        }
    }
    out
}

/// Whether anything in the machine acts.
fn acts(machine: &Machine) -> bool {
    let any = |a: &[CompiledAction]| !a.is_empty();
    machine
        .states
        .iter()
        .any(|s| any(&s.on_enter) || any(&s.on_exit))
        || machine.transitions.iter().any(|t| any(&t.actions))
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

/// The species' behaviours with their tags as slots: a school or kick turn without
/// `with` acts on its own kind.
fn behaviour_plans(species: &Species, kin_slot: Option<usize>) -> Vec<BehaviourPlan> {
    let sees = &species.file.perception.sees;
    species
        .file
        .behaviours
        .values()
        .map(|b| {
            let slots = match b.tags() {
                Some((_, tags)) if tags.is_empty() && b.untagged_means_kin() => {
                    kin_slot.map_or(0, |k| 1 << k)
                }
                tags => tags.map_or(0, |(_, tags)| mask(sees, tags)),
            };
            BehaviourPlan {
                behaviour: b.clone(),
                slots,
                event: 0,
            }
        })
        .collect()
}

/// Per state, its children in file order.
fn children(machine: &Machine) -> Vec<Vec<u16>> {
    let mut out = vec![Vec::new(); machine.states.len()];
    for (i, s) in machine.states.iter().enumerate() {
        if let (Some(p), Ok(i)) = (s.parent, u16::try_from(i)) {
            out[p].push(i);
        }
    }
    out
}

/// The bits of the events whose origin a guard or a `level` rate reads (`heard(event)`).
fn heard_in_guards(machine: &Machine, event_bits: &[u32]) -> u32 {
    let programs = machine
        .transitions
        .iter()
        .map(|t| &t.guard)
        .chain(machine.rates.iter().flatten());
    programs.flat_map(|p| &p.ops).fold(0, |m, op| match op {
        shoal_schema::expr::Op::Heard(e) => m | event_bits[usize::from(*e)],
        _ => m,
    })
}

/// Whether any guard asks for `nearest(tag)`.
fn guards_read_nearest(machine: &Machine) -> bool {
    machine
        .transitions
        .iter()
        .flat_map(|t| &t.guard.ops)
        .any(|op| matches!(op, shoal_schema::expr::Op::Nearest(_)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_event_bits_follow_the_schema_list() {
        let mut table = EventTable::default();
        let bits = [ATE, CAUGHT, KIN_EATEN, LOST_TARGET, HIT_OBSTACLE];
        assert_eq!(bits.len(), BuiltinEvent::all().count());
        for (name, bit) in BuiltinEvent::all().map(BuiltinEvent::name).zip(bits) {
            assert_eq!(table.bit(name).ok(), Some(bit), "{name}");
        }
        assert_eq!(
            table.bit("alarm").ok(),
            Some(1 << BuiltinEvent::all().count())
        );
        for i in 0..26 {
            assert!(table.bit(&format!("e{i}")).is_ok());
        }
        assert!(table.bit("one_too_many").is_err());
    }

    /// The shipped species at `name` (relative to the species folder), parsed.
    fn shipped(name: &str) -> Species {
        let path =
            std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../species")).join(name);
        let text = std::fs::read_to_string(&path).expect("a shipped species");
        let (report, species) = shoal_schema::parse_species(&path, &text);
        species.unwrap_or_else(|| panic!("{}", report.render(false)))
    }

    #[test]
    fn the_scan_sums_for_each_slot_what_reads_it() {
        let tetra = shipped("neon_tetra.toml");
        let (mut tags, mut events) = (TagTable::default(), EventTable::default());
        let plan = SpeciesPlan::new(&tetra, &mut tags, &mut events).expect("plan");
        let sees = &tetra.file.perception.sees;
        let slot = |tag: &str| sees.iter().position(|t| t == tag).expect("sensed");
        // Mates are schooled with and nothing else; predators are feared and fled.
        assert_eq!(plan.slot_sums[slot("kin")], Sums::SCHOOL);
        assert_eq!(
            plan.slot_sums[slot("predator")],
            Sums::FEAR.with(Sums::AWAY)
        );
        // A zone-model school sums its mates zone by zone, not in the slot.
        let mill = shipped("schooling/mill.toml");
        let plan = SpeciesPlan::new(&mill, &mut tags, &mut events).expect("plan");
        assert_eq!(plan.slot_sums, [Sums::NONE; MAX_SLOTS]);
    }
}
