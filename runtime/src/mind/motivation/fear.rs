//! Fear, the `proximity` model: `min(comfort_zone · (Σ_calm 1/d + m · Σ_hunting 1/d), 1)`
//! over the feared fish in view, `m` the feeding multiplier for a hunting one. It keeps
//! nothing between steps but its value: the stock is the value.

use shoal_schema::species::Proximity;

use shoal_schema::expr::{GuardInputs, Program};

use super::Motive;
use crate::perception::senses::{Senses, Sums, mask};

/// The `proximity` model's numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fear {
    /// Comfort zone in metres.
    pub comfort_zone: f32,
    /// Multiplier for a hunting feared fish.
    pub feeding_multiplier: f32,
    /// Sensed-tag slots that cause it.
    pub slots: u8,
}

impl Fear {
    /// The model as declared, its feared tags turned into slots of `sees`.
    #[must_use]
    pub fn new(p: &Proximity, sees: &[String], _rate: Option<&Program>) -> Self {
        Self {
            comfort_zone: p.comfort_zone,
            feeding_multiplier: p.feeding_multiplier,
            slots: mask(sees, &p.fears),
        }
    }
}

impl Motive for Fear {
    fn initial_stock(&self) -> f32 {
        0.0
    }

    #[inline]
    fn step(&self, stock: &mut f32, senses: &Senses, _: &impl GuardInputs, _dt: f32) -> f32 {
        let feared = senses.over(self.slots);
        *stock = fear(
            self.comfort_zone,
            self.feeding_multiplier,
            feared.inv_d_calm,
            feared.inv_d_hunting,
        );
        *stock
    }

    fn value(&self, stock: f32) -> f32 {
        stock
    }

    fn stock_for(&self, value: f32) -> f32 {
        value
    }

    fn reads(&self) -> (u8, Sums) {
        (self.slots, Sums::FEAR)
    }

    fn recomputed(&self) -> Option<&'static str> {
        Some("a `proximity` motivation is recomputed every step from the feared fish in view")
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fear_is_comfort_over_distance_capped_at_one() {
        assert!((fear(1.0, 2.0, 1.0 / 4.0, 0.0) - 0.25).abs() < 1e-6);
        assert!((fear(1.0, 2.0, 0.0, 1.0 / 4.0) - 0.5).abs() < 1e-6);
        assert!((fear(1.0, 2.0, 10.0, 0.0) - 1.0).abs() < 1e-6);
        assert!(fear(1.0, 2.0, 0.0, 0.0).abs() < 1e-6);
    }
}
