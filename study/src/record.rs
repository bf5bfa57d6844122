//! What a run is written as: the group measures of each species each step
//! (`metrics.csv`) and every living fish's place and motion (`trajectories.csv`), as
//! text rows formatted once here for every writer.

use shoal_runtime::{World, metrics};

/// The per-species columns of `metrics.csv` and `sweep.csv`, after `SPECIES_`.
pub const METRICS: [&str; 8] = [
    "alive",
    "polarisation",
    "rotation",
    "groups",
    "largest_group",
    "largest_polarisation",
    "largest_rotation",
    "nn_distance",
];

/// The columns of `trajectories.csv`.
pub const TRAJECTORY_COLUMNS: [&str; 11] = [
    "step", "time", "fish", "species", "state", "x", "y", "z", "vx", "vy", "vz",
];

/// The group measures of species `s`. Two fish are in one group when a chain of fish,
/// each within one perception range of the next, joins them: each could see the next.
#[must_use]
pub fn group_stats(world: &World, s: usize) -> metrics::GroupStats {
    let link = world.plan(s).species.file.perception.range;
    metrics::GroupStats::of(world, &world.members(s), link)
}

/// The measures in the order of [`METRICS`].
#[must_use]
#[expect(clippy::cast_precision_loss, reason = "fish counts")]
pub fn metric_values(g: &metrics::GroupStats) -> [f64; 8] {
    [
        g.alive as f64,
        f64::from(g.polarisation),
        f64::from(g.rotation),
        g.groups as f64,
        g.largest as f64,
        f64::from(g.largest_polarisation),
        f64::from(g.largest_rotation),
        f64::from(g.nearest_neighbour),
    ]
}

/// Writes a world's rows, knowing its species' names.
#[derive(Debug, Clone)]
pub struct Recorder {
    names: Vec<String>,
}

impl Recorder {
    /// A recorder for `world`'s species.
    #[must_use]
    pub fn new(world: &World) -> Self {
        Self {
            names: world.species().map(|s| s.name().to_owned()).collect(),
        }
    }

    /// The species' names, in the world's order.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The columns of `metrics.csv`.
    #[must_use]
    pub fn metrics_header(&self) -> Vec<String> {
        let mut header = vec!["step".to_owned(), "time".to_owned()];
        for n in &self.names {
            header.extend(METRICS.iter().map(|m| format!("{n}_{m}")));
        }
        header.push("kills".into());
        header
    }

    /// The `metrics.csv` row of the world as it is after `step` steps.
    #[must_use]
    pub fn metrics_row(&self, world: &World, step: u64) -> Vec<String> {
        let mut row = vec![step.to_string(), format!("{:.4}", world.time())];
        for s in 0..self.names.len() {
            row.extend(metric_values(&group_stats(world, s)).map(|v| {
                if v.fract() == 0.0 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.4}")
                }
            }));
        }
        row.push(world.stats().kills.iter().sum::<u64>().to_string());
        row
    }

    /// One `trajectories.csv` row per living fish.
    #[must_use]
    pub fn trajectory_rows(&self, world: &World, step: u64) -> Vec<[String; 11]> {
        let time = format!("{:.4}", world.time());
        (0..world.fish_count())
            .filter(|&i| world.fish.alive(i))
            .map(|i| {
                let (p, v) = (world.fish.pos(i), world.fish.vel(i));
                [
                    step.to_string(),
                    time.clone(),
                    i.to_string(),
                    self.names[world.fish.species(i)].clone(),
                    world.state_name(i).to_owned(),
                    format!("{:.4}", p.x),
                    format!("{:.4}", p.y),
                    format!("{:.4}", p.z),
                    format!("{:.4}", v.x),
                    format!("{:.4}", v.y),
                    format!("{:.4}", v.z),
                ]
            })
            .collect()
    }
}
