//! One fish's sense-think-act pass: perceive → motivations → transitions → blended
//! steering → integrate. It reads only the index built at the start of the step (the
//! previous step's state) and writes only its own fish, so fish can be updated in any
//! order, on any number of threads, with the same result.

use glam::Vec3;
use shoal_schema::expr::GuardInputs;
use shoal_schema::species::Behaviour;

use super::fish::{Fish, Outcome};
use super::kinds::{Kinds, Seen};
use super::plan::{MAX_MOTIVATIONS, MotivationPlan, SpeciesPlan};
use super::{NO_FISH, Tank, random_direction};
use crate::body::lanes::{LANES, integrate_lanes};
use crate::body::steering::{self, Agent};
use crate::body::swim::advance_phase;
use crate::mind::machine::fire;
use crate::mind::motivation;
use crate::perception::grid::Grid;
use crate::perception::senses::{Neighbour, Observer, Senses};

/// What every fish's pass reads: the species, the tank and the index of the step.
pub(crate) struct Pass<'a> {
    pub plans: &'a [SpeciesPlan],
    pub kinds: &'a Kinds,
    pub grid: &'a Grid<Seen>,
    pub tank: &'a Tank,
    /// Per fish id: its slot in the index.
    pub slot_of: &'a [u32],
    pub dt: f32,
}

/// What the guards read of one fish.
struct Inputs<'a> {
    motivation: &'a [f32; MAX_MOTIVATIONS],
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

