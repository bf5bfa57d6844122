//! Reynolds' wander: a random displacement on a small sphere moves a target around a
//! larger sphere projected ahead of the fish.

use glam::Vec3;

use shoal_schema::species::Wander;

use super::{Agent, Context, Steer};
use crate::random::random_direction;

/// Updates the wander vector `w` (kept on the sphere of `radius`) with the random unit
/// vector `jolt` and returns the force.
#[must_use]
pub fn wander(
    agent: &Agent,
    w: &mut Vec3,
    jolt: Vec3,
    radius: f32,
    distance: f32,
    jitter: f32,
    dt: f32,
) -> Vec3 {
    let moved = *w + jolt * jitter * dt.sqrt() * radius;
    *w = moved.try_normalize().unwrap_or(agent.heading) * radius;
    let target = agent.pos + agent.heading * distance + *w;
    agent.steer_along(target - agent.pos, agent.cruise_speed)
}

impl Steer for Wander {
    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        let jolt = random_direction(ctx.rng);
        wander(
            ctx.agent,
            ctx.wander,
            jolt,
            self.radius,
            self.distance,
            self.jitter,
            ctx.dt,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn wander_vector_stays_on_its_sphere() {
        let a = test_agent();
        let mut w = Vec3::Y;
        for i in 0..100 {
            #[expect(clippy::cast_precision_loss, reason = "test angles")]
            let t = i as f32;
            let jolt = Vec3::new(t.sin(), t.cos(), (t * 0.7).sin()).normalize();
            let f = wander(&a, &mut w, jolt, 1.5, 2.0, 0.8, 0.016);
            assert!((w.length() - 1.5).abs() < 1e-4);
            assert!(f.is_finite());
        }
    }

    #[test]
    fn wander_keeps_cruise_speed_ahead() {
        let a = test_agent();
        let mut w = Vec3::ZERO;
        let f = wander(&a, &mut w, Vec3::ZERO, 1.0, 3.0, 0.0, 0.016);
        // Zero wander vector falls back to straight ahead at cruise speed: no force.
        assert!(f.length() < 1e-4, "{f}");
    }
}
