//! Burst-and-coast swimming (docs/model.md, "Gaits"): a kick, in which the fish turns to
//! the heading its behaviours choose and accelerates to a kick speed, then a straight
//! glide whose speed decays with a time constant, until the next kick.
//!
//! Every phase is timed in seconds and each step advances it exactly (the kick's ramp
//! and turn in proportion to the time left, the glide's decay as `e^(−dt/τ)`), so the
//! same fish kicks at the same moments and speeds at any step.

use glam::{Quat, Vec3};
use rand_xoshiro::Xoshiro128PlusPlus;
use shoal_schema::species::{BurstCoast, Gait};
use shoal_schema::{Species, Varying};

use crate::body::locomotion::Limits;
use crate::random;

/// One number of a gait: its value, or the distribution it is drawn from at each kick.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// The value when nothing is drawn (the file's number, or its distribution's centre).
    pub value: f32,
    /// The distribution and the key's range, when the file writes one.
    pub varies: Option<Varying>,
}

impl Draw {
    fn of(species: &Species, key: &str, value: f32) -> Self {
        Self {
            value,
            varies: species
                .per_kick
                .iter()
                .find(|v| v.key.to_string() == key)
                .cloned(),
        }
    }

    /// This kick's value.
    fn draw(&self, rng: &mut Xoshiro128PlusPlus) -> f32 {
        match &self.varies {
            None => self.value,
            #[expect(clippy::cast_possible_truncation, reason = "an f32 key")]
            Some(v) => v.bounds.clamp(random::sample(&v.distribution, rng)) as f32,
        }
    }
}

/// A species' burst-and-coast gait, ready to swim.
#[derive(Debug, Clone, PartialEq)]
pub struct BurstCoastPlan {
    /// Speed a kick reaches, in m/s.
    pub kick_speed: Draw,
    /// Seconds a kick accelerates.
    pub kick_duration: Draw,
    /// Seconds from a kick's start to the next's.
    pub interval: Draw,
    /// The glide's time constant, in seconds.
    pub glide_tau: f32,
}

impl BurstCoastPlan {
    /// The gait of `species`, or `None` for the continuous gait.
    #[must_use]
    pub fn of(species: &Species) -> Option<Self> {
        let Gait::BurstCoast(BurstCoast {
            kick_speed,
            kick_duration,
            interval,
            glide_tau,
        }) = species.file.body.gait
        else {
            return None;
        };
        Some(Self {
            kick_speed: Draw::of(species, "body.gait.kick_speed", kick_speed),
            kick_duration: Draw::of(species, "body.gait.kick_duration", kick_duration),
            interval: Draw::of(species, "body.gait.interval", interval),
            glide_tau,
        })
    }
}

/// Where a burst-and-coast fish is in its bout, kept in its record. All zero before its
/// first bout (a fish just spawned or respawned). A zone-model fish with no gait keeps
/// its heading decision here the same way: the seconds since it decided, its interval
/// and the heading it decided on.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Bout {
    /// Seconds since this bout's kick began.
    pub clock: f32,
    /// Seconds this bout lasts (0: no bout yet).
    pub interval: f32,
    /// Seconds its kick accelerates.
    pub duration: f32,
    /// The speed its kick reaches.
    pub kick_speed: f32,
    /// The heading its kick turns to.
    pub heading: Vec3,
}

impl Bout {
    /// Seconds over which a gliding fish's body straightens after its kick.
    pub const STRAIGHTENS_IN: f32 = 0.1;

    /// How strongly the tail beats now, 1 to 0: fully through the kick, dying away over
    /// the glide's first moments (time constant [`Bout::STRAIGHTENS_IN`]), so the body is
    /// straight while it coasts. 1 before the first bout.
    #[must_use]
    pub fn beat(&self) -> f32 {
        let gliding = self.clock - self.duration;
        if self.interval <= 0.0 || gliding <= 0.0 {
            1.0
        } else {
            (-gliding / Self::STRAIGHTENS_IN).exp()
        }
    }
}

/// How a state scales the gait: its kick speed and its interval, as multiples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// Of the kick speed (the state's `speed`).
    pub kick_speed: f32,
    /// Of the interval (the state's `kick_interval`).
    pub interval: f32,
}

/// What one step of the gait needs besides the bout: the fish's velocity before the
/// step and the force its behaviours blended.
#[derive(Debug, Clone, Copy)]
pub struct Swimmer<'a> {
    /// The velocity before the step.
    pub vel: Vec3,
    /// The behaviours' blended force.
    pub force: Vec3,
    /// The state's limits (its speed range and mass).
    pub limits: &'a Limits,
    /// The state's scaling of the gait.
    pub scale: Scale,
    /// Whether the force is the heading to kick along (a `kick_turn`'s) rather than a
    /// push to integrate over the bout.
    pub aims: bool,
}

