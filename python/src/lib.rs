//! The native half of the `shoal` Python package: validation findings, scenes edited by
//! dotted keys, worlds stepped with the GIL released and read as `NumPy` arrays, the
//! rows `shoal simulate` and `shoal sweep` write, and tracked fish with their statistics
//! (`tracks.rs`). The Python half (`shoal/__init__.py`) turns rows into pandas
//! `DataFrame`s and spreads sweeps over Dask.

mod fit;
mod frames;
mod tracks;

use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyIOError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shoal_runtime::World as RuntimeWorld;
use shoal_schema::Loader;
use shoal_study::portable::PortableScene;
use shoal_study::{Run, Setting, Sweep};

/// A located finding of the validator, as `shoal validate` prints it.
#[pyclass(frozen, get_all, module = "shoal._native")]
#[derive(Debug, Clone)]
struct Finding {
    /// The diagnostic's code (`unknown-key`, ...).
    code: String,
    /// `error` or `warning`.
    severity: String,
    /// The file, relative to the working directory when inside it.
    file: String,
    /// The line, from 1 (0 when the finding has no place in the file).
    line: usize,
    /// The column, from 1 (0 when unplaced).
    column: usize,
    /// The dotted key it is about.
    key: String,
    /// What is wrong, and the help on a line of its own.
    message: String,
}

#[pymethods]
impl Finding {
    fn __repr__(&self) -> String {
        format!(
            "{}:{}:{}: {} [{}] {}",
            self.file, self.line, self.column, self.severity, self.code, self.message
        )
    }
}

/// Every finding in the species and scene files at `paths` (files, or folders searched
/// as `shoal validate` searches them).
#[pyfunction]
#[expect(
    clippy::needless_pass_by_value,
    reason = "pyo3 hands arguments over owned"
)]
fn validate(paths: Vec<PathBuf>) -> PyResult<Vec<Finding>> {
    let checked =
        shoal_forge::files::check(&paths).map_err(|e| PyIOError::new_err(e.to_string()))?;
    if let Some(first) = checked.unreadable.first() {
        return Err(PyIOError::new_err(first.clone()));
    }
    let cwd = std::env::current_dir().unwrap_or_default();
    let reports = checked.loader.reports();
    let names: Vec<String> = reports
        .iter()
        .map(|r| shoal_forge::relative_path(&r.path, &cwd))
        .collect();
    Ok(shoal_forge::findings(reports, &names)
        .iter()
        .map(|f| Finding {
            code: f.diagnostic.code.to_owned(),
            severity: match f.diagnostic.severity {
                shoal_schema::Severity::Error => "error",
                shoal_schema::Severity::Warning => "warning",
            }
            .to_owned(),
            file: f.path.to_owned(),
            line: f.start.map_or(0, |s| s.line),
            column: f.start.map_or(0, |s| s.column),
            key: f.diagnostic.key.clone(),
            message: f.full_message(),
        })
        .collect())
}

/// A scene with its species, loaded and validated; edited by dotted keys.
#[pyclass(module = "shoal._native")]
#[derive(Debug, Clone)]
struct Scene {
    path: PathBuf,
    loaded: shoal_schema::Scene,
    /// The settings made since loading, in order (what a copy elsewhere repeats).
    settings: Vec<(String, f64)>,
}

/// Loads a scene and its species, with every finding in the error when it is invalid.
#[pyfunction]
fn load_scene(path: PathBuf) -> PyResult<Scene> {
    let mut checker = Loader::new();
    match checker.scene(&path) {
        Ok(loaded) => Ok(Scene {
            path,
            loaded,
            settings: Vec::new(),
        }),
        Err(e) => {
            let found: String = checker
                .reports()
                .iter()
                .filter(|r| !r.diagnostics.is_empty())
                .map(|r| r.render(false))
                .collect();
            Err(PyValueError::new_err(format!(
                "could not load scene `{}`: {e}\n{found}",
                path.display()
            )))
        }
    }
}

/// What a pickled scene holds: its carried JSON, its path and its settings.
type Carried = (String, PathBuf, Vec<(String, f64)>);

/// A scene a pickle carried ([`Scene::__reduce__`]), rebuilt without reading a file.
#[pyfunction]
fn _scene_from_carried(json: &str, path: PathBuf, settings: Vec<(String, f64)>) -> PyResult<Scene> {
    let loaded = PortableScene::from_json(json)
        .and_then(|p| p.scene())
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(Scene {
        path,
        loaded,
        settings,
    })
}

