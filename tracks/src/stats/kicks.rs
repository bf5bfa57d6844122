//! Kicks read off a fish's speed, as burst-and-coast swimming shows in tracks: a kick
//! starts at a low of the speed and ends at the next high, and counts when that high is
//! at least [`RISE`] times the low (smaller wiggles are tracking noise or steady
//! swimming). Of each kick: its duration (low to high) and its peak speed; of each pair
//! of kicks in one stretch of detections, the interval between their starts, the path
//! swum between them, and the glide's time constant between the first's peak and the
//! second's low; of each kick with a frame before its start and after its peak, the
//! angle it turned the fish's heading by, from the one to the other (Calovi et al.'s
//! heading change δφ, unsigned).

use super::Stats;
use super::motion::Motion;

/// How much a speed must rise from its low for the rise to be a kick.
pub const RISE: f64 = 1.2;

/// The least share of its speed a glide must lose for its time constant to be read: a
/// glide that barely slows (a fish coasting into its next kick, or cut short by it)
/// reads as a τ of hours, which would swamp every mean and distance taken over them.
pub const GLIDE_LOSS: f64 = 0.05;

/// Adds the kicks of `fish` to `stats`.
pub(super) fn of_fish(motion: &Motion<'_>, fish: usize, stats: &mut Stats) {
    let fps = motion.frame_rate();
    // Each stretch of frames with a velocity: (frame, speed).
    let mut stretch: Vec<(usize, f64)> = Vec::new();
    for frame in 0..=motion.frames() {
        if let Some(v) = motion.velocity(frame, fish) {
            stretch.push((frame, v.length()));
        } else {
            kicks_in(motion, fish, &stretch, fps, stats);
            stretch.clear();
        }
    }
}

#[expect(clippy::cast_precision_loss, reason = "frame counts")]
fn kicks_in(
    motion: &Motion<'_>,
    fish: usize,
    stretch: &[(usize, f64)],
    fps: f64,
    stats: &mut Stats,
) {
    let mut kick_starts = Vec::new();
    let mut peaks = Vec::new();
    let mut low: Option<usize> = None;
    for k in 1..stretch.len().saturating_sub(1) {
        let (before, here, after) = (stretch[k - 1].1, stretch[k].1, stretch[k + 1].1);
        if here <= before && here < after {
            low = Some(k);
        }
        if let Some(l) = low
            && here >= before
            && here > after
        {
            if here >= RISE * stretch[l].1 {
                stats
                    .kick_duration
                    .push((stretch[k].0 - stretch[l].0) as f64 / fps);
                stats.kick_speed.push(here);
                kick_starts.push(l);
                peaks.push(k);
                if let Some(turned) = heading_change(motion, fish, stretch, (l, k)) {
                    stats.heading_change.push(turned);
                }
            }
            low = None;
        }
    }
    // A glide from the frame after a peak to the frame before the next low: each
    // speed is a mean over one frame, and the means of an exponential over frames one
    // apart keep its ratio, so τ = Δt / ln(s₀ / s₁).
    for (k, &peak) in peaks.iter().enumerate() {
        if let Some(&low) = kick_starts.get(k + 1)
            && low >= peak + 3
        {
            let (a, b) = (stretch[peak + 1], stretch[low - 1]);
            let ratio = a.1 / b.1;
            if b.1 <= (1.0 - GLIDE_LOSS) * a.1 {
                stats.glide_tau.push((b.0 - a.0) as f64 / fps / ratio.ln());
            }
        }
    }
    for pair in kick_starts.windows(2) {
        let (from, to) = (stretch[pair[0]].0, stretch[pair[1]].0);
        stats.kick_interval.push((to - from) as f64 / fps);
        let path: f64 = (from..to)
            .filter_map(|f| {
                Some(
                    motion
                        .position(f + 1, fish)?
                        .distance(motion.position(f, fish)?),
                )
            })
            .sum();
        stats.kick_length.push(path);
    }
}

/// The angle between the fish's heading in the frame before the kick from `low` to
/// `peak` and in the frame after it: both glide, so the kick's whole turn lies between.
fn heading_change(
    motion: &Motion<'_>,
    fish: usize,
    stretch: &[(usize, f64)],
    (low, peak): (usize, usize),
) -> Option<f64> {
    let before = motion.velocity(stretch.get(low.checked_sub(1)?)?.0, fish)?;
    let after = motion.velocity(stretch.get(peak + 1)?.0, fish)?;
    let cos = before.dot(after) / (before.length() * after.length());
    cos.is_finite().then(|| cos.clamp(-1.0, 1.0).acos())
}