impl Pass<'_> {
    /// Perceives and thinks for the fish `u` (alive and indexed), leaving what it
    /// sensed in `senses` for [`Pass::steer`]; returns its speed and heading.
    pub fn sense(&self, u: &mut Fish, senses: &mut Senses) -> (f32, Vec3) {
        let species = usize::from(u.species);
        let plan = &self.plans[species];
        let (speed, heading) = speed_heading(u.vel);
        u.outcome = Outcome {
            from: u.state,
            ..Outcome::NONE
        };
        self.perceive(u.pos, species, plan, heading, u.target, senses);
        self.think(u, plan, senses, speed);
        (speed, heading)
    }

    /// The blended force of the fish's active state and its avoidance, from what it
    /// sensed, to be applied by [`Pass::act`]. Moving runs as a separate loop over a
    /// job's fish: the body's chain of square roots and divisions then overlaps from one
    /// fish to the next instead of stalling behind each fish's mispredicted branches.
    pub fn steer(&self, u: &mut Fish, senses: &Senses, (speed, heading): (f32, Vec3)) -> Vec3 {
        let plan = &self.plans[usize::from(u.species)];
        let body = &plan.species.file.body;
        let agent = Agent {
            pos: u.pos,
            vel: u.vel,
            speed,
            heading,
            max_speed: body.max_speed,
            cruise_speed: body.cruise_speed,
            max_force: body.max_force,
            gain: plan.steer_gain,
        };
        let mut force = Vec3::ZERO;
        let state = &plan.species.machine.states[usize::from(u.state)];
        for &(b, weight) in &state.behaviours {
            let bp = &plan.behaviours[b];
            force +=
                weight * self.behaviour_force(&agent, bp.slots, &bp.behaviour, senses, u, plan);
        }
        let range = plan.species.file.perception.range;
        let avoid = steering::avoid_tank(&agent, self.tank, body.radius, range, true, true, true)
            + steering::avoid_fish(&agent, senses.touching);
        force + plan.species.file.avoidance.weight * avoid
    }

    /// Moves the fish on by one step under the forces [`Pass::steer`] chose, eight at a
    /// time through the integrator: integrate, keep them in the water, advance their
    /// swim.
    pub fn act(&self, fish: &mut [Fish], forces: &[Vec3]) {
        for (group, forces) in fish.chunks_mut(LANES).zip(forces.chunks(LANES)) {
            // A short last group repeats its first fish in the spare lanes.
            let pick = |k: usize| k.min(group.len() - 1);
            let vel = std::array::from_fn(|k| group[pick(k)].vel);
            let up = std::array::from_fn(|k| group[pick(k)].up);
            let force = std::array::from_fn(|k| forces[pick(k).min(forces.len() - 1)]);
            let limits =
                std::array::from_fn(|k| self.plans[usize::from(group[pick(k)].species)].limits);
            let moved = integrate_lanes(&vel, &up, &force, &limits, self.dt);
            for (u, &moved) in group.iter_mut().zip(&moved) {
                self.settle(u, moved);
            }
        }
    }

    /// Takes the integrated velocity, up vector and speed of one fish and keeps it in the
    /// water, sliding along what it hit; advances its swim.
    fn settle(&self, u: &mut Fish, (mut vel, up, mut speed): (Vec3, Vec3, f32)) {
        let dt = self.dt;
        let plan = &self.plans[usize::from(u.species)];
        let body = &plan.species.file.body;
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
            speed = vel.length();
        }
        u.pos = pos;
        u.vel = vel;
        u.up = up;
        u.phase = advance_phase(u.phase, &plan.swim, speed, body.cruise_speed, dt);
    }

    /// Motivations, the state machine, the choice of prey and what the fish remembers
    /// of this step's view.
    fn think(&self, u: &mut Fish, plan: &SpeciesPlan, senses: &Senses, speed: f32) {
        let dt = self.dt;
        // This step's values, for the guards; the fish keeps its drives.
        let mut values = [0.0; MAX_MOTIVATIONS];
        for (m, mp) in plan.motivations.iter().enumerate() {
            match *mp {
                MotivationPlan::DecayTopup {
                    digest_rate,
                    appetite,
                } => {
                    u.drive[m] = motivation::digest(u.drive[m], digest_rate, dt);
                    values[m] = motivation::hunger(u.drive[m], appetite);
                }
                MotivationPlan::Proximity {
                    comfort_zone,
                    feeding_multiplier,
                    slots,
                } => {
                    let feared = senses.over(slots);
                    values[m] = motivation::fear(
                        comfort_zone,
                        feeding_multiplier,
                        feared.inv_d_calm,
                        feared.inv_d_hunting,
                    );
                    u.drive[m] = values[m];
                }
            }
        }

        // Behaviour selection.
        u.time_in_state += dt;
        let inputs = Inputs {
            motivation: &values,
            senses,
            time_in_state: u.time_in_state,
            speed,
        };
        let exits = &plan.exits[usize::from(u.state)];
        if let Some((to, t)) = fire(&plan.species.machine, &plan.guards, exits, &inputs) {
            #[expect(
                clippy::cast_possible_truncation,
                reason = "state and transition counts are small"
            )]
            {
                u.state = to as u16;
                u.outcome.transition = t as u16;
            }
            u.time_in_state = 0.0;
        }

        // Target choice: keep the current prey unless another is better by switch_ratio.
        u.target = if senses.best_prey == NO_FISH {
            NO_FISH
        } else {
            match senses.target_score {
                Some(current) if current <= senses.best_score * plan.switch_ratio => u.target,
                _ => senses.best_prey,
            }
        };
        u.crowd = plan.kin_slot.map_or(0, |k| {
            #[expect(clippy::cast_possible_truncation, reason = "saturated")]
            let n = senses.slots[k].count.min(u32::from(u16::MAX)) as u16;
            n
        });
        let seen = senses.seen_mask(plan.slot_bits.len());
        let kin = plan.kin_slot.map_or(0, |k| 1u8 << k);
        u.outcome.sighted = seen & !u.seen & !kin;
        u.seen = seen;
    }

    /// Gathers what the fish at `pos` can see into `senses`: range, field of view, its
    /// sensed tags.
    fn perceive(
        &self,
        pos: Vec3,
        species: usize,
        plan: &SpeciesPlan,
        heading: Vec3,
        target: u32,
        senses: &mut Senses,
    ) {
        let range = plan.species.file.perception.range;
        let bias = plan.straggler_bias;
        let (cos_fov, spacing, eats) = (plan.cos_half_fov, plan.spacing, plan.eats_slots);
        let masks = self.kinds.masks(species);
        let touches = self.kinds.touch(species);
        // Only its own slots: the others may hold what the last fish of another species saw,
        // but nothing of this fish reads them.
        senses.reset(plan.slot_bits.len());
        let (data, ids) = (self.grid.data(), self.grid.ids());
        let me = Observer {
            pos,
            spacing,
            nearest: plan.reads_nearest,
        };
        self.grid.for_each_in_range(pos, range, heading, |near| {
            // Not itself: the scan leaves out the fish at `pos`.
            let s = near.slot;
            let e = &data[s];
            let kind = usize::from(e.kind);
            let (mask, touch) = (masks[kind], touches[kind]);
            let (offset, d) = (near.offset, near.distance);
            if d < touch {
                // Felt, not seen (the lateral line): no field-of-view test.
                senses.touching -= offset * near.inv_distance * (1.0 - d / touch);
            }
            // Out of view, or of no interest. Fields of view are wide (a blind spot
            // behind), so the test goes the same way for most neighbours and predicts.
            if mask == 0 || near.ahead < cos_fov * d {
                return;
            }
            let n = Neighbour {
                index: ids[s],
                offset,
                distance: d,
                inv_distance: near.inv_distance,
                velocity: e.vel,
                hunting: Kinds::hunting(e.kind),
                crowd: e.crowd,
            };
            senses.see(&n, mask, &me);
            // The species' test first: the same for every neighbour, so it predicts.
            if mask & eats != 0 {
                senses.consider_prey(&n, bias, target);
            }
        });
    }

    /// Position and velocity of fish `id` at the start of the step, and its species, if
    /// it is in the index.
    fn other(&self, id: u32) -> Option<(Vec3, Vec3, usize)> {
        let slot = *self.slot_of.get(id as usize)? as usize;
        (slot < self.grid.indexed()).then(|| {
            let seen = &self.grid.data()[slot];
            (self.grid.pos(slot), seen.vel, usize::from(seen.kind / 2))
        })
    }

    fn behaviour_force(
        &self,
        agent: &Agent,
        slots: u8,
        behaviour: &Behaviour,
        senses: &Senses,
        u: &mut Fish,
        plan: &SpeciesPlan,
    ) -> Vec3 {
        let dt = self.dt;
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
                let mates = senses.over(slots);
                steering::school(
                    agent,
                    mates.count,
                    mates.sum_pos,
                    mates.sum_vel,
                    mates.crowding,
                    [s.separation, s.alignment, s.cohesion],
                )
            }
            Behaviour::Hunt(h) => {
                let Some((tp, tv, ts)) = self.other(u.target) else {
                    return Vec3::ZERO;
                };
                let reach = plan.species.file.body.radius + self.plans[ts].species.file.body.radius;
                if agent.pos.distance(tp) <= reach * 1.1 {
                    u.outcome.eat = u.target;
                }
                steering::pursue(agent, tp, tv, h.prediction)
            }
            Behaviour::Flee(_) => steering::flee(agent, senses.over(slots).away),
            Behaviour::Evade(e) => senses
                .nearest(slots)
                .and_then(|(_, j)| self.other(j))
                .map_or(Vec3::ZERO, |(p, v, _)| {
                    steering::evade(agent, p, v, e.prediction)
                }),
            Behaviour::Mob(m) => senses
                .nearest(slots)
                .and_then(|(_, j)| self.other(j))
                .map_or(Vec3::ZERO, |(p, _, _)| steering::mob(agent, p, m.distance)),
            Behaviour::Seek(s) => steering::seek(agent, Vec3::from(s.point)),
            Behaviour::Arrive(a) => steering::arrive(agent, Vec3::from(a.point), a.slowing_radius),
            Behaviour::Avoid(a) => {
                let range = plan.species.file.perception.range;
                let radius = plan.species.file.body.radius;
                let mut force = steering::avoid_tank(
                    agent,
                    self.tank,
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
}

/// Speed and unit heading of a velocity (+x when it has none).
fn speed_heading(vel: Vec3) -> (f32, Vec3) {
    let speed = vel.length();
    if speed > 1e-12 && speed.is_finite() {
        (speed, vel * (1.0 / speed))
    } else {
        (speed, Vec3::X)
    }
}

/// The scan payload of one fish.
pub(crate) fn seen(plans: &[SpeciesPlan], f: &Fish) -> Seen {
    Seen {
        vel: f.vel,
        kind: Kinds::of(plans, f.species, f.state),
        crowd: f.crowd,
    }
}
