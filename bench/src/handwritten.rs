//! The interpretation-overhead baseline: the neon tetra and the bull shark written by hand
//! in Rust — their states, guards and behaviour blends hard-coded as `match`es and
//! constants — on the runtime's own building blocks (grid, steering primitives, point-mass
//! integrator, tank), processed the same way (cell order, in parallel, from the previous
//! step). What it leaves out is exactly what the data-driven runtime adds: compiled guard
//! programs, behaviour lists, tag slots and per-species plans.

use glam::Vec3;
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro128PlusPlus;
use rayon::prelude::*;
use shoal_runtime::Tank;
use shoal_runtime::body::lanes::{LANES, integrate_lanes};
use shoal_runtime::body::locomotion::{Limits, settle};
use shoal_runtime::body::steering::{self, Agent, PERSONAL_SPACE, Surfaces};
use shoal_runtime::body::swim::advance_phase;
use shoal_runtime::perception::cos_half_fov;
use shoal_runtime::perception::grid::{Grid, Key, NOT_INDEXED, Near};
use shoal_runtime::perception::prey::score_prey;
use shoal_runtime::perception::senses::crowding_weight;
use shoal_runtime::random::{random_direction as direction, unit};
use shoal_schema::species::Body;
use shoal_schema::{Scene, Species, SwimParams};

const NONE: u32 = u32::MAX;

/// Tetra states and shark states share the numbers 0..3.
const WANDER: u8 = 0;
const SCHOOL: u8 = 1;
const FLEE: u8 = 2;
const HUNT: u8 = 1;

/// One species' numbers, copied from its file once.
#[derive(Debug, Clone)]
struct Kind {
    limits: Limits,
    gain: f32,
    cruise: f32,
    radius: f32,
    range: f32,
    cos_fov: f32,
    swim: SwimParams,
    food_value: f32,
    body: Body,
}

impl Kind {
    fn new(s: &Species) -> Self {
        let b = &s.file.body;
        Self {
            limits: Limits::of(b),
            gain: Agent::steer_gain(b.max_force, b.max_speed),
            cruise: b.cruise_speed,
            radius: b.radius,
            range: s.file.perception.range,
            cos_fov: cos_half_fov(s.file.perception.fov),
            swim: s.swim,
            food_value: b.food_value,
            body: b.clone(),
        }
    }
}

/// A fish, all of it in one place.
#[derive(Debug, Clone)]
struct Fish {
    id: u32,
    pos: Vec3,
    vel: Vec3,
    up: Vec3,
    wander: Vec3,
    shark: bool,
    alive: bool,
    state: u8,
    crowd: u16,
    time_in_state: f32,
    /// Fear for a tetra, food for a shark.
    drive: f32,
    target: u32,
    phase: f32,
    respawn_in: f32,
    eat: u32,
    rng: Xoshiro128PlusPlus,
}

/// What a neighbour scan needs, stored in the grid.
#[derive(Debug, Clone, Copy, Default)]
struct Seen {
    vel: Vec3,
    shark: bool,
    hunting: bool,
    crowd: u16,
}

/// The hand-written world.
pub struct HandWorld {
    tank: Tank,
    tetra: Kind,
    shark: Kind,
    cell: f32,
    /// In cell order after each sort.
    fish: Vec<Fish>,
    spare: Vec<Fish>,
    slot_of: Vec<u32>,
    /// Per fish in `fish`: its cell, found when the last step moved it.
    cells: Vec<u32>,
    next_cells: Vec<u32>,
    grid: Grid<Seen>,
    eats: Vec<(u32, u32)>,
    dead: Vec<usize>,
}

