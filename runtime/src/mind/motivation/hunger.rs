//! Hunger, the `decay_topup` model: food in the gut decays each step
//! (`food -= digest_rate · dt · food`), eating adds the prey's `food_value` up to the
//! appetite, and the value is `1 − food / appetite`. The stock is the food.

use shoal_schema::species::DecayTopup;

use shoal_schema::expr::{GuardInputs, Program};

use super::Motive;
use crate::perception::senses::Senses;

/// The `decay_topup` model's numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hunger {
    /// Fraction digested per second.
    pub digest_rate: f32,
    /// Food at which the value is 0.
    pub appetite: f32,
    /// The value of a newborn fish.
    pub initial: f32,
}

impl Hunger {
    /// The model as declared (it reads no tags).
    #[must_use]
    pub fn new(d: &DecayTopup, _sees: &[String], _rate: Option<&Program>) -> Self {
        Self {
            digest_rate: d.digest_rate,
            appetite: d.appetite,
            initial: d.initial,
        }
    }
}

impl Motive for Hunger {
    fn initial_stock(&self) -> f32 {
        self.stock_for(self.initial)
    }

    #[inline]
    fn step(&self, food: &mut f32, _: &Senses, _: &impl GuardInputs, dt: f32) -> f32 {
        *food = digest(*food, self.digest_rate, dt);
        hunger(*food, self.appetite)
    }

    fn value(&self, food: f32) -> f32 {
        hunger(food, self.appetite)
    }

    fn stock_for(&self, value: f32) -> f32 {
        (1.0 - value) * self.appetite
    }

    fn eaten(&self, food: f32, value: f32) -> f32 {
        eat(food, value, self.appetite)
    }
}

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
}
