//! Hunt: pursue the chosen prey's predicted position `p' = p + r·d·v` (perception
//! chooses the prey: [`crate::perception::prey`]).

use glam::Vec3;

use shoal_schema::species::Hunt;

use super::{Agent, Context, Needs, PreyChoice, Steer};

/// Pursues a prey at `prey_pos` moving at `prey_vel` with prediction ratio `r`.
#[must_use]
pub fn pursue(agent: &Agent, prey_pos: Vec3, prey_vel: Vec3, r: f32) -> Vec3 {
    let d = agent.pos.distance(prey_pos);
    let predicted = prey_pos + prey_vel * (r * d);
    agent.steer_along(predicted - agent.pos, agent.max_speed)
}

impl Steer for Hunt {
    fn needs(&self) -> Needs {
        Needs {
            prey: Some(PreyChoice {
                straggler_bias: self.straggler_bias,
                switch_ratio: self.switch_ratio,
            }),
            ..Needs::NOTHING
        }
    }

    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        ctx.index.fish(ctx.target).map_or(Vec3::ZERO, |(p, v, _)| {
            pursue(ctx.agent, p, v, self.prediction)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn pursuit_leads_a_crossing_prey() {
        let a = test_agent();
        let prey = Vec3::new(10.0, 0.0, 0.0);
        let direct = pursue(&a, prey, Vec3::Z * 2.0, 0.0);
        let leading = pursue(&a, prey, Vec3::Z * 2.0, 0.3);
        assert!(direct.z.abs() < 1e-5);
        assert!(leading.z > 0.0);
    }
}