impl HandWorld {
    /// The tetras and sharks of `scene` (population 0 and 1), spawned at random.
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let tank = Tank::from_scene(&scene.file);
        let (tetra, shark) = (Kind::new(&scene.species[0]), Kind::new(&scene.species[1]));
        let mut w = Self {
            cell: tetra.range.min(shark.range) * 1.5,
            tank,
            tetra,
            shark,
            fish: Vec::new(),
            spare: Vec::new(),
            slot_of: Vec::new(),
            cells: Vec::new(),
            next_cells: Vec::new(),
            grid: Grid::default(),
            eats: Vec::new(),
            dead: Vec::new(),
        };
        for (s, p) in scene.file.population.iter().take(2).enumerate() {
            for _ in 0..p.count {
                let mut rng = Xoshiro128PlusPlus::seed_from_u64(w.fish.len() as u64 * 7919 + 1);
                let k = if s == 1 { &w.shark } else { &w.tetra };
                let pos = w.spot(&mut rng, k.radius);
                let vel = direction(&mut rng) * k.cruise;
                let id = u32::try_from(w.fish.len()).unwrap_or(u32::MAX);
                w.slot_of.push(id);
                w.fish.push(Fish {
                    id,
                    pos,
                    vel,
                    up: Vec3::Y,
                    wander: vel.normalize_or(Vec3::X),
                    shark: s == 1,
                    alive: true,
                    state: WANDER,
                    crowd: 0,
                    time_in_state: 0.0,
                    drive: if s == 1 { 0.5 } else { 0.0 },
                    target: NONE,
                    phase: 0.0,
                    respawn_in: 0.0,
                    eat: NONE,
                    rng,
                });
            }
        }
        w
    }

    fn spot(&self, rng: &mut Xoshiro128PlusPlus, radius: f32) -> Vec3 {
        let u = Vec3::new(unit(rng), unit(rng), unit(rng));
        self.tank
            .constrain(
                self.tank.min + (self.tank.max - self.tank.min) * u,
                radius * 2.0,
            )
            .0
    }

    /// Number of fish.
    #[must_use]
    pub fn len(&self) -> usize {
        self.fish.len()
    }

    /// One step of `dt` seconds, run inside the thread pool as the runtime's is.
    pub fn step(&mut self, dt: f32) {
        rayon::scope(|_| self.step_in_pool(dt));
    }

    fn step_in_pool(&mut self, dt: f32) {
        let n = self.fish.len();
        let grid = &mut self.grid;
        grid.set_bounds(self.tank.min, self.tank.max, self.cell);
        if self.cells.len() != n {
            self.cells = self
                .fish
                .iter()
                .map(|f| {
                    if f.alive {
                        grid.cell_of(f.pos)
                    } else {
                        NOT_INDEXED
                    }
                })
                .collect();
        }
        grid.sort(&self.cells);
        grid.fill(
            &self.fish,
            |f| Key {
                id: f.id,
                pos: f.pos,
            },
            |f| Seen {
                vel: f.vel,
                shark: f.shark,
                hunting: f.shark && f.state == HUNT,
                crowd: f.crowd,
            },
        );
        grid.place_ids(&mut self.slot_of);
        let indexed = grid.indexed();
        let me = Thinker {
            tank: &self.tank,
            tetra: &self.tetra,
            shark: &self.shark,
            grid: &self.grid,
            slot_of: &self.slot_of,
        };
        let (old, src, grid) = (&self.fish, self.grid.old_index(), &self.grid);
        if self.spare.len() != n {
            self.spare.clone_from(old);
        }
        self.next_cells.resize(n, NOT_INDEXED);
        self.spare[..indexed]
            .par_chunks_mut(256)
            .zip(self.next_cells[..indexed].par_chunks_mut(256))
            .enumerate()
            .for_each(|(job, (chunk, cells))| {
                let mut forces = [Vec3::ZERO; 256];
                for (k, (f, force)) in chunk.iter_mut().zip(&mut forces).enumerate() {
                    let slot = job * 256 + k;
                    f.clone_from(&old[src[slot] as usize]);
                    *force = me.think(f, dt);
                }
                me.act(chunk, &forces[..chunk.len()], dt);
                for (f, c) in chunk.iter_mut().zip(cells) {
                    *c = grid.cell_of(f.pos);
                }
            });
        for slot in indexed..n {
            self.spare[slot].clone_from(&old[src[slot] as usize]);
            self.next_cells[slot] = NOT_INDEXED;
        }
        std::mem::swap(&mut self.fish, &mut self.spare);
        std::mem::swap(&mut self.cells, &mut self.next_cells);
        self.settle(indexed, dt);
    }

    /// Eating in predator order, then births.
    fn settle(&mut self, indexed: usize, dt: f32) {
        let n = self.fish.len();
        self.eats.clear();
        self.eats.extend(
            self.fish[..indexed]
                .iter()
                .filter(|f| f.eat != NONE)
                .map(|f| (f.id, f.eat)),
        );
        self.eats.sort_unstable();
        self.dead.clear();
        for k in 0..self.eats.len() {
            let (a, b) = (self.eats[k].0 as usize, self.eats[k].1 as usize);
            let (a, b) = (self.slot_of[a] as usize, self.slot_of[b] as usize);
            if self.fish[a].alive && self.fish[b].alive {
                let value = if self.fish[b].shark {
                    self.shark.food_value
                } else {
                    self.tetra.food_value
                };
                self.fish[b].alive = false;
                self.fish[b].respawn_in = 8.0;
                self.cells[b] = NOT_INDEXED;
                self.dead.push(b);
                self.fish[a].drive = (self.fish[a].drive + value).min(1.0);
                self.fish[a].target = NONE;
            }
        }
        // Births: the fish left out of this step's index, and those eaten just now.
        self.dead.extend(indexed..n);
        for k in 0..self.dead.len() {
            let i = self.dead[k];
            if !self.fish[i].alive && !self.fish[i].shark {
                self.fish[i].respawn_in -= dt;
                if self.fish[i].respawn_in <= 0.0 {
                    let mut rng = self.fish[i].rng.clone();
                    let pos = self.spot(&mut rng, self.tetra.radius);
                    let f = &mut self.fish[i];
                    f.pos = pos;
                    f.vel = direction(&mut rng) * self.tetra.cruise;
                    (f.rng, f.alive, f.state, f.time_in_state) = (rng, true, WANDER, 0.0);
                    (f.drive, f.target, f.up) = (0.0, NONE, Vec3::Y);
                    self.cells[i] = self.grid.cell_of(pos);
                }
            }
        }
    }
}

