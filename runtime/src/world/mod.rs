//! The world (rapier's `PhysicsWorld` is the model): plain data and an explicit,
//! fixed-step [`World::step`]. No globals.

mod events;
mod fish;
mod fish_pass;
pub mod food;
pub mod individual;
mod kinds;
pub mod plan;
mod probe;
mod start;
mod step;
pub mod why;

pub use events::Event;
pub use fish::{Fish, FishStore, Heard, NO_FISH};
pub use probe::Probe;

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;
use shoal_schema::species::{MAX_HISTORY_STATES, MAX_STATE_DEPTH};
use shoal_schema::{Scene, Species};

use crate::body::gait::Bout;
use crate::mind::motivation::{MAX_MOTIVATIONS, Motive};
use crate::perception::Appearance;
use crate::perception::grid::{Grid, NOT_INDEXED};
use crate::random::{self, random_direction, unit};
use crate::tank::Tank;
use food::Pantry;
use kinds::Kinds;
use plan::{EventTable, PlanError, SpeciesPlan, TagTable};
use step::Tally;

/// Why a world could not be built.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// A species does not fit the runtime's limits.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// No such species in this world.
    #[error("no species `{0}` in this world")]
    UnknownSpecies(String),
    /// The fish is not a body the host moves.
    #[error(
        "fish {fish} is a `{species}`, which swims by itself: only a species with `body.motion = \"host\"` can be driven"
    )]
    NotDriven {
        /// The fish.
        fish: usize,
        /// Its species.
        species: String,
    },
    /// No such motivation in the fish's species.
    #[error("species `{species}` has no motivation `{motivation}`")]
    UnknownMotivation {
        /// The species.
        species: String,
        /// The motivation asked for.
        motivation: String,
    },
}

/// Respawn rule of one species.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Respawn {
    /// Whether eaten fish come back.
    pub enabled: bool,
    /// After how many seconds.
    pub delay: f32,
}

/// Running totals the CLI summarises.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Fish eaten, per eater species.
    pub kills: Vec<u64>,
    /// Fish lost, per prey species.
    pub eaten: Vec<u64>,
    /// Items of food eaten, per eater species.
    pub food: Vec<u64>,
    /// Fish-seconds spent in each state, per species.
    pub state_time: Vec<Vec<f64>>,
    /// Transitions taken, per species.
    pub transitions: Vec<u64>,
}

/// In [`World`]'s per-fish plans: the fish runs its species' plan.
const TYPICAL: u32 = u32::MAX;

/// The plan fish `id` of `species` runs, given the world's per-fish `individual` plans.
#[inline]
pub(crate) fn plan_of(individual: &[u32], id: usize, species: usize) -> usize {
    match individual.get(id) {
        Some(&p) if p != TYPICAL => p as usize,
        _ => species,
    }
}

/// The most cells the neighbour grid may have (a `u32` each in the counting sort).
pub const MAX_GRID_CELLS: f32 = 4_194_304.0;

/// A tank of fish and the species that drive them.
#[derive(Debug, Clone)]
pub struct World {
    /// The tank.
    pub tank: Tank,
    /// Every fish.
    pub fish: FishStore,
    /// The species' plans, in population order, then one per fish drawn as an
    /// individual (its own values of the species' distributions).
    plans: Vec<SpeciesPlan>,
    /// How many of `plans` are the species'.
    species_count: usize,
    /// Per fish id, the plan of a fish drawn as an individual, or [`TYPICAL`] (the
    /// fish runs its species' plan); empty while no fish varies.
    individual: Vec<u32>,
    /// The scene's tags and events, for compiling individuals' plans with the same bits.
    tables: (TagTable, EventTable),
    /// Per observer species and neighbour kind: the slots filled and the sums made.
    kinds: Kinds,
    respawn: Vec<Respawn>,
    grid: Grid<Appearance>,
    cell: f32,
    /// Per parallel job of a step: what its fish did.
    tallies: Vec<Tally>,
    /// Per species: where its states start in the flat per-state tables.
    state_base: Vec<usize>,
    /// Fish-steps per state this step, flat.
    state_counts: Vec<u64>,
    /// `(predator, prey)` caught this step, in predator order.
    eaters: Vec<(u32, u32)>,
    /// `(fish, food item)` reached this step.
    food_eaters: Vec<(u32, u32)>,
    /// `(fish, events)` emitted this step.
    emitters: Vec<(u32, u32)>,
    /// The food in the tank.
    pantry: Pantry,
    /// Food items eaten so far.
    food_eaten: u64,
    /// The fish whose guard inputs each step records, or [`NO_FISH`].
    probe: u32,
    /// What the probed fish's guards read in the last step.
    probed: Option<Probe>,
    /// The scene's event names, each the bit of its place in a fish's inbox.
    event_names: Vec<String>,
    /// Fish that may respawn this step.
    dead: Vec<u32>,
    /// Per fish id, where it last heard the events it heeds from (empty until one
    /// does).
    heard: Vec<Heard>,
    events: Vec<Event>,
    /// Whether to record events (off for benchmarks of huge crowds).
    pub record_events: bool,
    stats: Stats,
    time: f64,
    steps: u64,
    seed: u64,
}

