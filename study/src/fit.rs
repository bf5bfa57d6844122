//! Fitting a species to tracks: the values of some keys whose runs look most like the
//! data by the statistics of [`shoal_tracks`].
//!
//! The search is in two stages, both over the same seeds (common random numbers, so
//! two candidates differ only by their values):
//! 1. a grid: `grid` values across each key's range, every combination run in
//!    parallel, as a sweep would;
//! 2. Nelder–Mead (from the `argmin` crate) started at each of the `starts` best grid
//!    points, its simplex a half grid step across, searching the ranges scaled to
//!    [0, 1] (a point outside is moved back to the edge and charged for the distance).
//!    Several starts, because a school's statistics have valleys: between a mill and a
//!    polarised school the best grid point can sit in the wrong one.
//!
//! A candidate's distance is [`Comparison::distance`] between the data's statistics and
//! those of its runs pooled over the seeds.

use std::sync::Mutex;

use argmin::core::{CostFunction, Executor, State as _};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use shoal_schema::Scene;
use shoal_tracks::{Comparison, Options, Statistic, Stats};

use crate::tracks::{FilmError, Filming, film};
use crate::{KeyError, Setting, configured};

/// A key and the range its value is searched in.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// `SPECIES.dotted.key`, as `shoal sweep` writes it.
    pub key: String,
    /// The smallest value tried.
    pub low: f64,
    /// The largest.
    pub high: f64,
}

/// Which stage of the search a trial belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The grid.
    Grid,
    /// The local optimiser.
    Local,
}

/// One candidate tried.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The stage.
    pub stage: Stage,
    /// The keys' values, in the order of [`Fit::vary`].
    pub values: Vec<f64>,
    /// Its distance to the data.
    pub distance: f64,
}

/// What a fit found.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The best values, in the order of [`Fit::vary`].
    pub values: Vec<f64>,
    /// Their distance to the data.
    pub distance: f64,
    /// Every candidate, in the order tried.
    pub trials: Vec<Trial>,
    /// The best candidate's statistics, pooled over the seeds.
    pub model: Stats,
    /// Data against that model.
    pub comparison: Comparison,
}

