//! The per-fish pass of a step: for each fish, perceive → motivations → transitions →
//! target → blended steering, then, eight fish at a time, integrate. It reads only the index built at the start of the step (the
//! previous step's state) and writes only its own fish, so fish can be updated in any
//! order, on any number of threads, with the same result.

use glam::Vec3;
use shoal_schema::expr::GuardInputs;

use super::NO_FISH;
use super::fish::{Fish, Outcome};
use super::kinds::Kinds;
use super::plan::SpeciesPlan;
use crate::body::lanes::{LANES, integrate_lanes};
use crate::body::locomotion::{limit_turn, settle};
use crate::body::steering::{self, Agent, Context, Surfaces};
use crate::body::swim::advance_phase;
use crate::mind::machine::fire;
use crate::mind::motivation::{MAX_MOTIVATIONS, Motive};
use crate::perception::senses::{Neighbour, Observer, Senses};
use crate::perception::zones::ZoneSense;
use crate::perception::{Appearance, Index};
use crate::tank::Tank;

/// What every fish's pass reads: the species, the tank and the index of the step.
pub(crate) struct Pass<'a> {
    pub plans: &'a [SpeciesPlan],
    pub kinds: &'a Kinds,
    /// The step's index: every fish as it was at the start of the step.
    pub index: Index<'a>,
    pub tank: &'a Tank,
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
        let file = &plan.species.file;
        let (radius, range) = (body.radius, file.perception.range);
        let mut ctx = Context {
            agent: &agent,
            senses,
            index: self.index,
            tank: self.tank,
            radius,
            range,
            target: u.target,
            wander: &mut u.wander,
            rng: &mut u.rng,
            dt: self.dt,
        };
        let mut force = Vec3::ZERO;
        let state = usize::from(u.state);
        for &(b, weight) in &plan.species.machine.states[state].behaviours {
            let bp = &plan.behaviours[b];
            force += weight * steering::force(&bp.behaviour, &mut ctx, bp.slots);
        }
        if plan.hunting_states[state] {
            u.outcome.eat = self.caught(u, plan);
        }
        let avoid = steering::avoid_tank(&agent, self.tank, radius, range, Surfaces::ALL)
            + steering::avoid_fish(&agent, senses.touching);
        force + file.avoidance.weight * avoid
    }

    /// The target, if a hunting fish has reached it this step (or [`NO_FISH`]).
    fn caught(&self, u: &Fish, plan: &SpeciesPlan) -> u32 {
        let Some((tp, _, ts)) = self.index.fish(u.target) else {
            return NO_FISH;
        };
        let reach = plan.species.file.body.radius + self.plans[ts].species.file.body.radius;
        if u.pos.distance(tp) <= reach * 1.1 {
            u.target
        } else {
            NO_FISH
        }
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
                let plan = &self.plans[usize::from(u.species)];
                let body = &plan.species.file.body;
                let moved = match body.max_turn_rate {
                    None => moved,
                    Some(rate) => turn_limited(u.vel, moved, rate, self.dt),
                };
                let (pos, vel, up, speed) = settle(self.tank, body, u.pos, moved, self.dt);
                (u.pos, u.vel, u.up) = (pos, vel, up);
                u.phase = advance_phase(u.phase, &plan.swim, speed, body.cruise_speed, self.dt);
            }
        }
    }

    /// Motivations, the state machine, the choice of prey and what the fish remembers
    /// of this step's view.
    fn think(&self, u: &mut Fish, plan: &SpeciesPlan, senses: &Senses, speed: f32) {
        let dt = self.dt;
        // This step's values, for the guards; the fish keeps its drives.
        let mut values = [0.0; MAX_MOTIVATIONS];
        for ((value, stock), model) in values
            .iter_mut()
            .zip(&mut u.motivation_stock)
            .zip(&plan.motivations)
        {
            *value = model.step(stock, senses, dt);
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
        // Only its own slots: the others may hold what the last fish of another species saw,
        // but nothing of this fish reads them.
        senses.reset(plan.slot_bits.len());
        let at = (pos, species, heading, target);
        // Two scans, so a species without the zone model pays nothing for it per neighbour.
        match plan.zones {
            None => self.scan(at, plan, senses, |_, _, _| {}),
            Some((zones, zone_slots)) => {
                senses.zones = ZoneSense::EMPTY;
                self.scan(at, plan, senses, move |senses, n, mask| {
                    if mask & zone_slots != 0 {
                        senses.zones.add(n, &zones);
                    }
                });
            }
        }
    }

    /// The neighbour scan of one fish at `(pos, species, heading, target)`: what it feels
    /// and sees into `senses`, and each neighbour in view, with the slots it fills, to
    /// `also`.
    fn scan(
        &self,
        (pos, species, heading, target): (Vec3, usize, Vec3, u32),
        plan: &SpeciesPlan,
        senses: &mut Senses,
        mut also: impl FnMut(&mut Senses, &Neighbour, u8),
    ) {
        let range = plan.species.file.perception.range;
        let bias = plan.straggler_bias;
        let (cos_fov, spacing, eats) = (plan.cos_half_fov, plan.spacing, plan.eats_slots);
        let masks = self.kinds.masks(species);
        let touches = self.kinds.touch(species);
        let grid = self.index.grid;
        let (data, ids) = (grid.payloads(), grid.ids());
        let me = Observer {
            pos,
            spacing,
            nearest: plan.reads_nearest,
        };
        grid.for_each_in_range(pos, range, heading, |near| {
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
                hunting: Appearance::hunting(e.kind),
                crowd: e.crowd,
            };
            senses.see(&n, mask, &me);
            also(senses, &n, mask);
            // The species' test first: the same for every neighbour, so it predicts.
            if mask & eats != 0 {
                senses.consider_prey(&n, bias, target);
            }
        });
    }
}

/// An integrated `(velocity, up, speed)` with its turn limited to `rate` degrees per
/// second (out of line: only bodies with a `max_turn_rate` come here).
#[inline(never)]
fn turn_limited(previous: Vec3, moved: (Vec3, Vec3, f32), rate: f32, dt: f32) -> (Vec3, Vec3, f32) {
    let vel = limit_turn(previous, moved.0, rate.to_radians() * dt);
    (vel, moved.1, vel.length())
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

/// What the others see of one fish this step.
pub(crate) fn appearance(plans: &[SpeciesPlan], f: &Fish) -> Appearance {
    Appearance {
        vel: f.vel,
        kind: Kinds::of(plans, f.species, f.state),
        crowd: f.crowd,
    }
}
