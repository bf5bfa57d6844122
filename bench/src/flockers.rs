//! The agent-based-modelling peer: krABMaga (crates.io `krabmaga`, MIT), on Flockers, the
//! benchmark its authors and MASON's measure with. Each bird sees every bird within its
//! neighbourhood and steers by five terms (avoidance, cohesion, consistency with the
//! neighbours' headings, randomness and its own momentum), then jumps a fixed distance,
//! on a torus. Written on krABMaga's own API: a [`State`] holding a double-buffered
//! [`Field2D`], birds as [`Agent`]s on its [`Schedule`].
//!
//! Built with `--features krabmaga`, krABMaga's sequential engine runs the birds on one
//! thread; with `--features krabmaga-parallel`, its parallel schedule splits them over
//! `threads` (it steps each bird holding a lock on the whole state).

use std::any::Any;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::time::Instant;

use krabmaga::engine::agent::Agent;
use krabmaga::engine::fields::field::Field;
use krabmaga::engine::fields::field_2d::{
    Field2D, Location2D, toroidal_distance, toroidal_transform,
};
use krabmaga::engine::location::Real2D;
use krabmaga::engine::schedule::Schedule;
use krabmaga::engine::state::State;
use krabmaga::rand::Rng;

/// Flockers' parameters: the neighbourhood radius and the jump are the workload the
/// Shoal side matches; the weights are the model's defaults, all one.
#[derive(Debug, Clone, Copy)]
pub struct Params {
    /// How far a bird sees its neighbours.
    pub neighbourhood: f32,
    /// How far a bird moves each step.
    pub jump: f32,
    /// Area per bird: the square's side is `sqrt(birds * area)`.
    pub area_per_bird: f32,
}

/// One bird: where it is and the step it took last.
#[derive(Debug, Clone, Copy)]
struct Bird {
    id: u32,
    loc: Real2D,
    last: Real2D,
}

impl Hash for Bird {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.id.hash(state);
    }
}

impl PartialEq for Bird {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}

impl Eq for Bird {}

impl fmt::Display for Bird {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "bird {}", self.id)
    }
}

impl Location2D<Real2D> for Bird {
    fn get_location(self) -> Real2D {
        self.loc
    }
    fn set_location(&mut self, loc: Real2D) {
        self.loc = loc;
    }
}

/// The flock: the field the birds live in, and how many neighbours they saw.
struct Flock {
    field: Field2D<Bird>,
    side: f32,
    birds: u32,
    params: Params,
    /// Neighbours seen, summed over every bird's every step.
    seen: u64,
}

impl Flock {
    fn new(birds: u32, params: Params) -> Self {
        #[expect(clippy::cast_precision_loss, reason = "flock sizes")]
        let side = (birds as f32 * params.area_per_bird).sqrt();
        Self {
            // Cells as wide as the neighbourhood: the neighbour query then covers it all.
            field: Field2D::new(side, side, params.neighbourhood, true),
            side,
            birds,
            params,
            seen: 0,
        }
    }
}

