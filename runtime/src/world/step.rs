//! One fixed step: perceive → motivations → transitions → blended steering → integrate,
//! for every fish in parallel from the previous step's state (so the result does not
//! depend on thread count or order), then eating and births in fish order.

use glam::Vec3;
use rand_xoshiro::Xoshiro128PlusPlus;
use rayon::prelude::*;
use shoal_schema::expr::GuardInputs;
use shoal_schema::species::Behaviour;

use rand_core::SeedableRng;

use super::kinds::{Kinds, Seen};
use super::plan::{MAX_MOTIVATIONS, MotivationPlan, SpeciesPlan};
use super::{Event, NO_FISH, World, random_direction};
use crate::body::locomotion::{Limits, integrate};
use crate::body::steering::{self, Agent};
use crate::body::swim::advance_phase;
use crate::mind::machine::next_state;
use crate::mind::motivation;
use crate::perception::grid::Entry;
use crate::perception::senses::{Neighbour, Senses};

/// One fish's next state, computed in parallel (in place, into a reused buffer) and
/// applied afterwards.
#[derive(Debug, Clone)]
pub(crate) struct Update {
    pos: Vec3,
    vel: Vec3,
    up: Vec3,
    wander: Vec3,
    state: u16,
    time_in_state: f32,
    /// Index of the transition that fired, or `u16::MAX`.
    transition: u16,
    target: u32,
    crowd: u16,
    seen: u8,
    phase: f32,
    /// The prey it caught this step, or `NO_FISH`.
    eat: u32,
    rng: Xoshiro128PlusPlus,
    motivation: [f32; MAX_MOTIVATIONS],
    food: [f32; MAX_MOTIVATIONS],
}

impl Default for Update {
    fn default() -> Self {
        Self {
            pos: Vec3::ZERO,
            vel: Vec3::ZERO,
            up: Vec3::Y,
            wander: Vec3::ZERO,
            state: 0,
            time_in_state: 0.0,
            transition: u16::MAX,
            target: NO_FISH,
            crowd: 0,
            seen: 0,
            phase: 0.0,
            eat: NO_FISH,
            rng: Xoshiro128PlusPlus::seed_from_u64(0),
            motivation: [0.0; MAX_MOTIVATIONS],
            food: [0.0; MAX_MOTIVATIONS],
        }
    }
}

/// Copies a few motivations element by element: a `memcpy` call costs more than the
/// copy for so few.
#[inline]
fn copy_small(dst: &mut [f32], src: &[f32]) {
    for (d, s) in dst.iter_mut().zip(src).take(MAX_MOTIVATIONS) {
        *d = *s;
    }
}

/// Fish per parallel job: enough to amortise scheduling, few enough to balance.
const CHUNK: usize = 256;

struct Inputs<'a> {
    motivation: &'a [f32],
    senses: &'a Senses,
    time_in_state: f32,
    speed: f32,
}

impl GuardInputs for Inputs<'_> {
    fn motivation(&self, index: usize) -> f32 {
        self.motivation[index]
    }
    fn visible(&self, slot: usize) -> f32 {
        #[expect(clippy::cast_precision_loss, reason = "neighbour counts are small")]
        let n = self.senses.slots[slot].count as f32;
        n
    }
    fn nearest(&self, slot: usize) -> f32 {
        self.senses.slots[slot].nearest
    }
    fn time_in_state(&self) -> f32 {
        self.time_in_state
    }
    fn speed(&self) -> f32 {
        self.speed
    }
}

