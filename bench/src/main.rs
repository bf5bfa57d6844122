//! The bench suite: Shoal against its baselines, side by side in one run and reported as
//! ratios, so a noisy machine moves both sides of each ratio alike.
//!
//! - the interpretation overhead: the default scene's tetra and shark, data-driven,
//!   against the same two written by hand on the runtime's building blocks;
//! - a peer: schooling tetras against the `boids` crate (`--features peer`, GPL-3.0, so
//!   never in the shipped binary) and the paper's O(n²) lookup.
//!
//! `cargo run --release -p shoal-bench [--features peer] -- [SCENE]`.

mod handwritten;
#[cfg(feature = "peer")]
mod peer;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;
use shoal_bench::{median, quadratic_lookup, scaled, steps_for, time_one, time_world, warm_up};
use shoal_runtime::World;
use shoal_schema::Scene;

/// Shoal against its baselines (use a release build).
#[derive(Debug, Parser)]
#[command(name = "shoal-bench", about, long_about = None)]
struct Args {
    /// Scene whose tetras and sharks are compared (default: the default scene).
    scene: Option<PathBuf>,
    /// Timed pairs of steps per size are twice this (at least 30).
    #[arg(long, default_value_t = 60)]
    steps: u32,
    /// Crowd sizes for the data-driven against hand-written comparison.
    #[arg(long, value_delimiter = ',', default_values_t = [10_000_usize, 100_000])]
    overhead_sizes: Vec<usize>,
    /// Crowd size for the comparison with the peer crate (it is O(n²)).
    #[arg(long, default_value_t = 1_000)]
    peer_size: usize,
}

/// The data-driven runtime against the hand-written tetra and shark, side by side.
fn overhead(scene: &Scene, args: &Args) -> Result<()> {
    println!(
        "\n== Interpretation overhead: tetras and sharks, data-driven against hand-written =="
    );
    let names: Vec<&str> = scene
        .species
        .iter()
        .map(shoal_schema::Species::name)
        .collect();
    if names.len() < 2 || names[0] != "neon_tetra" || names[1] != "bull_shark" {
        println!(
            "skipped: the hand-written baseline is the default scene's neon_tetra and bull_shark"
        );
        return Ok(());
    }
    println!(
        "{:>10} {:>22} {:>22} {:>28}",
        "fish", "data-driven steps/s", "hand-written steps/s", "ratio (target: ≤ 1.15×)"
    );
    for &n in &args.overhead_sizes {
        let mut s = scaled(scene, n);
        s.file.population.truncate(2);
        s.species.truncate(2);
        let mut world = World::from_scene(&s).context("could not build the world")?;
        let mut hand = handwritten::HandWorld::new(&s);
        let (steps, warm, _) = steps_for(n, args.steps);
        let dt = s.file.dt;
        world.record_events = false;
        for _ in 0..warm {
            world.step(dt);
            hand.step(dt);
        }
        // Step for step, each pair timed back to back (which goes first alternating), so
        // that a busy moment on the machine slows one pair, and the median pair is the
        // ratio.
        let (mut data, mut by_hand, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for pair in 0..steps.max(15) * 2 {
            let (d, h) = if pair % 2 == 0 {
                let d = time_one(|| world.step(dt));
                (d, time_one(|| hand.step(dt)))
            } else {
                let h = time_one(|| hand.step(dt));
                (time_one(|| world.step(dt)), h)
            };
            data.push(d);
            by_hand.push(h);
            ratios.push(d / h);
        }
        println!(
            "{:>10} {:>22.1} {:>22.1} {:>27.2}×",
            world.fish_count(),
            1.0 / median(data),
            1.0 / median(by_hand),
            median(ratios)
        );
        debug_assert_eq!(world.fish_count(), hand.len());
    }
    Ok(())
}

/// Seconds per step of the peer crate on the same fish, when built with `peer`.
#[cfg(feature = "peer")]
#[expect(
    clippy::unnecessary_wraps,
    reason = "the same signature as without the feature"
)]
fn peer_seconds(world: &World, tetra: &shoal_schema::SpeciesFile, dt: f32) -> Option<f64> {
    let spacing = tetra
        .behaviours
        .values()
        .find_map(|b| match b {
            shoal_schema::species::Behaviour::School(sc) => Some(sc.spacing),
            _ => None,
        })
        .unwrap_or(0.6);
    Some(peer::seconds_per_step(
        world,
        spacing,
        tetra.perception.range,
        dt,
        10,
    ))
}

/// Without `peer` there is no peer to run.
#[cfg(not(feature = "peer"))]
fn peer_seconds(_: &World, _: &shoal_schema::SpeciesFile, _: f32) -> Option<f64> {
    None
}

/// Shoal's schooling tetras against the peer crate and the O(n²) floor.
fn against_peer(scene: &Scene, args: &Args) -> Result<()> {
    println!(
        "\n== Against a peer: schooling tetras only, {} fish, same box and density ==",
        args.peer_size
    );
    let mut s = scaled(scene, args.peer_size);
    s.file.population.truncate(1);
    s.species.truncate(1);
    let mut world = World::from_scene(&s).context("could not build the world")?;
    let shoal = time_world(&mut world, s.file.dt, args.steps, 20);
    let tetra = &s.species[0].file;
    let range = tetra.perception.range;
    let peer = peer_seconds(&world, tetra, s.file.dt);
    let start = Instant::now();
    let pairs = quadratic_lookup(&world, range);
    let quad = start.elapsed().as_secs_f64();
    println!(
        "  Shoal (data-driven tetra: grid, fov, fear, states, avoidance) {:>9.3} ms/step",
        shoal * 1e3
    );
    match peer {
        Some(peer) => println!(
            "  boids 0.1.0 crate (rayon; flock-wide scans, 3 passes)     {:>9.3} ms/step = {:.1}× Shoal's time",
            peer * 1e3,
            peer / shoal
        ),
        None => println!(
            "  boids 0.1.0 crate: build with `--features peer` (GPL-3.0, so not in the default build)"
        ),
    }
    println!(
        "  the paper's O(n²) neighbour lookup alone ({pairs} pairs)     {:>9.3} ms/step = {:.1}× Shoal's time",
        quad * 1e3,
        quad / shoal
    );
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    let run = || -> Result<()> {
        let path = args
            .scene
            .clone()
            .unwrap_or_else(|| PathBuf::from("species/scenes/default.toml"));
        let scene = shoal_schema::load_scene(&path)
            .with_context(|| format!("could not load scene `{}`", path.display()))?;
        if cfg!(debug_assertions) {
            println!(
                "warning: a debug build; run `cargo run --release -p shoal-bench` for real figures"
            );
        }
        warm_up(&scene)?;
        overhead(&scene, &args)?;
        against_peer(&scene, &args)
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:?}");
            ExitCode::from(2)
        }
    }
}
