//! Source: steer away from (or towards) where an event last came from.

use glam::Vec3;

use shoal_schema::species::Source;

use super::{Agent, Context, Steer};

/// Away from `origin` at full speed, or towards it at cruise speed.
#[must_use]
pub fn from_source(agent: &Agent, origin: Vec3, away: bool) -> Vec3 {
    if away {
        agent.steer_along(agent.pos - origin, agent.max_speed)
    } else {
        agent.steer_along(origin - agent.pos, agent.cruise_speed)
    }
}

impl Steer for Source {
    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        match ctx.heard {
            Some((origin, events)) if events & ctx.event != 0 => {
                from_source(ctx.agent, origin, self.away)
            }
            _ => Vec3::ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn away_pushes_from_the_origin_and_towards_pulls_to_it() {
        let a = test_agent();
        let origin = Vec3::new(0.0, 0.0, -3.0);
        assert!(from_source(&a, origin, true).z > 0.0);
        assert!(from_source(&a, origin, false).z < 0.0);
    }
}
