//! A Shoal run written by `shoal simulate --out` and read back by `shoal tracks` gives
//! the statistics computed from the run directly, bit for bit (the file holds every
//! digit of its float32 positions, and its frame rate and body lengths as written); tracks with a tenth of their
//! detections missing give nearly the same ones, and never a NaN; `shoal tracks` and
//! `shoal fit` write what they say.

mod common;

use shoal_study::{Filming, film};
use shoal_tracks::{Meta, Options, Space, Statistic, Stats, Summary};

const SCENE: &str = "species/schooling/scenes/mill.toml";

fn direct(frames: usize) -> Stats {
    let scene = common::scene(SCENE);
    // `simulate` writes a row after each step: the first frame is after step 1.
    let filming = Filming {
        settle: 1,
        every: 1,
        frames,
    };
    let tracks = film(&scene, scene.file.seed, 0, filming).expect("film");
    Stats::of(
        &tracks,
        &Options {
            space: Space::Volume,
            ..Options::default()
        },
    )
}

/// Runs `shoal simulate` on the scene for `steps` steps, a row every step, into `out`.
fn simulate_into(out: &std::path::Path, steps: u32) -> std::path::PathBuf {
    let steps = steps.to_string();
    let (code, _, err) = common::shoal(
        std::path::Path::new(common::ROOT),
        &[
            "simulate",
            SCENE,
            "--steps",
            &steps,
            "--every",
            "1",
            "--out",
            out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    out.to_owned()
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1e-3)
}

#[test]
fn a_simulated_run_read_back_gives_the_statistics_of_the_run() {
    let out = tempfile::tempdir().expect("dir");
    let sim = simulate_into(out.path(), 200);
    let read = shoal_tracks::read::read(&sim.join("trajectories.csv"), Meta::default(), None)
        .expect("the run's own sidecar describes it");
    assert!(
        (read.frame_rate() - 10.0).abs() < 1e-3,
        "{}",
        read.frame_rate()
    );
    let options = Options {
        space: Space::Volume,
        ..Options::default()
    };
    let (from_file, from_run) = (Stats::of(&read, &options), direct(200));
    for s in Statistic::ALL {
        let (a, b) = (s.samples(&from_file), s.samples(&from_run));
        assert!(
            !a.is_empty() || s.is_kick() || s == Statistic::WallDistance,
            "{}: no samples",
            s.name()
        );
        assert!(
            a == b,
            "{}: file {:?}, run {:?}",
            s.name(),
            Summary::of(&a),
            Summary::of(&b)
        );
    }
}

#[test]
fn a_tenth_of_detections_missing_changes_little_and_makes_no_nan() {
    let scene = common::scene(SCENE);
    let tracks = film(
        &scene,
        scene.file.seed,
        0,
        Filming {
            settle: 100,
            every: 1,
            frames: 300,
        },
    )
    .expect("film");
    // A fixed scatter of lost detections, 10 % of them.
    let gappy = tracks.without(|fish, frame| (fish * 7919 + frame * 104_729) % 10 == 0);
    assert!(
        (gappy.missing_share() - 0.1).abs() < 0.01,
        "{}",
        gappy.missing_share()
    );
    let options = Options {
        space: Space::Volume,
        ..Options::default()
    };
    let (full, holed) = (Stats::of(&tracks, &options), Stats::of(&gappy, &options));
    for s in Statistic::ALL {
        let samples = s.samples(&holed);
        assert!(samples.iter().all(|v| v.is_finite()), "{}: a NaN", s.name());
        if s.samples(&full).is_empty() {
            // A school of constant speed in a box: no kicks and no round wall, with gaps
            // or without.
            assert!(samples.is_empty(), "{}: samples only with gaps", s.name());
            continue;
        }
        assert!(!samples.is_empty(), "{}: none with gaps", s.name());
        let (a, b) = (Summary::of(&s.samples(&full)), Summary::of(&samples));
        // Within 10 %: P of a disordered swarm counted over nine fish in ten is a little
        // higher (its finite-size floor rises), the one statistic near that edge.
        assert!(
            close(a.median, b.median, 0.1),
            "{}: full {a:?}, with gaps {b:?}",
            s.name()
        );
    }
}

#[test]
fn tracks_stats_and_compare_write_their_tables_and_pictures() {
    let out = tempfile::tempdir().expect("dir");
    let dir = out.path();
    let root = std::path::Path::new(common::ROOT);
    let sim = simulate_into(&dir.join("sim"), 120);
    let traj = sim.join("trajectories.csv");
    let stats_out = dir.join("stats");
    let (code, text, err) = common::shoal(
        root,
        &[
            "tracks",
            "stats",
            traj.to_str().expect("utf-8"),
            "--3d",
            "--out",
            stats_out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        text.contains("nn_distance") && text.contains("turning_rate"),
        "{text}"
    );
    for name in ["stats.csv", "order.csv", "force_map.csv", "stats.png"] {
        let bytes = std::fs::read(stats_out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            !bytes.is_empty() && !String::from_utf8_lossy(&bytes).contains("NaN"),
            "{name}"
        );
    }
    let cmp_out = dir.join("compare");
    let (code, text, err) = common::shoal(
        root,
        &[
            "tracks",
            "compare",
            traj.to_str().expect("utf-8"),
            traj.to_str().expect("utf-8"),
            "--out",
            cmp_out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        text.contains("distance (sum of W1 / data spread): 0.0000"),
        "the same file is at distance 0: {text}"
    );
    assert!(cmp_out.join("compare.png").is_file() && cmp_out.join("compare.csv").is_file());
    // Data with no sidecar, described by flags, against the run with its own: the flags
    // describe the data, and do not clash with the model's sidecar.
    let data = dir.join("tracked.csv");
    std::fs::copy(&traj, &data).expect("copy the run");
    let (code, text, err) = common::shoal(
        root,
        &[
            "tracks",
            "compare",
            data.to_str().expect("utf-8"),
            traj.to_str().expect("utf-8"),
            "--frame-rate",
            "10",
            "--unit",
            "m",
            "--body-length",
            "0.4",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        text.contains("distance (sum of W1 / data spread): 0.0000"),
        "the same fish, described twice: {text}"
    );
}

#[test]
fn a_fit_writes_a_species_that_extends_the_original_and_validates() {
    let out = tempfile::tempdir().expect("dir");
    let dir = out.path();
    let root = std::path::Path::new(common::ROOT);
    let sim = simulate_into(&dir.join("sim"), 60);
    // The data said to be filmed at 7 fps, which no whole number of the scene's 0.1 s
    // steps gives: the fit says the model cannot be filmed alike.
    let sidecar = sim.join("trajectories.toml");
    let described = std::fs::read_to_string(&sidecar).expect("the run's sidecar");
    assert!(described.contains("frame_rate = 10\n"), "{described}");
    std::fs::write(
        &sidecar,
        described.replace("frame_rate = 10\n", "frame_rate = 7\n"),
    )
    .expect("write the sidecar");
    let fit_out = root.join("target/tmp/fit-test");
    let _ = std::fs::remove_dir_all(&fit_out);
    let (code, text, err) = common::shoal(
        root,
        &[
            "fit",
            SCENE,
            "--tracks",
            sim.join("trajectories.csv").to_str().expect("utf-8"),
            "--3d",
            "--vary",
            "couzin_mill.behaviours.school.orientation=0.5:3",
            // Far below the true 40°/s: fish that barely turn, the best at the range's top,
            // where the fit pins it and says so.
            "--vary",
            "couzin_mill.body.max_turn_rate=1:2",
            "--grid",
            "2",
            "--seeds",
            "1",
            "--settle",
            "1",
            "--iterations",
            "3",
            "--out",
            fit_out.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        text.contains("couzin_mill.behaviours.school.orientation = "),
        "{text}"
    );
    assert!(
        text.contains("warning: `couzin_mill.body.max_turn_rate`")
            && text.contains("sits on its search bound"),
        "{text}"
    );
    assert!(
        err.contains("warning: the model is filmed at") && err.contains("the data at 7 fps"),
        "{err}"
    );
    let fitted = fit_out.join("couzin_mill_fitted.toml");
    let variant = std::fs::read_to_string(&fitted).expect("the fitted species");
    assert!(
        variant.contains("extends = ")
            && variant.contains("[behaviours.school]")
            && variant.contains("orientation = "),
        "{variant}"
    );
    assert!(
        !variant.contains("attraction"),
        "only the fitted keys: {variant}"
    );
    let (code, _, err) = common::shoal(root, &["validate", fitted.to_str().expect("utf-8")]);
    assert_eq!(code, Some(0), "the fitted species validates: {err}");
    for name in ["fit.csv", "compare.csv", "compare.png", "report.md"] {
        assert!(fit_out.join(name).is_file(), "{name}");
    }
    let _ = std::fs::remove_dir_all(&fit_out);
}

/// A fit whose output folder lies outside the species' project could not write a
/// species that `extends` the original: it is refused before any run, saying where to
/// write instead.
#[test]
fn a_fit_out_of_the_project_is_refused_before_it_runs() {
    let out = tempfile::tempdir().expect("dir");
    let dir = out.path();
    let sim = simulate_into(&dir.join("sim"), 20);
    let elsewhere = dir.join("fit");
    let (code, _, err) = common::shoal(
        std::path::Path::new(common::ROOT),
        &[
            "fit",
            SCENE,
            "--tracks",
            sim.join("trajectories.csv").to_str().expect("utf-8"),
            "--3d",
            "--vary",
            "couzin_mill.behaviours.school.orientation=0.5:3",
            "--out",
            elsewhere.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, Some(2), "a usage error: {err}");
    assert!(
        err.contains("outside the output's project") && err.contains("write the fit inside"),
        "{err}"
    );
    assert!(!elsewhere.exists(), "nothing written: {err}");
}

/// A window with no frames in it is an error, not a table of zeros; a frame rate that
/// makes the fish sprint at hundreds of body lengths a second is warned of by name.
#[test]
fn an_empty_window_is_refused_and_an_impossible_speed_is_warned_of() {
    let out = tempfile::tempdir().expect("dir");
    let sim = simulate_into(out.path(), 40);
    let tracks = sim.join("trajectories.csv");
    let tracks = tracks.to_str().expect("utf-8");
    let root = std::path::Path::new(common::ROOT);
    let (code, text, err) = common::shoal(
        root,
        &[
            "tracks", "stats", tracks, "--3d", "--from", "20", "--to", "10",
        ],
    );
    assert_eq!(code, Some(2), "{text}{err}");
    assert!(
        err.contains("`--from 20 --to 10` holds 0 frame(s)")
            && err.contains("the tracks run from 0 to"),
        "{err}"
    );
    let (code, _, err) = common::shoal(root, &["tracks", "stats", tracks, "--3d"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(!err.contains("warning"), "a run at its own rate: {err}");
    // The sidecar says 3,200 fps where the run was written at 10: a typo's speeds.
    let sidecar = sim.join("trajectories.toml");
    let described = std::fs::read_to_string(&sidecar).expect("the run's sidecar");
    std::fs::write(
        &sidecar,
        described.replace("frame_rate = 10\n", "frame_rate = 3200\n"),
    )
    .expect("write the sidecar");
    let (code, _, err) = common::shoal(root, &["tracks", "stats", tracks, "--3d"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("warning:")
            && err.contains("at 3200 fps")
            && err.contains("is the frame rate"),
        "{err}"
    );
}
