//! `shoal.simulate`'s frames as columns of the runtime's own values (not the command
//! line's text): positions and velocities as float32, times and measures as float64,
//! counts as int64, names as strings for pandas to make categories of.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shoal_runtime::World as RuntimeWorld;
use shoal_study::record::{FishRow, RecordedRun};

use crate::{Scene, seed_from};

/// The living fish of every sampled step, column by column.
#[derive(Default)]
struct FishColumns {
    step: Vec<i64>,
    time: Vec<f64>,
    fish: Vec<i64>,
    species: Vec<String>,
    state: Vec<String>,
    coordinates: [Vec<f32>; 6],
}

impl FishColumns {
    fn push(&mut self, world: &RuntimeWorld, names: &[String], rows: &[FishRow]) {
        let step = i64::try_from(world.steps()).unwrap_or(i64::MAX);
        for r in rows {
            self.step.push(step);
            self.time.push(world.time());
            self.fish.push(i64::try_from(r.fish).unwrap_or(i64::MAX));
            self.species.push(names[r.species].clone());
            self.state.push(world.state_name(r.fish).to_owned());
            for (column, value) in self
                .coordinates
                .iter_mut()
                .zip(r.position.iter().chain(&r.velocity))
            {
                column.push(*value);
            }
        }
    }

    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("step", PyArray1::from_vec(py, self.step))?;
        out.set_item("time", PyArray1::from_vec(py, self.time))?;
        out.set_item("fish", PyArray1::from_vec(py, self.fish))?;
        out.set_item("species", self.species)?;
        out.set_item("state", self.state)?;
        for (name, column) in ["x", "y", "z", "vx", "vy", "vz"]
            .into_iter()
            .zip(self.coordinates)
        {
            out.set_item(name, PyArray1::from_vec(py, column))?;
        }
        Ok(out)
    }
}

/// Runs `scene` for `steps` steps from `seed` as `shoal simulate` does and returns
/// `(trajectories, metrics)` as dicts of columns: the living fish every `every` steps,
/// and the measures every step, at full precision. The GIL is released for the run.
///
/// # Errors
/// A negative step count, an `every` below 1, a seed out of range, or a world the
/// scene cannot build.
#[pyfunction]
#[pyo3(signature = (scene, steps, every = 10, seed = None))]
pub fn simulate_columns<'py>(
    py: Python<'py>,
    scene: &Scene,
    steps: i64,
    every: i64,
    seed: Option<i128>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let steps = u64::try_from(steps)
        .map_err(|_| PyValueError::new_err(format!("a step count is 0 or more, not {steps}")))?;
    let every = u64::try_from(every)
        .ok()
        .filter(|&e| e >= 1)
        .ok_or_else(|| PyValueError::new_err(format!("`every` is 1 or more, not {every}")))?;
    let seed = seed_from(seed)?.unwrap_or(scene.loaded.file.seed);
    let world = RuntimeWorld::from_scene_with_seed(&scene.loaded, seed)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let dt = scene.loaded.file.dt;
    let (header, counts, metric_rows, fish) = py.detach(|| {
        let mut run = RecordedRun::new(world, dt, every);
        let names = run.recorder.names().to_vec();
        let mut fish = FishColumns::default();
        let mut rows = Vec::new();
        for _ in 0..steps {
            let (metrics, sampled) = run.step_numbers();
            rows.push(metrics);
            if let Some(living) = sampled {
                fish.push(&run.world, &names, &living);
            }
        }
        (run.metrics_header(), run.metric_counts(), rows, fish)
    });
    let metrics = PyDict::new(py);
    for (k, (name, count)) in header.iter().zip(counts).enumerate() {
        let column = metric_rows.iter().map(|row| row[k]);
        if count {
            #[expect(clippy::cast_possible_truncation, reason = "whole counts")]
            let whole: Vec<i64> = column.map(|v| v as i64).collect();
            metrics.set_item(name, PyArray1::from_vec(py, whole))?;
        } else {
            metrics.set_item(name, PyArray1::from_vec(py, column.collect::<Vec<f64>>()))?;
        }
    }
    Ok((fish.into_dict(py)?, metrics))
}
