//! `shoal bench`: throughput of the data-driven runtime at growing crowd sizes and fixed
//! density, its scaling and memory per fish; its interpretation overhead against the same
//! tetra and shark written by hand; and, on a flocking workload, a peer crate and the
//! paper's O(n²) lookup. Everything is measured side by side in one run and reported as
//! ratios, so a noisy machine moves both sides of each ratio alike.

mod handwritten;
#[cfg(feature = "peer-bench")]
mod peer;

use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use shoal_runtime::World;
use shoal_schema::Scene;

/// Arguments of `shoal bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene whose species mix and density are scaled (default: the default scene).
    scene: Option<std::path::PathBuf>,
    /// Crowd sizes to measure.
    #[arg(long, value_delimiter = ',', default_values_t = [1_000_usize, 10_000, 100_000, 1_000_000])]
    sizes: Vec<usize>,
    /// Timed steps per size, after 20 untimed ones (a quarter of them above 100,000
    /// fish), each timed on its own: a world's figure is its median step, and a size's
    /// the median of fresh worlds (fifteen up to 10,000 fish, five up to 100,000, one
    /// above), the sizes taken in turn. The overhead comparison times twice as many pairs
    /// of steps.
    #[arg(long, default_value_t = 60)]
    steps: u32,
    /// Crowd sizes for the data-driven against hand-written comparison.
    #[arg(long, value_delimiter = ',', default_values_t = [10_000_usize, 100_000])]
    overhead_sizes: Vec<usize>,
    /// Crowd size for the comparison with the peer crate (it is O(n²)).
    #[arg(long, default_value_t = 1_000)]
    peer_size: usize,
    /// Print a digest of the run instead (for checking that an optimisation changes nothing).
    #[arg(long)]
    digest: bool,
}

/// FNV-1a over every fish's position, velocity, state and liveness after `steps` steps.
fn digest(scene: &Scene, steps: u32) -> Result<u64> {
    let mut world = World::from_scene(scene).context("could not build the world")?;
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    let mut eat = |v: u32| {
        for b in v.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
        }
    };
    let mut events = 0_u32;
    for _ in 0..steps {
        world.step(scene.file.dt);
        #[expect(clippy::cast_possible_truncation, reason = "a checksum")]
        {
            events = events.wrapping_add(world.events().len() as u32);
        }
    }
    for i in 0..world.fish_count() {
        let (p, v) = (world.fish.pos(i), world.fish.vel(i));
        for x in [p.x, p.y, p.z, v.x, v.y, v.z] {
            eat(x.to_bits());
        }
        eat(u32::from(world.fish.get(i).state));
        eat(u32::from(world.fish.alive(i)));
    }
    eat(events);
    Ok(h)
}

/// The scene scaled to about `n` fish at the same density and species mix.
fn scaled(scene: &Scene, n: usize) -> Scene {
    let mut s = scene.clone();
    let total: u32 = scene
        .file
        .population
        .iter()
        .map(|p| p.count)
        .sum::<u32>()
        .max(1);
    #[expect(clippy::cast_precision_loss, reason = "a ratio of crowd sizes")]
    let factor = n as f32 / total as f32;
    for p in &mut s.file.population {
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss,
            reason = "rounded counts"
        )]
        {
            p.count = ((p.count as f32 * factor).round() as u32).max(1);
        }
    }
    let side = factor.cbrt();
    s.file.world.size = scene.file.world.size.map(|v| v * side);
    // Rocks and dunes are positioned for the original box; keep the water open.
    s.file.obstacles.clear();
    s.file.terrain = None;
    s
}

/// The paper's lookup: every fish tests every other fish (one step of it).
fn quadratic_lookup(world: &World, range: f32) -> usize {
    let pos: Vec<glam::Vec3> = world.fish.iter().map(|f| f.pos).collect();
    let r2 = range * range;
    pos.iter()
        .map(|p| pos.iter().filter(|q| p.distance_squared(**q) <= r2).count())
        .sum()
}

/// Timed steps, warm-up steps and repetitions for a crowd of `n`. Every size is timed
/// over the same stretch of simulated time after the same warm-up (how much the fish have
/// schooled changes how many neighbours each one has), repeated on fresh worlds with
/// other seeds: more of them for the small crowds, whose runs are short.
fn steps_for(n: usize, steps: u32) -> (u32, u32, usize) {
    match n {
        0..=10_000 => (steps, 20, 15),
        10_001..=100_000 => (steps, 20, 5),
        _ => ((steps / 4).max(5), 20, 1),
    }
}

/// Steps a world of about 10,000 fish for a third of a second, so the thread pool and
/// the clocks are up to speed before anything is timed.
fn warm_up(scene: &Scene) -> Result<()> {
    let s = scaled(scene, 10_000);
    let mut world = World::from_scene(&s).context("could not build the world")?;
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < 0.33 {
        world.step(s.file.dt);
    }
    Ok(())
}

/// Seconds taken by one call of `step`.
fn time_one(step: impl FnOnce()) -> f64 {
    let start = Instant::now();
    step();
    start.elapsed().as_secs_f64()
}

/// The median: a busy moment on a shared machine moves one sample, not the result.
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// Seconds per step of `world`: the median of `steps` steps, each timed on its own,
/// after `warm` untimed ones (a step slowed by another process on the machine is one
/// sample, not a share of the result).
fn time_world(world: &mut World, dt: f32, steps: u32, warm: u32) -> f64 {
    world.record_events = false;
    for _ in 0..warm {
        world.step(dt);
    }
    median(
        (0..steps.max(1))
            .map(|_| time_one(|| world.step(dt)))
            .collect(),
    )
}

