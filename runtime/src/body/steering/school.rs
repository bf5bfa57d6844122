//! Schooling, by one of two models: Reynolds' boids (weighted separation, alignment and
//! cohesion over visible mates), or the zones of Couzin et al. (2002) (repulsion, else
//! orientation and attraction, with angular noise; the turning rate is the body's).

use glam::Vec3;

use shoal_schema::species::{School, SchoolModel};

use super::{Agent, Context, Needs, Steer};
use crate::perception::senses::{Sums, crowded};
use crate::perception::zones::Zones;
use crate::random::{random_direction, unit};

/// The school force from mate sums: `count` mates whose positions sum to `sum_pos` and
/// velocities to `sum_vel`, and `crowding` = Σ w(d)·(p − pⱼ)/d² over mates closer than
/// `spacing` (w the crowding weight). Separation steers away at full speed, as strongly
/// as the fish is [`crowded`]: from not at all for a mate at the spacing to in full for
/// one at [`FULL_CROWDING`](crate::perception::senses::FULL_CROWDING) of it or closer.
/// Continuous, so its effect over a second does not depend on the step.
#[must_use]
#[inline]
pub fn school(
    agent: &Agent,
    count: u32,
    (sum_pos, sum_vel): (Vec3, Vec3),
    (crowding, spacing): (Vec3, f32),
    weights: [f32; 3],
) -> Vec3 {
    if count == 0 {
        return Vec3::ZERO;
    }
    #[expect(clippy::cast_precision_loss, reason = "neighbour counts are small")]
    let n = count as f32;
    let [w_sep, w_align, w_coh] = weights;
    let separation =
        agent.steer_along(crowding, agent.max_speed) * crowded(crowding.length(), spacing);
    let inv_n = 1.0 / n;
    let mean_vel = sum_vel * inv_n;
    let alignment =
        agent.steer(mean_vel.try_normalize().unwrap_or(agent.heading) * agent.cruise_speed);
    let cohesion = agent.steer_along(sum_pos * inv_n - agent.pos, agent.cruise_speed);
    separation * w_sep + alignment * w_align + cohesion * w_coh
}

/// The zones of a `school` behaviour, as outer radii.
#[must_use]
pub fn zones_of(s: &School) -> Zones {
    let orientation = s.repulsion + s.orientation;
    Zones {
        repulsion: s.repulsion,
        orientation,
        attraction: orientation + s.attraction,
    }
}

