//! A species after validation: names resolved to indices, guards compiled.

use std::path::PathBuf;

use crate::expr::Program;
use crate::species::{SpeciesFile, SwimParams};

/// A validated species, ready for the runtime.
#[derive(Debug, Clone, PartialEq)]
pub struct Species {
    /// The file as written.
    pub file: SpeciesFile,
    /// Where it was loaded from.
    pub path: PathBuf,
    /// The model asset, resolved against the species file's folder.
    pub model: Option<PathBuf>,
    /// Swim parameters with the preset filled in.
    pub swim: SwimParams,
    /// The state machine with names resolved.
    pub machine: Machine,
}

/// The state machine in the form the runtime interprets.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Machine {
    /// States in file order.
    pub states: Vec<CompiledState>,
    /// Index of the initial state.
    pub initial: usize,
    /// Transitions by descending priority, file order among equals.
    pub transitions: Vec<CompiledTransition>,
}

/// One state: which behaviours it blends, by index into the species' behaviours.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledState {
    /// Its name.
    pub name: String,
    /// `(behaviour index, weight)` pairs.
    pub behaviours: Vec<(usize, f32)>,
}

/// One transition with its compiled guard.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledTransition {
    /// Source state, or `None` for `any`.
    pub from: Option<usize>,
    /// Target state.
    pub to: usize,
    /// The guard.
    pub guard: Program,
    /// Its priority.
    pub priority: i32,
    /// Index of the `[[transitions]]` entry it came from.
    pub source_index: usize,
}

impl Machine {
    /// Index of a state by name.
    #[must_use]
    pub fn state(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s.name == name)
    }
}

impl Species {
    /// The species' machine name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.file.name
    }
}
