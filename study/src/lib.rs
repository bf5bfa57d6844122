//! Studies of Shoal scenes, shared by `shoal simulate`/`shoal sweep`/`shoal fit` and the
//! Python package so that both write the same rows: keys set by their dotted names
//! ([`keys`]), the measures and trajectories of a run ([`record`]), sweeps over
//! combinations of keys ([`sweep`]) and continued up and down one key
//! ([`continuation`]), runs filmed as tracks ([`tracks`]) and species
//! fitted to tracked fish ([`fit`], a burst-and-coast gait read off their kicks first:
//! [`gait_estimate`]).

pub mod continuation;
pub mod evasion;
pub mod fit;
pub mod gait_estimate;
pub mod keys;
pub mod portable;
pub mod record;
pub mod sweep;
pub mod tracks;

pub use continuation::{Branch, Continuation, ContinuationError};
pub use evasion::{Attack, Evasion, EvasionSummary};
pub use fit::{Bounds, Fit, FitError, Fitted, Stage, Trial};
pub use gait_estimate::{
    Estimate, GaitFit, as_written, candidates_at_most, fit_with_gait, gait_from_kicks, read_gait,
    statistics_for, with_gait,
};
pub use keys::{KeyError, Setting, configured, parse_values};
pub use record::{METRICS, Recorder, group_stats, metric_values};
pub use sweep::{Run, Sweep};
pub use tracks::{FilmError, Filming, TrackRecorder, film};