impl World {
    /// A world with the scene's tank and population, spawned from its seed.
    ///
    /// # Errors
    /// A species beyond the runtime's limits.
    pub fn from_scene(scene: &Scene) -> Result<Self, WorldError> {
        Self::from_scene_with_seed(scene, scene.file.seed)
    }

    /// As [`World::from_scene`] with another seed.
    ///
    /// # Errors
    /// A species beyond the runtime's limits.
    pub fn from_scene_with_seed(scene: &Scene, seed: u64) -> Result<Self, WorldError> {
        let respawn = scene
            .file
            .population
            .iter()
            .map(|p| Respawn {
                enabled: p.respawn,
                delay: p.respawn_delay,
            })
            .collect();
        let mut world = Self::empty(Tank::from_scene(&scene.file), &scene.species, seed)?;
        world.respawn = respawn;
        world.pantry = Pantry::new(&scene.file.food, &world.tank, seed);
        for (s, p) in scene.file.population.iter().enumerate() {
            let axis = p
                .start
                .map_or((world.tank.min + world.tank.max) * 0.5, |b| {
                    Vec3::from(b.center)
                });
            for _ in 0..p.count {
                let fish = match p.start {
                    None => world.spawn_random(s),
                    Some(ball) => world.spawn_in_ball(s, Vec3::from(ball.center), ball.radius),
                };
                if let Some(heading) = p.heading {
                    world.head(fish, heading, axis);
                }
            }
        }
        Ok(world)
    }

    /// A world with no fish yet, for tests and tools that place fish themselves.
    ///
    /// # Errors
    /// A species beyond the runtime's limits.
    pub fn empty(tank: Tank, species: &[Species], seed: u64) -> Result<Self, WorldError> {
        let (mut tags, mut events) = (TagTable::default(), EventTable::default());
        let plans = species
            .iter()
            .map(|s| SpeciesPlan::new(s, &mut tags, &mut events))
            .collect::<Result<Vec<_>, _>>()?;
        let n = plans.len();
        let kinds = Kinds::new(&plans);
        let tables = (tags, events.clone());
        // Cells half again the shortest view: a view's cube then spans two or three
        // cells a side, few rows, and the range test (a lane at a time) is cheap enough
        // that fewer, fuller rows beat more, emptier ones (measured: 1.0× the range was
        // ~10 % slower at 100,000 fish, 1.4–2.0× about the same).
        let cell = plans
            .iter()
            .map(|p| p.species.file.perception.range)
            .fold(f32::INFINITY, f32::min)
            .clamp(0.5, 1e6)
            * 1.5;
        // A huge, sparse box would otherwise need a cell per cube of view: cells grow
        // instead, so the grid's memory stays bounded whatever the box.
        let volume = (tank.max - tank.min).max(Vec3::splat(cell));
        let cell = cell.max((volume.x / MAX_GRID_CELLS * volume.y * volume.z).cbrt());
        let stats = Stats {
            kills: vec![0; n],
            eaten: vec![0; n],
            food: vec![0; n],
            state_time: plans
                .iter()
                .map(|p| vec![0.0; p.species.machine.states.len()])
                .collect(),
            transitions: vec![0; n],
        };
        Ok(Self {
            tank,
            fish: FishStore::default(),
            respawn: vec![
                Respawn {
                    enabled: false,
                    delay: 0.0
                };
                n
            ],
            plans,
            species_count: n,
            individual: Vec::new(),
            tables,
            kinds,
            grid: Grid::default(),
            cell,
            tallies: Vec::new(),
            state_base: Vec::new(),
            state_counts: Vec::new(),
            eaters: Vec::new(),
            food_eaters: Vec::new(),
            emitters: Vec::new(),
            pantry: Pantry::new(&[], &Tank::open(Vec3::ONE), seed),
            food_eaten: 0,
            probe: NO_FISH,
            probed: None,
            event_names: events.into_names(),
            dead: Vec::new(),
            heard: Vec::new(),
            events: Vec::new(),
            record_events: true,
            stats,
            time: 0.0,
            steps: 0,
            seed,
        })
    }

