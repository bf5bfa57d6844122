//! Avoidance: always on beside every state. Predicts collisions along the velocity ray
//! with walls, terrain and rocks, and keeps a personal space around other fish.

use glam::Vec3;
use shoal_schema::species::Avoid;

use super::{Agent, Context, Steer};
use crate::tank::Tank;

/// Extra distance beyond touching at which fish start to keep apart.
pub const PERSONAL_SPACE: f32 = 0.1;

/// Which parts of the tank a fish steers clear of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Surfaces {
    /// The rocks.
    pub rocks: bool,
    /// The box's walls, floor and surface.
    pub walls: bool,
    /// The sandy floor.
    pub terrain: bool,
}

impl Surfaces {
    /// All of them: the always-on avoidance beside every state.
    pub const ALL: Self = Self {
        rocks: true,
        walls: true,
        terrain: true,
    };
}

/// Pushes away from walls, sand and rocks the fish would hit within `lookahead` metres,
/// weighted by how imminent the hit is.
#[must_use]
pub fn avoid_tank(
    agent: &Agent,
    tank: &Tank,
    radius: f32,
    lookahead: f32,
    surfaces: Surfaces,
) -> Vec3 {
    let Surfaces {
        rocks,
        walls,
        terrain,
    } = surfaces;
    let mut push = Vec3::ZERO;
    let margin = radius * 2.0 + 0.5;
    let ahead = agent.pos + agent.heading * lookahead.min(agent.speed * 2.0 + margin);
    // Clearance to the nearest wall, now and ahead, per axis: most fish are far from
    // every wall, and one test tells them so.
    let clear_lo = (agent.pos - tank.min).min(ahead - tank.min);
    let clear_hi = (tank.max - agent.pos).min(tank.max - ahead);
    if walls && clear_lo.min(clear_hi).min_element() < margin {
        for axis in 0..3 {
            // A round tank's side walls are its cylinder, below; its floor and surface
            // are the box's.
            if tank.round.is_some() && axis != 1 {
                continue;
            }
            for (wall, inward) in [(tank.min[axis], 1.0_f32), (tank.max[axis], -1.0)] {
                // Distance inside the wall of the current and the predicted position.
                let now = (agent.pos[axis] - wall) * inward;
                let then = (ahead[axis] - wall) * inward;
                let closest = now.min(then);
                if closest < margin {
                    let urgency = ((margin - closest) / margin).clamp(0.0, 2.0);
                    let mut n = Vec3::ZERO;
                    n[axis] = inward;
                    push += n * urgency;
                }
            }
        }
    }
    if walls && let Some(round) = tank.round {
        push += avoid_round_wall(agent.pos, ahead, round, margin);
    }
    if terrain && tank.terrain.is_some() {
        let clearance = (ahead.y - tank.floor(ahead.x, ahead.z))
            .min(agent.pos.y - tank.floor(agent.pos.x, agent.pos.z));
        if clearance < margin {
            push += Vec3::Y * ((margin - clearance) / margin).clamp(0.0, 2.0);
        }
    }
    if rocks {
        for rock in &tank.rocks {
            let to_center = rock.center - agent.pos;
            let along = to_center.dot(agent.heading);
            let reach = rock.radius + radius + 0.3;
            if along < -reach || along > lookahead + reach {
                continue;
            }
            let closest = agent.pos + agent.heading * along.max(0.0);
            let off = closest - rock.center;
            let miss = off.length();
            if miss < reach + margin {
                let side = off
                    .try_normalize()
                    .unwrap_or_else(|| agent.heading.any_orthonormal_vector());
                let urgency = 1.0 - (along.max(0.0) / (lookahead + reach)).min(1.0);
                push += side * ((reach + margin - miss) / (reach + margin)) * (0.5 + urgency);
            }
        }
    }
    if push == Vec3::ZERO {
        return Vec3::ZERO;
    }
    push * agent.max_force
}

/// The push off a round tank's wall of radius `round` for a fish at `pos` that will be
/// at `ahead`: inward, growing as the nearer of the two comes within `margin`.
fn avoid_round_wall(pos: Vec3, ahead: Vec3, round: f32, margin: f32) -> Vec3 {
    let flat = |p: Vec3| Vec3::new(p.x, 0.0, p.z);
    let (now, then) = (round - flat(pos).length(), round - flat(ahead).length());
    let (closest, at) = if then < now {
        (then, ahead)
    } else {
        (now, pos)
    };
    if closest >= margin {
        return Vec3::ZERO;
    }
    let urgency = ((margin - closest) / margin).clamp(0.0, 2.0);
    -flat(at).normalize_or_zero() * urgency
}

/// Keeps personal space: `crowding` = Σ (p − pⱼ)/d · overlap over fish about to touch.
#[must_use]
pub fn avoid_fish(agent: &Agent, crowding: Vec3) -> Vec3 {
    crowding.clamp_length_max(2.0) * agent.max_force
}

impl Steer for Avoid {
    fn force(&self, ctx: &mut Context<'_>, _slots: u8) -> Vec3 {
        let surfaces = Surfaces {
            rocks: self.obstacles,
            walls: self.walls,
            terrain: self.terrain,
        };
        let mut force = avoid_tank(ctx.agent, ctx.tank, ctx.radius, ctx.range, surfaces);
        if self.fish {
            force += avoid_fish(ctx.agent, ctx.senses.touching);
        }
        force
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;
    use crate::tank::{Rock, Tank};

    #[test]
    fn heading_for_a_round_wall_pushes_back_towards_the_centre() {
        let mut tank = Tank::open(Vec3::new(10.0, 10.0, 10.0));
        tank.round = Some(5.0);
        let mut a = test_agent();
        // Near the round wall on the diagonal, where the box's walls are far away.
        a.pos = Vec3::new(3.3, 5.0, 3.3);
        a.heading = Vec3::new(1.0, 0.0, 1.0).normalize();
        let f = avoid_tank(&a, &tank, 0.2, 5.0, Surfaces::ALL);
        assert!(f.x < 0.0 && f.z < 0.0, "{f}");
        a.pos = Vec3::new(0.0, 5.0, 0.0);
        assert_eq!(avoid_tank(&a, &tank, 0.2, 5.0, Surfaces::ALL), Vec3::ZERO);
    }

    #[test]
    fn heading_for_a_wall_pushes_back() {
        let tank = Tank::open(Vec3::new(10.0, 10.0, 10.0));
        let mut a = test_agent();
        a.pos = Vec3::new(4.0, 5.0, 0.0);
        let f = avoid_tank(&a, &tank, 0.2, 5.0, Surfaces::ALL);
        assert!(f.x < 0.0, "{f}");
        a.pos = Vec3::new(0.0, 5.0, 0.0);
        assert_eq!(avoid_tank(&a, &tank, 0.2, 1.0, Surfaces::ALL), Vec3::ZERO);
    }

    #[test]
    fn a_rock_ahead_pushes_sideways() {
        let mut tank = Tank::open(Vec3::new(40.0, 10.0, 40.0));
        tank.rocks.push(Rock {
            center: Vec3::new(4.0, 5.0, 0.3),
            radius: 1.0,
        });
        let mut a = test_agent();
        a.pos = Vec3::new(0.0, 5.0, 0.0);
        let f = avoid_tank(&a, &tank, 0.2, 6.0, Surfaces::ALL);
        assert!(f.z < 0.0, "{f}");
    }
}
