//! Any drive, the `level` model: a value in [0, 1] whose rate of change per second is an
//! expression in the guard language (`0.02 * (1 - hunger)` for Tu and Terzopoulos'
//! libido, `in(flee) * 0.3 - 0.1` for fatigue). The stock is the value.

use shoal_schema::expr::{GuardInputs, Program};

use super::Motive;
use crate::perception::senses::Senses;

/// The `level` model's numbers and its compiled rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// Rate of change per second.
    pub rate: Program,
    /// The value of a newborn fish.
    pub initial: f32,
}

impl Level {
    /// The model as declared, with its compiled rate (none compiles to a rate of 0).
    #[must_use]
    pub fn new(
        declared: &shoal_schema::species::Level,
        _sees: &[String],
        rate: Option<&Program>,
    ) -> Self {
        Self {
            rate: rate.cloned().unwrap_or_default(),
            initial: declared.initial.clamp(0.0, 1.0),
        }
    }
}

impl Motive for Level {
    fn initial_stock(&self) -> f32 {
        self.initial
    }

    fn step(&self, stock: &mut f32, _: &Senses, inputs: &impl GuardInputs, dt: f32) -> f32 {
        if !self.rate.ops.is_empty() {
            let rate = self.rate.eval(inputs);
            // A rate that is not a number (0 / 0) leaves the level where it is.
            if rate.is_finite() {
                *stock = (*stock + rate * dt).clamp(0.0, 1.0);
            }
        }
        *stock
    }

    fn value(&self, stock: f32) -> f32 {
        stock
    }

    fn stock_for(&self, value: f32) -> f32 {
        value.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_schema::expr::Op;

    struct Hungry(f32);
    impl GuardInputs for Hungry {
        fn motivation(&self, _: usize) -> f32 {
            self.0
        }
        fn visible(&self, _: usize) -> f32 {
            0.0
        }
        fn nearest(&self, _: usize) -> f32 {
            f32::INFINITY
        }
        fn time_in_state(&self) -> f32 {
            0.0
        }
        fn speed(&self) -> f32 {
            0.0
        }
    }

    #[test]
    fn a_level_moves_at_its_rate_and_stays_in_bounds() {
        // rate = 0.5 * (1 - hunger)
        let rate = Program {
            ops: vec![
                Op::Const(0.5),
                Op::Const(1.0),
                Op::Motivation(0),
                Op::Sub,
                Op::Mul,
            ],
        };
        let level = Level { rate, initial: 0.1 };
        let mut stock = level.initial_stock();
        let senses = Senses::default();
        let v = level.step(&mut stock, &senses, &Hungry(0.0), 0.2);
        assert!((v - 0.2).abs() < 1e-6, "{v}");
        // Starving: no growth at all.
        assert!((level.step(&mut stock, &senses, &Hungry(1.0), 1.0) - 0.2).abs() < 1e-6);
        for _ in 0..10 {
            level.step(&mut stock, &senses, &Hungry(0.0), 1.0);
        }
        assert!((stock - 1.0).abs() < f32::EPSILON);
    }
}
