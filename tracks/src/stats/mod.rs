//! The statistics labs compare groups of fish by, each documented with its formula in
//! `docs/model.md` ("Statistics of tracks"):
//!
//! - speed |vᵢ(t)|, with vᵢ(t) = (pᵢ(t+1) − pᵢ(t)) · fps, in body lengths per second;
//! - turning rate, the angle from vᵢ(t) to vᵢ(t+1) times fps, in radians per second
//!   (either way: a mill's mirror image turns alike);
//! - nearest-neighbour distance and distance to the group's centroid, in body lengths;
//! - acceleration |vᵢ(t+1) − vᵢ(t)| · fps, in body lengths per second squared;
//! - of each fish's nearest neighbour j: the relative heading, the angle between vᵢ and
//!   vⱼ, and the viewing angle, between vᵢ and pⱼ − pᵢ (both 0 to π radians);
//! - in a round tank, the distance to the wall R − |pᵢ − c|, in body lengths;
//! - kicks, read off each fish's speed (`kicks.rs`): the kick duration, its peak speed,
//!   the kick length, the interval between kicks and the glide's time constant;
//! - the speed autocorrelation, Pearson's r of |vᵢ(t)| and |vᵢ(t + τ)| over every fish
//!   and t, for lags τ up to 2 s (`autocorrelation.rs`);
//! - polarisation P(t) = |Σ v̂ᵢ| / n and rotation M(t) = |Σ r̂ᵢ × v̂ᵢ| / n (r̂ᵢ the unit
//!   vector from the centroid), as in Couzin et al. (2002);
//! - force maps: where neighbours sit around a focal fish and how it turns and speeds
//!   up as a function of that position (Katz et al. 2011; Herbert-Read et al. 2011).
//!
//! A value that needs a missing detection is left out, never guessed. Tracks filmed
//! faster than 100 fps are smoothed first ([`Smoothing`]).

mod autocorrelation;
mod force_map;
mod kicks;
mod motion;

use glam::DVec3;

pub use autocorrelation::Autocorrelation;
pub use force_map::ForceMap;

use crate::{Smoothing, Space, Tracks};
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
    /// Whether the tank is round: the distance to its wall is then measured, the wall
    /// being the circle about the middle of the tracks' extent through the farthest
    /// detection from it.
    pub round_tank: bool,
    /// How positions are smoothed before they are differenced.
    pub smoothing: Smoothing,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            from: None,
            to: None,
            space: Space::Plane,
            map_reach: 4.0,
            map_cell: 0.5,
            round_tank: false,
            smoothing: Smoothing::Auto,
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
    /// Accelerations, body lengths per second squared.
    pub acceleration: Vec<f64>,
    /// Angles between each fish's heading and its nearest neighbour's, radians.
    pub relative_heading: Vec<f64>,
    /// Angles at which each fish sees its nearest neighbour, radians from its heading.
    pub viewing_angle: Vec<f64>,
    /// Distances to a round tank's wall, body lengths (none unless `round_tank`).
    pub wall_distance: Vec<f64>,
    /// Seconds from a kick's start to its peak speed.
    pub kick_duration: Vec<f64>,
    /// Body lengths swum from one kick's start to the next's.
    pub kick_length: Vec<f64>,
    /// Seconds from one kick's start to the next's.
    pub kick_interval: Vec<f64>,
    /// Each kick's peak speed, body lengths per second.
    pub kick_speed: Vec<f64>,
    /// Each glide's time constant τ (its speed decays as e^(−t/τ)), seconds.
    pub glide_tau: Vec<f64>,
    /// Each kick's change of heading, radians.
    pub heading_change: Vec<f64>,
    /// P and M at each frame with at least two moving fish.
    pub order: Vec<Moment>,
    /// The speed autocorrelation, by lag.
    pub autocorrelation: Autocorrelation,
    /// The frames the positions were smoothed over before differencing (none: not
    /// smoothed).
    pub smoothed_over: Option<usize>,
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
    /// Acceleration.
    Acceleration,
    /// Relative heading of the nearest neighbour.
    RelativeHeading,
    /// Viewing angle of the nearest neighbour.
    ViewingAngle,
    /// Distance to a round tank's wall.
    WallDistance,
    /// Kick duration.
    KickDuration,
    /// Kick length.
    KickLength,
    /// Interval between kicks.
    KickInterval,
    /// A kick's peak speed.
    KickSpeed,
    /// A glide's time constant.
    GlideTau,
    /// A kick's change of heading.
    HeadingChange,
    /// Polarisation over time.
    Polarisation,
    /// Rotation over time.
    Rotation,
}

