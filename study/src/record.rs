//! What a run is written as: the group measures of each species each step
//! (`metrics.csv`) and every living fish's place and motion (`trajectories.csv`), as
//! text rows formatted once here for every writer.

use shoal_runtime::{Event, World, metrics};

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

/// Which of [`METRICS`] count (fish, groups): whole numbers.
pub const METRIC_COUNTS: [bool; 8] = [true, false, false, true, true, false, false, false];

/// The columns of `trajectories.csv`.
pub const TRAJECTORY_COLUMNS: [&str; 11] = [
    "step", "time", "fish", "species", "state", "x", "y", "z", "vx", "vy", "vz",
];

/// The columns of `events.csv`: what happened (`transition`, `emitted`, `heard`, `ate`,
/// `ate_food`, `sighted`, `respawned`), to which fish, and what explains it (the guard
/// that fired, the events, the tag), with the other fish involved (the prey, the emitter).
pub const EVENT_COLUMNS: [&str; 9] = [
    "step", "time", "event", "fish", "species", "from", "to", "why", "other",
];

/// The group measures of species `s`. Two fish are in one group when a chain of fish,
/// each within one perception range of the next, joins them: each could see the next.
/// A measure with nothing to measure is NaN, not a number that looks measured: the
/// order (P, M) and the nearest neighbour of fewer than two fish, and every order
/// measure of a body the host moves (it does not school).
#[must_use]
pub fn group_stats(world: &World, s: usize) -> metrics::GroupStats {
    let link = world.plan(s).species.file.perception.range;
    let mut g = metrics::GroupStats::of(world, &world.members(s), link);
    if g.alive < 2 || world.plan(s).driven {
        g.polarisation = f32::NAN;
        g.rotation = f32::NAN;
        g.nearest_neighbour = f32::NAN;
    }
    if g.largest < 2 || world.plan(s).driven {
        g.largest_polarisation = f32::NAN;
        g.largest_rotation = f32::NAN;
    }
    g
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
        let values = self.metric_numbers(world, step);
        let counts = self.metric_counts();
        values
            .iter()
            .zip(counts)
            .enumerate()
            .map(|(k, (v, count))| match (k, count) {
                (1, _) => format!("{v:.4}"),
                (_, true) => format!("{v:.0}"),
                // A measure that is whole (a P of exactly 1) is written without decimals.
                _ if v.fract() == 0.0 => format!("{v:.0}"),
                _ => format!("{v:.4}"),
            })
            .collect()
    }

    /// The `metrics.csv` row's values, unrounded, in [`Recorder::metrics_header`]'s
    /// order: counts as whole numbers, NaN where a measure has nothing to measure.
    #[must_use]
    pub fn metric_numbers(&self, world: &World, step: u64) -> Vec<f64> {
        #[expect(clippy::cast_precision_loss, reason = "step counts")]
        let mut row = vec![step as f64, world.time()];
        for s in 0..self.names.len() {
            row.extend(metric_values(&group_stats(world, s)));
        }
        #[expect(clippy::cast_precision_loss, reason = "fish counts")]
        row.push(world.stats().kills.iter().sum::<u64>() as f64);
        row
    }

    /// Which of [`Recorder::metrics_header`]'s columns count (steps, fish, groups,
    /// kills): whole numbers in every row.
    #[must_use]
    pub fn metric_counts(&self) -> Vec<bool> {
        let mut counts = vec![true, false];
        for _ in &self.names {
            counts.extend(METRIC_COUNTS);
        }
        counts.push(true);
        counts
    }

    /// One `events.csv` row per event of `world`'s last step, in the log's order.
    #[must_use]
    pub fn event_rows(&self, world: &World) -> Vec<[String; 9]> {
        let (step, time) = (world.steps().to_string(), format!("{:.4}", world.time()));
        world
            .events()
            .iter()
            .map(|e| {
                let described = describe(world, e);
                let species = self.names[world.fish.species(described.fish as usize)].clone();
                [
                    step.clone(),
                    time.clone(),
                    described.event.to_owned(),
                    described.fish.to_string(),
                    species,
                    described.from,
                    described.to,
                    described.why,
                    described.other.map(|o| o.to_string()).unwrap_or_default(),
                ]
            })
            .collect()
    }

    /// One `trajectories.csv` row per living fish.
    #[must_use]
    pub fn trajectory_rows(&self, world: &World, step: u64) -> Vec<[String; 11]> {
        let time = format!("{:.4}", world.time());
        fish_rows(world)
            .into_iter()
            .map(|r| {
                // Every digit the runtime holds: a 3 cm fish filmed at 50 fps moves a few
                // tenths of a millimetre a frame, which four decimals of a metre would
                // turn into steps of speed and turning (tracking noise that is not there).
                let [x, y, z] = r.position.map(|c| c.to_string());
                let [vx, vy, vz] = r.velocity.map(|c| c.to_string());
                [
                    step.to_string(),
                    time.clone(),
                    r.fish.to_string(),
                    self.names[r.species].clone(),
                    world.state_name(r.fish).to_owned(),
                    x,
                    y,
                    z,
                    vx,
                    vy,
                    vz,
                ]
            })
            .collect()
    }
}

/// One living fish at one step, unrounded: a `trajectories.csv` row before it is text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FishRow {
    /// The fish's index.
    pub fish: usize,
    /// Its species' index.
    pub species: usize,
    /// Its position, metres.
    pub position: [f32; 3],
    /// Its velocity, metres a second.
    pub velocity: [f32; 3],
}

/// Every living fish of `world`, in index order (its state is `world.state_name(fish)`).
#[must_use]
pub fn fish_rows(world: &World) -> Vec<FishRow> {
    (0..world.fish_count())
        .filter(|&i| world.fish.alive(i))
        .map(|i| FishRow {
            fish: i,
            species: world.fish.species(i),
            position: world.fish.pos(i).to_array(),
            velocity: world.fish.vel(i).to_array(),
        })
        .collect()
}

