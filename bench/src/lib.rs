//! The measuring kit behind `shoal bench` and the bench suite: a scene scaled to any crowd
//! at the same density, worlds timed step by step (a world's figure is its median step,
//! so a busy moment on a shared machine moves one sample, not the result), and a digest
//! of a run for checking that an optimisation changes no bit. The baselines Shoal is
//! compared with live in this crate's binary (`cargo run --release -p shoal-bench`), not
//! in the shipped `shoal`.

use std::time::Instant;

use anyhow::{Context, Result};
use shoal_runtime::World;
use shoal_schema::Scene;

/// FNV-1a over every fish's position, velocity, state and liveness after `steps` steps.
///
/// # Errors
/// A scene whose world cannot be built.
pub fn digest(scene: &Scene, steps: u32) -> Result<u64> {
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

/// How a scene grows to a larger crowd at the same density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Scaling {
    /// `area` for a tank flatter than it is wide (lower than both its width and depth),
    /// `volume` otherwise.
    Auto,
    /// Width and depth grow, the height is kept: a flat tank stays as deep, and a fish
    /// sees as many mates through its height.
    Area,
    /// All three sides grow alike: the tank keeps its proportions.
    Volume,
}

/// A scene grown to a crowd size, and how it grew.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// The grown scene.
    pub scene: Scene,
    /// [`Scaling::Area`] or [`Scaling::Volume`]: what [`Scaling::Auto`] chose.
    pub scaling: Scaling,
    /// The factor each grown side was multiplied by.
    pub side: f32,
}

impl Scaled {
    /// How the tank grew, in words: "width and depth ×3.16, height kept (flatter than
    /// wide)".
    #[must_use]
    pub fn how(&self) -> String {
        let [w, h, d] = self.scene.file.world.size;
        match self.scaling {
            Scaling::Area => format!(
                "width and depth ×{:.2}, height kept: {w:.0} × {h:.0} × {d:.0} m",
                self.side
            ),
            _ => format!("all sides ×{:.2}: {w:.0} × {h:.0} × {d:.0} m", self.side),
        }
    }
}

/// The scene scaled to about `n` fish at the same density and species mix, its tank
/// grown as `scaling` says.
#[must_use]
pub fn scaled_by(scene: &Scene, n: usize, scaling: Scaling) -> Scaled {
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
    let [width, height, depth] = scene.file.world.size;
    let scaling = match scaling {
        Scaling::Auto if height < width && height < depth => Scaling::Area,
        Scaling::Auto => Scaling::Volume,
        chosen => chosen,
    };
    let side = if scaling == Scaling::Area {
        let side = factor.sqrt();
        s.file.world.size = [width * side, height, depth * side];
        side
    } else {
        let side = factor.cbrt();
        s.file.world.size = scene.file.world.size.map(|v| v * side);
        side
    };
    // Rocks and dunes are positioned for the original box; keep the water open.
    s.file.obstacles.clear();
    s.file.terrain = None;
    Scaled {
        scene: s,
        scaling,
        side,
    }
}

/// The scene scaled to about `n` fish at the same density and species mix, grown as
/// [`Scaling::Auto`] chooses.
#[must_use]
pub fn scaled(scene: &Scene, n: usize) -> Scene {
    scaled_by(scene, n, Scaling::Auto).scene
}

/// The paper's lookup: every fish tests every other fish (one step of it).
#[must_use]
pub fn quadratic_lookup(world: &World, range: f32) -> usize {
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
#[must_use]
pub fn steps_for(n: usize, steps: u32) -> (u32, u32, usize) {
    match n {
        0..=10_000 => (steps, 20, 15),
        10_001..=100_000 => (steps, 20, 5),
        _ => ((steps / 4).max(5), 20, 1),
    }
}

/// Steps a world of about 10,000 fish for a third of a second, so the thread pool and
/// the clocks are up to speed before anything is timed.
///
/// # Errors
/// A scene whose world cannot be built.
pub fn warm_up(scene: &Scene) -> Result<()> {
    let s = scaled(scene, 10_000);
    let mut world = World::from_scene(&s).context("could not build the world")?;
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < 0.33 {
        world.step(s.file.dt);
    }
    Ok(())
}

/// Seconds taken by one call of `step`.
pub fn time_one(step: impl FnOnce()) -> f64 {
    let start = Instant::now();
    step();
    start.elapsed().as_secs_f64()
}

/// The median: a busy moment on a shared machine moves one sample, not the result.
#[must_use]
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// Seconds per step of `world`: the median of `steps` steps, each timed on its own,
/// after `warm` untimed ones (a step slowed by another process on the machine is one
/// sample, not a share of the result).
pub fn time_world(world: &mut World, dt: f32, steps: u32, warm: u32) -> f64 {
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
///
/// `progress(done, total)` is told of each repetition as it starts.
///
/// # Errors
/// A scene whose world cannot be built.
pub fn time_scenes(
    scenes: &[(Scene, (u32, u32, usize))],
    mut progress: impl FnMut(u64, u64),
) -> Result<Vec<(f64, World)>> {
    let rounds = scenes
        .iter()
        .map(|(_, (_, _, reps))| *reps)
        .max()
        .unwrap_or(0);
    let mut times = vec![Vec::new(); scenes.len()];
    let mut last: Vec<Option<World>> = scenes.iter().map(|_| None).collect();
    let total = scenes.iter().map(|(_, (_, _, reps))| *reps as u64).sum();
    progress(0, total);
    let mut done = 0;
    for rep in 0..rounds {
        for (k, (s, (steps, warm, reps))) in scenes.iter().enumerate() {
            if rep >= *reps {
                continue;
            }
            done += 1;
            progress(done, total);
            // The last world of this size goes before the next is built: one at a time.
            last[k] = None;
            let mut world = World::from_scene_with_seed(s, s.file.seed.wrapping_add(rep as u64))
                .context("could not build the world")?;
            times[k].push(time_world(&mut world, s.file.dt, *steps, *warm));
            last[k] = Some(world);
        }
    }
    times
        .into_iter()
        .zip(last)
        .map(|(t, w)| Ok((median(t), w.context("no repetition")?)))
        .collect()
}

/// Fish-steps per second of `fish` fish at `secs` seconds per step.
#[must_use]
pub fn rate(fish: usize, secs: f64) -> f64 {
    #[expect(clippy::cast_precision_loss, reason = "reporting")]
    let n = fish as f64;
    n / secs
}