impl World {
    /// Advances the world by one fixed step of `dt` seconds.
    pub fn step(&mut self, dt: f32) {
        self.events.clear();
        let dt = if dt.is_finite() {
            dt.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (plans, f) = (&self.plans, &self.fish);
        self.grid.rebuild(
            self.tank.min,
            self.tank.max,
            self.cell,
            &f.pos,
            &f.alive,
            |i| Seen {
                vel: f.vel[i],
                kind: Kinds::of(plans, f.species[i], f.state[i]),
                crowd: f.crowd[i],
            },
        );
        // Fish are updated in the grid's cell order, so that consecutive fish scan the
        // same cells while they are still in cache; each update lands in the same place
        // as its fish in the grid and is applied in fish order afterwards.
        let mut updates = std::mem::take(&mut self.updates);
        updates.resize_with(self.grid.entries().len(), Update::default);
        let world = &*self;
        // First scatter each fish's own state into cell order, reading the store in
        // order (cheaper than gathering from scattered fish), so the thinking pass reads
        // its input in order.
        for i in 0..self.fish.len() {
            if let Some(slot) = self.grid.slot(i) {
                let e = self.grid.entries()[slot];
                world.load(&e, &mut updates[slot]);
            }
        }
        updates
            .par_iter_mut()
            .zip(self.grid.entries().par_iter())
            .with_min_len(CHUNK)
            .for_each_init(Senses::default, |senses, (u, e)| {
                world.update(e, dt, u, senses);
            });
        self.apply(&updates, dt);
        self.updates = updates;
        self.time += f64::from(dt);
        self.steps += 1;
    }

    /// Copies fish `i`'s state into its update, ready to be changed.
    fn load(&self, e: &Entry<Seen>, u: &mut Update) {
        let f = &self.fish;
        let stride = f.stride;
        let i = e.index as usize;
        // Position, velocity and crowd come with the grid entry, in order.
        u.pos = e.pos;
        u.vel = e.data.vel;
        u.crowd = e.data.crowd;
        u.up = f.up[i];
        u.wander = f.wander[i];
        u.state = f.state[i];
        u.time_in_state = f.time_in_state[i];
        u.transition = u16::MAX;
        u.target = f.target[i];
        u.seen = f.seen[i];
        u.phase = f.phase[i];
        u.eat = NO_FISH;
        u.rng.clone_from(&f.rng[i]);
        copy_small(
            &mut u.motivation,
            &f.motivation[i * stride..(i + 1) * stride],
        );
        copy_small(&mut u.food, &f.food[i * stride..(i + 1) * stride]);
    }

    /// Perceives, thinks and acts for fish `i` (alive, its state loaded into `u`), reading
    /// only the previous step.
    #[expect(
        clippy::too_many_lines,
        reason = "one sense-think-act pass reads best in order"
    )]
    fn update(&self, e: &Entry<Seen>, dt: f32, u: &mut Update, senses: &mut Senses) {
        let i = e.index as usize;
        // The species comes with the grid entry (its kind), read in order.
        let species = usize::from(e.data.kind / 2);
        let plan = &self.plans[species];
        let body = &plan.species.file.body;
        let speed = u.vel.length();
        let heading = u.vel.try_normalize().unwrap_or(Vec3::X);

        self.perceive(i, u.pos, species, plan, heading, u.target, senses);
        let senses = &*senses;

        // Motivations.
        for (m, mp) in plan.motivations.iter().enumerate() {
            match *mp {
                MotivationPlan::DecayTopup {
                    digest_rate,
                    appetite,
                } => {
                    u.food[m] = motivation::digest(u.food[m], digest_rate, dt);
                    u.motivation[m] = motivation::hunger(u.food[m], appetite);
                }
                MotivationPlan::Proximity {
                    comfort_zone,
                    feeding_multiplier,
                    slots,
                } => {
                    let calm = senses.total(slots, |s| s.inv_d_calm);
                    let hunting = senses.total(slots, |s| s.inv_d_hunting);
                    u.motivation[m] =
                        motivation::fear(comfort_zone, feeding_multiplier, calm, hunting);
                }
            }
        }

        // Behaviour selection.
        u.time_in_state += dt;
        let inputs = Inputs {
            motivation: &u.motivation,
            senses,
            time_in_state: u.time_in_state,
            speed,
        };
        if let Some((to, t)) = next_state(&plan.species.machine, usize::from(u.state), &inputs) {
            #[expect(
                clippy::cast_possible_truncation,
                reason = "state and transition counts are small"
            )]
            {
                u.state = to as u16;
                u.transition = t as u16;
            }
            u.time_in_state = 0.0;
        }

        // Target choice: keep the current prey unless another is better by switch_ratio.
        u.target = if senses.best_prey == NO_FISH {
            NO_FISH
        } else {
            let switch = plan.switch_ratio;
            match senses.target_score {
                Some(current) if current <= senses.best_score * switch => u.target,
                _ => senses.best_prey,
            }
        };
        u.crowd = plan.kin_slot.map_or(0, |k| {
            #[expect(clippy::cast_possible_truncation, reason = "saturated")]
            let n = senses.slots[k].count.min(u32::from(u16::MAX)) as u16;
            n
        });
        u.seen = senses.seen_mask();

        // Steering.
        let agent = Agent {
            pos: u.pos,
            vel: u.vel,
            heading,
            max_speed: body.max_speed,
            cruise_speed: body.cruise_speed,
            max_force: body.max_force,
        };
        let mut force = Vec3::ZERO;
        let state = &plan.species.machine.states[usize::from(u.state)];
        for &(b, weight) in &state.behaviours {
            let bp = &plan.behaviours[b];
            force +=
                weight * self.behaviour_force(&agent, bp.slots, &bp.behaviour, senses, u, dt, plan);
        }
        let range = plan.species.file.perception.range;
        let avoid = steering::avoid_tank(&agent, &self.tank, body.radius, range, true, true, true)
            + steering::avoid_fish(&agent, senses.touching);
        force += plan.species.file.avoidance.weight * avoid;

        // Body.
        let limits = Limits {
            mass: body.mass,
            max_force: body.max_force,
            max_speed: body.max_speed,
            min_speed: body.min_speed,
            banking: body.banking,
        };
        let (mut vel, up) = integrate(u.vel, u.up, force, &limits, dt);
        let (pos, normal) = self.tank.constrain(u.pos + vel * dt, body.radius);
        if let Some(n) = normal {
            // Slide along what was hit instead of pushing into it.
            let into = vel.dot(n);
            if into < 0.0 {
                vel -= n * into;
            }
            if vel.length() < body.min_speed {
                vel = (vel + n * body.min_speed).normalize_or(n) * body.min_speed;
            }
        }
        u.pos = pos;
        u.vel = vel;
        u.up = up;
        u.phase = advance_phase(u.phase, &plan.swim, vel.length(), body.cruise_speed, dt);
    }

    /// Gathers what fish `i` can see into `senses`: range, field of view, its sensed tags.
    #[expect(
        clippy::too_many_arguments,
        reason = "the per-fish context of one scan"
    )]
    fn perceive(
        &self,
        i: usize,
        pos: Vec3,
        species: usize,
        plan: &SpeciesPlan,
        heading: Vec3,
        target: u32,
        senses: &mut Senses,
    ) {
        let range = plan.species.file.perception.range;
        let range2 = range * range;
        let bias = plan.straggler_bias;
        let (cos_fov, spacing, eats) = (plan.cos_half_fov, plan.spacing, plan.eats_slots);
        let masks = self.kinds.masks(species);
        let touches = self.kinds.touch(species);
        senses.reset(self.kinds.max_slots());
        #[expect(clippy::cast_possible_truncation, reason = "fish indices fit in u32")]
        let me = i as u32;
        self.grid.rows_near(pos, range, |row| {
            // Range test without branches, 32 entries at a time; then only the few in
            // range take the branchy path, in the same order.
            for block in row.chunks(32) {
                let mut near = 0_u32;
                for (k, e) in block.iter().enumerate() {
                    let d2 = (e.pos - pos).length_squared();
                    near |= u32::from(d2 <= range2 && d2 >= 1e-12) << k;
                }
                while near != 0 {
                    let e = &block[near.trailing_zeros() as usize];
                    near &= near - 1;
                    if e.index == me {
                        continue;
                    }
                    let offset = e.pos - pos;
                    let d2 = offset.length_squared();
                    let kind = usize::from(e.data.kind);
                    let mask = masks[kind];
                    let touch = touches[kind];
                    // Neither sensed nor near enough to feel: no square root needed. The
                    // margin keeps the exact `d < touch` test below for anything close.
                    if mask == 0 && d2 > touch * touch * 1.001 {
                        continue;
                    }
                    let d = d2.sqrt();
                    if d < touch {
                        // Felt, not seen (the lateral line): no field-of-view test.
                        senses.touching -= offset / d * (1.0 - d / touch);
                    }
                    if mask == 0 || offset.dot(heading) < cos_fov * d {
                        continue;
                    }
                    let n = Neighbour {
                        index: e.index,
                        offset,
                        distance: d,
                        velocity: e.data.vel,
                        hunting: Kinds::hunting(e.data.kind),
                        crowd: e.data.crowd,
                    };
                    senses.see(&n, mask, pos, spacing);
                    if mask & eats != 0 {
                        senses.consider_prey(&n, bias, target);
                    }
                }
            }
        });
    }

    #[expect(
        clippy::too_many_arguments,
        reason = "the per-fish context of one behaviour"
    )]
    fn behaviour_force(
        &self,
        agent: &Agent,
        slots: u8,
        behaviour: &Behaviour,
        senses: &Senses,
        u: &mut Update,
        dt: f32,
        plan: &SpeciesPlan,
    ) -> Vec3 {
        let f = &self.fish;
        match behaviour {
            Behaviour::Wander(w) => {
                let jolt = random_direction(&mut u.rng);
                steering::wander(
                    agent,
                    &mut u.wander,
                    jolt,
                    w.radius,
                    w.distance,
                    w.jitter,
                    dt,
                )
            }
            Behaviour::School(s) => {
                let count = senses.count(slots);
                steering::school(
                    agent,
                    count,
                    senses.total_vec(slots, |s| s.sum_pos),
                    senses.total_vec(slots, |s| s.sum_vel),
                    senses.total_vec(slots, |s| s.crowding),
                    [s.separation, s.alignment, s.cohesion],
                )
            }
            Behaviour::Hunt(h) => {
                if u.target == NO_FISH {
                    return Vec3::ZERO;
                }
                let t = u.target as usize;
                let (tp, tv) = (f.pos[t], f.vel[t]);
                let reach = plan.species.file.body.radius
                    + self.plans[usize::from(f.species[t])]
                        .species
                        .file
                        .body
                        .radius;
                if agent.pos.distance(tp) <= reach * 1.1 {
                    u.eat = u.target;
                }
                steering::pursue(agent, tp, tv, h.prediction)
            }
            Behaviour::Flee(_) => steering::flee(agent, senses.total_vec(slots, |s| s.away)),
            Behaviour::Evade(e) => senses.nearest(slots).map_or(Vec3::ZERO, |(_, j)| {
                steering::evade(agent, f.pos[j as usize], f.vel[j as usize], e.prediction)
            }),
            Behaviour::Mob(m) => senses.nearest(slots).map_or(Vec3::ZERO, |(_, j)| {
                steering::mob(agent, f.pos[j as usize], m.distance)
            }),
            Behaviour::Seek(s) => steering::seek(agent, Vec3::from(s.point)),
            Behaviour::Arrive(a) => steering::arrive(agent, Vec3::from(a.point), a.slowing_radius),
            Behaviour::Avoid(a) => {
                let range = plan.species.file.perception.range;
                let radius = plan.species.file.body.radius;
                let mut force = steering::avoid_tank(
                    agent,
                    &self.tank,
                    radius,
                    range,
                    a.obstacles,
                    a.walls,
                    a.terrain,
                );
                if a.fish {
                    force += steering::avoid_fish(agent, senses.touching);
                }
                force
            }
        }
    }

    /// Writes the updates back, logs events, resolves eating in fish order and respawns.
    fn apply(&mut self, updates: &[Update], dt: f32) {
        if self.record_events {
            self.log_events(updates);
        }
        // Totals and catches in cell order (the totals do not depend on the order).
        self.eaters.clear();
        for (u, e) in updates.iter().zip(self.grid.entries()) {
            let species = usize::from(e.data.kind / 2);
            if u.eat != NO_FISH {
                self.eaters.push((e.index, u.eat));
            }
            if u.transition != u16::MAX {
                self.stats.transitions[species] += 1;
            }
            self.stats.state_time[species][usize::from(u.state)] += f64::from(dt);
        }
        self.eaters.sort_unstable();
        self.write_back(updates);
        // Eating: in fish order, first come first served, so the result is deterministic.
        for k in 0..self.eaters.len() {
            let (i, prey) = self.eaters[k];
            let (i, prey) = (i as usize, prey as usize);
            if !self.fish.alive[i] || !self.fish.alive[prey] {
                continue;
            }
            self.eat(i, prey);
        }
        // Births.
        for i in 0..self.fish.len() {
            if self.fish.alive[i] {
                continue;
            }
            let s = usize::from(self.fish.species[i]);
            if !self.respawn[s].enabled {
                continue;
            }
            self.fish.respawn_in[i] -= dt;
            if self.fish.respawn_in[i] <= 0.0 {
                self.respawn_at(i);
            }
        }
    }

    /// Logs state changes and new sightings, in fish order, before the write-back.
    fn log_events(&mut self, updates: &[Update]) {
        let f = &self.fish;
        for i in 0..f.len() {
            if !f.alive[i] {
                continue;
            }
            let Some(slot) = self.grid.slot(i) else {
                continue;
            };
            let u = &updates[slot];
            #[expect(clippy::cast_possible_truncation, reason = "fish indices fit in u32")]
            let fish = i as u32;
            if u.transition != u16::MAX {
                self.events.push(Event::StateChanged {
                    fish,
                    from: f.state[i],
                    to: u.state,
                    transition: u.transition,
                });
            }
            let species = usize::from(f.species[i]);
            let new = u.seen & !f.seen[i];
            let kin = self.plans[species].kin_slot.map_or(0, |k| 1u8 << k);
            for slot in 0..8_u8 {
                if new & !kin & (1 << slot) != 0 {
                    self.events.push(Event::Sighted { fish, slot });
                }
            }
        }
    }

    /// Copies every living fish's update into the store, in parallel (each fish's own
    /// slots only).
    fn write_back(&mut self, updates: &[Update]) {
        let grid = &self.grid;
        let super::FishStore {
            alive,
            pos,
            vel,
            up,
            wander,
            state,
            time_in_state,
            target,
            crowd,
            seen,
            phase,
            rng,
            motivation,
            food,
            stride,
            ..
        } = &mut self.fish;
        let (alive, stride) = (&*alive, *stride);
        (
            pos.par_iter_mut(),
            vel.par_iter_mut(),
            up.par_iter_mut(),
            wander.par_iter_mut(),
            state.par_iter_mut(),
            time_in_state.par_iter_mut(),
            target.par_iter_mut(),
            crowd.par_iter_mut(),
            seen.par_iter_mut(),
            phase.par_iter_mut(),
            rng.par_iter_mut(),
            motivation
                .par_chunks_mut(stride)
                .zip(food.par_chunks_mut(stride)),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(CHUNK * 4)
            .for_each(|(i, fish)| {
                if !alive[i] {
                    return;
                }
                let Some(slot) = grid.slot(i) else {
                    return;
                };
                let u = &updates[slot];
                let (pos, vel, up, wander, state, time, target, crowd, seen, phase, rng, mf) = fish;
                *pos = u.pos;
                *vel = u.vel;
                *up = u.up;
                *wander = u.wander;
                *state = u.state;
                *time = u.time_in_state;
                *target = u.target;
                *crowd = u.crowd;
                *seen = u.seen;
                *phase = u.phase;
                rng.clone_from(&u.rng);
                copy_small(mf.0, &u.motivation[..stride]);
                copy_small(mf.1, &u.food[..stride]);
            });
    }

    fn eat(&mut self, predator: usize, prey: usize) {
        let f = &mut self.fish;
        let prey_species = usize::from(f.species[prey]);
        let value = self.plans[prey_species].species.file.body.food_value;
        f.alive[prey] = false;
        f.respawn_in[prey] = self.respawn[prey_species].delay;
        let species = usize::from(f.species[predator]);
        let base = predator * f.stride;
        for (m, mp) in self.plans[species].motivations.iter().enumerate() {
            if let MotivationPlan::DecayTopup { appetite, .. } = *mp {
                f.food[base + m] = motivation::eat(f.food[base + m], value, appetite);
                f.motivation[base + m] = motivation::hunger(f.food[base + m], appetite);
            }
        }
        f.target[predator] = NO_FISH;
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
        let s = usize::from(self.fish.species[i]);
        let mut rng = self.fish.rng[i].clone();
        let radius = self.plans[s].species.file.body.radius;
        let pos = self.random_spot(&mut rng, radius);
        let heading = random_direction(&mut rng);
        let f = &mut self.fish;
        f.rng[i] = rng;
        f.alive[i] = true;
        f.pos[i] = pos;
        f.vel[i] = heading * self.plans[s].species.file.body.cruise_speed.max(0.1);
        f.up[i] = Vec3::Y;
        #[expect(clippy::cast_possible_truncation, reason = "state counts are small")]
        {
            f.state[i] = self.plans[s].species.machine.initial as u16;
        }
        f.time_in_state[i] = 0.0;
        f.target[i] = NO_FISH;
        f.seen[i] = 0;
        self.reset_motivations(i);
        if self.record_events {
            #[expect(clippy::cast_possible_truncation, reason = "fish indices fit in u32")]
            self.events.push(Event::Respawned { fish: i as u32 });
        }
    }
}