/// What every fish's pass reads: the index of the step and the two species.
struct Thinker<'a> {
    tank: &'a Tank,
    tetra: &'a Kind,
    shark: &'a Kind,
    grid: &'a Grid<Seen>,
    slot_of: &'a [u32],
}

impl Thinker<'_> {
    /// The force on fish `f` this step, from the step's index (the previous step) only.
    fn think(&self, f: &mut Fish, dt: f32) -> Vec3 {
        let pos = f.pos;
        f.eat = NONE;
        let k = if f.shark { &self.shark } else { &self.tetra };
        let speed = f.vel.length();
        let heading = if speed > 1e-12 && speed.is_finite() {
            f.vel * (1.0 / speed)
        } else {
            Vec3::X
        };
        let agent = Agent {
            pos,
            vel: f.vel,
            speed,
            heading,
            max_speed: k.limits.max_speed,
            cruise_speed: k.cruise,
            max_force: k.limits.max_force,
            gain: k.gain,
        };
        f.time_in_state += dt;
        let mut force = Vec3::ZERO;
        let mut touching = Vec3::ZERO;
        if f.shark {
            force += self.shark_mind(f, &agent, &mut touching, dt);
        } else {
            force += self.tetra_mind(f, &agent, &mut touching, dt);
        }
        let avoid = steering::avoid_tank(&agent, self.tank, k.radius, k.range, Surfaces::ALL)
            + steering::avoid_fish(&agent, touching);
        force + 3.0 * avoid
    }

    /// Moves the fish on under their forces, eight at a time through the integrator.
    fn act(&self, fish: &mut [Fish], forces: &[Vec3], dt: f32) {
        for (group, forces) in fish.chunks_mut(LANES).zip(forces.chunks(LANES)) {
            let pick = |k: usize| k.min(group.len() - 1);
            let kind = |f: &Fish| if f.shark { &self.shark } else { &self.tetra };
            let vel = std::array::from_fn(|k| group[pick(k)].vel);
            let up = std::array::from_fn(|k| group[pick(k)].up);
            let force = std::array::from_fn(|k| forces[pick(k)]);
            let limits = std::array::from_fn(|k| kind(&group[pick(k)]).limits);
            let moved = integrate_lanes(&vel, &up, &force, &limits, dt);
            for (f, &moved) in group.iter_mut().zip(&moved) {
                self.settle(f, kind(f), moved, dt);
            }
        }
    }

    /// Keeps one fish in the water and advances its swim.
    fn settle(&self, f: &mut Fish, k: &Kind, moved: (Vec3, Vec3, f32), dt: f32) {
        let (pos, vel, up, speed) = settle(self.tank, &k.body, f.pos, moved, dt);
        (f.pos, f.vel, f.up) = (pos, vel, up);
        f.phase = advance_phase(f.phase, &k.swim, speed, k.cruise, dt);
    }

    /// The lateral line: a push away from a neighbour about to touch, seen or not.
    fn feel(&self, kind: &Kind, shark: bool, near: &Near, touching: &mut Vec3) {
        let other = if shark {
            self.shark.radius
        } else {
            self.tetra.radius
        };
        let touch = kind.radius + other + PERSONAL_SPACE;
        let d = near.distance;
        if d < touch {
            *touching -= near.offset * near.inv_distance * (1.0 - d / touch);
        }
    }

    fn set_state(f: &mut Fish, state: u8) {
        f.state = state;
        f.time_in_state = 0.0;
    }

    /// Fear, wander ⇄ school, any → flee; cruise, school, escape + huddle.
    fn tetra_mind(&self, me: &mut Fish, agent: &Agent, touching: &mut Vec3, dt: f32) -> Vec3 {
        let (kind, pos) = (&self.tetra, agent.pos);
        let (mut mates, mut sum_pos, mut sum_vel, mut crowding) =
            (0_u32, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
        let (mut calm, mut hunting, mut away) = (0.0_f32, 0.0_f32, Vec3::ZERO);
        // Crowding at the state's own spacing: the huddle's in flight, the school's else.
        let spacing = if me.state == FLEE { 0.35 } else { 0.6 };
        let data = self.grid.payloads();
        self.grid
            .for_each_in_range(pos, kind.range, agent.heading, |near| {
                let (s, offset, d) = (near.slot, near.offset, near.distance);
                let e = &data[s];
                self.feel(kind, e.shark, near, touching);
                if near.ahead < kind.cos_fov * d {
                    return;
                }
                let push = -offset * (near.inv_distance * near.inv_distance);
                if e.shark {
                    away += push;
                    if e.hunting {
                        hunting += near.inv_distance;
                    } else {
                        calm += near.inv_distance;
                    }
                } else {
                    mates += 1;
                    sum_pos += pos + offset;
                    sum_vel += e.vel;
                    crowding += push * crowding_weight(d, spacing);
                }
            });
        me.drive = (calm + 2.5 * hunting).min(1.0);
        me.crowd = u16::try_from(mates).unwrap_or(u16::MAX);
        let next = match me.state {
            s if s != FLEE && me.drive > 0.4 => FLEE,
            FLEE if me.drive < 0.1 && mates > 0 => SCHOOL,
            FLEE if me.drive < 0.1 => WANDER,
            WANDER if mates > 0 => SCHOOL,
            SCHOOL if mates == 0 && me.time_in_state > 2.0 => WANDER,
            s => s,
        };
        if next != me.state {
            Self::set_state(me, next);
        }
        let school = |w: [f32; 3]| {
            steering::school(agent, mates, (sum_pos, sum_vel), (crowding, spacing), w)
        };
        match me.state {
            WANDER => Self::cruise(me, agent, 1.0, 2.0, 0.6, dt),
            SCHOOL => school([1.2, 3.0, 2.0]) + 0.15 * Self::cruise(me, agent, 1.0, 2.0, 0.6, dt),
            _ => 2.0 * steering::flee(agent, away) + 0.8 * school([0.8, 2.0, 2.0]),
        }
    }

    /// Hunger, wander ⇄ hunt; cruise, chase the best prey and eat it.
    fn shark_mind(&self, me: &mut Fish, agent: &Agent, touching: &mut Vec3, dt: f32) -> Vec3 {
        let (kind, pos) = (&self.shark, agent.pos);
        let (mut prey, mut best, mut best_score, mut target_score) =
            (0_u32, NONE, f32::INFINITY, None);
        let (data, ids) = (self.grid.payloads(), self.grid.ids());
        self.grid
            .for_each_in_range(pos, kind.range, agent.heading, |near| {
                let (s, d) = (near.slot, near.distance);
                let e = &data[s];
                self.feel(kind, e.shark, near, touching);
                if e.shark || near.ahead < kind.cos_fov * d {
                    return;
                }
                prey += 1;
                let score = score_prey(d, e.crowd, 0.8);
                if score < best_score {
                    (best_score, best) = (score, ids[s]);
                }
                if ids[s] == me.target {
                    target_score = Some(score);
                }
            });
        me.drive = (me.drive - 0.03 * dt * me.drive).max(0.0);
        let hunger = (1.0 - me.drive).clamp(0.0, 1.0);
        let next = match me.state {
            HUNT if hunger < 0.05 => WANDER,
            HUNT if prey == 0 && me.time_in_state > 4.0 => WANDER,
            WANDER if hunger > 0.6 && prey > 0 => HUNT,
            s => s,
        };
        if next != me.state {
            Self::set_state(me, next);
        }
        me.target = match target_score {
            _ if best == NONE => NONE,
            Some(current) if current <= best_score * 1.5 => me.target,
            _ => best,
        };
        if me.state == WANDER {
            return Self::cruise(me, agent, 1.5, 4.0, 0.4, dt);
        }
        let mut force = 0.1 * Self::cruise(me, agent, 1.5, 4.0, 0.4, dt);
        if me.target != NONE {
            let t = self.slot_of[me.target as usize] as usize;
            let (tp, tv) = (self.grid.pos(t), self.grid.payloads()[t].vel);
            if pos.distance(tp) <= (kind.radius + self.tetra.radius) * 1.1 {
                me.eat = me.target;
            }
            force += steering::pursue(agent, tp, tv, 0.3);
        }
        force
    }

    fn cruise(f: &mut Fish, a: &Agent, radius: f32, distance: f32, jitter: f32, dt: f32) -> Vec3 {
        let jolt = direction(&mut f.rng);
        steering::wander(a, &mut f.wander, jolt, radius, distance, jitter, dt)
    }
}
