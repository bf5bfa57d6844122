//! Smoothing positions before they are differenced: a tracker's jitter of a pixel, divided
//! by the 3 ms between frames at 350 fps, is a speed, and the angle between two such
//! jitters a turning rate of hundreds of radians a second. Each coordinate of each
//! stretch of consecutive detections goes through a Savitzky–Golay filter (a polynomial
//! fitted by least squares over a sliding window, as `scipy.signal.savgol_filter` in its
//! `interp` mode), which keeps a kick's rise where a moving average would flatten it.

use glam::DVec3;

use crate::Tracks;

/// How positions are smoothed before the statistics are taken.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Smoothing {
    /// [`Smoothing::AUTO_WINDOW`] seconds of frames above [`Smoothing::AUTO_ABOVE`] fps,
    /// nothing at slower frame rates (where a frame's motion dwarfs a tracker's jitter).
    #[default]
    Auto,
    /// None.
    Off,
    /// A window of this many frames (odd, more than [`Smoothing::ORDER`]).
    Frames(usize),
}

impl Smoothing {
    /// Frame rates above which `Auto` smooths, frames per second.
    pub const AUTO_ABOVE: f64 = 100.0;
    /// The window `Auto` smooths over, seconds: half a kick of a small fish.
    pub const AUTO_WINDOW: f64 = 0.05;
    /// The degree of the polynomial fitted in each window: a cubic keeps an acceleration
    /// that changes within the window.
    pub const ORDER: usize = 3;

    /// The window, in frames, for tracks at `frame_rate`, or `None` for no smoothing.
    #[must_use]
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a frame count from a positive frame rate"
    )]
    pub fn window(self, frame_rate: f64) -> Option<usize> {
        match self {
            Self::Off => None,
            Self::Frames(n) => Some(n),
            // A run filmed at 100 fps in f32 steps reads 100.0001: still 100.
            Self::Auto if frame_rate <= Self::AUTO_ABOVE * 1.001 => None,
            Self::Auto => {
                // The odd number of frames nearest the window.
                let half = ((frame_rate * Self::AUTO_WINDOW - 1.0) / 2.0).round() as usize;
                Some((2 * half + 1).max(Self::ORDER + 2))
            }
        }
    }

    /// Whether `window` frames is a window this filter takes: odd, and more than the
    /// polynomial's degree.
    #[must_use]
    pub fn takes(window: usize) -> bool {
        window % 2 == 1 && window > Self::ORDER
    }
}

impl Tracks {
    /// These tracks with each fish's positions smoothed over `window` frames, one stretch
    /// of consecutive detections at a time; a stretch shorter than the window is kept as
    /// it was, and gaps stay gaps.
    #[must_use]
    pub fn smoothed(&self, window: usize) -> Self {
        let mut out = self.clone();
        if !Smoothing::takes(window) {
            return out;
        }
        for fish in 0..self.fish() {
            let mut start = 0;
            while start < self.frames() {
                if self.at(start, fish).is_none() {
                    start += 1;
                    continue;
                }
                let end = (start..self.frames())
                    .find(|&f| self.at(f, fish).is_none())
                    .unwrap_or(self.frames());
                if end - start >= window {
                    out.smooth_stretch(fish, start..end, window);
                }
                start = end;
            }
        }
        out
    }

    /// Smooths fish `fish` over the frames `stretch`, all of them detections.
    fn smooth_stretch(&mut self, fish: usize, stretch: std::ops::Range<usize>, window: usize) {
        let positions: Vec<DVec3> = stretch.clone().filter_map(|f| self.at(f, fish)).collect();
        let axis = |pick: fn(&DVec3) -> f64| -> Option<Vec<f64>> {
            let data: Vec<f64> = positions.iter().map(pick).collect();
            savgol_rs::savgol_filter(&savgol_rs::SavGolInput {
                data: &data,
                window_length: window,
                poly_order: Smoothing::ORDER,
                derivative: 0,
            })
            .ok()
        };
        let (Some(x), Some(y), Some(z)) = (axis(|p| p.x), axis(|p| p.y), axis(|p| p.z)) else {
            return;
        };
        for (k, frame) in stretch.enumerate() {
            self.set(frame, fish, DVec3::new(x[k], y[k], z[k]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Space;

    /// One fish along `path(t)` at `fps` for `frames` frames.
    fn tracks(fps: f64, frames: usize, path: impl Fn(f64) -> DVec3) -> Tracks {
        #[expect(clippy::cast_precision_loss, reason = "frame indices")]
        let positions = (0..frames).map(|f| path(f as f64 / fps)).collect();
        Tracks::new(fps, 0, vec!["a".into()], Space::Volume, positions).expect("tracks")
    }

    #[test]
    fn auto_smooths_only_fast_frame_rates_over_a_twentieth_of_a_second() {
        assert_eq!(Smoothing::Auto.window(32.0), None);
        assert_eq!(Smoothing::Auto.window(100.0), None);
        assert_eq!(Smoothing::Auto.window(350.0), Some(17));
        assert_eq!(Smoothing::Auto.window(120.0), Some(7));
        assert_eq!(Smoothing::Off.window(1000.0), None);
    }

    #[test]
    fn a_cubic_path_is_kept_and_a_zigzag_flattened() {
        let cubic = |t: f64| DVec3::new(t * t * t - t, 2.0 * t, 0.5 * t * t);
        let smooth = tracks(350.0, 200, cubic).smoothed(17);
        for f in 0..200 {
            let (a, b) = (
                smooth.at(f, 0).expect("kept"),
                tracks(350.0, 200, cubic).at(f, 0),
            );
            assert!(a.distance(b.expect("there")) < 1e-9, "frame {f}: {a} moved");
        }
        let zigzag = |t: f64| {
            #[expect(clippy::cast_possible_truncation, reason = "a frame index")]
            let odd = ((t * 350.0).round() as i64) % 2 == 1;
            DVec3::new(t, if odd { 0.01 } else { -0.01 }, 0.0)
        };
        let smooth = tracks(350.0, 200, zigzag).smoothed(17);
        for f in 20..180 {
            let y = smooth.at(f, 0).expect("kept").y;
            assert!(y.abs() < 0.002, "frame {f}: y {y}");
        }
    }

    #[test]
    fn gaps_stay_gaps_and_short_stretches_stay_as_they_were() {
        let line = |t: f64| DVec3::new(t, 0.0, 0.0);
        let t = tracks(350.0, 60, line).without(|_, f| f == 10 || f == 30);
        let s = t.smoothed(17);
        assert!(s.at(10, 0).is_none() && s.at(30, 0).is_none());
        assert_eq!(s.at(5, 0), t.at(5, 0));
        assert!(
            s.at(40, 0)
                .expect("kept")
                .distance(t.at(40, 0).expect("there"))
                < 1e-9
        );
    }
}
