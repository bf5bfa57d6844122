//! `shoal bench`: throughput of the data-driven runtime at growing crowd sizes and fixed
//! density, its scaling, memory per fish, and the paper's O(n²) lookup as the floor.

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
    #[arg(long, value_delimiter = ',', default_values_t = [1_000_usize, 10_000, 100_000])]
    sizes: Vec<usize>,
    /// Measured steps per size (after 20 warm-up steps).
    #[arg(long, default_value_t = 60)]
    steps: u32,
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
        let (p, v) = (world.fish.pos[i], world.fish.vel[i]);
        for x in [p.x, p.y, p.z, v.x, v.y, v.z] {
            eat(x.to_bits());
        }
        eat(u32::from(world.fish.state[i]));
        eat(u32::from(world.fish.alive[i]));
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
    let pos = &world.fish.pos;
    let r2 = range * range;
    pos.iter()
        .map(|p| pos.iter().filter(|q| p.distance_squared(**q) <= r2).count())
        .sum()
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
    println!(
        "{:>10} {:>16} {:>12} {:>14} {:>12}",
        "fish", "fish-steps/s", "steps/s", "ns/fish-step", "bytes/fish"
    );
    let mut per_fish = Vec::new();
    for &n in &args.sizes {
        let s = scaled(&scene, n);
        let mut world = World::from_scene(&s).context("could not build the world")?;
        world.record_events = false;
        for _ in 0..20 {
            world.step(s.file.dt);
        }
        let start = Instant::now();
        for _ in 0..args.steps {
            world.step(s.file.dt);
        }
        let secs = start.elapsed().as_secs_f64();
        #[expect(clippy::cast_precision_loss, reason = "reporting")]
        let fish = world.fish_count() as f64;
        let rate = fish * f64::from(args.steps) / secs;
        let ns = 1e9 / rate;
        per_fish.push((world.fish_count(), ns));
        println!(
            "{:>10} {:>16.0} {:>12.1} {:>14.1} {:>12}",
            world.fish_count(),
            rate,
            f64::from(args.steps) / secs,
            ns,
            world.bytes() / world.fish_count().max(1)
        );
        if world.fish_count() <= 20_000 {
            let range = world
                .species()
                .map(|sp| sp.file.perception.range)
                .fold(0.0, f32::max);
            let start = Instant::now();
            let pairs = quadratic_lookup(&world, range);
            let quad = start.elapsed().as_secs_f64();
            let step = secs / f64::from(args.steps);
            println!(
                "{:>10} O(n²) lookup alone: {:.2} ms per step ({pairs} pairs) = {:.1}× a whole Shoal step ({:.2} ms)",
                "",
                quad * 1e3,
                quad / step,
                step * 1e3
            );
        }
    }
    if let (Some(first), Some(last)) = (per_fish.first(), per_fish.last()) {
        println!(
            "scaling: cost per fish-step at {} fish is {:.2}× that at {} fish (flat is 1.0)",
            last.0,
            last.1 / first.1,
            first.0
        );
    }
    Ok(ExitCode::SUCCESS)
}
