//! Choosing a prey: stragglers and odd ones out first (paper §2.3), so a predator's
//! target is the fish a real one would pick, not merely the nearest.

/// How attractive a prey is: lower is better.
pub type PreyScore = f32;

/// Scores a prey at distance `d` with `mates` visible mates of its own: isolation
/// (1 / (1 + mates)) shrinks the effective distance by `straggler_bias`.
#[must_use]
pub fn score_prey(d: f32, mates: u16, straggler_bias: f32) -> PreyScore {
    let isolation = 1.0 / (1.0 + f32::from(mates));
    d / (1.0 + straggler_bias * isolation)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stragglers_score_better_than_schooled_prey_at_the_same_distance() {
        assert!(score_prey(5.0, 0, 0.8) < score_prey(5.0, 10, 0.8));
        assert!((score_prey(5.0, 0, 0.0) - 5.0).abs() < 1e-6);
        assert!(score_prey(3.0, 10, 0.8) < score_prey(6.0, 0, 0.8));
    }
}
