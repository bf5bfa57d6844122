//! Every fish's position at every frame.

use glam::DVec3;

use crate::TracksError;

/// Whether tracks are flat (filmed from above: x and y of the file, no depth) or in 3D.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// The horizontal plane only.
    Plane,
    /// Three dimensions.
    Volume,
}

/// The most fish × frames one set of tracks may hold (800 MB of positions), so a wrong
/// column read as a frame number is an error, not an exhausted memory.
pub(crate) const MAX_CELLS: usize = 100_000_000;

/// The positions of a group of fish over consecutive frames, in body lengths, in Shoal's
/// axes: `x` and `z` span the horizontal plane (a file's `x` and `y`), `y` points up (a
/// file's `z`). A fish not detected in a frame has no position there: a gap, never
/// filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracks {
    frame_rate: f64,
    first_frame: i64,
    ids: Vec<String>,
    space: Space,
    /// Frame-major: the position of fish `i` at frame `f` is `positions[f * fish + i]`,
    /// NaN where it is missing.
    positions: Vec<DVec3>,
}

impl Tracks {
    /// Tracks of `ids.len()` fish from frame-major `positions` (NaN for a gap) at
    /// `frame_rate` frames per second, the first frame numbered `first_frame`.
    ///
    /// # Errors
    /// No fish, a frame rate that is not positive, a position count that is not a whole
    /// number of frames, or more than 100,000,000 positions.
    pub fn new(
        frame_rate: f64,
        first_frame: i64,
        ids: Vec<String>,
        space: Space,
        mut positions: Vec<DVec3>,
    ) -> Result<Self, TracksError> {
        let given = |message: String| TracksError::Given {
            what: "tracks".into(),
            message,
        };
        if !(frame_rate.is_finite() && frame_rate > 0.0) {
            return Err(given(format!(
                "the frame rate is {frame_rate}, but it must be greater than 0"
            )));
        }
        if ids.is_empty() {
            return Err(given("there are no fish".into()));
        }
        if !positions.len().is_multiple_of(ids.len()) || positions.len() > MAX_CELLS {
            return Err(given(format!(
                "{} positions are not a whole number of frames of {} fish (at most {MAX_CELLS})",
                positions.len(),
                ids.len()
            )));
        }
        // A gap is a gap in every coordinate: no half-known positions.
        for p in &mut positions {
            if !p.is_finite() {
                *p = DVec3::NAN;
            }
            if space == Space::Plane {
                p.y = if p.x.is_nan() { f64::NAN } else { 0.0 };
            }
        }
        Ok(Self {
            frame_rate,
            first_frame,
            ids,
            space,
            positions,
        })
    }

    /// Frames per second.
    #[must_use]
    pub fn frame_rate(&self) -> f64 {
        self.frame_rate
    }

    /// The number of the first frame.
    #[must_use]
    pub fn first_frame(&self) -> i64 {
        self.first_frame
    }

    /// The fish's identities, as the file names them.
    #[must_use]
    pub fn ids(&self) -> &[String] {
        &self.ids
    }

    /// Flat or 3D.
    #[must_use]
    pub fn space(&self) -> Space {
        self.space
    }

    /// How many fish.
    #[must_use]
    pub fn fish(&self) -> usize {
        self.ids.len()
    }

    /// How many frames.
    #[must_use]
    pub fn frames(&self) -> usize {
        self.positions.len() / self.ids.len()
    }

    /// Seconds from the first frame to `frame` (an index from 0).
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "frame counts")]
    pub fn time(&self, frame: usize) -> f64 {
        frame as f64 / self.frame_rate
    }

    /// Where fish `fish` is at frame `frame` (an index from 0), in body lengths, if it
    /// was detected.
    #[must_use]
    pub fn at(&self, frame: usize, fish: usize) -> Option<DVec3> {
        let p = self.positions[frame * self.ids.len() + fish];
        p.is_finite().then_some(p)
    }

    /// Moves fish `fish` at frame `frame` to `p` (a detection).
    pub(crate) fn set(&mut self, frame: usize, fish: usize, p: DVec3) {
        self.positions[frame * self.ids.len() + fish] = p;
    }

    /// The share of fish × frames with no position.
    #[must_use]
    #[expect(clippy::cast_precision_loss, reason = "counts")]
    pub fn missing_share(&self) -> f64 {
        let missing = self.positions.iter().filter(|p| !p.is_finite()).count();
        missing as f64 / self.positions.len().max(1) as f64
    }

    /// The frames from `from` to `to` seconds (either end open), as tracks of their own.
    #[must_use]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "frame indices of a window inside the tracks"
    )]
    pub fn window(&self, from: Option<f64>, to: Option<f64>) -> Self {
        let frames = self.frames();
        let index = |t: f64| ((t * self.frame_rate).ceil().max(0.0) as usize).min(frames);
        let start = from.map_or(0, index);
        let end = to.map_or(frames, |t| {
            (((t * self.frame_rate).floor().max(-1.0) + 1.0) as usize).min(frames)
        });
        let end = end.max(start);
        let n = self.ids.len();
        Self {
            frame_rate: self.frame_rate,
            first_frame: self.first_frame + i64::try_from(start).unwrap_or(i64::MAX),
            ids: self.ids.clone(),
            space: self.space,
            positions: self.positions[start * n..end * n].to_vec(),
        }
    }

    /// These tracks with the detections `drop(fish, frame)` picks removed: how a tracker
    /// that lost sight of some fish would have recorded them.
    #[must_use]
    pub fn without(&self, mut drop: impl FnMut(usize, usize) -> bool) -> Self {
        let mut out = self.clone();
        let n = self.ids.len();
        for (k, p) in out.positions.iter_mut().enumerate() {
            if drop(k % n, k / n) {
                *p = DVec3::NAN;
            }
        }
        out
    }
}