impl BurstCoastPlan {
    /// The velocity after one step of `dt` seconds, advancing `bout`. A kick due inside
    /// the step begins at its moment: the step is swum in pieces at each kick.
    pub fn swim(
        &self,
        bout: &mut Bout,
        fish: Swimmer<'_>,
        rng: &mut Xoshiro128PlusPlus,
        dt: f32,
    ) -> Vec3 {
        let Swimmer { vel, limits, .. } = fish;
        let current = vel.try_normalize().unwrap_or(Vec3::X);
        if bout.interval <= 0.0 {
            // A fish new to the water starts gliding at a random point of a bout, so a
            // school does not kick in step.
            let interval = self.interval(fish.scale, rng);
            *bout = Bout {
                clock: random::unit(rng) * interval,
                interval,
                duration: 0.0,
                kick_speed: vel.length(),
                heading: current,
            };
        }
        let (mut speed, mut heading) = (vel.length(), current);
        let mut left = dt;
        while left > 0.0 {
            if bout.clock >= bout.interval {
                let late = bout.clock - bout.interval;
                *bout = self.kick(fish, heading, rng);
                bout.clock = late.min(bout.interval);
            }
            let to_end = bout.interval - bout.clock;
            let span = left.min(to_end);
            (speed, heading) = self.advance(bout, (speed, heading), span);
            if span >= to_end {
                // Exactly at the bout's end, whatever the rounding: the next kick is due.
                bout.clock = bout.interval;
            }
            left -= span;
        }
        heading * speed.clamp(limits.min_speed, limits.max_speed.max(limits.min_speed))
    }

    /// `span` seconds of one bout (none of it past the bout's end): in the kick, the
    /// share of what is left of the ramp and the turn that the span covers, so a kick
    /// ends at its speed and heading whatever the step; in the glide, the decay.
    fn advance(
        &self,
        bout: &mut Bout,
        (mut speed, mut heading): (f32, Vec3),
        span: f32,
    ) -> (f32, Vec3) {
        let (start, end) = (bout.clock, bout.clock + span);
        if start < bout.duration {
            let share = ((bout.duration.min(end) - start) / (bout.duration - start)).min(1.0);
            speed += (bout.kick_speed - speed) * share;
            heading = turn_towards(heading, bout.heading, share);
        }
        let glide = end - start.max(bout.duration);
        if glide > 0.0 {
            speed *= (-glide / self.glide_tau).exp();
        }
        bout.clock = end;
        (speed, heading)
    }

    /// This bout's interval, drawn and scaled (never shorter than a millisecond).
    fn interval(&self, scale: Scale, rng: &mut Xoshiro128PlusPlus) -> f32 {
        (self.interval.draw(rng) * scale.interval).max(1e-3)
    }

    /// A new bout: its interval, kick duration and speed drawn, its heading the force's
    /// direction when the state aims its kicks, else the one the behaviours' force would
    /// give over the bout (`v + F/m · interval`).
    fn kick(&self, fish: Swimmer<'_>, current: Vec3, rng: &mut Xoshiro128PlusPlus) -> Bout {
        let interval = self.interval(fish.scale, rng);
        let duration = self.kick_duration.draw(rng).min(interval);
        let limits = fish.limits;
        let kick_speed = (self.kick_speed.draw(rng) * fish.scale.kick_speed)
            .clamp(limits.min_speed, limits.max_speed.max(limits.min_speed));
        let force = fish.force.clamp_length_max(limits.max_force);
        let aim = if fish.aims {
            force
        } else {
            fish.vel + force * limits.inv_mass * interval
        };
        Bout {
            clock: 0.0,
            interval,
            duration,
            kick_speed,
            heading: aim.try_normalize().unwrap_or(current),
        }
    }
}

/// `from` turned towards `to` by `share` of the angle between them (both unit vectors).
fn turn_towards(from: Vec3, to: Vec3, share: f32) -> Vec3 {
    let angle = from.dot(to).clamp(-1.0, 1.0).acos();
    if angle < 1e-6 {
        return to;
    }
    let axis = from
        .cross(to)
        .try_normalize()
        .unwrap_or_else(|| from.any_orthonormal_vector());
    (Quat::from_axis_angle(axis, angle * share) * from).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_shared_over_steps_ends_where_one_turn_does() {
        let (from, to) = (Vec3::X, Vec3::new(-0.2, 0.9, 0.1).normalize());
        let mut h = from;
        for k in (1..=4).rev() {
            #[expect(clippy::cast_precision_loss, reason = "a count of 4")]
            let share = 1.0 / k as f32;
            h = turn_towards(h, to, share);
        }
        assert!(h.distance(to) < 1e-5, "{h} vs {to}");
    }
}