    /// A random spot in open water for a fish of `radius`.
    fn random_spot(&self, rng: &mut Xoshiro128PlusPlus, radius: f32) -> Vec3 {
        let mut p = Vec3::ZERO;
        for _ in 0..16 {
            let u = Vec3::new(unit(rng), unit(rng), unit(rng));
            p = self.tank.min + (self.tank.max - self.tank.min) * u;
            let (fixed, hit) = self.tank.constrain(p, radius * 2.0);
            p = fixed;
            if hit.is_none() {
                break;
            }
        }
        p
    }

    /// Adds a fish of species `species` at a random spot, heading a random way.
    pub fn spawn_random(&mut self, species: usize) -> usize {
        let index = self.fish.len();
        let mut rng = random::fish_stream(self.seed, index);
        let radius = self.plans[species].species.file.body.radius;
        let pos = self.random_spot(&mut rng, radius);
        let mut heading = random_direction(&mut rng);
        heading.y *= 0.3;
        let vel = heading.normalize_or(Vec3::X)
            * self.plans[species].species.file.body.cruise_speed.max(0.1);
        self.push_fish(species, pos, vel, rng)
    }

    /// Adds a fish of species `species` at a random spot in the ball of `radius` around
    /// `center` (kept in the water), heading a random way; returns its index.
    pub fn spawn_in_ball(&mut self, species: usize, center: Vec3, radius: f32) -> usize {
        let index = self.fish.len();
        let mut rng = random::fish_stream(self.seed, index);
        let body = &self.plans[species].species.file.body;
        let offset = random_direction(&mut rng) * radius * unit(&mut rng).cbrt();
        let (pos, _) = self.tank.constrain(center + offset, body.radius * 2.0);
        let vel = random_direction(&mut rng) * body.cruise_speed.max(0.1);
        self.push_fish(species, pos, vel, rng)
    }

    /// Turns fish `fish` as `heading` says, at its species' cruise speed (about the
    /// vertical axis through `axis` for a mill), drawing from the fish's own stream.
    pub fn head(&mut self, fish: usize, heading: shoal_schema::StartHeading, axis: Vec3) {
        let speed = self.plans[self.plan_index(fish)]
            .species
            .file
            .body
            .cruise_speed
            .max(0.1);
        let f = self.fish.get_mut_in_place(fish);
        f.vel = start::start_velocity(heading, f.pos, axis, speed, &mut f.rng);
        f.wander = f.vel.normalize_or(Vec3::X);
    }

    /// Adds a fish at `pos` moving at `vel`; returns its index.
    pub fn spawn(&mut self, species: usize, pos: Vec3, vel: Vec3) -> usize {
        let index = self.fish.len();
        let rng = random::fish_stream(self.seed, index);
        self.push_fish(species, pos, vel, rng)
    }

