//! The bench suite: Shoal against its baselines, side by side in one run and reported as
//! ratios, so a noisy machine moves both sides of each ratio alike.
//!
//! - the interpretation overhead: the default scene's tetra and shark, data-driven,
//!   against the same two written by hand on the runtime's building blocks;
//! - a peer: schooling tetras against the `boids` crate (`--features peer`, GPL-3.0, so
//!   never in the shipped binary) and the paper's O(n²) lookup.
//!
//! `cargo run --release -p shoal-bench [--features peer] -- [SCENE]`.

#[cfg(feature = "krabmaga")]
mod flockers;
mod handwritten;
#[cfg(feature = "peer")]
mod peer;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;
use shoal_bench::{
    Scaling, median, quadratic_lookup, scaled_by, steps_for, time_one, time_world, warm_up,
};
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
    /// Crowd sizes for the data-driven against hand-written comparison, separated by
    /// spaces or commas.
    #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [10_000_usize, 100_000])]
    overhead_sizes: Vec<usize>,
    /// How the tank grows with the crowd (see `shoal bench --help`).
    #[arg(long, value_enum, default_value_t = Scaling::Auto)]
    scale: Scaling,
    /// Run only one of the comparisons.
    #[arg(long, value_enum)]
    only: Option<Part>,
    /// Step only one side of the overhead comparison, untimed, at the first of
    /// `--overhead-sizes`: 20 steps and then `--steps` more, for counting instructions
    /// (`valgrind --tool=callgrind --toggle-collect='*step_in_pool*'`).
    #[arg(long, value_enum)]
    count: Option<Side>,
    /// Flock sizes for the comparison with krABMaga (`--features krabmaga`), separated
    /// by spaces or commas.
    #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [1_000_usize, 10_000, 100_000])]
    krabmaga_sizes: Vec<usize>,
    /// Crowd size for the comparison with the peer crate (it is O(n²)).
    #[arg(long, default_value_t = 1_000)]
    peer_size: usize,
}

/// One of the comparisons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Part {
    /// Data-driven against hand-written.
    Overhead,
    /// Against the `boids` crate.
    Peer,
    /// Against krABMaga on Flockers.
    Krabmaga,
}

/// A side of the overhead comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Side {
    /// The runtime, running the species files.
    Data,
    /// The same tetra and shark written by hand.
    Hand,
}

/// The default scene's tetras and sharks only, grown to about `n` fish.
fn tetras_and_sharks(scene: &Scene, n: usize, scaling: Scaling) -> Scene {
    let mut s = scaled_by(scene, n, scaling).scene;
    s.file.population.truncate(2);
    s.species.truncate(2);
    s
}

