//! Flee and evade: get away from threats, from where they are or where they will be.

use glam::Vec3;

use shoal_schema::species::{Evade, Flee};

use super::{Agent, Context, Needs, Steer};
use crate::perception::senses::Sums;

/// Flees along `away` = Σ (p − pⱼ)/d² over visible threats, at full speed.
#[must_use]
pub fn flee(agent: &Agent, away: Vec3) -> Vec3 {
    agent.steer_along(away, agent.max_speed)
}

/// Evades the threat at `threat_pos` moving at `threat_vel`, from its position predicted
/// with ratio `r`.
#[must_use]
pub fn evade(agent: &Agent, threat_pos: Vec3, threat_vel: Vec3, r: f32) -> Vec3 {
    let d = agent.pos.distance(threat_pos);
    let predicted = threat_pos + threat_vel * (r * d);
    agent.steer_along(agent.pos - predicted, agent.max_speed)
}

impl Steer for Flee {
    fn needs(&self) -> Needs {
        Needs {
            sums: Sums::AWAY,
            ..Needs::NOTHING
        }
    }

    fn force(&self, ctx: &mut Context<'_>, slots: u8) -> Vec3 {
        flee(ctx.agent, ctx.senses.over(slots).away)
    }
}

impl Steer for Evade {
    fn needs(&self) -> Needs {
        Needs::NEAREST
    }

    fn force(&self, ctx: &mut Context<'_>, slots: u8) -> Vec3 {
        ctx.nearest(slots)
            .map_or(Vec3::ZERO, |(p, v)| evade(ctx.agent, p, v, self.prediction))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn flee_pushes_away_and_asks_for_full_speed() {
        let a = test_agent();
        let f = flee(&a, Vec3::new(1.0, 0.0, 0.0));
        // Desired velocity is 4 along +x; current is 1 along +x: accelerate forward.
        assert!(f.x > 0.0 && f.y.abs() < 1e-6);
        assert_eq!(flee(&a, Vec3::ZERO), Vec3::ZERO);
    }

    #[test]
    fn evade_uses_the_predicted_position() {
        let a = test_agent();
        let threat = Vec3::new(0.0, 0.0, 5.0);
        // Threat moving along +x: its predicted spot is ahead in x, so evade pushes −x.
        let f = evade(&a, threat, Vec3::X * 3.0, 0.5);
        assert!(f.z < 0.0 && f.x < 0.0);
    }
}
