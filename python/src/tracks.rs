//! Tracks in Python: built from a NumPy array (as idtracker.ai's `trajectories.npy`
//! holds them) or read from any file `shoal tracks` reads, and their statistics as
//! NumPy arrays for pandas.

use std::path::PathBuf;

use glam::DVec3;
use numpy::{PyArray1, PyReadonlyArray3, PyUntypedArrayMethods as _};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shoal_tracks::{Meta, Options, Space, Statistic, Stats, Unit};

/// Tracked fish: positions per frame per fish, in body lengths, NaN where a fish was
/// not detected.
#[pyclass(module = "shoal._native")]
pub struct Tracks {
    tracks: shoal_tracks::Tracks,
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

#[pymethods]
impl Tracks {
    /// Tracks from `positions`, a `(frames, fish, 2 or 3)` float array in the file's
    /// axes (x, y in the horizontal plane, z up; NaN for a gap), at `frame_rate`, in
    /// units of which `body_length` is one body length.
    #[new]
    #[pyo3(signature = (positions, frame_rate, body_length = 1.0, first_frame = 0))]
    #[expect(
        clippy::needless_pass_by_value,
        reason = "pyo3 hands arguments over owned"
    )]
    fn new(
        positions: PyReadonlyArray3<'_, f64>,
        frame_rate: f64,
        body_length: f64,
        first_frame: i64,
    ) -> PyResult<Self> {
        let shape = positions.shape().to_vec();
        let (frames, fish, dims) = (shape[0], shape[1], shape[2]);
        if !(dims == 2 || dims == 3) {
            return Err(value_error(format!(
                "positions: the last axis holds x, y (and z), so it has 2 or 3 values, not {dims}"
            )));
        }
        if !(body_length.is_finite() && body_length > 0.0) {
            return Err(value_error(format!(
                "body_length: {body_length} is not a positive length"
            )));
        }
        let view = positions.as_array();
        let mut cells = Vec::with_capacity(frames * fish);
        for f in 0..frames {
            for i in 0..fish {
                let z = if dims == 3 { view[[f, i, 2]] } else { 0.0 };
                // The file's x, y (the plane) and z (up) in Shoal's axes.
                cells.push(DVec3::new(view[[f, i, 0]], z, view[[f, i, 1]]) / body_length);
            }
        }
        let space = if dims == 3 {
            Space::Volume
        } else {
            Space::Plane
        };
        let ids = (0..fish).map(|i| i.to_string()).collect();
        let tracks = shoal_tracks::Tracks::new(frame_rate, first_frame, ids, space, cells)
            .map_err(value_error)?;
        Ok(Self { tracks })
    }

    /// Reads any file `shoal tracks` reads (a long CSV, Shoal's `trajectories.csv`, a
    /// TRex `.npz` or a folder of them), described by the arguments and the sidecar TOML.
    #[staticmethod]
    #[pyo3(signature = (path, frame_rate = None, unit = None, body_length = None, species = None))]
    #[expect(
        clippy::needless_pass_by_value,
        reason = "pyo3 hands arguments over owned"
    )]
    fn read(
        path: PathBuf,
        frame_rate: Option<f64>,
        unit: Option<&str>,
        body_length: Option<f64>,
        species: Option<&str>,
    ) -> PyResult<Self> {
        let unit = unit
            .map(|u| {
                Unit::parse(u).ok_or_else(|| {
                    value_error(format!("unit: `{u}` is not one of {}", Unit::names()))
                })
            })
            .transpose()?;
        let meta = Meta::given(frame_rate, unit, body_length).map_err(value_error)?;
        let tracks = shoal_tracks::read::read(&path, meta, species).map_err(value_error)?;
        Ok(Self { tracks })
    }

    /// Frames.
    #[getter]
    fn frames(&self) -> usize {
        self.tracks.frames()
    }

    /// Fish.
    #[getter]
    fn fish(&self) -> usize {
        self.tracks.fish()
    }

    /// Frames per second.
    #[getter]
    fn frame_rate(&self) -> f64 {
        self.tracks.frame_rate()
    }

    /// The share of detections missing.
    #[getter]
    fn missing_share(&self) -> f64 {
        self.tracks.missing_share()
    }

    /// Writes the tracks as a long CSV in body lengths with its sidecar, for the
    /// command line (`shoal tracks`, `shoal fit`).
    #[expect(
        clippy::needless_pass_by_value,
        reason = "pyo3 hands arguments over owned"
    )]
    fn write_csv(&self, path: PathBuf) -> PyResult<()> {
        shoal_tracks::write_csv(&self.tracks, &path).map_err(value_error)
    }

    /// The statistics over the window `start`..`end` seconds, in the plane or in 3D: a
    /// dict of float64 arrays, one per statistic (`speed`, `turning_rate`,
    /// `nn_distance`, `centroid_distance`, `polarisation`, `rotation`), and `time` for
    /// the frames of the last two.
    #[pyo3(signature = (start = None, end = None, three_d = false))]
    fn stats<'py>(
        &self,
        py: Python<'py>,
        start: Option<f64>,
        end: Option<f64>,
        three_d: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options = Options {
            from: start,
            to: end,
            space: if three_d { Space::Volume } else { Space::Plane },
            ..Options::default()
        };
        let stats = py.detach(|| Stats::of(&self.tracks, &options));
        let out = PyDict::new(py);
        for s in Statistic::ALL {
            out.set_item(s.name(), PyArray1::from_vec(py, s.samples(&stats)))?;
        }
        let times: Vec<f64> = stats.order.iter().map(|m| m.time).collect();
        out.set_item("time", PyArray1::from_vec(py, times))?;
        Ok(out)
    }
}