/// Steps one side for instruction counting (see `--count`).
fn count(scene: &Scene, args: &Args, side: Side) -> Result<()> {
    let n = args.overhead_sizes.first().copied().unwrap_or(10_000);
    let s = tetras_and_sharks(scene, n, args.scale);
    let dt = s.file.dt;
    let steps = 20 + args.steps;
    if side == Side::Data {
        let mut world = World::from_scene(&s).context("could not build the world")?;
        world.record_events = false;
        (0..steps).for_each(|_| world.step(dt));
        println!("data-driven: {} fish, {steps} steps", world.fish_count());
    } else {
        let mut hand = handwritten::HandWorld::new(&s);
        (0..steps).for_each(|_| hand.step(dt));
        println!("hand-written: {} fish, {steps} steps", hand.len());
    }
    Ok(())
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
        "fish", "data-driven steps/s", "hand-written steps/s", "ratio (target: ≤ 1.10×)"
    );
    for &n in &args.overhead_sizes {
        let s = tetras_and_sharks(scene, n, args.scale);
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
    let mut s = scaled_by(scene, args.peer_size, args.scale).scene;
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

/// Shoal's flockers on `threads` threads (all of rayon's when `None`): seconds per
/// step and the mean number of mates each fish saw, over the timed steps.
#[cfg(feature = "krabmaga")]
fn shoal_flock(scene: &Scene, threads: Option<usize>, warm: u32, steps: u32) -> Result<(f64, f64)> {
    let mut world = World::from_scene(scene).context("could not build the world")?;
    world.record_events = false;
    let pool = match threads {
        Some(t) => Some(rayon::ThreadPoolBuilder::new().num_threads(t).build()?),
        None => None,
    };
    let dt = scene.file.dt;
    let step = |world: &mut World| match &pool {
        Some(pool) => pool.install(|| world.step(dt)),
        None => world.step(dt),
    };
    (0..warm).for_each(|_| step(&mut world));
    let (mut times, mut seen) = (Vec::new(), 0_u64);
    for _ in 0..steps.max(1) {
        times.push(time_one(|| step(&mut world)));
        seen += world.fish.iter().map(|f| u64::from(f.crowd)).sum::<u64>();
    }
    #[expect(clippy::cast_precision_loss, reason = "reporting")]
    let neighbours = seen as f64 / (world.fish_count() as f64 * f64::from(steps.max(1)));
    Ok((median(times), neighbours))
}

/// Timed steps at a flock size: fewer for the largest, whose steps are long.
#[cfg(feature = "krabmaga")]
fn flock_steps(n: usize, steps: u32) -> u32 {
    if n > 30_000 {
        (steps / 3).max(10)
    } else {
        steps
    }
}

/// Shoal against krABMaga on Flockers, at every size, on one thread and on all.
#[cfg(feature = "krabmaga")]
fn against_krabmaga(args: &Args) -> Result<()> {
    let path = std::path::Path::new("bench/flockers/flockers.toml");
    let scene = shoal_schema::load_scene(path)
        .with_context(|| format!("could not load scene `{}`", path.display()))?;
    let threads = rayon::current_num_threads();
    let params = flockers::Params {
        neighbourhood: 10.0,
        jump: 0.7,
        area_per_bird: 9.0,
    };
    let k_all = if flockers::PARALLEL { threads } else { 1 };
    println!(
        "\n== Against krABMaga 0.6.2: Flockers (radius 10, 0.7 a step, 9 square units an agent) =="
    );
    println!(
        "krABMaga's {} engine; Shoal's flockers in a tank 3 units high (bench/flockers); agent-steps/s, the median step",
        if flockers::PARALLEL {
            "parallel"
        } else {
            "sequential"
        }
    );
    println!(
        "{:>8} {:>17} {:>13} {:>15} {:>7} {:>13} {:>15} {:>7}",
        "agents",
        "neighbours S / K",
        "Shoal 1 thr",
        "krABMaga 1 thr",
        "S / K",
        format!("Shoal {threads} thr"),
        format!("krABMaga {k_all} thr"),
        "S / K"
    );
    for &n in &args.krabmaga_sizes {
        let steps = flock_steps(n, args.steps);
        let grown = scaled_by(&scene, n, Scaling::Area);
        let birds = u32::try_from(n).context("too many agents")?;
        let (s1, seen) = shoal_flock(&grown.scene, Some(1), 10, steps)?;
        let k1 = flockers::run(birds, params, 10, steps, 1);
        let (s_all, _) = shoal_flock(&grown.scene, None, 10, steps)?;
        let k_all_run = if flockers::PARALLEL {
            flockers::run(birds, params, 10, steps, k_all)
        } else {
            k1
        };
        #[expect(clippy::cast_precision_loss, reason = "reporting")]
        let rate = |secs: f64| n as f64 / secs;
        println!(
            "{n:>8} {:>17} {:>13.3e} {:>15.3e} {:>6.2}× {:>13.3e} {:>15.3e} {:>6.2}×",
            format!("{seen:.1} / {:.1}", k1.neighbours),
            rate(s1),
            rate(k1.seconds),
            k1.seconds / s1,
            rate(s_all),
            rate(k_all_run.seconds),
            k_all_run.seconds / s_all
        );
    }
    Ok(())
}

/// Without `krabmaga` there is nothing to compare with.
#[cfg(not(feature = "krabmaga"))]
#[expect(
    clippy::unnecessary_wraps,
    reason = "the same signature as with the feature"
)]
fn against_krabmaga(_: &Args) -> Result<()> {
    println!("\nkrABMaga on Flockers: build with `--features krabmaga` (or `krabmaga-parallel`)");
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
        if let Some(side) = args.count {
            return count(&scene, &args, side);
        }
        warm_up(&scene)?;
        let runs = |part| args.only.is_none_or(|only| only == part);
        if runs(Part::Overhead) {
            overhead(&scene, &args)?;
        }
        if runs(Part::Peer) {
            against_peer(&scene, &args)?;
        }
        if runs(Part::Krabmaga) {
            against_krabmaga(&args)?;
        }
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:?}");
            ExitCode::from(2)
        }
    }
}
