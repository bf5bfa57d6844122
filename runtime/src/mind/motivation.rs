//! Motivation models (MODEL.md §7.1): hunger (decay and top-up) and fear (proximity).

use crate::world::plan::MotivationPlan;

/// Digests for one step: `food -= digest_rate · dt · food`. Returns the new food.
#[must_use]
pub fn digest(food: f32, digest_rate: f32, dt: f32) -> f32 {
    (food - digest_rate * dt * food).max(0.0)
}

/// Eating: `food = min(food + value, appetite)`.
#[must_use]
pub fn eat(food: f32, value: f32, appetite: f32) -> f32 {
    (food + value).min(appetite)
}

/// Hunger from food: `1 − food / appetite`.
#[must_use]
pub fn hunger(food: f32, appetite: f32) -> f32 {
    (1.0 - food / appetite).clamp(0.0, 1.0)
}

/// Fear from `Σ 1/d` over feared fish in view, split into calm and hunting ones:
/// `min(cz · (Σ_calm 1/d + m · Σ_hunting 1/d), 1)`.
#[must_use]
pub fn fear(
    comfort_zone: f32,
    feeding_multiplier: f32,
    inv_d_calm: f32,
    inv_d_hunting: f32,
) -> f32 {
    (comfort_zone * (inv_d_calm + feeding_multiplier * inv_d_hunting)).min(1.0)
}

/// The stored state of a motivation for a fresh fish: food for hunger, 0 for fear.
#[must_use]
pub fn initial_state(plan: &MotivationPlan, initial_value: f32) -> f32 {
    match *plan {
        MotivationPlan::DecayTopup { appetite, .. } => (1.0 - initial_value) * appetite,
        MotivationPlan::Proximity { .. } => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn food_decays_and_hunger_rises() {
        let mut food = 1.0;
        for _ in 0..600 {
            food = digest(food, 0.05, 1.0 / 60.0);
        }
        // 10 s at 5 %/s: e^{-0.5} ≈ 0.607.
        assert!((food - 0.607).abs() < 0.01, "{food}");
        assert!((hunger(food, 1.0) - 0.393).abs() < 0.01);
    }

    #[test]
    fn eating_tops_up_to_the_appetite() {
        assert!((eat(0.5, 0.3, 1.0) - 0.8).abs() < 1e-6);
        assert!((eat(0.9, 0.3, 1.0) - 1.0).abs() < 1e-6);
        assert!(hunger(1.0, 1.0).abs() < 1e-6);
    }

    #[test]
    fn fear_is_comfort_over_distance_capped_at_one() {
        assert!((fear(1.0, 2.0, 1.0 / 4.0, 0.0) - 0.25).abs() < 1e-6);
        assert!((fear(1.0, 2.0, 0.0, 1.0 / 4.0) - 0.5).abs() < 1e-6);
        assert!((fear(1.0, 2.0, 10.0, 0.0) - 1.0).abs() < 1e-6);
        assert!(fear(1.0, 2.0, 0.0, 0.0).abs() < 1e-6);
    }
}
