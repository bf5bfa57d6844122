//! Studies of Shoal scenes, shared by `shoal simulate`/`shoal sweep` and the Python
//! package so that both write the same rows: keys set by their dotted names
//! ([`keys`]), the measures and trajectories of a run ([`record`]), and sweeps over
//! combinations of keys ([`sweep`]).

pub mod keys;
pub mod record;
pub mod sweep;

pub use keys::{KeyError, Setting, configured, parse_values};
pub use record::{METRICS, Recorder, group_stats, metric_values};
pub use sweep::{Run, Sweep};
