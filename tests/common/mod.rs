//! Helpers shared by the integration tests: shipped species and scenes, small tanks.

#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::{Path, PathBuf};

use glam::Vec3;
use rayon::prelude::*;
use shoal_runtime::{Tank, World};
use shoal_schema::{Scene, Species};

/// The repository root, as text (snapshots replace it with `<repo>`).
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A path inside the repository.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(ROOT).join(rel)
}

/// Every `.toml` file under `rel` (relative to the repository), at most `depth` folders
/// down (1: the folder's own files), sorted.
pub fn toml_files_to_depth(rel: &str, depth: usize) -> Vec<PathBuf> {
    walkdir::WalkDir::new(repo(rel))
        .max_depth(depth)
        .sort_by_file_name()
        .into_iter()
        .map(|e| e.unwrap_or_else(|e| panic!("could not list `{rel}`: {e}")))
        .filter(|e| e.file_type().is_file() && e.path().extension().is_some_and(|x| x == "toml"))
        .map(walkdir::DirEntry::into_path)
        .collect()
}

/// Every `.toml` file under `rel` (relative to the repository), recursively, sorted.
pub fn toml_files(rel: &str) -> Vec<PathBuf> {
    toml_files_to_depth(rel, usize::MAX)
}

/// A shipped species by file stem, e.g. `neon_tetra`.
pub fn species(name: &str) -> Species {
    shoal_schema::load_species(&repo(&format!("species/{name}.toml")))
        .unwrap_or_else(|e| panic!("{e:?}"))
}

/// A shipped species (by file stem) with each `(from, to)` of `edits` replaced in its
/// text, parsed as if it were that file: a test's variant of it. A `from` the file does
/// not hold fails the test, so an edit that no longer applies cannot pass unnoticed.
pub fn species_edited(name: &str, edits: &[(&str, &str)]) -> Species {
    let path = repo(&format!("species/{name}.toml"));
    let mut text =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    for (from, to) in edits {
        assert!(
            text.contains(from),
            "{}: no `{from}` to edit",
            path.display()
        );
        text = text.replace(from, to);
    }
    let (report, species) = shoal_schema::parse_species(&path, &text);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// A scene by path relative to the repository.
pub fn scene(rel: &str) -> Scene {
    shoal_schema::load_scene(&repo(rel)).unwrap_or_else(|e| panic!("{e:?}"))
}

/// How a scene is filmed for its statistics: seconds to settle, frames per second, and
/// frames.
#[derive(Debug, Clone, Copy)]
pub struct Shoot {
    /// Seconds before the first frame.
    pub settle: f32,
    /// Frames per second.
    pub fps: f64,
    /// Frames filmed.
    pub frames: usize,
}

/// The statistics of the first species of the scene at `rel`, stepped at `dt` and filmed
/// as `shoot` says, for each seed of `seeds`, pooled.
pub fn filmed_stats(
    rel: &str,
    dt: f32,
    shoot: Shoot,
    seeds: std::ops::RangeInclusive<u64>,
    options: &shoal_tracks::Options,
) -> shoal_tracks::Stats {
    let mut scene = scene(rel);
    scene.file.dt = dt;
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a test's step count"
    )]
    let filming = shoal_study::Filming {
        settle: (shoot.settle / dt).round() as u64,
        every: shoal_study::Filming::every_for(shoot.fps, dt),
        frames: shoot.frames,
    };
    // One seed per thread: the runs are independent, and pooled in the seeds' order.
    let runs: Vec<shoal_tracks::Stats> = seeds
        .collect::<Vec<u64>>()
        .into_par_iter()
        .map(|seed| {
            let tracks = shoal_study::film(&scene, seed, 0, filming).expect("film");
            shoal_tracks::Stats::of(&tracks, options)
        })
        .collect();
    shoal_tracks::Stats::pooled(runs).expect("at least one seed")
}

/// An open tank (no terrain, no rocks) with the given species.
pub fn open_world(size: Vec3, species: &[Species], seed: u64) -> World {
    World::empty(Tank::open(size), species, seed).expect("species fit the runtime")
}

/// Steps `world` for `seconds` at 60 Hz, calling `each` after every step.
pub fn run(world: &mut World, seconds: f32, mut each: impl FnMut(&World)) {
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "test durations"
    )]
    let steps = (seconds * 60.0).round() as usize;
    for _ in 0..steps {
        world.step(1.0 / 60.0);
        each(world);
    }
}

/// A loose ball of `count` fish of `species` around `center`, headings spread.
pub fn spawn_ball(
    world: &mut World,
    species: usize,
    count: usize,
    center: Vec3,
    radius: f32,
) -> Vec<usize> {
    (0..count)
        .map(|k| {
            #[expect(clippy::cast_precision_loss, reason = "test layout")]
            let t = k as f32;
            let dir = Vec3::new(
                (t * 2.399).cos(),
                ((t * 0.618) % 1.0) * 2.0 - 1.0,
                (t * 2.399).sin(),
            )
            .normalize();
            let pos = center + dir * radius * ((t * 0.37) % 1.0);
            world.spawn(
                species,
                pos,
                Vec3::new((t * 1.3).cos(), 0.0, (t * 1.3).sin()),
            )
        })
        .collect()
}

/// A scratch project in a temporary folder (removed when dropped): a `shoal.toml`
/// marker and copies of the shipped species, scenes and models, to break at will.
pub fn scratch_project() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("shoal.toml"), "# project root marker\n").expect("marker");
    for rel in ["species", "species/scenes", "assets"] {
        let to = dir.path().join(rel);
        std::fs::create_dir_all(&to).expect("folder");
        for entry in std::fs::read_dir(repo(rel)).expect("a shipped folder") {
            let path = entry.expect("entry").path();
            if path.is_file() {
                std::fs::copy(&path, to.join(path.file_name().expect("a name"))).expect("copy");
            }
        }
    }
    dir
}

/// Runs the `shoal` binary with `args` in `dir`: exit code, standard output and error.
pub fn shoal(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("runs shoal");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
