//! Steering primitives (MODEL.md §7.2). Each turns what the fish senses into one force;
//! states blend them with weights.

mod avoid;
mod flee;
mod hunt;
mod mob;
mod school;
mod seek;
mod wander;

pub use avoid::{avoid_fish, avoid_tank};
pub use flee::{evade, flee};
pub use hunt::{PreyScore, pursue, score_prey};
pub use mob::mob;
pub use school::school;
pub use seek::{arrive, seek};
pub use wander::wander;

use glam::Vec3;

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