#[pymethods]
impl Scene {
    /// Sets the number at a dotted key, as `shoal sweep --vary` names it
    /// (`couzin_mill.behaviours.school.orientation`, `scene.seed`); the scene is
    /// validated with it, and unchanged when it is refused.
    fn set(&mut self, key: &str, value: f64) -> PyResult<()> {
        let setting = Setting {
            key: key.to_owned(),
            value,
        };
        self.loaded = shoal_study::configured(&self.loaded, &[setting])
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.settings.push((key.to_owned(), value));
        Ok(())
    }

    /// The file it was loaded from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The settings made since loading, in order.
    #[getter]
    fn settings(&self) -> Vec<(String, f64)> {
        self.settings.clone()
    }

    /// The scene's own seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.loaded.file.seed
    }

    /// The scene's step, in seconds.
    #[getter]
    fn dt(&self) -> f32 {
        self.loaded.file.dt
    }

    /// Its species' names, in the scene's order.
    #[getter]
    fn species(&self) -> Vec<String> {
        self.loaded
            .species
            .iter()
            .map(|s| s.name().to_owned())
            .collect()
    }

    /// How pickle (and so Dask) carries a scene: the texts it was loaded from, merged
    /// and with every setting made, so that a worker runs this scene whatever the files
    /// on its machine say now and wherever it was started.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Carried)> {
        let json = PortableScene::of(&self.loaded)
            .and_then(|p| p.to_json())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let rebuild = py.import("shoal._native")?.getattr("_scene_from_carried")?;
        Ok((rebuild, (json, self.path.clone(), self.settings.clone())))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(\"{}\", species={:?}, settings={:?})",
            self.path.display(),
            self.species(),
            self.settings
        )
    }
}

/// A running world. Its state sits behind a lock, so that threads sharing one World
/// take turns: each step (and each read) runs whole, one thread at a time.
#[pyclass(frozen, module = "shoal._native")]
struct World {
    world: Mutex<RuntimeWorld>,
    dt: f32,
}

/// How long a step call runs with the GIL released before it looks for a signal (a
/// notebook's interrupt): short enough that Ctrl+C answers within a second.
const SIGNAL_CHECK: Duration = Duration::from_millis(200);

