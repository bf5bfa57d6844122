//! The statistics labs compare groups of fish by, each documented with its formula in
//! `docs/model.md` ("Statistics of tracks"):
//!
//! - speed |vᵢ(t)|, with vᵢ(t) = (pᵢ(t+1) − pᵢ(t)) · fps, in body lengths per second;
//! - turning rate, the angle from vᵢ(t) to vᵢ(t+1) times fps, in radians per second
//!   (either way: a mill's mirror image turns alike);
//! - nearest-neighbour distance and distance to the group's centroid, in body lengths;
//! - polarisation P(t) = |Σ v̂ᵢ| / n and rotation M(t) = |Σ r̂ᵢ × v̂ᵢ| / n (r̂ᵢ the unit
//!   vector from the centroid), as in Couzin et al. (2002);
//! - force maps: where neighbours sit around a focal fish and how it turns and speeds
//!   up as a function of that position (Katz et al. 2011; Herbert-Read et al. 2011).
//!
//! A value that needs a missing detection is left out, never guessed.

mod force_map;
mod motion;

use glam::DVec3;

pub use force_map::ForceMap;

use crate::{Space, Tracks};
use motion::Motion;

/// How the statistics are taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Seconds from the start of the tracks where the window begins (none: the start).
    pub from: Option<f64>,
    /// Seconds from the start where it ends (none: the end).
    pub to: Option<f64>,
    /// In the horizontal plane (as tanks are filmed from above) or in 3D.
    pub space: Space,
    /// How far around a focal fish the force map reaches, body lengths.
    pub map_reach: f64,
    /// The side of a force map's cell, body lengths.
    pub map_cell: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            from: None,
            to: None,
            space: Space::Plane,
            map_reach: 4.0,
            map_cell: 0.5,
        }
    }
}

/// The group's order at one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moment {
    /// Seconds from the start of the window.
    pub time: f64,
    /// Polarisation P.
    pub polarisation: f64,
    /// Rotation M.
    pub rotation: f64,
}

/// The statistics of one set of tracks over a window.
#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    /// Speeds, body lengths per second, one per fish per frame.
    pub speed: Vec<f64>,
    /// Turning rates, radians per second.
    pub turning: Vec<f64>,
    /// Nearest-neighbour distances, body lengths.
    pub nearest_neighbour: Vec<f64>,
    /// Distances to the group's centroid, body lengths.
    pub centroid_distance: Vec<f64>,
    /// P and M at each frame with at least two moving fish.
    pub order: Vec<Moment>,
    /// Neighbour positions and the focal fish's answer to them.
    pub map: ForceMap,
}

/// One of the statistics, by name: the list commands and tables derive from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// Speed.
    Speed,
    /// Turning rate.
    Turning,
    /// Nearest-neighbour distance.
    NearestNeighbour,
    /// Distance to the centroid.
    CentroidDistance,
    /// Polarisation over time.
    Polarisation,
    /// Rotation over time.
    Rotation,
}

impl Statistic {
    /// Every statistic, in the order tables list them.
    pub const ALL: [Self; 6] = [
        Self::Speed,
        Self::Turning,
        Self::NearestNeighbour,
        Self::CentroidDistance,
        Self::Polarisation,
        Self::Rotation,
    ];

    /// Its name in tables and files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Turning => "turning_rate",
            Self::NearestNeighbour => "nn_distance",
            Self::CentroidDistance => "centroid_distance",
            Self::Polarisation => "polarisation",
            Self::Rotation => "rotation",
        }
    }

    /// Its unit.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::Speed => "BL/s",
            Self::Turning => "rad/s",
            Self::NearestNeighbour | Self::CentroidDistance => "BL",
            Self::Polarisation | Self::Rotation => "",
        }
    }

    /// Its samples in `stats`.
    #[must_use]
    pub fn samples(self, stats: &Stats) -> Vec<f64> {
        match self {
            Self::Speed => stats.speed.clone(),
            Self::Turning => stats.turning.clone(),
            Self::NearestNeighbour => stats.nearest_neighbour.clone(),
            Self::CentroidDistance => stats.centroid_distance.clone(),
            Self::Polarisation => stats.order.iter().map(|m| m.polarisation).collect(),
            Self::Rotation => stats.order.iter().map(|m| m.rotation).collect(),
        }
    }
}

