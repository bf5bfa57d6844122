//! A burst-and-coast school swims as fast and as close together at any step: the five
//! rummy-nose tetras in their round tank (kicks drawn from distributions, Calovi et
//! al.'s kick decision), stepped at dt, dt/2 and dt/4 and filmed alike at 10 fps, give
//! speed and nearest-neighbour distributions within a Kolmogorov–Smirnov distance of
//! 0.05 of each other, pooled over eight seeds of 400 s (eight other seeds at the same
//! step differ by 0.01).

mod common;

use shoal_tracks::{Options, Statistic, Stats, ks_distance};

/// The five tetras' statistics at `dt`, filmed at 10 fps for 400 s after 20 s, seeds 1–8.
fn stats_at(dt: f32) -> Stats {
    let shoot = common::Shoot {
        settle: 20.0,
        fps: 10.0,
        frames: 4000,
    };
    common::filmed_stats(
        "species/schooling/scenes/rummy_nose_five.toml",
        dt,
        shoot,
        1..=8,
        &Options::default(),
    )
}

#[test]
fn five_tetras_at_three_steps_swim_as_fast_and_as_close() {
    let dt = 0.02;
    let coarse = stats_at(dt);
    for finer in [dt / 2.0, dt / 4.0] {
        let fine = stats_at(finer);
        for s in [Statistic::Speed, Statistic::NearestNeighbour] {
            let ks = ks_distance(&s.samples(&coarse), &s.samples(&fine));
            assert!(
                ks <= 0.05,
                "{} at dt = {dt} s against {finer} s: KS {ks:.3}",
                s.name()
            );
        }
    }
}
