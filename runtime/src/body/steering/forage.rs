//! Forage: swim to the nearest food item in view, slowing near it to pick it up.

use glam::Vec3;

use shoal_schema::species::Forage;

use super::{Context, Needs, Steer, arrive};

impl Steer for Forage {
    fn needs(&self) -> Needs {
        Needs {
            food: true,
            ..Needs::NOTHING
        }
    }

    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        ctx.senses.food.map_or(Vec3::ZERO, |(_, at)| {
            // Arrive, but never slower than cruising: the fish eats on contact.
            let slow = arrive(ctx.agent, at, self.slowing_radius);
            let cruise = ctx
                .agent
                .steer_along(at - ctx.agent.pos, ctx.agent.cruise_speed);
            if ctx.agent.pos.distance(at) < self.slowing_radius {
                cruise
            } else {
                slow
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;
    use crate::perception::senses::Senses;
    use crate::perception::{Index, grid::Grid};
    use crate::tank::Tank;

    #[test]
    fn forage_pulls_towards_the_food_and_ignores_none() {
        let agent = test_agent();
        let mut senses = Senses::default();
        let grid = Grid::default();
        let tank = Tank::open(Vec3::splat(20.0));
        let (mut wander, mut rng) = (Vec3::X, crate::random::fish_stream(1, 0));
        let mut force = |senses: &Senses| {
            let mut ctx = Context {
                agent: &agent,
                senses,
                index: Index {
                    grid: &grid,
                    slot_of: &[],
                },
                tank: &tank,
                radius: 0.1,
                mass: 1.0,
                turns_at_rate: false,
                range: 5.0,
                target: u32::MAX,
                wander: &mut wander,
                rng: &mut rng,
                decision: None,
                dt: 0.1,
                heard: None,
                event: 0,
            };
            Forage {
                slowing_radius: 0.5,
            }
            .force(&mut ctx, 0)
        };
        assert_eq!(force(&senses), Vec3::ZERO);
        senses.food = Some((0, Vec3::new(0.0, 0.0, 3.0)));
        assert!(force(&senses).z > 0.0);
    }
}
