//! The per-fish pass of a step: for each fish, perceive → motivations → transitions →
//! target → blended steering, then, eight fish at a time, integrate. It reads only the index built at the start of the step (the
//! previous step's state) and writes only its own fish, so fish can be updated in any
//! order, on any number of threads, with the same result.

use glam::Vec3;
use shoal_schema::expr::GuardInputs;

use shoal_schema::CompiledAction;
use shoal_schema::species::MAX_STATE_DEPTH;

use super::NO_FISH;
use super::fish::{Fish, Heard, Outcome};
use super::food::{FOOD_RADIUS, FoodItem};
use super::kinds::{KindView, Kinds};
use super::plan::{HIT_OBSTACLE, LOST_TARGET, NO_STATE, SpeciesPlan, in_chain, time_in_chain};
use super::probe::Probe;
use crate::body::gait::Swimmer;
use crate::body::lanes::{LANES, integrate_lanes};
use crate::body::locomotion::{at_cruise, limit_turn, settle_touching};
use crate::body::steering::{self, Agent, Context, PERSONAL_SPACE, Surfaces};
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
    /// The food items, as at the start of the step.
    pub food: &'a [FoodItem],
    pub dt: f32,
    /// The fish whose guard inputs to record, or [`NO_FISH`].
    pub probe: u32,
    /// The step being taken (the world's step count after it).
    pub step: u64,
    /// Where each fish (by id) last heard the events it heeds from.
    pub heard: &'a [Heard],
    /// Per fish id, the plan of a fish drawn as an individual (see `World`).
    pub individual: &'a [u32],
}

/// What the guards read of one fish: references to what it is and sensed, so that
/// gathering them costs a few stores a fish, and the rare reads (its state's ancestors,
/// its size, where it heard an event) are worked out only by a guard that asks.
struct Inputs<'a> {
    motivation: &'a [f32; MAX_MOTIVATIONS],
    senses: &'a Senses,
    fish: &'a Fish,
    plan: &'a SpeciesPlan,
    speed: f32,
    /// Where each fish (by id) last heard the events it heeds from.
    heard: &'a [Heard],
}

impl Inputs<'_> {
    /// Its state and that state's ancestors.
    fn chain(&self) -> [u16; MAX_STATE_DEPTH] {
        self.plan.chains[usize::from(self.fish.state)]
    }
}

/// Guard inputs for motivation models that read none (every model but `level`).
struct NoInputs;

impl GuardInputs for NoInputs {
    fn motivation(&self, _: usize) -> f32 {
        0.0
    }
    fn visible(&self, _: usize) -> f32 {
        0.0
    }
    fn nearest(&self, _: usize) -> f32 {
        f32::INFINITY
    }
    fn time_in_state(&self) -> f32 {
        0.0
    }
    fn speed(&self) -> f32 {
        0.0
    }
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
        self.fish.time_in_state
    }
    fn speed(&self) -> f32 {
        self.speed
    }
    fn size(&self) -> f32 {
        2.0 * self.plan.species.file.body.radius
    }
    // The state questions and `heard` are rare in guards: out of line, so the common
    // reads (a motivation, a count) stay small enough to inline into every comparison.
    #[inline(never)]
    fn in_state(&self, state: usize) -> bool {
        in_chain(self.chain(), state)
    }
    #[inline(never)]
    fn time_in(&self, state: usize) -> f32 {
        time_in_chain(
            self.chain(),
            self.fish.clocks,
            self.fish.time_in_state,
            state,
        )
    }
    #[inline(never)]
    fn heard(&self, event: usize) -> f32 {
        match heard_by(self.heard, self.fish.id, self.plan) {
            Some(h) if h.events & self.plan.event_bits[event] != 0 => {
                self.fish.pos.distance(h.from)
            }
            _ => f32::INFINITY,
        }
    }
}

/// Where fish `id` (running `plan`) last heard its heeded events from, in `heard`, if
/// it heeds any and has.
#[inline]
fn heard_by<'h>(heard: &'h [Heard], id: u32, plan: &SpeciesPlan) -> Option<&'h Heard> {
    if plan.heeds == 0 {
        return None;
    }
    heard.get(id as usize).filter(|h| h.events != 0)
}

