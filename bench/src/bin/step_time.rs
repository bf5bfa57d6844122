//! Seconds that `World::step` takes for a scene, timed around the stepping only: the
//! yardstick the Python package's stepping is compared with
//! (`bench/python/overhead.py`).
//!
//! `cargo run --release -p shoal-bench --bin step-time -- SCENE --steps 200 --seed 1`
//! prints one line: `seconds <s> fish <n> steps <k>`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;

/// Times stepping a scene.
#[derive(Debug, Parser)]
#[command(name = "step-time", about, long_about = None)]
struct Args {
    /// The scene.
    scene: PathBuf,
    /// Steps timed.
    #[arg(long, default_value_t = 200)]
    steps: u64,
    /// The seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let mut checker = shoal_schema::Loader::new();
    let result = checker.scene(&args.scene);
    for report in checker.reports() {
        if !report.diagnostics.is_empty() {
            eprint!("{}", report.render(false));
        }
    }
    let scene = result.with_context(|| format!("could not load `{}`", args.scene.display()))?;
    let mut world = shoal_runtime::World::from_scene_with_seed(&scene, args.seed)?;
    let start = Instant::now();
    for _ in 0..args.steps {
        world.step(scene.file.dt);
    }
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "seconds {seconds:.4} fish {} steps {}",
        world.fish_count(),
        args.steps
    );
    Ok(())
}
