//! Steering primitives (docs/model.md, "Behaviours").
//! Each turns what the fish senses into one force; states blend them with weights.
//!
//! A new behaviour kind is its schema type (a variant of
//! [`shoal_schema::species::Behaviour`]), a module here implementing [`Steer`] for it,
//! and one name in the `behaviours!` registration below. What the runtime gathers for
//! a species (the nearest fish of a tag, a chosen prey, schooling spacing) follows from
//! each behaviour's [`Steer::needs`]; a kind left out of the registration is a compile
//! error.

mod avoid;
mod flee;
mod forage;
mod hunt;
mod kick_turn;
mod mob;
mod school;
mod seek;
mod source;
mod wander;

pub use avoid::{PERSONAL_SPACE, Surfaces, avoid_fish, avoid_tank};
pub use flee::{evade, flee};
pub use hunt::pursue;
pub use mob::mob;
pub use school::school;
pub use seek::{arrive, seek};
pub use source::from_source;
pub use wander::wander;

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;
use shoal_schema::species::Behaviour;

use crate::body::gait::Bout;
use crate::perception::Index;
use crate::perception::senses::{Senses, Sums};
use crate::perception::zones::Zones;
use crate::tank::Tank;

/// How a hunter picks its prey among those in view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreyChoice {
    /// How much isolation shrinks a prey's effective distance.
    pub straggler_bias: f32,
    /// A new prey replaces the target only when this many times better.
    pub switch_ratio: f32,
}

/// What a behaviour needs gathered for it, beyond the per-slot sums every scan makes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Needs {
    /// The nearest fish of its slots (evade, mob).
    pub nearest: bool,
    /// A prey chosen among its slots, and how; a state with such a behaviour hunts.
    pub prey: Option<PreyChoice>,
    /// Schooling spacing: mates closer than this crowd the fish.
    pub spacing: Option<f32>,
    /// Couzin's zones, whose mates are summed zone by zone.
    pub zones: Option<Zones>,
    /// The nearest food item in view; a state with such a behaviour eats food.
    pub food: bool,
    /// The sums it reads of its slots.
    pub sums: Sums,
    /// Whether its force is the heading to take at a kick (for a burst-and-coast gait)
    /// rather than a push: a state that blends it aims its kicks along the blend.
    pub aims: bool,
}

impl Needs {
    /// Nothing beyond the per-slot sums.
    pub const NOTHING: Self = Self {
        nearest: false,
        prey: None,
        spacing: None,
        zones: None,
        food: false,
        sums: Sums::NONE,
        aims: false,
    };

    /// The nearest fish of the behaviour's slots.
    pub const NEAREST: Self = Self {
        nearest: true,
        ..Self::NOTHING
    };
}

/// Everything a behaviour's force may read of one fish in one step.
#[derive(Debug)]
pub struct Context<'a> {
    /// The fish as a moving body.
    pub agent: &'a Agent,
    /// What it sensed this step.
    pub senses: &'a Senses,
    /// Where every fish was at the start of the step.
    pub index: Index<'a>,
    /// The tank.
    pub tank: &'a Tank,
    /// Its body radius.
    pub radius: f32,
    /// Its body mass.
    pub mass: f32,
    /// Whether its body has a `max_turn_rate` (which then caps every turn).
    pub turns_at_rate: bool,
    /// Its perception range (also how far ahead it looks for obstacles).
    pub range: f32,
    /// Its hunt target, a fish id or [`crate::NO_FISH`].
    pub target: u32,
    /// Its wander vector, kept between steps.
    pub wander: &'a mut Vec3,
    /// Its random stream.
    pub rng: &'a mut Xoshiro128PlusPlus,
    /// Its heading decision, kept between steps for a zone-model school (none for a
    /// fish whose gait decides at its kicks).
    pub decision: Option<&'a mut Bout>,
    /// The step in seconds.
    pub dt: f32,
    /// Where the emitted events it heeds last came from, and which they were (scene-wide
    /// bits), when it has heard any.
    pub heard: Option<(Vec3, u32)>,
    /// The scene-wide bit of the event the behaviour being asked reads (a `source`'s).
    pub event: u32,
}

impl Context<'_> {
    /// Position and velocity, at the start of the step, of the nearest fish in view
    /// filling any of `slots` (for behaviours whose [`Needs::nearest`] is set).
    #[must_use]
    pub fn nearest(&self, slots: u8) -> Option<(Vec3, Vec3)> {
        let (_, id) = self.senses.nearest(slots)?;
        self.index.fish(id).map(|(p, v, _)| (p, v))
    }
}

/// A behaviour kind's runtime: the force it asks for, and what it needs gathered.
pub trait Steer {
    /// What the runtime must gather for it (nothing beyond the slot sums by default).
    fn needs(&self) -> Needs {
        Needs::NOTHING
    }
    /// The force this behaviour asks for, acting on the sensed `slots` (its tags).
    fn force(&self, ctx: &mut Context<'_>, slots: u8) -> Vec3;
}

/// The registration: every [`Behaviour`] variant, dispatched to its [`Steer`].
macro_rules! behaviours {
    ($($kind:ident),* $(,)?) => {
        /// The force of one declared behaviour.
        #[inline]
        pub fn force(behaviour: &Behaviour, ctx: &mut Context<'_>, slots: u8) -> Vec3 {
            match behaviour {
                $(Behaviour::$kind(b) => b.force(ctx, slots),)*
            }
        }

        /// What one declared behaviour needs gathered.
        #[must_use]
        pub fn needs(behaviour: &Behaviour) -> Needs {
            match behaviour {
                $(Behaviour::$kind(b) => b.needs(),)*
            }
        }
    };
}

behaviours!(
    Wander, School, Hunt, Flee, Evade, Mob, Seek, Arrive, Avoid, Forage, Source, KickTurn
);

/// The moving body a steering force acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agent {
    /// Position.
    pub pos: Vec3,
    /// Velocity.
    pub vel: Vec3,
    /// Unit heading (the direction of the velocity).
    pub heading: Vec3,
    /// Speed, |`vel`|.
    pub speed: f32,
    /// Top speed.
    pub max_speed: f32,
    /// Comfortable speed.
    pub cruise_speed: f32,
    /// Largest force.
    pub max_force: f32,
    /// `max_force / max_speed`: force per unit of velocity error (see
    /// [`Agent::steer_gain`]; one division per species, not one per behaviour per fish).
    pub gain: f32,
}

impl Agent {
    /// Reynolds' steering: the force that turns the velocity into `desired`, scaled so a
    /// full-speed correction is `max_force`.
    #[must_use]
    pub fn steer(&self, desired: Vec3) -> Vec3 {
        (desired - self.vel) * self.gain
    }

    /// The [`Agent::gain`] of a body: a full-speed correction is `max_force`.
    #[must_use]
    pub fn steer_gain(max_force: f32, max_speed: f32) -> f32 {
        max_force / max_speed.max(1e-6)
    }

    /// Steers towards moving along `direction` at `speed`; no force for a zero direction.
    #[must_use]
    pub fn steer_along(&self, direction: Vec3, speed: f32) -> Vec3 {
        direction
            .try_normalize()
            .map_or(Vec3::ZERO, |d| self.steer(d * speed))
    }
}

#[cfg(test)]
pub(crate) fn test_agent() -> Agent {
    Agent {
        pos: Vec3::ZERO,
        vel: Vec3::X,
        heading: Vec3::X,
        speed: 1.0,
        max_speed: 4.0,
        cruise_speed: 1.0,
        max_force: 8.0,
        gain: Agent::steer_gain(8.0, 4.0),
    }
}