impl<'a> Pass<'a> {
    /// Perceives and thinks for the fish `u` (alive and indexed), leaving what it
    /// sensed in `senses` for [`Pass::steer`]; returns its speed and heading.
    pub fn sense(
        &self,
        u: &mut Fish,
        plan: &SpeciesPlan,
        senses: &mut Senses,
        outcome: &mut Outcome,
        probe: &mut Option<Probe>,
    ) -> (f32, Vec3) {
        let species = usize::from(u.species);
        let (speed, heading) = speed_heading(u.vel);
        *outcome = Outcome {
            from: u.state,
            ..Outcome::NONE
        };
        // What it received is for this step only; what it suffers now is for the next.
        let inbox = std::mem::take(&mut u.inbox);
        senses.spacing = plan.states[usize::from(u.state)].spacing;
        self.perceive(u.pos, species, plan, heading, u.target, senses);
        self.think(u, plan, senses, speed, inbox, outcome, probe);
        (speed, heading)
    }

    /// The blended force of the fish's active state and its avoidance, from what it
    /// sensed, to be applied by [`Pass::act`]. Moving runs as a separate loop over a
    /// job's fish: the body's chain of square roots and divisions then overlaps from one
    /// fish to the next instead of stalling behind each fish's mispredicted branches.
    pub fn steer(
        &self,
        u: &mut Fish,
        plan: &SpeciesPlan,
        senses: &Senses,
        (speed, heading): (f32, Vec3),
        outcome: &mut Outcome,
    ) -> Vec3 {
        let body = &plan.species.file.body;
        let state = &plan.states[usize::from(u.state)];
        let moves = &state.moves;
        let agent = Agent {
            pos: u.pos,
            vel: u.vel,
            speed,
            heading,
            max_speed: moves.max_speed,
            cruise_speed: moves.cruise_speed,
            max_force: moves.max_force,
            gain: moves.gain,
        };
        let file = &plan.species.file;
        let (radius, range) = (body.radius, file.perception.range);
        let mut ctx = Context {
            agent: &agent,
            senses,
            index: self.index,
            tank: self.tank,
            radius,
            mass: body.mass,
            turns_at_rate: body.max_turn_rate.is_some(),
            range,
            target: u.target,
            wander: &mut u.wander,
            rng: &mut u.rng,
            decision: plan.gait.is_none().then_some(&mut u.bout),
            dt: self.dt,
            heard: heard_by(self.heard, u.id, plan).map(|h| (h.from, h.events)),
            event: 0,
        };
        let mut force = Vec3::ZERO;
        for (bp, weight) in &state.blend {
            ctx.event = bp.event;
            force += weight * steering::force(&bp.behaviour, &mut ctx, bp.slots);
        }
        if state.hunting {
            outcome.eat = self.caught(u, plan);
        }
        if state.foraging {
            outcome.eat_food = reached_food(u.pos, body.radius, senses);
        }
        let avoid = steering::avoid_tank(&agent, self.tank, radius, range, Surfaces::ALL)
            + steering::avoid_fish(&agent, senses.touching);
        force + file.avoidance.weight * avoid
    }