/// Seconds per step of each scene (the median over its repetitions, fresh worlds with
/// seeds differing) and the last world timed. The repetitions are taken in rounds, one
/// of every scene in turn, so that a slow spell of a shared machine slows each scene a
/// little rather than one of them a lot.
fn time_scenes(scenes: &[(Scene, (u32, u32, usize))]) -> Result<Vec<(f64, World)>> {
    let rounds = scenes
        .iter()
        .map(|(_, (_, _, reps))| *reps)
        .max()
        .unwrap_or(0);
    let mut times = vec![Vec::new(); scenes.len()];
    let mut last: Vec<Option<World>> = scenes.iter().map(|_| None).collect();
    let total = scenes.iter().map(|(_, (_, _, reps))| *reps as u64).sum();
    // Gone when done: the table is what stays.
    let bar = super::progress_bar(total, "{spinner} timing worlds [{bar:30}] {pos}/{len}");
    for rep in 0..rounds {
        for (k, (s, (steps, warm, reps))) in scenes.iter().enumerate() {
            if rep >= *reps {
                continue;
            }
            bar.inc(1);
            // The last world of this size goes before the next is built: one at a time.
            last[k] = None;
            let mut world = World::from_scene_with_seed(s, s.file.seed.wrapping_add(rep as u64))
                .context("could not build the world")?;
            times[k].push(time_world(&mut world, s.file.dt, *steps, *warm));
            last[k] = Some(world);
        }
    }
    bar.finish_and_clear();
    times
        .into_iter()
        .zip(last)
        .map(|(t, w)| Ok((median(t), w.context("no repetition")?)))
        .collect()
}

/// Fish-steps per second of `fish` fish at `secs` seconds per step.
fn rate(fish: usize, secs: f64) -> f64 {
    #[expect(clippy::cast_precision_loss, reason = "reporting")]
    let n = fish as f64;
    n / secs
}

/// Throughput, scaling and memory of the default mix.
fn throughput(scene: &Scene, args: &Args) -> Result<()> {
    println!("\n== Throughput: the scene's mix, full state machines, perception, avoidance ==");
    println!(
        "{:>10} {:>14} {:>10} {:>14} {:>11} {:>10} {:>7}",
        "fish", "fish-steps/s", "steps/s", "ns/fish-step", "bytes/fish", "MiB", "steps"
    );
    let mut per_fish = Vec::new();
    let scenes: Vec<_> = args
        .sizes
        .iter()
        .map(|&n| (scaled(scene, n), steps_for(n, args.steps)))
        .collect();
    for ((_, (steps, _, _)), (secs, world)) in scenes.iter().zip(time_scenes(&scenes)?) {
        let fish = world.fish_count();
        let r = rate(fish, secs);
        per_fish.push((fish, 1e9 / r));
        #[expect(clippy::cast_precision_loss, reason = "reporting")]
        let mib = world.bytes() as f64 / f64::from(1u32 << 20);
        println!(
            "{fish:>10} {r:>14.0} {:>10.1} {:>14.1} {:>11} {mib:>10.1} {steps:>7}",
            1.0 / secs,
            1e9 / r,
            world.bytes() / fish.max(1),
        );
        if fish <= 20_000 {
            let range = world
                .species()
                .map(|sp| sp.file.perception.range)
                .fold(0.0, f32::max);
            let start = Instant::now();
            let pairs = quadratic_lookup(&world, range);
            let quad = start.elapsed().as_secs_f64();
            println!(
                "{:>10} the paper's O(n²) lookup alone: {:.2} ms per step ({pairs} pairs) = {:.1}× a whole Shoal step ({:.2} ms)",
                "",
                quad * 1e3,
                quad / secs,
                secs * 1e3
            );
        }
    }
    let (Some(first), Some(last)) = (per_fish.first(), per_fish.last()) else {
        return Ok(());
    };
    let worst = per_fish.iter().map(|p| p.1).fold(0.0, f64::max);
    let best = per_fish.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    println!(
        "scaling: cost per fish-step at {} fish is {:.2}× that at {} fish; worst/best over all sizes {:.2}× (target: within 1.5×)",
        last.0,
        last.1 / first.1,
        first.0,
        worst / best
    );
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

/// Seconds per step of the peer crate on the same fish, when built with `peer-bench`.
#[cfg(feature = "peer-bench")]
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

/// Without `peer-bench` there is no peer to run.
#[cfg(not(feature = "peer-bench"))]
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
            "  boids 0.1.0 crate: build with `--features peer-bench` (GPL-3.0, so not in the default build)"
        ),
    }
    println!(
        "  the paper's O(n²) neighbour lookup alone ({pairs} pairs)     {:>9.3} ms/step = {:.1}× Shoal's time",
        quad * 1e3,
        quad / shoal
    );
    Ok(())
}

/// Runs the command.
///
/// # Errors
/// An invalid scene.
pub fn run(args: &Args) -> Result<ExitCode> {
    let path = super::scene_or_default(args.scene.clone());
    let scene = super::simulate::load(&path)?;
    if args.digest {
        for (n, steps) in [(0, 600), (10_000, 60)] {
            let s = if n == 0 {
                scene.clone()
            } else {
                scaled(&scene, n)
            };
            println!("digest {n} {steps}: {:016x}", digest(&s, steps)?);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    println!(
        "shoal bench: scene `{}` scaled at fixed density, {cores} core(s), rayon {} thread(s)",
        scene.file.name,
        rayon::current_num_threads()
    );
    if cfg!(debug_assertions) {
        println!("warning: a debug build; run `cargo run --release -- bench` for real figures");
    }
    warm_up(&scene)?;
    throughput(&scene, args)?;
    overhead(&scene, args)?;
    against_peer(&scene, args)?;
    Ok(ExitCode::SUCCESS)
}