impl World {
    /// The world, for reading or stepping: waits for a step another thread is taking.
    fn lock(&self) -> std::sync::MutexGuard<'_, RuntimeWorld> {
        // A panic cannot leave a step half taken (the runtime never panics mid-step), so a
        // poisoned lock still holds a whole world.
        self.world
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// A seed from Python: a whole number from 0 to 2⁶⁴ − 1, else a `ValueError`.
fn seed_from(seed: Option<i128>) -> PyResult<Option<u64>> {
    seed.map(|s| {
        u64::try_from(s).map_err(|_| {
            PyValueError::new_err(format!(
                "a seed is a whole number from 0 to 18446744073709551615, not {s}"
            ))
        })
    })
    .transpose()
}

#[pymethods]
impl World {
    #[new]
    #[pyo3(signature = (scene, seed = None))]
    fn new(scene: &Scene, seed: Option<i128>) -> PyResult<Self> {
        let seed = seed_from(seed)?.unwrap_or(scene.loaded.file.seed);
        let world = RuntimeWorld::from_scene_with_seed(&scene.loaded, seed)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            world: Mutex::new(world),
            dt: scene.loaded.file.dt,
        })
    }

    /// Steps the world `n` times at the scene's `dt`, with the GIL released (other
    /// Python threads run meanwhile). It looks for signals every fifth of a second, so
    /// a notebook's interrupt raises `KeyboardInterrupt` with the world at a step
    /// boundary; two threads stepping one World take turns, step by step.
    #[pyo3(signature = (n = 1))]
    fn step(&self, py: Python<'_>, n: i64) -> PyResult<()> {
        let mut left = u64::try_from(n)
            .map_err(|_| PyValueError::new_err(format!("a step count is 0 or more, not {n}")))?;
        while left > 0 {
            left -= py.detach(|| {
                let mut world = self.lock();
                let started = Instant::now();
                let mut taken = 0;
                while taken < left && started.elapsed() < SIGNAL_CHECK {
                    world.step(self.dt);
                    taken += 1;
                }
                taken
            });
            py.check_signals()?;
        }
        Ok(())
    }

    /// Steps taken so far.
    #[getter]
    fn steps(&self) -> u64 {
        self.lock().steps()
    }

    /// Simulated time, in seconds.
    #[getter]
    fn time(&self) -> f64 {
        self.lock().time()
    }

    /// How many fish slots (eaten fish keep theirs until they respawn).
    fn __len__(&self) -> usize {
        self.lock().fish_count()
    }

    /// Every fish's position, an `(n, 3)` float32 array: NaN for an eaten fish (its slot
    /// waits for a respawn; `alive()` says which).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let w = &*self.lock();
        vectors(py, w.fish_count(), |i| {
            if w.fish.alive(i) {
                w.fish.pos(i).to_array()
            } else {
                [f32::NAN; 3]
            }
        })
    }

    /// Every fish's velocity, an `(n, 3)` float32 array: NaN for an eaten fish.
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        let w = &*self.lock();
        vectors(py, w.fish_count(), |i| {
            if w.fish.alive(i) {
                w.fish.vel(i).to_array()
            } else {
                [f32::NAN; 3]
            }
        })
    }

    /// Each fish's species, as an index into `species_names()`: an int32 array.
    fn species<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let w = &*self.lock();
        let out: Vec<i32> = (0..w.fish_count())
            .map(|i| i32::try_from(w.fish.species(i)).unwrap_or(-1))
            .collect();
        PyArray1::from_vec(py, out)
    }

    /// The names of the species, in the world's order.
    fn species_names(&self) -> Vec<String> {
        self.lock().species().map(|s| s.name().to_owned()).collect()
    }

    /// Whether each fish is alive: a bool array.
    fn alive<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let w = &*self.lock();
        PyArray1::from_vec(py, (0..w.fish_count()).map(|i| w.fish.alive(i)).collect())
    }

    /// The parent of each fish's current state (a nested state's), `None` for a state at
    /// the top and for an eaten fish.
    fn parents(&self) -> Vec<Option<String>> {
        let w = &*self.lock();
        (0..w.fish_count())
            .map(|i| {
                if !w.fish.alive(i) {
                    return None;
                }
                let file = &w.plan(w.fish.species(i)).species.file;
                file.states
                    .get(w.state_name(i))
                    .and_then(|s| s.parent.clone())
            })
            .collect()
    }

    /// Each fish's current state's name; `None` for an eaten fish, which has none.
    fn states(&self) -> Vec<Option<String>> {
        let w = &*self.lock();
        (0..w.fish_count())
            .map(|i| w.fish.alive(i).then(|| w.state_name(i).to_owned()))
            .collect()
    }

    /// Each fish's motivation `name`, a float32 array: NaN for fish whose species has
    /// no such motivation.
    fn motivation<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let w = &*self.lock();
        let index: Vec<Option<usize>> = (0..w.species().len())
            .map(|s| {
                w.plan(s)
                    .species
                    .file
                    .motivations
                    .keys()
                    .position(|k| k == name)
            })
            .collect();
        if index.iter().all(Option::is_none) {
            return Err(PyValueError::new_err(format!(
                "no species of this world has a motivation `{name}`"
            )));
        }
        let out: Vec<f32> = (0..w.fish_count())
            .map(|i| {
                index[w.fish.species(i)]
                    .filter(|_| w.fish.alive(i))
                    .map_or(f32::NAN, |k| w.motivation(i, k))
            })
            .collect();
        Ok(PyArray1::from_vec(py, out))
    }

    /// Each fish's own value of the key `key` (dotted, `body.cruise_speed`), drawn from
    /// its species' distribution: a float64 array, NaN for fish whose species writes
    /// the key as one number.
    fn drawn<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = &*self.lock();
        let varies = (0..w.species().len()).any(|s| {
            w.plan(s)
                .species
                .variation
                .iter()
                .any(|v| v.key.to_string() == key)
        });
        if !varies {
            return Err(PyValueError::new_err(format!(
                "no species of this world draws `{key}` from a distribution"
            )));
        }
        let out: Vec<f64> = (0..w.fish_count())
            .map(|i| {
                w.drawn(i)
                    .into_iter()
                    .find(|(k, _)| k == key)
                    .map_or(f64::NAN, |(_, v)| v)
            })
            .collect();
        Ok(PyArray1::from_vec(py, out))
    }

    /// The group measures `shoal simulate` prints, per species, in the world's order:
    /// `{species: {measure: value}}`.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = &*self.lock();
        let out = PyDict::new(py);
        for (s, species) in w.species().enumerate() {
            let values = shoal_study::metric_values(&shoal_study::group_stats(w, s));
            let named = PyDict::new(py);
            for (m, v) in shoal_study::METRICS.iter().zip(values) {
                named.set_item(*m, v)?;
            }
            out.set_item(species.name(), named)?;
        }
        Ok(out)
    }
}