    /// The plan fish `f` runs: its own, drawn as an individual, or its species'.
    #[inline]
    pub fn plan_of(&self, f: &Fish) -> &'a SpeciesPlan {
        &self.plans[super::plan_of(self.individual, f.id as usize, usize::from(f.species))]
    }

    /// The target, if a hunting fish has reached it this step (or [`NO_FISH`]).
    fn caught(&self, u: &Fish, plan: &SpeciesPlan) -> u32 {
        let Some((tp, _, its_radius)) = self.index.fish(u.target) else {
            return NO_FISH;
        };
        let reach = plan.species.file.body.radius + its_radius;
        if u.pos.distance(tp) <= reach * 1.1 {
            u.target
        } else {
            NO_FISH
        }
    }

    /// Moves the fish on by one step under the forces [`Pass::steer`] chose, eight at a
    /// time through the integrator: integrate, keep them in the water, advance their
    /// swim. `plans` holds each fish's plan.
    pub fn act(&self, fish: &mut [Fish], plans: &[&SpeciesPlan], forces: &[Vec3]) {
        for ((group, forces), plans) in fish
            .chunks_mut(LANES)
            .zip(forces.chunks(LANES))
            .zip(plans.chunks(LANES))
        {
            // A short last group repeats its first fish in the spare lanes.
            let pick = |k: usize| k.min(group.len() - 1);
            let vel = std::array::from_fn(|k| group[pick(k)].vel);
            let up = std::array::from_fn(|k| group[pick(k)].up);
            let force = std::array::from_fn(|k| forces[pick(k).min(forces.len() - 1)]);
            let limits = std::array::from_fn(|k| {
                plans[pick(k)].states[usize::from(group[pick(k)].state)]
                    .moves
                    .limits
            });
            let moved = integrate_lanes(&vel, &up, &force, &limits, self.dt);
            for (k, ((u, &moved), plan)) in group.iter_mut().zip(&moved).zip(plans).enumerate() {
                if plan.driven {
                    continue;
                }
                let body = &plan.species.file.body;
                let state = &plan.states[usize::from(u.state)];
                let moved = if let Some(gait) = &plan.gait {
                    let m = &state.moves;
                    let fish = Swimmer {
                        vel: u.vel,
                        force: force[k],
                        limits: &m.limits,
                        scale: m.gait,
                        aims: state.aims_kicks,
                    };
                    let vel = gait.swim(&mut u.bout, fish, &mut u.rng, self.dt);
                    (vel, moved.1, vel.length())
                } else if state.steers_heading {
                    let m = &state.moves;
                    let rate = m.gain * m.limits.inv_mass;
                    at_cruise(u.vel, moved, (m.cruise_speed, rate), &m.limits, self.dt)
                } else {
                    moved
                };
                let moved = match body.max_turn_rate {
                    None => moved,
                    Some(rate) => turn_limited(u.vel, moved, rate, self.dt),
                };
                let ((pos, vel, up, speed), touched) =
                    settle_touching(self.tank, body, u.pos, moved, self.dt);
                (u.pos, u.vel, u.up) = (pos, vel, up);
                if touched {
                    u.inbox |= HIT_OBSTACLE;
                }
                u.phase = advance_phase(u.phase, &plan.swim, speed, body.cruise_speed, self.dt);
            }
        }
    }

    /// Motivations, the state machine, the choice of prey and what the fish remembers
    /// of this step's view.
    #[expect(
        clippy::too_many_arguments,
        reason = "the fish, what it sensed and received, and the two records a think writes besides the fish"
    )]
    fn think(
        &self,
        u: &mut Fish,
        plan: &SpeciesPlan,
        senses: &Senses,
        speed: f32,
        inbox: u32,
        outcome: &mut Outcome,
        probe: &mut Option<Probe>,
    ) {
        let dt = self.dt;
        u.time_in_state += dt;
        if plan.nested {
            for clock in &mut u.clocks {
                *clock += dt;
            }
        }
        let values = self.motivations(u, plan, senses, speed);

        // Behaviour selection.
        let inputs = Inputs {
            motivation: &values,
            senses,
            fish: u,
            plan,
            speed,
            heard: self.heard,
        };
        if u.id == self.probe {
            *probe = Some(self.probe_of(u, plan, &inputs, inbox));
        }
        let exits = &plan.states[usize::from(u.state)].ways_out;
        if let Some((to, t)) = fire(exits, inbox, &inputs) {
            let from = usize::from(u.state);
            let to = if plan.histories {
                landing(u, plan, t)
            } else {
                to
            };
            #[expect(
                clippy::cast_possible_truncation,
                reason = "state and transition counts are small"
            )]
            {
                u.state = to as u16;
                outcome.transition = t as u16;
            }
            u.time_in_state = 0.0;
            if plan.nested || plan.acts {
                outcome.emitted = change_state(u, plan, from, t);
            }
        }

        // A fish with no target and no prey in view (any fish of a species that hunts
        // none) has no target to choose.
        if u.target != NO_FISH || senses.best_prey != NO_FISH {
            choose_target(u, plan, senses);
        }
        u.crowd = plan.kin_slot.map_or(0, |k| {
            #[expect(clippy::cast_possible_truncation, reason = "saturated")]
            let n = senses.slots[k].count.min(u32::from(u16::MAX)) as u16;
            n
        });
        let seen = senses.seen_mask(plan.slot_bits.len());
        let kin = plan.kin_slot.map_or(0, |k| 1u8 << k);
        outcome.sighted = seen & !u.seen & !kin;
        u.seen = seen;
    }

    /// What the probed fish's guards read this step (out of line: one fish a step).
    #[inline(never)]
    fn probe_of(&self, u: &Fish, plan: &SpeciesPlan, inputs: &Inputs<'_>, inbox: u32) -> Probe {
        let slots = plan.slot_bits.len();
        Probe {
            step: self.step,
            fish: u.id,
            state: u.state,
            chain: inputs.chain(),
            motivations: *inputs.motivation,
            visible: std::array::from_fn(|s| if s < slots { inputs.visible(s) } else { 0.0 }),
            nearest: std::array::from_fn(|s| {
                if s < slots {
                    inputs.nearest(s)
                } else {
                    f32::INFINITY
                }
            }),
            time_in_state: inputs.time_in_state(),
            clocks: u.clocks,
            speed: inputs.speed,
            size: inputs.size(),
            heard: std::array::from_fn(|e| {
                if e < plan.event_bits.len() {
                    inputs.heard(e)
                } else {
                    f32::INFINITY
                }
            }),
            inbox,
        }
    }

    /// Steps the fish's motivations; returns this step's values, for the guards. A
    /// `level` reads the values as the last step left them.
    fn motivations(
        &self,
        u: &mut Fish,
        plan: &SpeciesPlan,
        senses: &Senses,
        speed: f32,
    ) -> [f32; MAX_MOTIVATIONS] {
        let mut values = [0.0; MAX_MOTIVATIONS];
        if !plan.levels {
            // No model reads the guard inputs: none are gathered.
            for ((value, stock), model) in values
                .iter_mut()
                .zip(&mut u.motivation_stock)
                .zip(&plan.motivations)
            {
                *value = model.step(stock, senses, &NoInputs, self.dt);
            }
            return values;
        }
        let mut before = [0.0; MAX_MOTIVATIONS];
        for ((value, stock), model) in before
            .iter_mut()
            .zip(&u.motivation_stock)
            .zip(&plan.motivations)
        {
            *value = model.value(*stock);
        }
        let inputs = Inputs {
            motivation: &before,
            senses,
            fish: u,
            plan,
            speed,
            heard: self.heard,
        };
        // Stepped aside from the fish, which the inputs read.
        let mut stocks = u.motivation_stock;
        for ((value, stock), model) in values.iter_mut().zip(&mut stocks).zip(&plan.motivations) {
            *value = model.step(stock, senses, &inputs, self.dt);
        }
        u.motivation_stock = stocks;
        values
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
        // Three scans, so a species pays per neighbour only for what it reads: the zone
        // model's, the general one and the plain one of most prey (see `Kinds::plain`).
        match plan.zones {
            None if self.kinds.plain(species) => {
                self.scan::<false>(at, plan, senses, |_, _, _| {});
            }
            None => self.scan::<true>(at, plan, senses, |_, _, _| {}),
            Some((zones, zone_slots)) => {
                senses.zones = ZoneSense::EMPTY;
                self.scan::<true>(at, plan, senses, move |senses, n, mask| {
                    if mask & zone_slots != 0 {
                        senses.zones.add(n, &zones);
                    }
                });
            }
        }
        if let Some(slot) = plan.food_slot {
            senses.food = None;
            if !self.food.is_empty() {
                self.sense_food(pos, heading, plan, slot, senses);
            }
        }
    }

    /// The food items in view: their count and the nearest in the `food` slot (for
    /// `visible(food)` and `nearest(food)`), and the nearest for `forage`. Food is
    /// scanned item by item: a scene holds hundreds of items, not millions.
    fn sense_food(
        &self,
        pos: Vec3,
        heading: Vec3,
        plan: &SpeciesPlan,
        slot: usize,
        senses: &mut Senses,
    ) {
        let range = plan.species.file.perception.range;
        let cos_fov = plan.cos_half_fov;
        let sense = &mut senses.slots[slot];
        let mut nearest = None;
        for (i, item) in self.food.iter().enumerate() {
            let offset = item.pos - pos;
            let d = offset.length();
            if !item.present || d > range || offset.dot(heading) < cos_fov * d {
                continue;
            }
            sense.count += 1;
            if d < sense.nearest {
                sense.nearest = d;
                nearest = u32::try_from(i).ok().map(|i| (i, item.pos));
            }
        }
        senses.food = nearest;
    }

    /// The neighbour scan of one fish at `(pos, species, heading, target)`: what it feels
    /// and sees into `senses`, and each neighbour in view, with the slots it fills, to
    /// `also`. Without `FULL` (a species whose scan is plain, see [`Kinds::plain`]), it
    /// weighs no prey, keeps no nearest, reads no neighbour's id and takes every kind in
    /// view as filling one slot.
    fn scan<const FULL: bool>(
        &self,
        (pos, species, heading, target): (Vec3, usize, Vec3, u32),
        plan: &SpeciesPlan,
        senses: &mut Senses,
        mut also: impl FnMut(&mut Senses, &Neighbour, u8),
    ) {
        let (range, radius) = (
            plan.species.file.perception.range,
            plan.species.file.body.radius,
        );
        let bias = plan.straggler_bias;
        // The fish's own field of view: an individual's may differ from its species'.
        let (cos_fov, spacing) = (plan.cos_half_fov, senses.spacing);
        let views = self.kinds.views(species);
        let grid = self.index.grid;
        let data = grid.payloads();
        // As long as the payloads, so that a slot in range of one is in range of both.
        let ids = &grid.ids()[..data.len()];
        let me = Observer {
            pos,
            spacing,
            nearest: plan.reads_nearest,
            sums: plan.slot_sums,
        };
        grid.for_each_in_range(pos, range, heading, |near| {
            // Not itself: the scan leaves out the fish at `pos`.
            let s = near.slot;
            let e = &data[s];
            let view = views[usize::from(e.kind)];
            let (offset, d) = (near.offset, near.distance);
            // Each at its own size: an individual's radius may differ from its species'.
            let touch = radius + e.radius + PERSONAL_SPACE;
            if d < touch {
                // Felt, not seen (the lateral line): no field-of-view test.
                senses.touching -= offset * near.inv_distance * (1.0 - d / touch);
            }
            // Out of view, or of no interest (whose floor is +∞: every `d` is positive).
            // Fields of view are wide (a blind spot behind), so the test goes the same
            // way for most neighbours and predicts.
            if near.ahead < view.cos_fov_floor.max(cos_fov) * d {
                return;
            }
            let n = Neighbour {
                // Only the prey and nearest tests read who it is.
                index: if FULL { ids[s] } else { NO_FISH },
                offset,
                distance: d,
                inv_distance: near.inv_distance,
                velocity: e.vel,
                hunting: Appearance::hunting(e.kind),
                crowd: e.crowd,
            };
            if FULL && view.slot == KindView::SEVERAL {
                senses.see::<FULL>(&n, view.mask, &me);
            } else {
                senses.see_one::<FULL>(&n, view.slot, view.sums, &me);
            }
            also(senses, &n, view.mask);
            // Of a kind's fish, all or none are prey: the test predicts.
            if FULL && view.prey != 0 {
                senses.consider_prey(&n, bias, target);
            }
        });
    }
}