impl State for Flock {
    fn init(&mut self, schedule: &mut Schedule) {
        let mut rng = krabmaga::rng();
        for id in 0..self.birds {
            let loc = Real2D {
                x: rng.random_range(0.0..self.side),
                y: rng.random_range(0.0..self.side),
            };
            let bird = Bird {
                id,
                loc,
                last: Real2D { x: 0.0, y: 0.0 },
            };
            self.field.set_object_location(bird, loc);
            schedule.schedule_repeating(Box::new(bird), 0.0, 0);
        }
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_state_mut(&mut self) -> &mut dyn State {
        self
    }
    fn as_state(&self) -> &dyn State {
        self
    }
    fn reset(&mut self) {
        *self = Self::new(self.birds, self.params);
    }
    fn update(&mut self, _step: u64) {
        self.field.lazy_update();
    }
}

impl Agent for Bird {
    fn step(&mut self, state: &mut dyn State) {
        let Some(flock) = state.as_any_mut().downcast_mut::<Flock>() else {
            return;
        };
        let (side, p) = (flock.side, flock.params);
        let near = flock
            .field
            .get_neighbors_within_distance(self.loc, p.neighbourhood);
        let (mut avoid, mut cohere, mut consist, mut count) = ([0.0_f32; 2], [0.0; 2], [0.0; 2], 0);
        for other in near.iter().filter(|b| b.id != self.id) {
            let dx = toroidal_distance(self.loc.x, other.loc.x, side);
            let dy = toroidal_distance(self.loc.y, other.loc.y, side);
            let square = dx * dx + dy * dy;
            let falloff = 1.0 / (square * square + 1.0);
            avoid = [avoid[0] + dx * falloff, avoid[1] + dy * falloff];
            cohere = [cohere[0] + dx, cohere[1] + dy];
            consist = [consist[0] + other.last.x, consist[1] + other.last.y];
            count += 1;
        }
        flock.seen += count;
        let mut d = [self.last.x, self.last.y];
        if count > 0 {
            #[expect(clippy::cast_precision_loss, reason = "neighbour counts")]
            let n = count as f32;
            for k in 0..2 {
                d[k] += 400.0 * avoid[k] / n - cohere[k] / n / 10.0 + consist[k] / n;
            }
        }
        let mut rng = krabmaga::rng();
        let jolt: [f32; 2] = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let jolt_len = jolt[0].hypot(jolt[1]).max(1e-6);
        for k in 0..2 {
            d[k] += 0.05 * jolt[k] / jolt_len;
        }
        let len = d[0].hypot(d[1]);
        if len > 0.0 {
            d = [d[0] / len * p.jump, d[1] / len * p.jump];
        }
        self.last = Real2D { x: d[0], y: d[1] };
        self.loc = Real2D {
            x: toroidal_transform(self.loc.x + d[0], side),
            y: toroidal_transform(self.loc.y + d[1], side),
        };
        flock.field.set_object_location(*self, self.loc);
    }
}

/// What one run of the flock measured.
#[derive(Debug, Clone, Copy)]
pub struct Run {
    /// Seconds per step: the median of the timed steps.
    pub seconds: f64,
    /// Neighbours a bird saw, on average over the timed steps.
    pub neighbours: f64,
}

/// Runs `birds` birds for `warm` untimed steps and then `steps` timed ones, on `threads`
/// threads where krABMaga's parallel schedule is built (one otherwise).
#[must_use]
pub fn run(birds: u32, params: Params, warm: u32, steps: u32, threads: usize) -> Run {
    let mut flock = Flock::new(birds, params);
    let mut schedule = schedule(threads);
    flock.init(&mut schedule);
    for _ in 0..warm {
        schedule.step(&mut flock);
    }
    flock.seen = 0;
    let times: Vec<f64> = (0..steps.max(1))
        .map(|_| {
            let start = Instant::now();
            schedule.step(&mut flock);
            start.elapsed().as_secs_f64()
        })
        .collect();
    #[expect(clippy::cast_precision_loss, reason = "reporting")]
    let neighbours = flock.seen as f64 / (f64::from(birds) * f64::from(steps.max(1)));
    Run {
        seconds: shoal_bench::median(times),
        neighbours,
    }
}

/// krABMaga's sequential schedule: one thread.
#[cfg(not(feature = "krabmaga-parallel"))]
fn schedule(_threads: usize) -> Schedule {
    Schedule::new()
}

/// krABMaga's parallel schedule on `threads` threads.
#[cfg(feature = "krabmaga-parallel")]
fn schedule(threads: usize) -> Schedule {
    Schedule::with_threads(threads)
}

/// Whether this build runs krABMaga on more than one thread.
pub const PARALLEL: bool = cfg!(feature = "krabmaga-parallel");