/// An `(n, 3)` array of `each(i)`, filled in one pass and handed to `NumPy` whole (the
/// buffer is moved, not copied again).
fn vectors(py: Python<'_>, n: usize, each: impl Fn(usize) -> [f32; 3]) -> Bound<'_, PyArray2<f32>> {
    let flat: Vec<f32> = (0..n).flat_map(&each).collect();
    let array = numpy::ndarray::Array2::from_shape_vec((n, 3), flat)
        .unwrap_or_else(|_| numpy::ndarray::Array2::zeros((0, 3)));
    PyArray2::from_owned_array(py, array)
}

/// A sweep prepared: the combinations configured and validated once.
#[pyclass(module = "shoal._native")]
struct SweepPlan {
    sweep: Sweep,
    scenes: Vec<shoal_schema::Scene>,
    header: Vec<String>,
}

#[pymethods]
impl SweepPlan {
    /// Prepares a sweep of `scene` over `vary` (`[(key, [values])]`, the first key
    /// varying slowest) as `shoal sweep` runs it.
    #[new]
    #[pyo3(signature = (scene, vary, replicates = 1, steps = 3000, last = 0.5, every = 10))]
    fn new(
        scene: &Scene,
        vary: Vec<(String, Vec<f64>)>,
        replicates: i64,
        steps: i64,
        last: f64,
        every: i64,
    ) -> PyResult<Self> {
        let positive = |what: &str, v: i64| {
            u64::try_from(v)
                .ok()
                .filter(|&v| v >= 1)
                .ok_or_else(|| PyValueError::new_err(format!("`{what}` is 1 or more, not {v}")))
        };
        if !(last > 0.0 && last <= 1.0) {
            return Err(PyValueError::new_err(format!(
                "`last` is a share in (0, 1], not {last}"
            )));
        }
        if vary.is_empty() || vary.iter().any(|(_, v)| v.is_empty()) {
            return Err(PyValueError::new_err(
                "`vary` names at least one key, each with values",
            ));
        }
        let sweep = Sweep {
            vary,
            replicates: positive("replicates", replicates)?,
            steps: positive("steps", steps)?,
            last,
            every: positive("every", every)?,
        };
        let scenes = sweep
            .scenes(&scene.loaded)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let header = sweep.header(&scene.loaded);
        Ok(Self {
            sweep,
            scenes,
            header,
        })
    }

    /// The columns of `sweep.csv`.
    #[getter]
    fn header(&self) -> Vec<String> {
        self.header.clone()
    }

    /// Every run as `(index, combination, replicate)`, in row order.
    fn runs(&self) -> Vec<(u64, usize, u64)> {
        self.sweep
            .runs()
            .into_iter()
            .map(|r| (r.index, r.combination, r.replicate))
            .collect()
    }

    /// The values of combination `combination`, in the order of the keys.
    fn values(&self, combination: usize) -> Vec<f64> {
        self.sweep.values(combination)
    }

    /// Runs one run, with the GIL released, and returns its `sweep.csv` row at full
    /// precision: `(run, replicate, seed, [values of the keys..., measures...])`.
    fn row(
        &self,
        py: Python<'_>,
        index: u64,
        combination: usize,
        replicate: u64,
    ) -> PyResult<(u64, u64, u64, Vec<f64>)> {
        let scene = self
            .scenes
            .get(combination)
            .ok_or_else(|| PyValueError::new_err(format!("no combination {combination}")))?;
        let run = Run {
            index,
            combination,
            replicate,
        };
        let (seed, measures) = py
            .detach(|| self.sweep.row_values(run, scene))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let mut values = self.sweep.values(combination);
        values.extend(measures);
        Ok((index, replicate, seed, values))
    }
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // The workspace's one version, the same the wheel and `shoal --version` carry.
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(_scene_from_carried, m)?)?;
    m.add_function(wrap_pyfunction!(frames::simulate_columns, m)?)?;
    m.add_class::<Finding>()?;
    m.add_class::<Scene>()?;
    m.add_class::<World>()?;
    m.add_class::<SweepPlan>()?;
    m.add_class::<tracks::Tracks>()?;
    m.add_class::<fit::FitPlan>()?;
    Ok(())
}