/// The prey fish `u` hunts now: it keeps the current one unless another in view is better
/// by the species' `switch_ratio`; losing it is an event.
fn choose_target(u: &mut Fish, plan: &SpeciesPlan, senses: &Senses) {
    let had_target = u.target != NO_FISH;
    u.target = if senses.best_prey == NO_FISH {
        NO_FISH
    } else {
        match senses.target_score {
            Some(current) if current <= senses.best_score * plan.switch_ratio => u.target,
            _ => senses.best_prey,
        }
    };
    if had_target && u.target == NO_FISH {
        u.inbox |= LOST_TARGET;
    }
}

/// The food item in view that a fish at `pos` of `radius` touches, or [`NO_FISH`].
fn reached_food(pos: Vec3, radius: f32, senses: &Senses) -> u32 {
    match senses.food {
        Some((i, at)) if pos.distance(at) <= (radius + FOOD_RADIUS) * 1.1 => i,
        _ => NO_FISH,
    }
}

/// The fish's state has changed from leaf `from` by transition `t`: the exited states'
/// `on_exit` (innermost first), the transition's actions, the entered states'
/// `on_enter` (outermost first), each entered ancestor's clock restarted. Returns the
/// events the actions emitted.
fn change_state(u: &mut Fish, plan: &SpeciesPlan, from: usize, t: usize) -> u32 {
    let machine = &plan.species.machine;
    let to = usize::from(u.state);
    let (left, entered) = (&plan.chains[from], &plan.chains[to]);
    let live = |c: &[u16; MAX_STATE_DEPTH]| c.iter().take_while(|&&s| s != NO_STATE).count();
    // A leaf that re-enters itself leaves and enters itself only.
    let (exited, fresh): (Vec<u16>, Vec<u16>) = if from == to {
        (vec![left[0]], vec![entered[0]])
    } else {
        (
            left[..live(left)]
                .iter()
                .filter(|s| !entered.contains(s))
                .copied()
                .collect(),
            entered[..live(entered)]
                .iter()
                .filter(|s| !left.contains(s))
                .copied()
                .collect(),
        )
    };
    let mut emitted = 0;
    for &s in &exited {
        let state = &machine.states[usize::from(s)];
        if let Some(h) = state.history {
            // The chain runs innermost first: the child left is the one before it.
            let at = left.iter().position(|&c| c == s).unwrap_or(0);
            let child = left[at.saturating_sub(1)];
            let place = plan.children[usize::from(s)]
                .iter()
                .position(|&c| c == child);
            u.history[h] = place.and_then(|p| u8::try_from(p + 1).ok()).unwrap_or(0);
        }
        emitted |= act(u, plan, &state.on_exit);
    }
    emitted |= act(u, plan, &machine.transitions[t].actions);
    for &s in fresh.iter().rev() {
        let state = &machine.states[usize::from(s)];
        if usize::from(s) != to {
            u.clocks[state.depth] = 0.0;
        }
        emitted |= act(u, plan, &state.on_enter);
    }
    emitted
}