/// One event in words, for a row of `events.csv`.
struct Described {
    event: &'static str,
    fish: u32,
    from: String,
    to: String,
    why: String,
    other: Option<u32>,
}

/// The names of the events set in `bits`, space separated.
fn event_names(world: &World, bits: u32) -> String {
    let names: Vec<&str> = world
        .event_names()
        .iter()
        .enumerate()
        .filter(|(i, _)| bits & (1 << i) != 0)
        .map(|(_, n)| n.as_str())
        .collect();
    names.join(" ")
}

fn describe(world: &World, e: &Event) -> Described {
    let plain = |event, fish| Described {
        event,
        fish,
        from: String::new(),
        to: String::new(),
        why: String::new(),
        other: None,
    };
    match *e {
        Event::StateChanged {
            fish,
            from,
            to,
            transition,
        } => {
            let species = &world.plan(world.fish.species(fish as usize)).species;
            let state = |k: u16| species.machine.states[usize::from(k)].name.clone();
            let why = species
                .machine
                .transitions
                .get(usize::from(transition))
                .and_then(|t| species.file.transitions.get(t.source_index))
                .map(|t| match &t.on {
                    Some(on) => format!("on {on} when {}", t.when),
                    None => t.when.clone(),
                })
                .unwrap_or_default();
            Described {
                from: state(from),
                to: state(to),
                why,
                ..plain("transition", fish)
            }
        }
        Event::Sighted { fish, slot } => {
            let sees = &world
                .plan(world.fish.species(fish as usize))
                .species
                .file
                .perception
                .sees;
            Described {
                why: sees.get(usize::from(slot)).cloned().unwrap_or_default(),
                ..plain("sighted", fish)
            }
        }
        Event::Ate { predator, prey } => Described {
            other: Some(prey),
            ..plain("ate", predator)
        },
        Event::AteFood { fish, at } => Described {
            why: format!("{:.4} {:.4} {:.4}", at[0], at[1], at[2]),
            ..plain("ate_food", fish)
        },
        Event::Emitted { fish, events } => Described {
            why: event_names(world, events),
            ..plain("emitted", fish)
        },
        Event::Heard {
            fish,
            emitter,
            events,
        } => Described {
            why: event_names(world, events),
            other: Some(emitter),
            ..plain("heard", fish)
        },
        Event::Respawned { fish } => plain("respawned", fish),
    }
}

/// A run recorded as `shoal simulate` records it, written once for the command line and
/// the Python package: the world stepped at its scene's `dt`, each prey species' attacks
/// followed, and each step's `metrics.csv` row and (every `every` steps)
/// `trajectories.csv` rows.
#[derive(Debug)]
pub struct RecordedRun {
    /// The world, as the last step left it.
    pub world: World,
    /// Names the rows' species.
    pub recorder: Recorder,
    /// The attacks followed so far.
    pub evasion: crate::Evasion,
    dt: f32,
    every: u64,
}

/// The rows one step of a [`RecordedRun`] adds.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRows {
    /// Its `metrics.csv` row.
    pub metrics: Vec<String>,
    /// Its `trajectories.csv` rows: one per living fish on a sampled step, else none.
    pub trajectories: Vec<[String; 11]>,
}

impl RecordedRun {
    /// A run of `world`, stepped by `dt` seconds, its trajectories sampled every `every`
    /// steps (at least 1).
    #[must_use]
    pub fn new(world: World, dt: f32, every: u64) -> Self {
        Self {
            recorder: Recorder::new(&world),
            evasion: crate::Evasion::new(&world),
            world,
            dt,
            every: every.max(1),
        }
    }

    /// The header of `metrics.csv`: the group measures, then the attacks' columns.
    #[must_use]
    pub fn metrics_header(&self) -> Vec<String> {
        self.recorder
            .metrics_header()
            .into_iter()
            .chain(self.evasion.columns(self.recorder.names()))
            .collect()
    }

    /// Whether each column of [`RecordedRun::metrics_header`] counts (whole numbers).
    #[must_use]
    pub fn metric_counts(&self) -> Vec<bool> {
        let attacks = self.evasion.columns(self.recorder.names()).len() / 2;
        let mut counts = self.recorder.metric_counts();
        counts.extend(std::iter::repeat_n([false, true], attacks).flatten());
        counts
    }

    /// Takes the next step; whether its trajectories are sampled.
    fn advance(&mut self) -> bool {
        self.world.step(self.dt);
        self.evasion.observe(&self.world);
        self.world.steps().is_multiple_of(self.every)
    }

    /// Takes the next step and returns its rows.
    pub fn step(&mut self) -> StepRows {
        let sampled = self.advance();
        let step = self.world.steps();
        StepRows {
            metrics: self
                .recorder
                .metrics_row(&self.world, step)
                .into_iter()
                .chain(self.evasion.row(&self.world))
                .collect(),
            trajectories: if sampled {
                self.recorder.trajectory_rows(&self.world, step)
            } else {
                Vec::new()
            },
        }
    }

    /// Takes the next step and returns its rows' values, unrounded: the metrics (in
    /// [`RecordedRun::metrics_header`]'s order) and, on a sampled step, the living fish.
    pub fn step_numbers(&mut self) -> (Vec<f64>, Option<Vec<FishRow>>) {
        let sampled = self.advance();
        let step = self.world.steps();
        let metrics = self
            .recorder
            .metric_numbers(&self.world, step)
            .into_iter()
            .chain(self.evasion.values(&self.world))
            .collect();
        (metrics, sampled.then(|| fish_rows(&self.world)))
    }
}