/// `direction` turned by a random angle of standard deviation `sigma` radians (normal,
/// by Box–Muller) about a random axis across it.
fn jitter(direction: Vec3, sigma: f32, rng: &mut rand_xoshiro::Xoshiro128PlusPlus) -> Vec3 {
    if sigma <= 0.0 {
        return direction;
    }
    let (u1, u2) = (unit(rng).max(1e-7), unit(rng));
    let angle = sigma * (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos();
    let axis = direction
        .cross(random_direction(rng))
        .try_normalize()
        .unwrap_or_else(|| direction.any_orthonormal_vector());
    glam::Quat::from_axis_angle(axis, angle) * direction
}

/// The direction a zone-model fish heads for this step: `desired` with the noise
/// gathered since its last decision, taken at each decision and held until the next
/// (in `ctx.decision`), or taken afresh every step where the step is as long as the
/// interval or the fish keeps no decision (its gait decides at its kicks instead). The
/// noise is a rate: its angle grows as the square root of the time it gathered over, as
/// a random walk's does.
fn decided(school: &School, desired: Vec3, ctx: &mut Context<'_>) -> Vec3 {
    let rate = school.noise_rate_at(School::NOISE_REFERENCE_DT);
    let interval = school.decision_interval();
    let dt = ctx.dt;
    match ctx.decision.as_deref_mut() {
        Some(held) if interval > dt => {
            let first = held.interval <= 0.0;
            held.clock += dt;
            // Due at the step nearest the interval's end.
            if first || held.clock + 0.5 * dt >= interval {
                let gathered = if first { interval } else { held.clock };
                held.heading = jitter(desired, rate * gathered.sqrt(), ctx.rng);
                (held.clock, held.interval) = (0.0, interval);
            }
            held.heading
        }
        _ => jitter(desired, rate * dt.sqrt(), ctx.rng),
    }
}

/// The zone model's force: it steers the heading, not the speed. Couzin's desired
/// direction, turned by the noise and held between decisions ([`decided`]), is aimed
/// at whole when the body has a `max_turn_rate` (which then turns
/// it at that rate until there, Couzin's rule at any step), and otherwise approached as a
/// first-order response of rate `gain / mass` (the fraction `1 − e^(−rate·dt)` of the
/// angle each step, the same approach at any step), at cruise speed: the force is the one
/// that reaches that velocity in the step. Reynolds'
/// `steer` towards the desired velocity instead slows a fish in every turn and, where
/// `gain · dt / mass` passes 1, overshoots it to its top speed. Kept out of line so the
/// boids path, which every other species takes, stays as small as it was.
#[inline(never)]
fn zone_force(school: &School, ctx: &mut Context<'_>) -> Vec3 {
    let agent = ctx.agent;
    let heading = agent.heading;
    let desired = ctx.senses.zones.desired(heading).unwrap_or(heading);
    let turned = decided(school, desired, ctx);
    let mass = ctx.mass.max(1e-6);
    // With a turning rate, Couzin's rule at any step: turn towards the desired direction
    // at that rate until there (the body caps the turn); without one, a first-order
    // approach at `gain / mass` per second.
    let share = if ctx.turns_at_rate {
        1.0
    } else {
        1.0 - (-agent.gain / mass * ctx.dt).exp()
    };
    let aim = if share >= 1.0 {
        turned
    } else {
        let angle = heading.dot(turned).clamp(-1.0, 1.0).acos();
        let axis = heading
            .cross(turned)
            .try_normalize()
            .unwrap_or_else(|| heading.any_orthonormal_vector());
        glam::Quat::from_axis_angle(axis, angle * share) * heading
    };
    (aim * agent.cruise_speed - agent.vel) * (mass / ctx.dt.max(1e-6))
}

impl Steer for School {
    fn needs(&self) -> Needs {
        let zones = self.model == SchoolModel::Zones;
        Needs {
            spacing: Some(self.spacing),
            zones: zones.then(|| zones_of(self)),
            // The zone model sums its mates zone by zone instead.
            sums: if zones { Sums::NONE } else { Sums::SCHOOL },
            ..Needs::NOTHING
        }
    }

    #[inline]
    fn force(&self, ctx: &mut Context<'_>, slots: u8) -> Vec3 {
        if self.model == SchoolModel::Zones {
            return zone_force(self, ctx);
        }
        let mates = ctx.senses.over(slots);
        school(
            ctx.agent,
            mates.count,
            (mates.sum_pos, mates.sum_vel),
            (mates.crowding, ctx.senses.spacing),
            [self.separation, self.alignment, self.cohesion],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn cohesion_pulls_to_the_centre_and_separation_pushes_apart() {
        let a = test_agent();
        let mates = 2;
        let pos = Vec3::new(0.0, 0.0, 5.0) * 2.0;
        let f = school(
            &a,
            mates,
            (pos, Vec3::X * 2.0),
            (Vec3::ZERO, 1.0),
            [0.0, 0.0, 1.0],
        );
        assert!(f.z > 0.0);
        let f = school(
            &a,
            mates,
            (pos, Vec3::X * 2.0),
            (Vec3::new(0.0, 0.0, -3.0), 1.0),
            [1.0, 0.0, 0.0],
        );
        assert!(f.z < 0.0);
    }

    #[test]
    fn alignment_turns_towards_the_mates_heading() {
        let a = test_agent();
        let f = school(
            &a,
            3,
            (Vec3::ZERO, Vec3::Z * 3.0),
            (Vec3::ZERO, 1.0),
            [0.0, 1.0, 0.0],
        );
        assert!(f.z > 0.0 && f.x < 0.0);
    }

    #[test]
    fn no_mates_no_force() {
        assert_eq!(
            school(
                &test_agent(),
                0,
                (Vec3::ONE, Vec3::ONE),
                (Vec3::ONE, 1.0),
                [1.0; 3]
            ),
            Vec3::ZERO
        );
    }
}
