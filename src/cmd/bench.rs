//! `shoal bench`: throughput of the data-driven runtime at growing crowd sizes and fixed
//! density, its scaling and memory per fish, and the paper's O(n²) lookup beside it, for
//! the default scene or a user's own; `--digest` prints a checksum of a run instead. The
//! comparisons with baselines (a hand-written tetra and shark, the `boids` crate) are the
//! bench suite's, outside the shipped binary: `cargo run --release -p shoal-bench`.

use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use shoal_bench::{
    Scaling, digest, quadratic_lookup, rate, scaled_by, steps_for, time_scenes, warm_up,
};
use shoal_runtime::World;
use shoal_schema::Scene;

/// Arguments of `shoal bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene whose species mix and density are scaled (default: the default scene).
    scene: Option<std::path::PathBuf>,
    /// Crowd sizes to measure, separated by spaces or commas.
    #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [1_000_usize, 10_000, 100_000, 1_000_000])]
    sizes: Vec<usize>,
    /// How the tank grows with the crowd: `auto` grows a tank flatter than it is wide
    /// (lower than both its width and depth) in width and depth only, any other in all
    /// three sides.
    #[arg(long, value_enum, default_value_t = Scaling::Auto)]
    scale: Scaling,
    /// Timed steps per size, after 20 untimed ones (a quarter of them above 100,000
    /// fish), each timed on its own: a world's figure is its median step, and a size's
    /// the median of fresh worlds (fifteen up to 10,000 fish, five up to 100,000, one
    /// above), the sizes taken in turn.
    #[arg(long, default_value_t = 60)]
    steps: u32,
    /// Print a digest of the run instead (for checking that an optimisation changes nothing).
    #[arg(long)]
    digest: bool,
}

/// Times every scene with a progress bar, gone when done: the table is what stays.
fn timed(scenes: &[(Scene, (u32, u32, usize))]) -> Result<Vec<(f64, World)>> {
    let bar = super::progress_bar(0, "{spinner} timing worlds [{bar:30}] {pos}/{len}");
    let result = time_scenes(scenes, |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    result
}

/// Throughput, scaling and memory of the default mix.
fn throughput(scene: &Scene, args: &Args) -> Result<()> {
    println!("\n== Throughput: the scene's mix, full state machines, perception, avoidance ==");
    let grown: Vec<_> = args
        .sizes
        .iter()
        .map(|&n| scaled_by(scene, n, args.scale))
        .collect();
    for (n, g) in args.sizes.iter().zip(&grown) {
        println!("{n:>10} fish: the tank's {}", g.how());
    }
    println!(
        "{:>10} {:>14} {:>10} {:>14} {:>11} {:>10} {:>7}",
        "fish", "fish-steps/s", "steps/s", "ns/fish-step", "bytes/fish", "MiB", "steps"
    );
    let mut per_fish = Vec::new();
    let scenes: Vec<_> = grown
        .into_iter()
        .zip(&args.sizes)
        .map(|(g, &n)| (g.scene, steps_for(n, args.steps)))
        .collect();
    for ((_, (steps, _, _)), (secs, world)) in scenes.iter().zip(timed(&scenes)?) {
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

/// Runs the command.
///
/// # Errors
/// An invalid scene.
pub fn run(args: &Args) -> Result<ExitCode> {
    let path = super::scene_or_default(args.scene.clone());
    let scene = crate::common::scene::load(&path)?;
    if args.digest {
        // The digest's large world grows on all sides, as it always has, so that digests
        // compare across versions.
        for (n, steps) in [(0, 600), (10_000, 60)] {
            let s = if n == 0 {
                scene.clone()
            } else {
                scaled_by(&scene, n, Scaling::Volume).scene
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
    println!(
        "\nbaselines (hand-written tetra and shark, the `boids` crate): cargo run --release -p shoal-bench"
    );
    Ok(ExitCode::SUCCESS)
}