/// The leaf transition `t` lands fish `u` on: down from its target, each parent with a
/// history resumes the child the fish last left it from, every other parent (and one
/// never left) enters its initial child.
fn landing(u: &Fish, plan: &SpeciesPlan, t: usize) -> usize {
    let machine = &plan.species.machine;
    let mut s = machine.transitions[t].target;
    // Each pass goes one level down, so this ends within the depth limit.
    for _ in 0..MAX_STATE_DEPTH {
        let state = &machine.states[s];
        if state.entry == s {
            break;
        }
        let resumed = state
            .history
            .and_then(|h| usize::from(u.history[h]).checked_sub(1))
            .and_then(|place| plan.children[s].get(place));
        s = match resumed {
            Some(&child) => usize::from(child),
            // The initial child: the entry's ancestor just below `s`.
            _ => machine
                .chain(state.entry)
                .find(|&c| machine.states[c].parent == Some(s))
                .unwrap_or(state.entry),
        };
    }
    s
}

/// Does `actions` to fish `u`; returns the events they emit.
fn act(u: &mut Fish, plan: &SpeciesPlan, actions: &[CompiledAction]) -> u32 {
    let mut emitted = 0;
    for action in actions {
        match *action {
            CompiledAction::Set(m, v) | CompiledAction::Add(m, v) => {
                let model = &plan.motivations[m];
                let base = if matches!(action, CompiledAction::Add(..)) {
                    model.value(u.motivation_stock[m])
                } else {
                    0.0
                };
                u.motivation_stock[m] = model.stock_for((base + v).clamp(0.0, 1.0));
            }
            CompiledAction::Emit { event, .. } => emitted |= plan.event_bits[event],
            CompiledAction::Restart(s) => {
                let chain = &plan.chains[usize::from(u.state)];
                if chain[0] == u16::try_from(s).unwrap_or(NO_STATE) {
                    u.time_in_state = 0.0;
                } else if chain.iter().any(|&c| usize::from(c) == s) {
                    u.clocks[plan.species.machine.states[s].depth] = 0.0;
                }
            }
        }
    }
    emitted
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

/// What the others see of one fish this step; `individual` as [`Pass::individual`].
pub(crate) fn appearance(plans: &[SpeciesPlan], individual: &[u32], f: &Fish) -> Appearance {
    // Its own plan: an individual's has its species' states and its own size.
    let plan = &plans[super::plan_of(individual, f.id as usize, usize::from(f.species))];
    Appearance {
        vel: f.vel,
        kind: Appearance::kind_of(f.species, plan.states[usize::from(f.state)].hunting),
        crowd: f.crowd,
        radius: plan.species.file.body.radius,
    }
}
