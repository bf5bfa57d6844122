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

    /// Takes the next step and returns its rows.
    pub fn step(&mut self) -> StepRows {
        self.world.step(self.dt);
        self.evasion.observe(&self.world);
        let step = self.world.steps();
        StepRows {
            metrics: self
                .recorder
                .metrics_row(&self.world, step)
                .into_iter()
                .chain(self.evasion.row(&self.world))
                .collect(),
            trajectories: if step.is_multiple_of(self.every) {
                self.recorder.trajectory_rows(&self.world, step)
            } else {
                Vec::new()
            },
        }
    }
}
