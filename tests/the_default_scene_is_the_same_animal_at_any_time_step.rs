//! The default scene's neon tetras are the same animal at any step: stepped at 1/60 s,
//! 1/120 s and 1/240 s and filmed alike at 5 fps, their speed, turning-rate and
//! nearest-neighbour distributions lie within a Kolmogorov–Smirnov distance of 0.05 of
//! each other, and their mean polarisation P and rotation M within 0.05, pooled over 24
//! seeds: one seed's mean P or M over a minute varies by about 0.09 (sd, measured over
//! 16 seeds), as sharks and dolphins break the school up, so fewer seeds could not tell
//! 0.05 apart.

mod common;

use shoal_tracks::{Moment, Options, Statistic, Stats, ks_distance};

/// The tetras' statistics at `dt`: 20 s to settle, then 60 s filmed at 5 fps, seeds 1–24.
fn tetras_at(dt: f32) -> Stats {
    let shoot = common::Shoot {
        settle: 20.0,
        fps: 5.0,
        frames: 300,
    };
    common::filmed_stats(
        "species/scenes/default.toml",
        dt,
        shoot,
        1..=24,
        &Options::default(),
    )
}

/// The mean of P or M over the filmed frames.
#[expect(clippy::cast_precision_loss, reason = "frame counts")]
fn mean(stats: &Stats, pick: fn(&Moment) -> f64) -> f64 {
    stats.order.iter().map(pick).sum::<f64>() / stats.order.len().max(1) as f64
}

#[test]
fn the_default_scene_s_tetras_at_three_steps() {
    let dt = 1.0 / 60.0;
    let coarse = tetras_at(dt);
    let mut unlike = Vec::new();
    for finer in [dt / 2.0, dt / 4.0] {
        let fine = tetras_at(finer);
        for s in [
            Statistic::Speed,
            Statistic::Turning,
            Statistic::NearestNeighbour,
        ] {
            let ks = ks_distance(&s.samples(&coarse), &s.samples(&fine));
            if ks > 0.05 {
                unlike.push(format!("{} at {finer} s: KS {ks:.3}", s.name()));
            }
        }
        for (what, pick) in [
            ("P", (|m: &Moment| m.polarisation) as fn(&Moment) -> f64),
            ("M", |m: &Moment| m.rotation),
        ] {
            let (a, b) = (mean(&coarse, pick), mean(&fine, pick));
            if (a - b).abs() > 0.05 {
                unlike.push(format!("mean {what} {a:.3} against {b:.3} at {finer} s"));
            }
        }
    }
    assert!(
        unlike.is_empty(),
        "unlike the animal at dt = {dt} s: {unlike:#?}"
    );
}
