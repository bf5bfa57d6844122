//! One fixed step: re-sort the fish into cell order and index them, run every fish's
//! pass in parallel from that snapshot (so the result does not depend on thread count or
//! order), then eating and births in fish-id order.

use glam::Vec3;
use rayon::prelude::*;

use shoal_schema::species::{MAX_HISTORY_STATES, MAX_STATE_DEPTH};

use super::fish::{Fish, Heard, NO_TRANSITION, Outcome};
use super::fish_pass::{Pass, appearance};
use super::plan::{ATE, CAUGHT, KIN_EATEN};
use super::probe::Probe;
use super::{Event, NO_FISH, World};
use crate::mind::motivation::Motive;
use crate::perception::Index;
use crate::perception::grid::{Key, NOT_INDEXED};
use crate::perception::senses::Senses;
use crate::random::random_direction;

/// Fish per parallel job: enough to amortise scheduling, few enough to balance.
pub(crate) const CHUNK: usize = 256;

/// What one job's fish did, merged in job order after the parallel pass (so the
/// totals, though made on many threads, are made the same way every time).
#[derive(Debug, Clone, Default)]
pub(crate) struct Tally {
    /// Fish-steps per (species, state), at `state_base[species] + state`.
    state_steps: Vec<u32>,
    /// Transitions per species.
    transitions: Vec<u32>,
    /// `(predator, prey)` ids.
    eaters: Vec<(u32, u32)>,
    /// `(fish, food item)`.
    food_eaters: Vec<(u32, u32)>,
    /// `(fish, events emitted)`.
    emitters: Vec<(u32, u32)>,
    /// The probed fish's guard inputs, when it is one of this job's.
    probe: Option<Probe>,
    /// State changes and sightings, in slot order.
    events: Vec<Event>,
}

impl Tally {
    fn reset(&mut self, states: usize, species: usize) {
        self.state_steps.clear();
        self.state_steps.resize(states, 0);
        self.transitions.clear();
        self.transitions.resize(species, 0);
        self.eaters.clear();
        self.food_eaters.clear();
        self.emitters.clear();
        self.events.clear();
        self.probe = None;
    }

    /// Counts fish `f`'s step in its state, and what else `o` says it did. Most fish do
    /// nothing else in a step: the rest is out of line, behind one test.
    #[inline]
    fn add(&mut self, f: &Fish, o: &Outcome, state_base: &[usize], record_events: bool) {
        self.state_steps[state_base[usize::from(f.species)] + usize::from(f.state)] += 1;
        if o.eventful(record_events) {
            self.add_events(f, o, record_events);
        }
    }

    #[inline(never)]
    fn add_events(&mut self, f: &Fish, o: &Outcome, record_events: bool) {
        if o.eat != NO_FISH {
            self.eaters.push((f.id, o.eat));
        }
        if o.eat_food != NO_FISH {
            self.food_eaters.push((f.id, o.eat_food));
        }
        if o.emitted != 0 {
            self.emitters.push((f.id, o.emitted));
        }
        if o.transition != NO_TRANSITION {
            self.transitions[usize::from(f.species)] += 1;
            if record_events {
                self.events.push(Event::StateChanged {
                    fish: f.id,
                    from: o.from,
                    to: f.state,
                    transition: o.transition,
                });
            }
        }
        if record_events {
            let mut new = o.sighted;
            while new != 0 {
                #[expect(clippy::cast_possible_truncation, reason = "at most 8 slots")]
                let slot = new.trailing_zeros() as u8;
                new &= new - 1;
                self.events.push(Event::Sighted { fish: f.id, slot });
            }
        }
    }
}

/// The fish an event is about, for ordering the log by fish.
fn event_fish(e: &Event) -> u32 {
    match *e {
        Event::StateChanged { fish, .. }
        | Event::Sighted { fish, .. }
        | Event::AteFood { fish, .. }
        | Event::Emitted { fish, .. }
        | Event::Heard { fish, .. }
        | Event::Respawned { fish } => fish,
        Event::Ate { predator, .. } => predator,
    }
}

impl World {
    /// Advances the world by one fixed step of `dt` seconds.
    pub fn step(&mut self, dt: f32) {
        // The whole step runs on one of rayon's threads: its parallel loops then start
        // from inside the pool, instead of each one waking a worker, putting the calling
        // thread to sleep and waking it again.
        rayon::scope(|_| self.step_in_pool(dt));
    }

