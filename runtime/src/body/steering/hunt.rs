//! Hunt: choose a prey (stragglers and odd ones out first, §2.3) and pursue the predicted
//! position `p' = p + r·d·v`.

use glam::Vec3;

use super::Agent;

/// How attractive a prey is: lower is better.
pub type PreyScore = f32;

/// Scores a prey at distance `d` with `mates` visible mates of its own: isolation
/// (1 / (1 + mates)) shrinks the effective distance by `straggler_bias`.
#[must_use]
pub fn score_prey(d: f32, mates: u16, straggler_bias: f32) -> PreyScore {
    let isolation = 1.0 / (1.0 + f32::from(mates));
    d / (1.0 + straggler_bias * isolation)
}

/// Pursues a prey at `prey_pos` moving at `prey_vel` with prediction ratio `r`.
#[must_use]
pub fn pursue(agent: &Agent, prey_pos: Vec3, prey_vel: Vec3, r: f32) -> Vec3 {
    let d = agent.pos.distance(prey_pos);
    let predicted = prey_pos + prey_vel * (r * d);
    agent.steer_along(predicted - agent.pos, agent.max_speed)
}

#[cfg(test)]
mod tests {
    use super::super::test_agent;
    use super::*;

    #[test]
    fn stragglers_score_better_than_schooled_prey_at_the_same_distance() {
        assert!(score_prey(5.0, 0, 0.8) < score_prey(5.0, 10, 0.8));
        assert!((score_prey(5.0, 0, 0.0) - 5.0).abs() < 1e-6);
        assert!(score_prey(3.0, 10, 0.8) < score_prey(6.0, 0, 0.8));
    }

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
