//! A run recorded as tracks, the way a camera over the tank would have seen it: the
//! positions of one species' fish, in body lengths (twice the body radius, as the
//! renderer draws them), at a chosen frame rate.

use glam::DVec3;
use shoal_runtime::World;
use shoal_schema::Scene;
use shoal_tracks::{Space, Tracks, TracksError};

/// Records one species' fish of a running world, a frame at a time.
#[derive(Debug, Clone)]
pub struct TrackRecorder {
    fish: Vec<usize>,
    body_length: f64,
    positions: Vec<DVec3>,
}

impl TrackRecorder {
    /// A recorder of the fish of species `species` now in `world`.
    #[must_use]
    pub fn new(world: &World, species: usize) -> Self {
        let radius = world.plan(species).species.file.body.radius;
        Self {
            fish: world.members(species),
            body_length: 2.0 * decimal(radius),
            positions: Vec::new(),
        }
    }

    /// One body length, metres.
    #[must_use]
    pub fn body_length(&self) -> f64 {
        self.body_length
    }

    /// Adds the world as it is now as a frame (a fish eaten since is a gap).
    pub fn record(&mut self, world: &World) {
        for &i in &self.fish {
            self.positions.push(if world.fish.alive(i) {
                world.fish.pos(i).as_dvec3() / self.body_length
            } else {
                DVec3::NAN
            });
        }
    }

    /// The frames recorded, `frame_rate` apart.
    ///
    /// # Errors
    /// No fish, or a frame rate that is not positive.
    pub fn into_tracks(self, frame_rate: f64) -> Result<Tracks, TracksError> {
        let ids = self.fish.iter().map(ToString::to_string).collect();
        Tracks::new(frame_rate, 0, ids, Space::Volume, self.positions)
    }
}

/// How a run is filmed: after `settle` steps, a frame every `every` steps, `frames`
/// frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Filming {
    /// Steps before the first frame (the school forming).
    pub settle: u64,
    /// Steps between frames.
    pub every: u64,
    /// Frames.
    pub frames: usize,
}

impl Filming {
    /// The frame rate of a scene stepped at `dt` seconds.
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "a step count")]
    pub fn frame_rate(&self, dt: f32) -> f64 {
        1.0 / (decimal(dt) * self.every.max(1) as f64)
    }

    /// The steps between frames that come nearest `frame_rate` at step `dt`.
    #[must_use]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a small positive count"
    )]
    pub fn every_for(frame_rate: f64, dt: f32) -> u64 {
        (1.0 / (frame_rate * f64::from(dt))).round().max(1.0) as u64
    }
}

/// An f32 as the decimal it was written as (0.02, not 0.0199999995529651): how a run's
/// frame rate and body lengths are written beside its `trajectories.csv`, and taken when
/// it is filmed in memory, so that both give one kick of five frames the same duration.
#[must_use]
pub fn decimal(v: f32) -> f64 {
    v.to_string().parse::<f64>().unwrap_or(f64::from(v))
}

/// Runs `scene` with `seed` and films species `species` as `filming` says.
///
/// # Errors
/// The world cannot be built, or the species has no fish.
pub fn film(
    scene: &Scene,
    seed: u64,
    species: usize,
    filming: Filming,
) -> Result<Tracks, FilmError> {
    let mut world = World::from_scene_with_seed(scene, seed)?;
    let dt = scene.file.dt;
    for _ in 0..filming.settle {
        world.step(dt);
    }
    let mut recorder = TrackRecorder::new(&world, species);
    for frame in 0..filming.frames {
        if frame > 0 {
            for _ in 0..filming.every.max(1) {
                world.step(dt);
            }
        }
        recorder.record(&world);
    }
    Ok(recorder.into_tracks(filming.frame_rate(dt))?)
}

/// Why a run could not be filmed.
#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    /// The world could not be built.
    #[error(transparent)]
    World(#[from] shoal_runtime::WorldError),
    /// The recording is not tracks (no fish of the species).
    #[error(transparent)]
    Tracks(#[from] TracksError),
}