/// Why a fit could not run.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A key or value the scene refuses.
    #[error(transparent)]
    Key(#[from] KeyError),
    /// A run could not be made or filmed.
    #[error(transparent)]
    Film(#[from] FilmError),
    /// A range that cannot be searched.
    #[error("`{key}`: {why}")]
    Range {
        /// The key.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// No species of that name in the scene.
    #[error("no species `{0}` in the scene")]
    NoSpecies(String),
    /// The optimiser failed.
    #[error("the local search failed: {0}")]
    Optimiser(String),
}

/// A fit of some keys of one species of a scene to tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The keys and their ranges.
    pub vary: Vec<Bounds>,
    /// Grid values per key (at least 2).
    pub grid: usize,
    /// Seeds per candidate: the scene's seed, +1, ...
    pub seeds: u64,
    /// How each run is filmed.
    pub filming: Filming,
    /// The species filmed (its name).
    pub species: String,
    /// How the statistics are taken.
    pub options: Options,
    /// Iterations each local search may spend at most.
    pub iterations: u64,
    /// Local searches, from that many of the best grid points.
    pub starts: usize,
    /// The statistics compared.
    pub statistics: Vec<Statistic>,
}

impl Fit {
    /// Checks the ranges and the species.
    ///
    /// # Errors
    /// An empty or backward range, or no such species.
    pub fn check(&self, scene: &Scene) -> Result<usize, FitError> {
        for b in &self.vary {
            if !(b.low.is_finite() && b.high.is_finite() && b.low < b.high) {
                return Err(FitError::Range {
                    key: b.key.clone(),
                    why: format!(
                        "the range {}:{} must go from a lower to a higher number",
                        b.low, b.high
                    ),
                });
            }
        }
        scene
            .species
            .iter()
            .position(|s| s.name() == self.species)
            .ok_or_else(|| FitError::NoSpecies(self.species.clone()))
    }

    /// The settings that give the keys `values`.
    #[must_use]
    pub fn settings(&self, values: &[f64]) -> Vec<Setting> {
        self.vary
            .iter()
            .zip(values)
            .map(|(b, &value)| Setting {
                key: b.key.clone(),
                value,
            })
            .collect()
    }

    /// The statistics of the runs with the keys at `values`, pooled over the seeds.
    ///
    /// # Errors
    /// A value the species refuses, or a world that cannot be built.
    pub fn model(&self, scene: &Scene, values: &[f64]) -> Result<Stats, FitError> {
        let species = self.check(scene)?;
        let scene = configured(scene, &self.settings(values))?;
        let runs: Vec<Stats> = (0..self.seeds.max(1))
            .into_par_iter()
            .map(|k| {
                let tracks = film(
                    &scene,
                    scene.file.seed.wrapping_add(k),
                    species,
                    self.filming,
                )?;
                Ok(Stats::of(&tracks, &self.options))
            })
            .collect::<Result<_, FitError>>()?;
        Stats::pooled(runs).ok_or_else(|| FitError::Optimiser("a candidate ran no seeds".into()))
    }

    /// The distance to `data` of the runs with the keys at `values`.
    ///
    /// # Errors
    /// As [`Fit::model`].
    pub fn distance(&self, scene: &Scene, data: &Stats, values: &[f64]) -> Result<f64, FitError> {
        let model = self.model(scene, values)?;
        Ok(Comparison::of(data, &model, &self.statistics).distance())
    }

    /// The grid's combinations.
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "a small grid")]
    pub fn grid_points(&self) -> Vec<Vec<f64>> {
        let n = self.grid.max(2);
        let mut points = vec![Vec::new()];
        for b in &self.vary {
            let values: Vec<f64> = (0..n)
                .map(|i| b.low + (b.high - b.low) * i as f64 / (n - 1) as f64)
                .collect();
            points = points
                .into_iter()
                .flat_map(|p| values.iter().map(move |v| [p.clone(), vec![*v]].concat()))
                .collect();
        }
        points
    }

    /// Runs the search, calling `progress` after each candidate.
    ///
    /// # Errors
    /// A value the species refuses, a world that cannot be built, or the optimiser
    /// failing.
    pub fn run(
        &self,
        scene: &Scene,
        data: &Stats,
        progress: &(dyn Fn(&Trial) + Sync),
    ) -> Result<Fitted, FitError> {
        let grid = self.grid(scene, data, progress)?;
        self.refine(scene, data, grid, progress)
    }

    /// The grid stage: every grid point measured, in parallel.
    ///
    /// # Errors
    /// As [`Fit::run`].
    pub fn grid(
        &self,
        scene: &Scene,
        data: &Stats,
        progress: &(dyn Fn(&Trial) + Sync),
    ) -> Result<Vec<Trial>, FitError> {
        self.check(scene)?;
        self.grid_points()
            .into_par_iter()
            .map(|values| {
                let distance = self.distance(scene, data, &values)?;
                let trial = Trial {
                    stage: Stage::Grid,
                    values,
                    distance,
                };
                progress(&trial);
                Ok(trial)
            })
            .collect()
    }

    /// The local stage, from the best `starts` of `grid` (measured here or elsewhere,
    /// on a Dask cluster say), and the winner's statistics.
    ///
    /// # Errors
    /// As [`Fit::run`], or no grid point with a distance.
    pub fn refine(
        &self,
        scene: &Scene,
        data: &Stats,
        grid: Vec<Trial>,
        progress: &(dyn Fn(&Trial) + Sync),
    ) -> Result<Fitted, FitError> {
        self.check(scene)?;
        let mut ranked: Vec<&Trial> = grid.iter().filter(|t| t.distance.is_finite()).collect();
        ranked.sort_by(|a, b| a.distance.total_cmp(&b.distance));
        let starts: Vec<Trial> = ranked
            .into_iter()
            .take(self.starts.max(1))
            .cloned()
            .collect();
        let Some(best) = starts.first().cloned() else {
            return Err(FitError::Optimiser(
                "no grid point could be measured".into(),
            ));
        };
        let trials = Mutex::new(grid);
        let mut local = best;
        for start in &starts {
            let found = self.local_search(scene, data, start, &trials, progress)?;
            if found.distance < local.distance {
                local = found;
            }
        }
        let mut trials = trials
            .into_inner()
            .map_err(|e| FitError::Optimiser(e.to_string()))?;
        let winner = trials
            .iter()
            .filter(|t| t.distance.is_finite())
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .cloned()
            .unwrap_or(local);
        trials.shrink_to_fit();
        let model = self.model(scene, &winner.values)?;
        let comparison = Comparison::of(data, &model, &self.statistics);
        Ok(Fitted {
            values: winner.values,
            distance: winner.distance,
            trials,
            model,
            comparison,
        })
    }

    /// Nelder–Mead from `start`, in the ranges scaled to [0, 1].
    fn local_search(
        &self,
        scene: &Scene,
        data: &Stats,
        start: &Trial,
        trials: &Mutex<Vec<Trial>>,
        progress: &(dyn Fn(&Trial) + Sync),
    ) -> Result<Trial, FitError> {
        let unit: Vec<f64> = self
            .vary
            .iter()
            .zip(&start.values)
            .map(|(b, v)| (v - b.low) / (b.high - b.low))
            .collect();
        #[expect(clippy::cast_precision_loss, reason = "a small grid")]
        let step = 0.5 / (self.grid.max(2) - 1) as f64;
        let mut simplex = vec![unit.clone()];
        for k in 0..unit.len() {
            let mut vertex = unit.clone();
            // Step inward so the first simplex lies inside the ranges.
            vertex[k] += if vertex[k] + step <= 1.0 { step } else { -step };
            simplex.push(vertex);
        }
        let objective = Objective {
            fit: self,
            scene,
            data,
            trials,
            progress,
        };
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-4)
            .map_err(|e| FitError::Optimiser(e.to_string()))?;
        let result = Executor::new(objective, solver)
            .configure(|state| state.max_iters(self.iterations))
            .run()
            .map_err(|e| FitError::Optimiser(e.to_string()))?;
        let best = result.state().get_best_param().cloned().unwrap_or(unit);
        let values = self.values_at(&best).0;
        Ok(Trial {
            stage: Stage::Local,
            distance: result.state().get_best_cost(),
            values,
        })
    }

    /// Values from a point of the unit cube, moved back inside it, and how far it was
    /// outside.
    fn values_at(&self, unit: &[f64]) -> (Vec<f64>, f64) {
        let mut outside = 0.0;
        let values = self
            .vary
            .iter()
            .zip(unit)
            .map(|(b, u)| {
                let inside = u.clamp(0.0, 1.0);
                outside += (u - inside).abs();
                b.low + (b.high - b.low) * inside
            })
            .collect();
        (values, outside)
    }
}

/// The fit's distance as argmin's cost.
struct Objective<'a> {
    fit: &'a Fit,
    scene: &'a Scene,
    data: &'a Stats,
    trials: &'a Mutex<Vec<Trial>>,
    progress: &'a (dyn Fn(&Trial) + Sync),
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, unit: &Self::Param) -> Result<f64, argmin::core::Error> {
        let (values, outside) = self.fit.values_at(unit);
        let distance = self.fit.distance(self.scene, self.data, &values)?;
        let trial = Trial {
            stage: Stage::Local,
            values,
            distance,
        };
        (self.progress)(&trial);
        if let Ok(mut trials) = self.trials.lock() {
            trials.push(trial);
        }
        // Outside the ranges costs more the further out: the simplex turns back.
        Ok(distance + 10.0 * outside)
    }
}
