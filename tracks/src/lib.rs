//! Tracked fish, as tracking software writes them and as Shoal's runs do, and the
//! statistics that labs compare groups of fish by.
//!
//! - [`Tracks`]: every fish's position at every frame, in body lengths, with the frames a
//!   fish was not detected kept as gaps.
//! - [`read`]: a long CSV (`frame, id, x, y[, z]`), TRex's `.npz` exports and Shoal's own
//!   `trajectories.csv`, with the frame rate, unit and body length from flags or a
//!   sidecar TOML ([`Meta`]).
//! - [`Smoothing`]: a Savitzky–Golay filter over each fish's positions before they are
//!   differenced, for tracks filmed at hundreds of frames a second.
//! - [`stats`]: speed, turning rate, nearest-neighbour distance, distance to the centroid,
//!   polarisation and rotation over time, and force maps ([`Stats::of`]).
//! - [`compare`]: medians and quartiles side by side, and the Kolmogorov–Smirnov and
//!   Wasserstein-1 distances between data and model.
//!
//! Depends on nothing of Shoal's: a lab's tracks and a simulation meet here as data.

pub mod compare;
mod error;
mod meta;
pub mod read;
mod smooth;
pub mod stats;
mod tracks;
mod write;

pub use compare::{Comparison, Summary, ks_distance, map_distance, wasserstein_distance};
pub use error::TracksError;
pub use meta::{BodyLength, Meta, Unit};
pub use smooth::Smoothing;
pub use stats::{ForceMap, Moment, Options, Statistic, Stats};
pub use tracks::{Space, Tracks};
pub use write::write_csv;
