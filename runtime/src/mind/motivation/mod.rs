//! Motivation models (docs/model.md, "Motivations"):
//! what a fish keeps of each declared motivation from one step to the next (its
//! *stock*), how that changes each step and when the fish eats, and the value in [0, 1]
//! that guards read.
//!
//! A new model is its schema type (a variant of [`shoal_schema::species::Motivation`]),
//! a module here implementing [`Motive`], and one line in the `models!` registration
//! below; a variant left out of it is a compile error.

mod fear;
mod hunger;
mod level;

pub use fear::Fear;
pub use hunger::Hunger;
pub use level::Level;

use shoal_schema::expr::{GuardInputs, Program};
use shoal_schema::species::Motivation;

use crate::perception::senses::{Senses, Sums};

/// Most motivations one species may declare (the fish record keeps a fixed array).
pub const MAX_MOTIVATIONS: usize = 8;

/// The behaviour of one motivation model.
pub trait Motive {
    /// The stock of a newborn fish.
    fn initial_stock(&self) -> f32;
    /// One step of `dt` seconds: updates the stock from what the fish sensed (and, for
    /// models that read them, what its guards read: the motivations as the last step
    /// left them) and returns this step's value.
    fn step(&self, stock: &mut f32, senses: &Senses, inputs: &impl GuardInputs, dt: f32) -> f32;
    /// The value a stock gives.
    fn value(&self, stock: f32) -> f32;
    /// The stock that gives `value` (for tools that set a motivation).
    fn stock_for(&self, value: f32) -> f32;
    /// The slots whose sums it reads and which of them (none by default).
    fn reads(&self) -> (u8, Sums) {
        (0, Sums::NONE)
    }
    /// The stock after eating food worth `food` (unchanged by default).
    fn eaten(&self, stock: f32, food: f32) -> f32 {
        let _ = food;
        stock
    }
    /// Why a value set from outside lasts only until the next step, for a model that
    /// recomputes its value every step from what the fish senses (`None`: it lasts, and
    /// the model goes on from it).
    fn recomputed(&self) -> Option<&'static str> {
        None
    }
}

/// Declares [`Model`], one variant per model, and dispatches [`Motive`] to it.
macro_rules! models {
    ($($variant:ident => $model:ty),* $(,)?) => {
        /// One declared motivation, compiled for the runtime.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Model {
            $(
                #[doc = concat!("See [`", stringify!($model), "`].")]
                $variant($model),
            )*
        }

        impl Model {
            /// The model of a declared motivation, its tags turned into slots of `sees`,
            /// with its compiled `rate` where it has one.
            #[must_use]
            pub fn new(declared: &Motivation, sees: &[String], rate: Option<&Program>) -> Self {
                match declared {
                    $(Motivation::$variant(d) => Self::$variant(<$model>::new(d, sees, rate)),)*
                }
            }

        }

        impl Motive for Model {
            fn initial_stock(&self) -> f32 {
                match self { $(Self::$variant(m) => m.initial_stock(),)* }
            }
            #[inline]
            fn step(&self, stock: &mut f32, senses: &Senses, inputs: &impl GuardInputs, dt: f32) -> f32 {
                match self { $(Self::$variant(m) => m.step(stock, senses, inputs, dt),)* }
            }
            fn value(&self, stock: f32) -> f32 {
                match self { $(Self::$variant(m) => m.value(stock),)* }
            }
            fn stock_for(&self, value: f32) -> f32 {
                match self { $(Self::$variant(m) => m.stock_for(value),)* }
            }
            fn eaten(&self, stock: f32, food: f32) -> f32 {
                match self { $(Self::$variant(m) => m.eaten(stock, food),)* }
            }
            fn reads(&self) -> (u8, Sums) {
                match self { $(Self::$variant(m) => m.reads(),)* }
            }
            fn recomputed(&self) -> Option<&'static str> {
                match self { $(Self::$variant(m) => m.recomputed(),)* }
            }
        }
    };
}

models! {
    DecayTopup => Hunger,
    Proximity => Fear,
    Level => Level,
}