    fn push_fish(
        &mut self,
        species: usize,
        pos: Vec3,
        vel: Vec3,
        rng: Xoshiro128PlusPlus,
    ) -> usize {
        let index = self.fish.len();
        let plan = self.individual(species, index);
        self.set_plan(index, species, plan);
        #[expect(
            clippy::cast_possible_truncation,
            reason = "species, state and fish counts are small"
        )]
        self.fish.push(Fish {
            id: index as u32,
            species: species as u16,
            state: self.plans[plan].species.machine.initial as u16,
            alive: true,
            seen: 0,
            crowd: 0,
            pos,
            vel,
            up: Vec3::Y,
            wander: vel.try_normalize().unwrap_or(Vec3::X),
            time_in_state: 0.0,
            clocks: [0.0; MAX_STATE_DEPTH - 1],
            history: [0; MAX_HISTORY_STATES],
            inbox: 0,
            phase: 0.0,
            respawn_in: 0.0,
            target: NO_FISH,
            motivation_stock: [0.0; MAX_MOTIVATIONS],
            rng,
            bout: Bout::default(),
        });
        self.reset_motivations(index);
        index
    }

    /// The plan fish `index` of `species` runs: the species' own, or, when the species
    /// has distributions, one compiled from the fish's own draws.
    fn individual(&mut self, species: usize, index: usize) -> usize {
        let typical = &self.plans[species].species;
        if typical.variation.is_empty() {
            return species;
        }
        let values = individual::draw(typical, self.seed, index);
        // Draws are clamped into their keys' ranges, so neither step fails on a file
        // the loader accepted; were one to, the fish is the typical one.
        let Ok(one) = typical.individual(&values) else {
            return species;
        };
        let (mut tags, mut events) = self.tables.clone();
        match SpeciesPlan::new(&one, &mut tags, &mut events) {
            Ok(plan) => {
                self.plans.push(plan);
                self.plans.len() - 1
            }
            Err(_) => species,
        }
    }

    /// Records that fish `id` of `species` runs `plan`.
    fn set_plan(&mut self, id: usize, species: usize, plan: usize) {
        if plan != species {
            if self.individual.len() <= id {
                self.individual.resize(id + 1, TYPICAL);
            }
            #[expect(clippy::cast_possible_truncation, reason = "plan counts fit in u32")]
            {
                self.individual[id] = plan as u32;
            }
        } else if let Some(p) = self.individual.get_mut(id) {
            *p = TYPICAL;
        }
    }

    /// The plan fish `id` runs: its own when it was drawn as an individual, else its
    /// species'.
    #[must_use]
    fn plan_index(&self, id: usize) -> usize {
        plan_of(&self.individual, id, self.fish.species(id))
    }

    /// The species a fish is, with its own drawn values in place of the distributions
    /// (the species itself for a species without any).
    #[must_use]
    pub fn individual_species(&self, fish: usize) -> &Species {
        &self.plans[self.plan_index(fish)].species
    }

    /// Where fish `fish` last heard the events its species heeds from, if it has.
    #[must_use]
    pub fn heard(&self, fish: usize) -> Option<Heard> {
        self.heard.get(fish).copied().filter(|h| h.events != 0)
    }

    /// A fish's own values of its species' varying keys, as `(key, value)`, in the
    /// order the species declares them; empty for a species without distributions.
    #[must_use]
    pub fn drawn(&self, fish: usize) -> Vec<(String, f64)> {
        let species = &self.plans[self.fish.species(fish)].species;
        let values = individual::draw(species, self.seed, fish);
        species
            .variation
            .iter()
            .zip(values)
            .map(|(v, x)| (v.key.to_string(), x))
            .collect()
    }

    /// Puts a fish's motivations back to their declared initial values.
    fn reset_motivations(&mut self, i: usize) {
        let plan = &self.plans[self.plan_index(i)];
        let f = self.fish.get_mut_in_place(i);
        for (stock, model) in f.motivation_stock.iter_mut().zip(&plan.motivations) {
            *stock = model.initial_stock();
        }
    }

    /// Sets a motivation of one fish (hunger sets the food that gives that value).
    ///
    /// # Errors
    /// The fish's species has no motivation of that name.
    pub fn set_motivation(
        &mut self,
        fish: usize,
        name: &str,
        value: f32,
    ) -> Result<(), WorldError> {
        let (plan, m) = self.motivation_of(fish, name)?;
        let stock = plan.motivations[m].stock_for(value);
        self.fish.get_mut_in_place(fish).motivation_stock[m] = stock;
        Ok(())
    }

    /// Why a value [`World::set_motivation`] gives motivation `name` of fish `fish` lasts
    /// only until the next step, if it does: its model recomputes it every step from
    /// what the fish senses (fear by proximity).
    ///
    /// # Errors
    /// [`WorldError::UnknownMotivation`]: the fish's species declares no such motivation.
    pub fn motivation_recomputed(
        &self,
        fish: usize,
        name: &str,
    ) -> Result<Option<&'static str>, WorldError> {
        let (plan, m) = self.motivation_of(fish, name)?;
        Ok(plan.motivations[m].recomputed())
    }

    /// The plan fish `fish` runs and the index of its motivation `name`.
    fn motivation_of(&self, fish: usize, name: &str) -> Result<(&SpeciesPlan, usize), WorldError> {
        let plan = &self.plans[self.plan_index(fish)];
        let m = plan
            .species
            .file
            .motivations
            .get_index_of(name)
            .ok_or_else(|| WorldError::UnknownMotivation {
                species: plan.species.name().to_owned(),
                motivation: name.to_owned(),
            })?;
        Ok((plan, m))
    }

    /// Whether fish `fish` is a body the host moves (its species' `body.motion = "host"`).
    #[must_use]
    pub fn is_driven(&self, fish: usize) -> bool {
        self.plans[self.plan_index(fish)].driven
    }

    /// Puts the host-moved body `fish` at `pos` (kept in the water) moving at `vel`, for
    /// the next step: the others see it there, and the step leaves it there. A caught
    /// body stays out of the water until the host calls [`World::revive`].
    ///
    /// # Errors
    /// [`WorldError::NotDriven`]: the fish swims by itself.
    pub fn drive(&mut self, fish: usize, pos: Vec3, vel: Vec3) -> Result<(), WorldError> {
        let plan = &self.plans[self.plan_index(fish)];
        if !plan.driven {
            return Err(WorldError::NotDriven {
                fish,
                species: plan.species.name().to_owned(),
            });
        }
        let (pos, _) = self.tank.constrain(pos, plan.species.file.body.radius);
        let vel = if vel.is_finite() { vel } else { Vec3::ZERO };
        let alive = self.fish.alive(fish);
        let f = self.fish.get_mut_in_place(fish);
        (f.pos, f.vel, f.up) = (pos, vel, Vec3::Y);
        if alive {
            let cell = self.cell_now(pos);
            self.fish.set_cell(fish, cell);
        }
        Ok(())
    }

    /// Takes fish `fish` out of the water for good (a body the host no longer moves, a
    /// fish the game removed): it is not indexed, seen or respawned again.
    pub fn retire(&mut self, fish: usize) {
        let f = self.fish.get_mut_in_place(fish);
        f.alive = false;
        f.respawn_in = f32::INFINITY;
        self.fish.set_cell(fish, NOT_INDEXED);
    }

    /// Puts a retired or caught host-moved body back in the water where it is.
    ///
    /// # Errors
    /// [`WorldError::NotDriven`]: the fish swims by itself (it respawns by its rules).
    pub fn revive(&mut self, fish: usize) -> Result<(), WorldError> {
        let (pos, vel) = (self.fish.pos(fish), self.fish.vel(fish));
        self.drive(fish, pos, vel)?;
        let f = self.fish.get_mut_in_place(fish);
        f.alive = true;
        f.respawn_in = 0.0;
        let cell = self.cell_now(pos);
        self.fish.set_cell(fish, cell);
        Ok(())
    }

    /// The grid cell of `pos` between steps (before the first, the grid has no bounds
    /// yet).
    fn cell_now(&mut self, pos: Vec3) -> u32 {
        self.grid
            .set_bounds(self.tank.min, self.tank.max, self.cell);
        self.grid.cell_of(pos)
    }

    /// Drops `count` food pellets about `at` now; they sink and go stale as a scene's
    /// feeding does, and fish that sense `food` find them.
    pub fn drop_food(&mut self, at: Vec3, count: u32) {
        self.pantry.drop_at(&self.tank, at, count);
    }

    /// Index of a species by name.
    ///
    /// # Errors
    /// No species of that name.
    pub fn species_index(&self, name: &str) -> Result<usize, WorldError> {
        self.plans[..self.species_count]
            .iter()
            .position(|p| p.species.name() == name)
            .ok_or_else(|| WorldError::UnknownSpecies(name.to_owned()))
    }

    /// The species, in population order.
    #[must_use]
    pub fn species(&self) -> impl ExactSizeIterator<Item = &Species> {
        self.plans[..self.species_count].iter().map(|p| &p.species)
    }

    /// The compiled plan of a species.
    #[must_use]
    pub fn plan(&self, species: usize) -> &SpeciesPlan {
        &self.plans[species]
    }

    /// Swaps in a new version of a species (the editor's live preview): fish keep their
    /// place and, where the new machine still has it, their state.
    ///
    /// # Errors
    /// The new species is beyond the runtime's limits.
    pub fn replace_species(&mut self, index: usize, species: &Species) -> Result<(), WorldError> {
        let old_states: Vec<String> = self.plans[index]
            .species
            .machine
            .states
            .iter()
            .map(|s| s.name.clone())
            .collect();
        let mut all: Vec<Species> = self.species().cloned().collect();
        all[index] = species.clone();
        let rebuilt = Self::empty(self.tank.clone(), &all, self.seed)?;
        self.plans = rebuilt.plans;
        self.kinds = rebuilt.kinds;
        self.event_names = rebuilt.event_names;
        self.cell = rebuilt.cell;
        self.tables = rebuilt.tables;
        self.stats.state_time[index] = vec![0.0; species.machine.states.len()];
        for i in 0..self.fish.len() {
            // Every individual is compiled again against the new tables; each draws
            // what it drew before, unless its species' distributions changed.
            let species_of = self.fish.species(i);
            let plan = self.individual(species_of, i);
            self.set_plan(i, species_of, plan);
            if self.fish.species(i) != index {
                continue;
            }
            self.fish.get_mut_in_place(i).history = [0; MAX_HISTORY_STATES];
            let name = &old_states[self.fish.state(i).min(old_states.len() - 1)];
            // A state that became a parent is entered by its initial leaf.
            let state = species
                .machine
                .state(name)
                .map_or(species.machine.initial, |s| species.machine.states[s].entry);
            #[expect(clippy::cast_possible_truncation, reason = "state counts are small")]
            {
                self.fish.get_mut_in_place(i).state = state as u16;
            }
            self.reset_motivations(i);
        }
        Ok(())
    }

    /// The scene's event names: bit `i` of a fish's inbox is event `i`.
    #[must_use]
    pub fn event_names(&self) -> &[String] {
        &self.event_names
    }

    /// Simulated seconds so far.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken so far.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// What happened during the last step.
    #[must_use]
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Running totals.
    #[must_use]
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// The food in the tank.
    #[must_use]
    pub fn food(&self) -> &[food::FoodItem] {
        &self.pantry.items
    }

    /// Records, from the next step on, what fish `fish`'s guards read each step (see
    /// [`World::probed`]); `None` records nothing.
    pub fn set_probe(&mut self, fish: Option<usize>) {
        self.probe = fish.and_then(|f| u32::try_from(f).ok()).unwrap_or(NO_FISH);
        self.probed = None;
    }

    /// What the probed fish's guards read in the last step, if it thought in it.
    #[must_use]
    pub fn probed(&self) -> Option<&Probe> {
        self.probed.as_ref().filter(|p| p.step == self.steps)
    }

    /// Food items eaten so far.
    #[must_use]
    pub fn food_eaten(&self) -> u64 {
        self.food_eaten
    }

    /// Seconds fish `fish` has been in its active state, or in `state` if that is one of
    /// its active ancestors (0 when it is not active).
    #[must_use]
    pub fn time_in(&self, fish: usize, state: usize) -> f32 {
        let f = self.fish.get(fish);
        let machine = &self.plans[plan_of(&self.individual, f.id as usize, usize::from(f.species))]
            .species
            .machine;
        let leaf = usize::from(f.state);
        if state == leaf {
            f.time_in_state
        } else if machine.within(leaf, state) {
            f.clocks[machine.states[state].depth]
        } else {
            0.0
        }
    }

    /// Number of fish slots (alive or dead); indices are `0..fish_count()`.
    #[must_use]
    pub fn fish_count(&self) -> usize {
        self.fish.len()
    }

    /// Living fish of one species.
    #[must_use]
    pub fn population(&self, species: usize) -> usize {
        self.fish
            .iter()
            .filter(|f| f.alive && usize::from(f.species) == species)
            .count()
    }

    /// Indices of the living fish of a species.
    #[must_use]
    pub fn members(&self, species: usize) -> Vec<usize> {
        (0..self.fish.len())
            .filter(|&i| self.fish.alive(i) && self.fish.species(i) == species)
            .collect()
    }

    /// Name of a fish's active state.
    #[must_use]
    pub fn state_name(&self, fish: usize) -> &str {
        let plan = &self.plans[self.plan_index(fish)];
        &plan.species.machine.states[self.fish.state(fish)].name
    }

    /// Value of a fish's motivation by index (0 past its species' motivations).
    #[must_use]
    pub fn motivation(&self, fish: usize, m: usize) -> f32 {
        let plan = &self.plans[self.plan_index(fish)];
        let stock = self.fish.get(fish).motivation_stock.get(m).copied();
        plan.motivations
            .get(m)
            .zip(stock)
            .map_or(0.0, |(model, stock)| model.value(stock))
    }

    /// The compiled models of fish `fish`'s motivations, in declaration order (its own
    /// plan's, for a fish that drew its own values): with its record's
    /// `motivation_stock`, what each motivation's value is made from.
    #[must_use]
    pub fn motivation_models(&self, fish: usize) -> &[crate::mind::motivation::Model] {
        &self.plans[self.plan_index(fish)].motivations
    }

    /// The values of the motivations of the fish whose record is `f`, in declaration
    /// order (for reading every fish's in one pass over [`World::fish`]).
    pub fn motivation_values<'a>(&'a self, f: &'a Fish) -> impl Iterator<Item = f32> + 'a {
        let plan = &self.plans[plan_of(&self.individual, f.id as usize, usize::from(f.species))];
        plan.motivations
            .iter()
            .zip(&f.motivation_stock)
            .map(|(model, &stock)| model.value(stock))
    }

    /// Value of a fish's motivation by name, if its species has it.
    #[must_use]
    pub fn motivation_named(&self, fish: usize, name: &str) -> Option<f32> {
        let plan = &self.plans[self.plan_index(fish)];
        plan.species
            .file
            .motivations
            .get_index_of(name)
            .map(|m| self.motivation(fish, m))
    }

    /// The backbone joint angles of a fish this step (docs/model.md, "Swimming"): a
    /// burst-and-coast fish's tail beats while it kicks and its body is straight while it
    /// glides.
    pub fn joint_angles(&self, fish: usize, angles: &mut [f32]) {
        let f = self.fish.get(fish);
        let plan = &self.plans[plan_of(&self.individual, f.id as usize, usize::from(f.species))];
        let swim = shoal_schema::SwimParams {
            amplitude: plan.swim.amplitude * beat_of(f, plan),
            ..plan.swim
        };
        crate::body::swim::joint_angles(&swim, f.phase, angles);
    }

    /// How strongly a fish's tail beats this step, 1 to 0: always 1 for a steady swimmer;
    /// for a burst-and-coast fish 1 through each kick, dying away over the glide's first
    /// tenth of a second, so its body is straight while it coasts.
    #[must_use]
    pub fn tail_beat(&self, fish: usize) -> f32 {
        let f = self.fish.get(fish);
        beat_of(
            f,
            &self.plans[plan_of(&self.individual, f.id as usize, usize::from(f.species))],
        )
    }

    /// Bytes held by the world's per-fish data and index.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.fish.bytes()
            + self.grid.bytes()
            + self.tallies.capacity() * std::mem::size_of::<Tally>()
    }
}

/// How strongly fish `f`, running `plan`, beats its tail ([`World::tail_beat`]).
fn beat_of(f: &Fish, plan: &SpeciesPlan) -> f32 {
    if plan.gait.is_some() {
        f.bout.beat()
    } else {
        1.0
    }
}
