//! Mob: approach a threat, then circle it at a distance, harassing it.

use glam::Vec3;

use shoal_schema::species::Mob;

use super::{Agent, Context, Needs, Steer};

/// Mobs a target at `target`: closes in from afar, circles inside `distance`.
#[must_use]
pub fn mob(agent: &Agent, target: Vec3, distance: f32) -> Vec3 {
    let offset = target - agent.pos;
    let d = offset.length();
    if d < 1e-6 {
        return Vec3::ZERO;
    }
    let radial = offset / d;
    if d > distance * 1.5 {
        return agent.steer(radial * agent.max_speed);
    }
    // Circle: tangent around the target, with a spring holding the distance.
    let tangent = radial.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
    let tangent = if tangent.dot(agent.heading) < 0.0 {
        -tangent
    } else {
        tangent
    };
    let spring = radial * ((d - distance) / distance);
    agent.steer((tangent + spring).normalize_or_zero() * agent.max_speed)
}

impl Steer for Mob {
    fn needs(&self) -> Needs {
        Needs::NEAREST
    }

    fn force(&self, ctx: &mut Context<'_>, slots: u8) -> Vec3 {
        ctx.nearest(slots)
            .map_or(Vec3::ZERO, |(p, _)| mob(ctx.agent, p, self.distance))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn approaches_from_afar_and_circles_up_close() {
        let a = test_agent();
        let far = mob(&a, Vec3::new(0.0, 0.0, 20.0), 3.0);
        assert!(far.z > 0.0);
        let near = mob(&a, Vec3::new(0.0, 0.0, 3.0), 3.0);
        // At the circling distance the force is tangential (along x), not towards it.
        assert!(near.x > 0.0 && near.z.abs() < near.x);
    }
}