impl Statistic {
    /// Every statistic, in the order tables list them.
    pub const ALL: [Self; 16] = [
        Self::Speed,
        Self::Turning,
        Self::NearestNeighbour,
        Self::CentroidDistance,
        Self::Acceleration,
        Self::RelativeHeading,
        Self::ViewingAngle,
        Self::WallDistance,
        Self::KickDuration,
        Self::KickLength,
        Self::KickInterval,
        Self::KickSpeed,
        Self::GlideTau,
        Self::HeadingChange,
        Self::Polarisation,
        Self::Rotation,
    ];

    /// Whether it is read off kicks (burst-and-coast swimming): a fish of steady speed
    /// has none, except where a wall stops it short, which is not what it measures.
    #[must_use]
    pub fn is_kick(self) -> bool {
        matches!(
            self,
            Self::KickDuration
                | Self::KickLength
                | Self::KickInterval
                | Self::KickSpeed
                | Self::GlideTau
                | Self::HeadingChange
        )
    }

    /// Its name in tables and files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Speed => "speed",
            Self::Turning => "turning_rate",
            Self::NearestNeighbour => "nn_distance",
            Self::CentroidDistance => "centroid_distance",
            Self::Acceleration => "acceleration",
            Self::RelativeHeading => "relative_heading",
            Self::ViewingAngle => "viewing_angle",
            Self::WallDistance => "wall_distance",
            Self::KickDuration => "kick_duration",
            Self::KickLength => "kick_length",
            Self::KickInterval => "kick_interval",
            Self::KickSpeed => "kick_speed",
            Self::GlideTau => "glide_tau",
            Self::HeadingChange => "heading_change",
            Self::Polarisation => "polarisation",
            Self::Rotation => "rotation",
        }
    }

    /// Its unit.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::Speed | Self::KickSpeed => "BL/s",
            Self::Turning => "rad/s",
            Self::Acceleration => "BL/s²",
            Self::RelativeHeading | Self::ViewingAngle | Self::HeadingChange => "rad",
            Self::NearestNeighbour
            | Self::CentroidDistance
            | Self::WallDistance
            | Self::KickLength => "BL",
            Self::KickDuration | Self::KickInterval | Self::GlideTau => "s",
            Self::Polarisation | Self::Rotation => "",
        }
    }

    /// Its samples in `stats`.
    #[must_use]
    pub fn samples(self, stats: &Stats) -> Vec<f64> {
        match self {
            Self::Polarisation => stats.order.iter().map(|m| m.polarisation).collect(),
            Self::Rotation => stats.order.iter().map(|m| m.rotation).collect(),
            _ => self.values(stats).map(<[f64]>::to_vec).unwrap_or_default(),
        }
    }

    /// Its samples where `stats` keeps them as one list (all but P and M, which are
    /// kept by frame).
    #[must_use]
    pub fn values(self, stats: &Stats) -> Option<&[f64]> {
        Some(match self {
            Self::Speed => &stats.speed,
            Self::Turning => &stats.turning,
            Self::NearestNeighbour => &stats.nearest_neighbour,
            Self::CentroidDistance => &stats.centroid_distance,
            Self::Acceleration => &stats.acceleration,
            Self::RelativeHeading => &stats.relative_heading,
            Self::ViewingAngle => &stats.viewing_angle,
            Self::WallDistance => &stats.wall_distance,
            Self::KickDuration => &stats.kick_duration,
            Self::KickLength => &stats.kick_length,
            Self::KickInterval => &stats.kick_interval,
            Self::KickSpeed => &stats.kick_speed,
            Self::GlideTau => &stats.glide_tau,
            Self::HeadingChange => &stats.heading_change,
            Self::Polarisation | Self::Rotation => return None,
        })
    }

    /// The list `stats` keeps its samples in, to fill (all but P and M).
    pub fn values_mut(self, stats: &mut Stats) -> Option<&mut Vec<f64>> {
        match self {
            Self::Speed => Some(&mut stats.speed),
            Self::Turning => Some(&mut stats.turning),
            Self::NearestNeighbour => Some(&mut stats.nearest_neighbour),
            Self::CentroidDistance => Some(&mut stats.centroid_distance),
            Self::Acceleration => Some(&mut stats.acceleration),
            Self::RelativeHeading => Some(&mut stats.relative_heading),
            Self::ViewingAngle => Some(&mut stats.viewing_angle),
            Self::WallDistance => Some(&mut stats.wall_distance),
            Self::KickDuration => Some(&mut stats.kick_duration),
            Self::KickLength => Some(&mut stats.kick_length),
            Self::KickInterval => Some(&mut stats.kick_interval),
            Self::KickSpeed => Some(&mut stats.kick_speed),
            Self::GlideTau => Some(&mut stats.glide_tau),
            Self::HeadingChange => Some(&mut stats.heading_change),
            Self::Polarisation | Self::Rotation => None,
        }
    }

    /// Why it can have no samples: what the tracks must hold for it.
    #[must_use]
    pub fn needs(self) -> &'static str {
        match self {
            Self::Speed | Self::Acceleration | Self::Turning => {
                "a fish detected in consecutive frames"
            }
            Self::NearestNeighbour
            | Self::CentroidDistance
            | Self::RelativeHeading
            | Self::ViewingAngle
            | Self::Polarisation
            | Self::Rotation => "two fish in a frame",
            Self::WallDistance => "a round tank (--round-tank)",
            Self::KickDuration
            | Self::KickLength
            | Self::KickInterval
            | Self::KickSpeed
            | Self::GlideTau
            | Self::HeadingChange => {
                "kicks: a speed that rises by a fifth from a low (none in steady swimming)"
            }
        }
    }
}