    fn step_in_pool(&mut self, dt: f32) {
        self.events.clear();
        let dt = if dt.is_finite() {
            dt.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.index_fish();
        self.move_fish(dt);
        self.apply(dt);
        self.time += f64::from(dt);
        self.steps += 1;
    }

    /// Phase 1: sorts the fish by the cells the last step left them in and writes the
    /// scan's arrays (positions, appearances, ids) in the new order, then each id's slot.
    fn index_fish(&mut self) {
        let (plans, individual) = (&self.plans, &self.individual);
        let store = &mut self.fish;
        let grid = &mut self.grid;
        grid.set_bounds(self.tank.min, self.tank.max, self.cell);
        let n = store.fish.len();
        if store.cells.len() != n {
            // Fish were added or changed from outside: find every cell again.
            store.cells.resize(n, NOT_INDEXED);
            store
                .cells
                .par_iter_mut()
                .zip(store.fish.par_iter())
                .with_min_len(CHUNK * 8)
                .for_each(|(c, f)| {
                    *c = if f.alive {
                        grid.cell_of(f.pos)
                    } else {
                        NOT_INDEXED
                    }
                });
        }
        grid.sort(&store.cells);
        grid.fill(
            &store.fish,
            |f| Key {
                id: f.id,
                pos: f.pos,
            },
            |f| appearance(plans, individual, f),
        );
        grid.place_ids(&mut store.slot_of);
    }

    /// Phase 2: every indexed fish's pass, in parallel jobs of [`CHUNK`] in cell order,
    /// from the index alone. Each fish is read from its old place and written, moved on
    /// a step, to its new place, with the cell it is in now for the next step's sort;
    /// each job tallies what its fish did.
    fn move_fish(&mut self, dt: f32) {
        let (plans, species_count) = (&self.plans, self.species_count);
        self.state_base.clear();
        let mut states = 0;
        for p in &plans[..species_count] {
            self.state_base.push(states);
            states += p.species.machine.states.len();
        }
        let store = &mut self.fish;
        let (n, indexed) = (store.fish.len(), self.grid.indexed());
        self.tallies
            .resize_with(indexed.div_ceil(CHUNK), Tally::default);
        let grid = &self.grid;
        let pass = Pass {
            plans,
            kinds: &self.kinds,
            index: Index {
                grid,
                slot_of: &store.slot_of,
            },
            tank: &self.tank,
            food: &self.pantry.items,
            dt,
            probe: self.probe,
            step: self.steps + 1,
            heard: &self.heard,
            individual: &self.individual,
        };
        let (state_base, record) = (&self.state_base, self.record_events);
        let (old, old_index) = (&store.fish, grid.old_index());
        if store.spare.len() != n {
            store.spare.clone_from(old);
        }
        store.next_cells.resize(n, NOT_INDEXED);
        store.spare[..indexed]
            .par_chunks_mut(CHUNK)
            .zip(store.next_cells[..indexed].par_chunks_mut(CHUNK))
            .zip(self.tallies.par_iter_mut())
            .enumerate()
            .for_each(|(job, ((fish, cells), tally))| {
                tally.reset(states, species_count);
                let mut senses = Senses::default();
                let mut forces = [Vec3::ZERO; CHUNK];
                // What each fish did this step: the job's, not the fish's to keep.
                let mut outcomes = [Outcome::NONE; CHUNK];
                // Each fish's plan, looked up once for the whole of its step.
                let mut fish_plans = [&plans[0]; CHUNK];
                for (k, (((f, force), o), plan)) in fish
                    .iter_mut()
                    .zip(&mut forces)
                    .zip(&mut outcomes)
                    .zip(&mut fish_plans)
                    .enumerate()
                {
                    f.clone_from(&old[old_index[job * CHUNK + k] as usize]);
                    *plan = pass.plan_of(f);
                    if plan.driven {
                        // Where the host put it: it only shows itself to the others,
                        // and what it received is dropped, as a step would take it.
                        *o = Outcome::unchanged(f);
                        f.inbox = 0;
                        continue;
                    }
                    let motion = pass.sense(f, plan, &mut senses, o, &mut tally.probe);
                    *force = pass.steer(f, plan, &senses, motion, o);
                }
                let len = fish.len();
                pass.act(fish, &fish_plans[..len], &forces[..len]);
                for ((f, c), o) in fish.iter_mut().zip(cells).zip(&outcomes) {
                    *c = grid.cell_of(f.pos);
                    tally.add(f, o, state_base, record);
                }
            });
        // The fish left out of the index (the dead) keep their order after the living.
        for slot in indexed..n {
            store.spare[slot].clone_from(&old[old_index[slot] as usize]);
            store.next_cells[slot] = NOT_INDEXED;
        }
        std::mem::swap(&mut store.fish, &mut store.spare);
        std::mem::swap(&mut store.cells, &mut store.next_cells);
    }

    /// Merges the jobs' tallies, resolves eating in fish order and respawns.
    fn apply(&mut self, dt: f32) {
        self.eaters.clear();
        self.food_eaters.clear();
        self.emitters.clear();
        let jobs = self.grid.indexed().div_ceil(CHUNK);
        let states: usize = self.stats.state_time.iter().map(Vec::len).sum();
        let mut steps = std::mem::take(&mut self.state_counts);
        steps.clear();
        steps.resize(states, 0);
        for t in &self.tallies[..jobs] {
            for (s, &n) in t.transitions.iter().enumerate() {
                self.stats.transitions[s] += u64::from(n);
            }
            for (c, &n) in steps.iter_mut().zip(&t.state_steps) {
                *c += u64::from(n);
            }
            self.eaters.extend_from_slice(&t.eaters);
            self.food_eaters.extend_from_slice(&t.food_eaters);
            self.emitters.extend_from_slice(&t.emitters);
            if let Some(p) = t.probe {
                self.probed = Some(p);
            }
            if self.record_events {
                self.events.extend_from_slice(&t.events);
            }
        }
        for (s, times) in self.stats.state_time.iter_mut().enumerate() {
            let base = self.state_base[s];
            for (state, time) in times.iter_mut().enumerate() {
                #[expect(clippy::cast_precision_loss, reason = "fish-step counts")]
                {
                    *time += steps[base + state] as f64 * f64::from(dt);
                }
            }
        }
        self.state_counts = steps;
        // The log reads fish by fish, each fish's own events in the order they happened.
        self.events.sort_by_key(event_fish);
        self.eaters.sort_unstable();
        // Eating: in fish order, first come first served, so the result is deterministic.
        self.dead.clear();
        for k in 0..self.eaters.len() {
            let (i, prey) = self.eaters[k];
            if !self.fish.alive(i as usize) || !self.fish.alive(prey as usize) {
                continue;
            }
            self.eat(i as usize, prey as usize);
            self.dead.push(prey);
        }
        if !self.pantry.is_empty() {
            self.feed(dt);
        }
        self.deliver_events();
        // Births: the fish left out of this step's index are the dead ones (or fish
        // added since), and those eaten just now.
        let indexed = self.grid.indexed();
        self.dead.extend(
            self.fish.fish[indexed..]
                .iter()
                .filter(|f| !f.alive)
                .map(|f| f.id),
        );
        self.dead.sort_unstable();
        for k in 0..self.dead.len() {
            let i = self.dead[k] as usize;
            let s = self.fish.species(i);
            if !self.respawn[s].enabled {
                continue;
            }
            let f = self.fish.get_mut_in_place(i);
            f.respawn_in -= dt;
            if f.respawn_in <= 0.0 {
                self.respawn_at(i);
            }
        }
    }

    /// Food eaten, in fish order, first come first served; then the food grows, sinks,
    /// goes stale and drops.
    fn feed(&mut self, dt: f32) {
        self.food_eaters.sort_unstable();
        for k in 0..self.food_eaters.len() {
            let (i, item) = self.food_eaters[k];
            let i = i as usize;
            if !self.fish.alive(i) {
                continue;
            }
            let Some(value) = self.pantry.eat(item as usize) else {
                continue;
            };
            if self.record_events {
                let at = self.pantry.items[item as usize].pos.to_array();
                #[expect(clippy::cast_possible_truncation, reason = "fish ids fit in u32")]
                self.events.push(Event::AteFood { fish: i as u32, at });
            }
            let plan = &self.plans[self.plan_index(i)];
            let f = self.fish.get_mut_in_place(i);
            for (stock, model) in f.motivation_stock.iter_mut().zip(&plan.motivations) {
                *stock = model.eaten(*stock, value);
            }
            f.inbox |= ATE;
            self.food_eaten += 1;
            self.stats.food[self.fish.species(i)] += 1;
        }
        #[expect(clippy::cast_possible_truncation, reason = "feeding times are f32")]
        let now = (self.time + f64::from(dt)) as f32;
        self.pantry.step(&self.tank, now, dt);
    }

    /// The events fish emitted this step, to every other fish within range that
    /// listens for them, for the next step. Each receiver's inbox is a set of bits, so
    /// the order of delivery cannot change a run.
    fn deliver_events(&mut self) {
        if self.emitters.is_empty() {
            return;
        }
        self.emitters.sort_unstable();
        for k in 0..self.emitters.len() {
            let (i, bits) = self.emitters[k];
            if self.record_events {
                self.events.push(Event::Emitted {
                    fish: i,
                    events: bits,
                });
            }
            let from = self.fish.get(i as usize);
            let (pos, species) = (from.pos, usize::from(from.species));
            for e in 0..self.plans[species].emits.len() {
                let (bit, range) = self.plans[species].emits[e];
                if bits & bit != 0 {
                    self.broadcast(i, pos, range, bit, None);
                }
            }
        }
    }

    /// Sets event `bit` in the inbox of every fish within `range` of `pos` (as the step's
    /// index has them) that listens for it, of species `only` when given; `emitter` is
    /// where it came from, for the log.
    fn broadcast(&mut self, emitter: u32, pos: Vec3, range: f32, bit: u32, only: Option<usize>) {
        let (grid, fish, plans) = (&self.grid, &mut self.fish, &self.plans);
        let (heard, step) = (&mut self.heard, self.steps);
        let mut log = self.record_events.then_some(&mut self.events);
        let ids = grid.ids();
        grid.for_each_in_range(pos, range, Vec3::X, |near| {
            let id = ids[near.slot] as usize;
            let species = fish.species(id);
            // Every other fish: an emitter does not hear its own call.
            if id != emitter as usize
                && plans[species].listens & bit != 0
                && only.is_none_or(|s| s == species)
            {
                let f = fish.get_mut_in_place(id);
                f.inbox |= bit;
                if let Some(log) = log.as_mut() {
                    #[expect(clippy::cast_possible_truncation, reason = "fish ids fit in u32")]
                    log.push(Event::Heard {
                        fish: id as u32,
                        emitter,
                        events: bit,
                    });
                }
                if plans[species].heeds & bit != 0 {
                    if heard.len() <= id {
                        heard.resize(id + 1, Heard::default());
                    }
                    heard[id].hear(pos, f.pos, bit, step);
                }
            }
        });
    }

    fn eat(&mut self, predator: usize, prey: usize) {
        let (prey_species, prey_plan) = (self.fish.species(prey), self.plan_index(prey));
        if self.plans[prey_species].listens & KIN_EATEN != 0 {
            let range = self.plans[prey_plan].species.file.perception.range;
            #[expect(clippy::cast_possible_truncation, reason = "fish ids fit in u32")]
            self.broadcast(
                prey as u32,
                self.fish.pos(prey),
                range,
                KIN_EATEN,
                Some(prey_species),
            );
        }
        let value = self.plans[prey_plan].species.file.body.food_value;
        let delay = self.respawn[prey_species].delay;
        {
            let p = self.fish.get_mut_in_place(prey);
            p.alive = false;
            p.respawn_in = delay;
        }
        self.fish.set_cell(prey, NOT_INDEXED);
        let (species, predator_plan) = (self.fish.species(predator), self.plan_index(predator));
        let f = self.fish.get_mut_in_place(predator);
        for (stock, model) in f
            .motivation_stock
            .iter_mut()
            .zip(&self.plans[predator_plan].motivations)
        {
            *stock = model.eaten(*stock, value);
        }
        f.target = NO_FISH;
        f.inbox |= ATE | CAUGHT;
        self.stats.kills[species] += 1;
        self.stats.eaten[prey_species] += 1;
        if self.record_events {
            #[expect(clippy::cast_possible_truncation, reason = "fish indices fit in u32")]
            self.events.push(Event::Ate {
                predator: predator as u32,
                prey: prey as u32,
            });
        }
    }

    fn respawn_at(&mut self, i: usize) {
        let mut rng = self.fish.get(i).rng.clone();
        let plan = &self.plans[self.plan_index(i)];
        let radius = plan.species.file.body.radius;
        let pos = self.random_spot(&mut rng, radius);
        let heading = random_direction(&mut rng);
        let cruise = plan.species.file.body.cruise_speed.max(0.1);
        #[expect(clippy::cast_possible_truncation, reason = "state counts are small")]
        let initial = plan.species.machine.initial as u16;
        let cell = self.grid.cell_of(pos);
        self.fish.set_cell(i, cell);
        let f = self.fish.get_mut_in_place(i);
        f.rng = rng;
        f.alive = true;
        f.pos = pos;
        f.vel = heading * cruise;
        f.up = Vec3::Y;
        f.state = initial;
        f.time_in_state = 0.0;
        f.clocks = [0.0; MAX_STATE_DEPTH - 1];
        f.history = [0; MAX_HISTORY_STATES];
        f.inbox = 0;
        f.bout = crate::body::gait::Bout::default();
        if let Some(h) = self.heard.get_mut(i) {
            *h = Heard::default();
        }
        f.target = NO_FISH;
        f.seen = 0;
        self.reset_motivations(i);
        if self.record_events {
            #[expect(clippy::cast_possible_truncation, reason = "fish indices fit in u32")]
            self.events.push(Event::Respawned { fish: i as u32 });
        }
    }
}