impl Stats {
    /// The statistics of `tracks` as `options` say.
    #[must_use]
    pub fn of(tracks: &Tracks, options: &Options) -> Self {
        let window = tracks.window(options.from, options.to);
        let flat = options.space == Space::Plane || window.space() == Space::Plane;
        let motion = Motion::of(&window, flat);
        let mut stats = Self {
            speed: Vec::new(),
            turning: Vec::new(),
            nearest_neighbour: Vec::new(),
            centroid_distance: Vec::new(),
            order: Vec::new(),
            map: ForceMap::new(options.map_reach, options.map_cell),
        };
        for frame in 0..window.frames() {
            let here: Vec<DVec3> = (0..window.fish())
                .filter_map(|i| motion.position(frame, i))
                .collect();
            spacing(&here, &mut stats);
            let moving: Vec<(DVec3, DVec3)> = (0..window.fish())
                .filter_map(|i| Some((motion.position(frame, i)?, motion.velocity(frame, i)?)))
                .collect();
            stats.speed.extend(moving.iter().map(|(_, v)| v.length()));
            stats
                .turning
                .extend((0..window.fish()).filter_map(|i| motion.turning(frame, i)));
            if let Some((polarisation, rotation)) = order(&moving) {
                stats.order.push(Moment {
                    time: window.time(frame),
                    polarisation,
                    rotation,
                });
            }
            for i in 0..window.fish() {
                if let Some(focal) = motion.focal(frame, i) {
                    stats.map.add(&focal, &here);
                }
            }
        }
        stats
    }
}

/// Nearest-neighbour and centroid distances of the fish `here` at one frame.
#[expect(clippy::cast_precision_loss, reason = "fish counts")]
fn spacing(here: &[DVec3], stats: &mut Stats) {
    if here.len() < 2 {
        return;
    }
    let centroid = here.iter().sum::<DVec3>() / here.len() as f64;
    for (a, p) in here.iter().enumerate() {
        // Lab groups are tens of fish: every pair is cheaper than any index.
        let nearest = here
            .iter()
            .enumerate()
            .filter(|(b, _)| *b != a)
            .map(|(_, q)| p.distance(*q))
            .fold(f64::INFINITY, f64::min);
        stats.nearest_neighbour.push(nearest);
        stats.centroid_distance.push(p.distance(centroid));
    }
}

/// P and M of fish at `(position, velocity)`, if at least two move.
#[expect(clippy::cast_precision_loss, reason = "fish counts")]
fn order(moving: &[(DVec3, DVec3)]) -> Option<(f64, f64)> {
    let moving: Vec<_> = moving.iter().filter(|(_, v)| v.length() > 1e-9).collect();
    if moving.len() < 2 {
        return None;
    }
    let n = moving.len() as f64;
    let centroid = moving.iter().map(|(p, _)| *p).sum::<DVec3>() / n;
    let heading = |v: &DVec3| v.normalize_or_zero();
    let polarisation = moving
        .iter()
        .map(|(_, v)| heading(v))
        .sum::<DVec3>()
        .length()
        / n;
    let rotation = moving
        .iter()
        .map(|(p, v)| (*p - centroid).normalize_or_zero().cross(heading(v)))
        .sum::<DVec3>()
        .length()
        / n;
    Some((polarisation, rotation))
}

impl Stats {
    /// The samples of `runs` pooled into one (the runs of several seeds, or the trials
    /// of one experiment), or `None` when there are none.
    pub fn pooled(runs: impl IntoIterator<Item = Self>) -> Option<Self> {
        runs.into_iter().reduce(|mut all, more| {
            all.pool(more);
            all
        })
    }

    /// Adds `other`'s samples to these (the runs of several seeds pooled into one
    /// sample); the force maps must have the same grid.
    pub fn pool(&mut self, other: Self) {
        self.speed.extend(other.speed);
        self.turning.extend(other.turning);
        self.nearest_neighbour.extend(other.nearest_neighbour);
        self.centroid_distance.extend(other.centroid_distance);
        self.order.extend(other.order);
        if self.map.cells == other.map.cells {
            for k in 0..self.map.count.len() {
                self.map.count[k] += other.map.count[k];
                self.map.turning[k] += other.map.turning[k];
                self.map.speeding[k] += other.map.speeding[k];
            }
        }
    }
}