impl Stats {
    /// No samples, and an empty force map of `options`' grid: what [`Stats::of`] fills,
    /// or a caller that has the samples already.
    #[must_use]
    pub fn empty(options: &Options) -> Self {
        Self {
            speed: Vec::new(),
            turning: Vec::new(),
            nearest_neighbour: Vec::new(),
            centroid_distance: Vec::new(),
            acceleration: Vec::new(),
            relative_heading: Vec::new(),
            viewing_angle: Vec::new(),
            wall_distance: Vec::new(),
            kick_duration: Vec::new(),
            kick_length: Vec::new(),
            kick_interval: Vec::new(),
            kick_speed: Vec::new(),
            glide_tau: Vec::new(),
            heading_change: Vec::new(),
            order: Vec::new(),
            autocorrelation: Autocorrelation::empty(0.0),
            smoothed_over: None,
            map: ForceMap::new(options.map_reach, options.map_cell),
        }
    }

    /// The statistics of `tracks` as `options` say.
    #[must_use]
    pub fn of(tracks: &Tracks, options: &Options) -> Self {
        let window = tracks.window(options.from, options.to);
        let smoothed_over = options
            .smoothing
            .window(window.frame_rate())
            .filter(|n| Smoothing::takes(*n));
        let window = match smoothed_over {
            Some(frames) => window.smoothed(frames),
            None => window,
        };
        let flat = options.space == Space::Plane || window.space() == Space::Plane;
        let motion = Motion::of(&window, flat);
        let mut stats = Self::empty(options);
        stats.smoothed_over = smoothed_over;
        stats.autocorrelation = Autocorrelation::of(&motion, window.fish());
        let wall = options.round_tank.then(|| round_wall(&motion, &window));
        for frame in 0..window.frames() {
            let here: Vec<DVec3> = (0..window.fish())
                .filter_map(|i| motion.position(frame, i))
                .collect();
            spacing(&here, &mut stats);
            if let Some((centre, radius)) = wall {
                let flat = |p: DVec3| DVec3::new(p.x, 0.0, p.z);
                stats
                    .wall_distance
                    .extend(here.iter().map(|p| radius - flat(*p - centre).length()));
            }
            let moving: Vec<(DVec3, DVec3)> = (0..window.fish())
                .filter_map(|i| Some((motion.position(frame, i)?, motion.velocity(frame, i)?)))
                .collect();
            stats.speed.extend(moving.iter().map(|(_, v)| v.length()));
            neighbour_angles(&moving, &mut stats);
            for i in 0..window.fish() {
                stats.turning.extend(motion.turning(frame, i));
                stats.acceleration.extend(motion.acceleration(frame, i));
            }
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
        for i in 0..window.fish() {
            kicks::of_fish(&motion, i, &mut stats);
        }
        stats
    }
}

/// A round tank's wall as the tracks show it: the circle about the middle of their extent
/// in the plane through the farthest detection from it (its centre and radius).
fn round_wall(motion: &Motion<'_>, tracks: &Tracks) -> (DVec3, f64) {
    let flat = |p: DVec3| DVec3::new(p.x, 0.0, p.z);
    let seen: Vec<DVec3> = (0..tracks.frames())
        .flat_map(|f| (0..tracks.fish()).filter_map(move |i| motion.position(f, i)))
        .map(flat)
        .collect();
    let (lo, hi) = seen.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let centre = (lo + hi) / 2.0;
    let radius = seen.iter().map(|p| p.distance(centre)).fold(0.0, f64::max);
    (centre, radius)
}

/// Of each moving fish, its nearest moving neighbour's relative heading and the angle at
/// which it sees it.
fn neighbour_angles(moving: &[(DVec3, DVec3)], stats: &mut Stats) {
    for (a, (p, v)) in moving.iter().enumerate() {
        let nearest = moving
            .iter()
            .enumerate()
            .filter(|(b, _)| *b != a)
            .min_by(|(_, (q, _)), (_, (r, _))| p.distance(*q).total_cmp(&p.distance(*r)));
        let Some((_, (q, w))) = nearest else {
            continue;
        };
        if v.length() < 1e-9 || w.length() < 1e-9 || p.distance(*q) < 1e-9 {
            continue;
        }
        stats.relative_heading.push(v.angle_between(*w));
        stats.viewing_angle.push(v.angle_between(*q - *p));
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
        self.acceleration.extend(other.acceleration);
        self.relative_heading.extend(other.relative_heading);
        self.viewing_angle.extend(other.viewing_angle);
        self.wall_distance.extend(other.wall_distance);
        self.kick_duration.extend(other.kick_duration);
        self.kick_length.extend(other.kick_length);
        self.kick_interval.extend(other.kick_interval);
        self.kick_speed.extend(other.kick_speed);
        self.glide_tau.extend(other.glide_tau);
        self.heading_change.extend(other.heading_change);
        self.order.extend(other.order);
        self.autocorrelation.pool(&other.autocorrelation);
        self.smoothed_over = self.smoothed_over.or(other.smoothed_over);
        if self.map.cells == other.map.cells {
            for k in 0..self.map.count.len() {
                self.map.count[k] += other.map.count[k];
                self.map.turning[k] += other.map.turning[k];
                self.map.speeding[k] += other.map.speeding[k];
            }
        }
    }
}
