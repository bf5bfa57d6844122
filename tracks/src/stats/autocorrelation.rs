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
                .map(|f| motion.velocity(f, i).map(|v| v.length()))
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
