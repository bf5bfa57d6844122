//! Seek and arrive: steer to a point, at full speed or slowing down near it.

use glam::Vec3;

use shoal_schema::species::{Arrive, Seek};

use super::{Agent, Context, Steer};

/// Full speed towards `target`.
#[must_use]
pub fn seek(agent: &Agent, target: Vec3) -> Vec3 {
    agent.steer_along(target - agent.pos, agent.max_speed)
}

/// Towards `target`, slowing linearly inside `slowing_radius` to stop at it.
#[must_use]
pub fn arrive(agent: &Agent, target: Vec3, slowing_radius: f32) -> Vec3 {
    let offset = target - agent.pos;
    let d = offset.length();
    let speed = agent.max_speed * (d / slowing_radius.max(1e-6)).min(1.0);
    agent.steer_along(offset, speed)
}

impl Steer for Seek {
    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        seek(ctx.agent, Vec3::from(self.point))
    }
}

impl Steer for Arrive {
    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        arrive(ctx.agent, Vec3::from(self.point), self.slowing_radius)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn seek_pulls_towards_the_target() {
        let a = test_agent();
        assert!(seek(&a, Vec3::new(0.0, 0.0, 5.0)).z > 0.0);
    }

    #[test]
    fn arrive_brakes_near_the_target() {
        let a = test_agent();
        // At the target the desired velocity is zero, so the force opposes the motion.
        assert!(arrive(&a, a.pos + Vec3::X * 0.01, 2.0).x < 0.0);
        assert!(arrive(&a, a.pos + Vec3::X * 10.0, 2.0).x > 0.0);
    }
}
