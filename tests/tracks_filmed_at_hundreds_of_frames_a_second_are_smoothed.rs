//! Tracks filmed at hundreds of frames a second are smoothed before they are differenced:
//! a lone burst-and-coast tetra filmed at 350 fps, with a tracker's jitter of 0.005 body
//! lengths (about the distance it swims in a frame) added to every detection, turns at
//! hundreds of radians a second read raw; smoothed as `Smoothing::Auto` does (a cubic
//! Savitzky–Golay filter over 0.05 s), its median turning rate falls more than tenfold
//! (361 to 21 rad/s when this was written), and its median speed comes back within 5 % of the clean
//! tracks'. (Its turning cannot come back to the clean tracks' own, a few thousandths
//! of a radian a frame: that is far below any jitter.)

mod common;

use glam::DVec3;
use rand_core::SeedableRng;
use rand_distr::{Distribution, Normal};
use shoal_study::{Filming, film};
use shoal_tracks::{Options, Smoothing, Space, Stats, Summary, Tracks};

/// The clean tracks: 60 s of the lone tetra stepped and filmed at 350 fps.
fn clean() -> Tracks {
    let mut scene = common::scene("species/schooling/scenes/rummy_nose_one.toml");
    scene.file.dt = 1.0 / 350.0;
    let filming = Filming {
        settle: 350,
        every: 1,
        frames: 350 * 60,
    };
    film(&scene, 1, 0, filming).expect("film")
}

/// `tracks` with normal jitter of `sigma` body lengths added to each coordinate.
fn jittered(tracks: &Tracks, sigma: f64) -> Tracks {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
    let noise = Normal::new(0.0, sigma).expect("a normal");
    let mut shake = || noise.sample(&mut rng);
    let positions = (0..tracks.frames())
        .map(|f| {
            let p = tracks.at(f, 0).expect("a lone fish always seen");
            p + DVec3::new(shake(), 0.0, shake())
        })
        .collect();
    Tracks::new(
        tracks.frame_rate(),
        0,
        tracks.ids().to_vec(),
        Space::Plane,
        positions,
    )
    .expect("tracks")
}

/// Median turning rate and speed of `tracks` smoothed as `smoothing` says.
fn medians(tracks: &Tracks, smoothing: Smoothing) -> (f64, f64) {
    let stats = Stats::of(
        tracks,
        &Options {
            smoothing,
            ..Options::default()
        },
    );
    (
        Summary::of(&stats.turning).median,
        Summary::of(&stats.speed).median,
    )
}

#[test]
fn jitter_at_350_fps_is_smoothed_away() {
    let clean = clean();
    let noisy = jittered(&clean, 0.005);
    let (true_turning, true_speed) = medians(&clean, Smoothing::Off);
    let (raw_turning, _) = medians(&noisy, Smoothing::Off);
    let (turning, speed) = medians(&noisy, Smoothing::Auto);
    assert!(
        raw_turning > 20.0 * true_turning,
        "raw jitter should read as fast turning: {raw_turning:.1} against {true_turning:.2} rad/s"
    );
    assert!(
        turning < raw_turning / 10.0,
        "smoothed median turning {turning:.2} rad/s against {raw_turning:.1} raw (clean {true_turning:.2})"
    );
    assert!(
        (speed / true_speed - 1.0).abs() < 0.05,
        "smoothed median speed {speed:.3} BL/s against the clean tracks' {true_speed:.3}"
    );
}

#[test]
fn tracks_at_100_fps_or_slower_are_not_smoothed() {
    let stats = Stats::of(&clean(), &Options::default());
    assert_eq!(stats.smoothed_over, Some(17));
    let mut scene = common::scene("species/schooling/scenes/rummy_nose_one.toml");
    scene.file.dt = 0.01;
    let slow = film(
        &scene,
        1,
        0,
        Filming {
            settle: 0,
            every: 1,
            frames: 500,
        },
    )
    .expect("film");
    assert_eq!(Stats::of(&slow, &Options::default()).smoothed_over, None);
}
