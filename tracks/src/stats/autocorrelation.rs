//! The speed autocorrelation: how long a fish's speed remembers itself. A steady swimmer
//! stays correlated for seconds; a burst-and-coast fish's falls within a kick cycle and
//! rises again at the next kick.

use super::motion::Motion;

/// Lags reach this far, seconds.
const REACH: f64 = 2.0;
/// At most this many lags.
const MAX_LAGS: usize = 200;

/// Sums over every pair of speeds `τ` apart of the same fish, by lag: what the Pearson
/// correlation at each lag is read from, and what pooled runs add up.
#[derive(Debug, Clone, PartialEq)]
pub struct Autocorrelation {
    /// Seconds between consecutive lags.
    pub lag_step: f64,
    /// Per lag: n, Σx, Σy, Σx², Σy², Σxy over pairs (x = v(t), y = v(t + τ)).
    sums: Vec<[f64; 6]>,
}

impl Autocorrelation {
    /// No pairs yet, for lags `lag_step` apart.
    #[must_use]
    pub fn empty(lag_step: f64) -> Self {
        Self {
            lag_step,
            sums: Vec::new(),
        }
    }

    /// The frames between lags and the number of lags for tracks of `motion`'s frame rate.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "frame counts of a positive frame rate"
    )]
    fn lags(motion: &Motion<'_>) -> (usize, usize) {
        let reach = (REACH * motion.frame_rate()).round().max(1.0) as usize;
        let every = reach.div_ceil(MAX_LAGS).max(1);
        (every, reach / every + 1)
    }

    /// The sums over the first `fish_count` fish of `motion` (all of them).
    #[must_use]
    pub(super) fn of(motion: &Motion<'_>, fish_count: usize) -> Self {
        let (every, lags) = Self::lags(motion);
        #[expect(clippy::cast_precision_loss, reason = "frame counts")]
        let mut out = Self {
            lag_step: every as f64 / motion.frame_rate(),
            sums: vec![[0.0; 6]; lags],
        };
        for i in 0..fish_count {
            let speed: Vec<Option<f64>> = (0..motion.frames())
                .map(|f| motion.velocity(f, i).map(glam::DVec3::length))
                .collect();
            for (k, sums) in out.sums.iter_mut().enumerate() {
                let lag = k * every;
                for t in 0..speed.len().saturating_sub(lag) {
                    if let (Some(x), Some(y)) = (speed[t], speed[t + lag]) {
                        let add = [1.0, x, y, x * x, y * y, x * y];
                        for (s, a) in sums.iter_mut().zip(add) {
                            *s += a;
                        }
                    }
                }
            }
        }
        out
    }

    /// The correlation at each lag: (seconds, Pearson's r of v(t) and v(t + τ)), where at
    /// least two pairs with some spread were seen.
    #[must_use]
    pub fn curve(&self) -> Vec<(f64, f64)> {
        #[expect(clippy::cast_precision_loss, reason = "lag indices")]
        self.sums
            .iter()
            .enumerate()
            .filter_map(|(k, &[n, sx, sy, sxx, syy, sxy])| {
                let spread = (n * sxx - sx * sx) * (n * syy - sy * sy);
                (n >= 2.0 && spread > 0.0).then(|| {
                    (
                        k as f64 * self.lag_step,
                        (n * sxy - sx * sy) / spread.sqrt(),
                    )
                })
            })
            .collect()
    }

    /// The first lag at which the correlation falls below 1/e: the speed's memory,
    /// seconds (none if it stays above within the reach, or there are no pairs).
    #[must_use]
    pub fn memory(&self) -> Option<f64> {
        let threshold = (-1.0_f64).exp();
        self.curve()
            .into_iter()
            .find(|(_, r)| *r < threshold)
            .map(|(lag, _)| lag)
    }

    /// Adds `other`'s pairs (another run at the same lags; other lags are left out).
    pub fn pool(&mut self, other: &Self) {
        if self.sums.is_empty() {
            *self = other.clone();
        } else if (self.lag_step - other.lag_step).abs() < 1e-12
            && self.sums.len() == other.sums.len()
        {
            for (a, b) in self.sums.iter_mut().zip(&other.sums) {
                for (x, y) in a.iter_mut().zip(b) {
                    *x += y;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::{Space, Tracks};

    /// One fish along the x axis at 50 fps for 20 s, moving `speed(t)` BL/s.
    fn along(speed: impl Fn(f64) -> f64) -> Tracks {
        let (fps, mut x) = (50.0, 0.0);
        let positions = (0..1000)
            .map(|f| {
                let p = DVec3::new(x, 0.0, 0.0);
                x += speed(f64::from(f) / fps) / fps;
                p
            })
            .collect();
        Tracks::new(fps, 0, vec!["a".into()], Space::Plane, positions).expect("tracks")
    }

    #[test]
    fn a_kick_every_half_second_is_forgotten_within_it_and_recalled_at_the_next() {
        // A kick to 4 BL/s every 0.5 s, gliding down with τ = 0.15 s.
        let tracks = along(|t| 1.0 + 3.0 * (-(t % 0.5) / 0.15).exp());
        let a = Autocorrelation::of(&Motion::of(&tracks, true), 1);
        let memory = a.memory().expect("falls below 1/e");
        assert!(memory > 0.05 && memory < 0.25, "memory {memory} s");
        let at = |lag: f64| {
            a.curve()
                .into_iter()
                .find(|(l, _)| (l - lag).abs() < 1e-9)
                .map(|(_, r)| r)
                .expect("the lag")
        };
        assert!(at(0.0) > 0.999 && at(0.5) > 0.9, "r(0.5 s) = {}", at(0.5));
        assert!(at(0.26) < 0.0, "half a cycle on: r = {}", at(0.26));
    }

    #[test]
    fn a_slow_drift_of_speed_is_remembered_and_pooling_adds_pairs() {
        let tracks = along(|t| 2.0 + (t / 5.0).sin());
        let one = Autocorrelation::of(&Motion::of(&tracks, true), 1);
        assert_eq!(one.memory(), None, "stays above 1/e for 2 s");
        let mut two = one.clone();
        two.pool(&one);
        assert_eq!(two.curve(), one.curve(), "the same pairs twice: the same r");
        assert_eq!(two.sums[3][0].to_bits(), (2.0 * one.sums[3][0]).to_bits());
    }
}
