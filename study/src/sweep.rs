//! A sweep: every combination of some keys' values, each run a number of times with its
//! own seed, each run's group measures averaged over the last part of the run as one
//! row. Runs are independent and numbered, so any scheduler (rayon, shards, Dask) may
//! run them in any order and put the rows back in run order.

use shoal_runtime::World;
use shoal_schema::Scene;

use crate::keys::{KeyError, Setting, configured};
use crate::record::{METRICS, group_stats, metric_values};

/// The keys varied and how each run goes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Each key and its values, the first varying slowest.
    pub vary: Vec<(String, Vec<f64>)>,
    /// Runs of each combination; seeds the scene's seed, +1, +2, ...
    pub replicates: u64,
    /// Steps of each run.
    pub steps: u64,
    /// The share of each run, at its end, that the measures are averaged over.
    pub last: f64,
    /// Measure every this many steps of that share.
    pub every: u64,
}

/// One run of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Its number, from 0, in the order rows are written.
    pub index: u64,
    /// Which combination of values it runs.
    pub combination: usize,
    /// Which replicate of it.
    pub replicate: u64,
}

impl Sweep {
    /// How many combinations of values there are.
    #[must_use]
    pub fn count(&self) -> usize {
        self.vary.iter().map(|(_, values)| values.len()).product()
    }

    /// The values of combination `index`, the first key varying slowest (the digits of
    /// `index` in the mixed radix of the keys' value counts).
    #[must_use]
    pub fn values(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut out: Vec<f64> = self
            .vary
            .iter()
            .rev()
            .map(|(_, values)| {
                let digit = rest % values.len().max(1);
                rest /= values.len().max(1);
                values.get(digit).copied().unwrap_or(f64::NAN)
            })
            .collect();
        out.reverse();
        out
    }

    /// Every combination of the keys' values, in order.
    #[must_use]
    pub fn combinations(&self) -> Vec<Vec<f64>> {
        (0..self.count()).map(|c| self.values(c)).collect()
    }

    /// Every run, in order.
    #[must_use]
    pub fn runs(&self) -> Vec<Run> {
        (0..self.count())
            .flat_map(|c| (0..self.replicates).map(move |r| (c, r)))
            .zip(0..)
            .map(|((combination, replicate), index)| Run {
                index,
                combination,
                replicate,
            })
            .collect()
    }

    /// The scene of each combination, each configured and validated once, before
    /// anything runs: a bad key fails at once, and replicates share their scene.
    ///
    /// # Errors
    /// A key or value the scene refuses.
    pub fn scenes(&self, scene: &Scene) -> Result<Vec<Scene>, KeyError> {
        self.combinations()
            .iter()
            .map(|values| configured(scene, &self.settings(values)))
            .collect()
    }

    /// The settings of one combination.
    #[must_use]
    pub fn settings(&self, values: &[f64]) -> Vec<Setting> {
        self.vary
            .iter()
            .zip(values)
            .map(|((key, _), &value)| Setting {
                key: key.clone(),
                value,
            })
            .collect()
    }

    /// The columns of `sweep.csv` for a sweep of `scene`.
    #[must_use]
    pub fn header(&self, scene: &Scene) -> Vec<String> {
        let mut header = vec!["run".to_owned(), "replicate".to_owned(), "seed".to_owned()];
        header.extend(self.vary.iter().map(|(k, _)| k.clone()));
        for s in &scene.species {
            header.extend(METRICS.iter().map(|m| format!("{}_{m}", s.name())));
        }
        header
    }

    /// The seed of a replicate of `scene` (the scene's own seed, +1, +2, ...).
    #[must_use]
    pub fn seed(scene: &Scene, replicate: u64) -> u64 {
        scene.file.seed.wrapping_add(replicate)
    }

    /// Runs `run` on `configured` (its combination's scene, from [`Sweep::scenes`]) and
    /// returns its `sweep.csv` row.
    ///
    /// # Errors
    /// The world cannot be built from the scene.
    pub fn row(
        &self,
        run: Run,
        configured: &Scene,
    ) -> Result<Vec<String>, shoal_runtime::WorldError> {
        let (seed, measures) = self.row_values(run, configured)?;
        let mut row = vec![
            run.index.to_string(),
            run.replicate.to_string(),
            seed.to_string(),
        ];
        row.extend(self.values(run.combination).iter().map(f64::to_string));
        row.extend(measures.iter().map(|v| format!("{v:.6}")));
        Ok(row)
    }

    /// Runs `run` on `configured` and returns its seed and its measures unrounded (the
    /// `sweep.csv` row's last columns, averaged over the run's last share).
    ///
    /// # Errors
    /// The world cannot be built from the scene.
    pub fn row_values(
        &self,
        run: Run,
        configured: &Scene,
    ) -> Result<(u64, Vec<f64>), shoal_runtime::WorldError> {
        let seed = Self::seed(configured, run.replicate);
        Ok((seed, self.measure(configured, seed)?))
    }

    /// One run's measures, averaged over its last share.
    fn measure(&self, scene: &Scene, seed: u64) -> Result<Vec<f64>, shoal_runtime::WorldError> {
        let mut world = World::from_scene_with_seed(scene, seed)?;
        world.record_events = false;
        Ok(self.measure_world(&mut world, scene.file.dt))
    }

    /// Steps `world` through one run of `dt` steps and returns its measures, averaged
    /// over the run's last share, per species in [`METRICS`] order.
    #[must_use]
    pub fn measure_world(&self, world: &mut World, dt: f32) -> Vec<f64> {
        #[expect(
            clippy::cast_precision_loss,
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "step counts"
        )]
        let from = (self.steps as f64 * (1.0 - self.last)) as u64;
        let species = world.species().len();
        let mut sums = vec![0.0_f64; species * METRICS.len()];
        let mut samples = 0.0;
        for step in 1..=self.steps {
            world.step(dt);
            if step > from && (step - from).is_multiple_of(self.every.max(1)) {
                samples += 1.0;
                for s in 0..species {
                    let row = metric_values(&group_stats(world, s));
                    for (k, v) in row.iter().enumerate() {
                        sums[s * row.len() + k] += v;
                    }
                }
            }
        }
        sums.into_iter()
            .map(|v| v / f64::max(samples, 1.0))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_run_the_first_key_slowest() {
        let sweep = Sweep {
            vary: vec![
                ("a".into(), vec![1.0, 2.0]),
                ("b".into(), vec![3.0, 4.0, 5.0]),
            ],
            replicates: 2,
            steps: 1,
            last: 0.5,
            every: 1,
        };
        assert_eq!(sweep.count(), 6);
        assert_eq!(
            sweep.combinations(),
            [
                [1.0, 3.0],
                [1.0, 4.0],
                [1.0, 5.0],
                [2.0, 3.0],
                [2.0, 4.0],
                [2.0, 5.0]
            ]
        );
        let runs = sweep.runs();
        assert_eq!(runs.len(), 12);
        assert_eq!(
            (runs[3].combination, runs[3].replicate, runs[3].index),
            (1, 1, 3)
        );
    }
}
