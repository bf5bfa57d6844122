//! A continuation sweep, the experiment of collective memory (Couzin et al. 2002): one
//! key's values run in order up and then back down, each run starting from the world the
//! previous one left, so that where the school came from can decide where it ends.
//! Replicates are chains of their own, each with its own seed.

use shoal_runtime::{World, WorldError};
use shoal_schema::Scene;

use crate::keys::KeyError;
use crate::sweep::Sweep;

/// Why a continuation cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ContinuationError {
    /// The key is not a species key (a scene key, such as the tank's size, cannot change
    /// under fish already swimming).
    #[error(
        "`{0}`: a continuation changes a species key while the fish swim on; a scene key cannot change under them"
    )]
    SceneKey(String),
    /// A value the species refuses.
    #[error(transparent)]
    Key(#[from] KeyError),
    /// The world cannot be built or changed.
    #[error(transparent)]
    World(#[from] WorldError),
}

/// Which way along the key a run goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// Through the values in the order given, from a world started afresh.
    Up,
    /// Back through them in reverse, from the world the last upward run left.
    Down,
}

impl Branch {
    /// The branch as the plot's legend and a CSV reader name it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Up => "up",
            Self::Down => "down",
        }
    }
}

/// One key run up and back down, each run continuing the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// The key (`SPECIES.dotted.key`), its values in the upward order, and how each run
    /// goes and is measured: a [`Sweep`] of one key.
    pub sweep: Sweep,
}

impl Continuation {
    /// A continuation of `sweep`'s one key.
    ///
    /// # Errors
    /// The key is a scene key.
    pub fn new(sweep: Sweep) -> Result<Self, ContinuationError> {
        let key = sweep
            .vary
            .first()
            .map(|(k, _)| k.clone())
            .unwrap_or_default();
        if key.starts_with("scene.") {
            return Err(ContinuationError::SceneKey(key));
        }
        Ok(Self { sweep })
    }

    /// The runs of one chain in order: `(branch, index of the value)`, every value up,
    /// then every value again down.
    #[must_use]
    pub fn path(&self) -> Vec<(Branch, usize)> {
        let n = self.sweep.count();
        (0..n)
            .map(|i| (Branch::Up, i))
            .chain((0..n).rev().map(|i| (Branch::Down, i)))
            .collect()
    }

    /// How many runs each replicate's chain has.
    #[must_use]
    pub fn runs_per_chain(&self) -> usize {
        2 * self.sweep.count()
    }

    /// Runs replicate `replicate`'s chain on `scenes` (its value's scene per value, from
    /// [`Sweep::scenes`]); returns its `sweep.csv` rows in order, numbered after the
    /// chains before it. `done` is called after each run.
    ///
    /// # Errors
    /// The world cannot be built from the first scene, or take a later one's species.
    pub fn chain(
        &self,
        scenes: &[Scene],
        replicate: u64,
        mut done: impl FnMut(),
    ) -> Result<Vec<Vec<String>>, ContinuationError> {
        let Some(first) = scenes.first() else {
            return Ok(Vec::new());
        };
        let seed = Sweep::seed(first, replicate);
        let mut world = World::from_scene_with_seed(first, seed)?;
        world.record_events = false;
        let base = replicate * self.runs_per_chain() as u64;
        let mut rows = Vec::new();
        for (k, (_, value)) in (0_u64..).zip(self.path()) {
            let scene = &scenes[value];
            if k > 0 {
                for (s, species) in scene.species.iter().enumerate() {
                    world.replace_species(s, species)?;
                }
            }
            let mut row = vec![
                (base + k).to_string(),
                replicate.to_string(),
                seed.to_string(),
            ];
            row.extend(self.sweep.values(value).iter().map(f64::to_string));
            row.extend(
                self.sweep
                    .measure_world(&mut world, scene.file.dt)
                    .iter()
                    .map(|v| format!("{v:.6}")),
            );
            rows.push(row);
            done();
        }
        Ok(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(key: &str) -> Sweep {
        Sweep {
            vary: vec![(key.into(), vec![1.0, 2.0, 3.0])],
            replicates: 1,
            steps: 1,
            last: 0.5,
            every: 1,
        }
    }

    #[test]
    fn a_chain_goes_up_through_every_value_and_back_down() {
        let c = Continuation::new(sweep("fish.body.radius")).expect("a species key");
        let path: Vec<(&str, usize)> = c.path().iter().map(|(b, i)| (b.name(), *i)).collect();
        assert_eq!(
            path,
            [
                ("up", 0),
                ("up", 1),
                ("up", 2),
                ("down", 2),
                ("down", 1),
                ("down", 0)
            ]
        );
    }

    #[test]
    fn a_scene_key_cannot_be_continued() {
        assert!(matches!(
            Continuation::new(sweep("scene.world.size.0")),
            Err(ContinuationError::SceneKey(_))
        ));
    }
}
