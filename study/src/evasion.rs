//! How a school answers an attack (Pitcher & Wyche 1983; Magurran & Pitcher 1987): flash
//! expansion, the fountain effect, regrouping, and what the predator caught.
//!
//! An *attack* begins when a predator enters a hunting state (one with a `hunt`
//! behaviour) while a fish of a species it eats is within its perception range; the
//! attacked *group* is the group (fish linked by chains of neighbours each within one
//! perception range of the next) that fish is in. From then on, for [`WINDOW`] seconds:
//!
//! - **expansion rate**: the fastest the group's mean distance to its centroid grows,
//!   over any [`EXPANSION_SECONDS`] of the attack's first [`STRIKE_SECONDS`] (m/s;
//!   positive when the school flashes apart as the predator strikes);
//! - **fountain**: of the group's fish ahead of the predator at the start (within its
//!   range), the share that get behind it while it hunts, swimming the other way: they
//!   split round it and stream back past its flanks;
//! - **regroup time**: once the group has split (its largest part holds less than
//!   [`ONE_GROUP`] of its living fish), the seconds from the attack's start until it is
//!   one group again;
//! - **catches**: the group's fish the predator ate while it hunted.
//!
//! A fish of the group that is eaten leaves it (it may come back elsewhere, a stranger).

use shoal_runtime::{Event, World, metrics};

/// Seconds an attack is followed for.
pub const WINDOW: f64 = 60.0;
/// Seconds over which the expansion rate is taken.
pub const EXPANSION_SECONDS: f64 = 1.0;
/// Seconds after an attack's start within which its expansion is looked for: from the
/// predator's first sight of the group to its strike.
pub const STRIKE_SECONDS: f64 = 10.0;
/// The share of an attacked group's living fish its largest part must hold for it to be
/// one group.
pub const ONE_GROUP: f64 = 0.9;

/// One attack, as it is followed.
#[derive(Debug, Clone, PartialEq)]
pub struct Attack {
    /// The predator's fish id.
    pub predator: usize,
    /// The prey species' index.
    pub prey: usize,
    /// When it began, in simulated seconds.
    pub start: f64,
    /// The attacked group's fish ids (less those eaten since the start).
    pub group: Vec<usize>,
    /// The group's mean distance to its centroid, `(time, spread)`, back to the latest
    /// sample at least [`EXPANSION_SECONDS`] old.
    pub recent: std::collections::VecDeque<(f64, f64)>,
    /// The fastest expansion so far, once [`EXPANSION_SECONDS`] have passed.
    pub expansion_rate: Option<f64>,
    /// The group's fish ahead of the predator at the start, and whether each has been
    /// behind it since.
    pub ahead: Vec<(usize, bool)>,
    /// When the group first split, if it has.
    pub split_at: Option<f64>,
    /// Seconds from the start until it was one group again, once it has.
    pub regroup_time: Option<f64>,
    /// Fish of the group the predator ate while it hunted.
    pub catches: u64,
    /// Whether the predator still hunts.
    pub hunting: bool,
}

impl Attack {
    /// The share of the fish ahead at the start that got behind the predator (none
    /// ahead: `None`).
    #[must_use]
    pub fn fountain(&self) -> Option<f64> {
        #[expect(clippy::cast_precision_loss, reason = "fish counts")]
        let share = self.ahead.iter().filter(|(_, passed)| *passed).count() as f64
            / self.ahead.len() as f64;
        (!self.ahead.is_empty()).then_some(share)
    }
}

/// The attacks on one prey species, summed up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvasionSummary {
    /// How many attacks there were.
    pub attacks: usize,
    /// The mean expansion rate over attacks, m/s.
    pub expansion_rate: f64,
    /// The mean fountain share over attacks with fish ahead of the predator.
    pub fountain: f64,
    /// How many attacks split the group.
    pub split: usize,
    /// How many of those regrouped within the window.
    pub regrouped: usize,
    /// The mean regroup time of those, seconds.
    pub regroup_time: f64,
    /// Catches per attack.
    pub catches_per_attack: f64,
}

/// Follows every attack of a run: call [`Evasion::observe`] after each step.
#[derive(Debug, Clone, Default)]
pub struct Evasion {
    /// Per predator species: the prey species it eats.
    eats: Vec<Vec<usize>>,
    /// Per fish id: whether it hunted after the last step.
    was_hunting: Vec<bool>,
    /// Every attack so far.
    pub attacks: Vec<Attack>,
}

impl Evasion {
    /// A follower for `world`'s species (which eats which, from their tags).
    #[must_use]
    pub fn new(world: &World) -> Self {
        let n = world.species().len();
        let eats = (0..n)
            .map(|p| {
                let plan = world.plan(p);
                let eaten: u64 = (0..plan.slot_bits.len())
                    .filter(|k| plan.eats_slots & (1 << k) != 0)
                    .fold(0, |m, k| m | plan.slot_bits[k]);
                (0..n)
                    .filter(|&q| q != p && world.plan(q).tag_bits & eaten != 0)
                    .collect()
            })
            .collect();
        Self {
            eats,
            was_hunting: Vec::new(),
            attacks: Vec::new(),
        }
    }

    /// Whether species `s` is eaten by any species of the world.
    #[must_use]
    pub fn is_prey(&self, s: usize) -> bool {
        self.eats.iter().any(|e| e.contains(&s))
    }

    /// Looks at the world after a step: starts attacks, follows those under way.
    pub fn observe(&mut self, world: &World) {
        let now = world.time();
        self.was_hunting.resize(world.fish_count(), false);
        for id in 0..world.fish_count() {
            let hunting = world.fish.alive(id) && is_hunting(world, id);
            if hunting && !self.was_hunting[id] {
                self.begin(world, id, now);
            }
            self.was_hunting[id] = hunting;
        }
        let ate: Vec<(usize, usize)> = world
            .events()
            .iter()
            .filter_map(|e| match *e {
                Event::Ate { predator, prey } => Some((predator as usize, prey as usize)),
                _ => None,
            })
            .collect();
        for attack in self.attacks.iter_mut().filter(|a| now - a.start <= WINDOW) {
            follow(world, attack, now, &ate);
        }
    }

    /// Starts an attack by predator `id` on each prey species it eats that has a fish
    /// within its range.
    fn begin(&mut self, world: &World, id: usize, now: f64) {
        let species = world.fish.species(id);
        let range = world.plan(species).species.file.perception.range;
        let at = world.fish.pos(id);
        for &prey in &self.eats[species] {
            let members = world.members(prey);
            let Some(&nearest) = members.iter().min_by(|&&a, &&b| {
                at.distance(world.fish.pos(a))
                    .total_cmp(&at.distance(world.fish.pos(b)))
            }) else {
                continue;
            };
            if at.distance(world.fish.pos(nearest)) > range {
                continue;
            }
            let link = world.plan(prey).species.file.perception.range;
            let group = metrics::group_members(world, &members, link)
                .into_iter()
                .find(|g| g.contains(&nearest))
                .unwrap_or_default();
            let heading = world.fish.vel(id).normalize_or_zero();
            let ahead = group
                .iter()
                .filter(|&&f| {
                    let rel = world.fish.pos(f) - at;
                    rel.length() <= range && rel.dot(heading) > 0.0
                })
                .map(|&f| (f, false))
                .collect();
            self.attacks.push(Attack {
                predator: id,
                prey,
                start: now,
                recent: std::collections::VecDeque::from([(now, spread(world, &group))]),
                group,
                expansion_rate: None,
                ahead,
                split_at: None,
                regroup_time: None,
                catches: 0,
                hunting: true,
            });
        }
    }

    /// The prey species, in the world's order.
    #[must_use]
    pub fn prey_species(&self) -> Vec<usize> {
        (0..self.eats.len()).filter(|&s| self.is_prey(s)).collect()
    }

    /// The columns [`Evasion::row`] adds to `metrics.csv`, for species named `names`:
    /// per prey species, its fish's mean distance to their centroid and the attacks on
    /// it under way.
    #[must_use]
    pub fn columns(&self, names: &[String]) -> Vec<String> {
        self.prey_species()
            .into_iter()
            .flat_map(|s| {
                [
                    format!("{}_spread", names[s]),
                    format!("{}_attacks", names[s]),
                ]
            })
            .collect()
    }

    /// The values of [`Evasion::columns`] after the last step observed, as text.
    #[must_use]
    pub fn row(&self, world: &World) -> Vec<String> {
        self.values(world)
            .chunks(2)
            .flat_map(|pair| [format!("{:.4}", pair[0]), format!("{:.0}", pair[1])])
            .collect()
    }

    /// The values of [`Evasion::columns`] after the last step observed: each prey
    /// species' spread (metres) and the attacks on it under way (a count).
    #[must_use]
    pub fn values(&self, world: &World) -> Vec<f64> {
        self.prey_species()
            .into_iter()
            .flat_map(|s| {
                let under_way = self
                    .attacks
                    .iter()
                    .filter(|a| a.prey == s && a.hunting)
                    .count();
                #[expect(clippy::cast_precision_loss, reason = "attack counts")]
                [spread(world, &world.members(s)), under_way as f64]
            })
            .collect()
    }

    /// The attacks on prey species `prey`, summed up; `None` when there were none.
    #[must_use]
    pub fn summary(&self, prey: usize) -> Option<EvasionSummary> {
        let attacks: Vec<&Attack> = self.attacks.iter().filter(|a| a.prey == prey).collect();
        if attacks.is_empty() {
            return None;
        }
        let mean = |values: Vec<f64>| {
            #[expect(clippy::cast_precision_loss, reason = "attack counts")]
            let n = values.len() as f64;
            if values.is_empty() {
                0.0
            } else {
                values.iter().sum::<f64>() / n
            }
        };
        let regrouped: Vec<f64> = attacks.iter().filter_map(|a| a.regroup_time).collect();
        #[expect(clippy::cast_precision_loss, reason = "catch counts")]
        let catches = attacks.iter().map(|a| a.catches).sum::<u64>() as f64;
        #[expect(clippy::cast_precision_loss, reason = "attack counts")]
        let per_attack = catches / attacks.len() as f64;
        Some(EvasionSummary {
            attacks: attacks.len(),
            expansion_rate: mean(attacks.iter().filter_map(|a| a.expansion_rate).collect()),
            fountain: mean(attacks.iter().filter_map(|a| a.fountain()).collect()),
            split: attacks.iter().filter(|a| a.split_at.is_some()).count(),
            regrouped: regrouped.len(),
            regroup_time: mean(regrouped),
            catches_per_attack: per_attack,
        })
    }
}

/// Whether fish `id` is in a hunting state.
fn is_hunting(world: &World, id: usize) -> bool {
    let plan = world.plan(world.fish.species(id));
    plan.states[world.fish.state(id)].hunting
}

/// The mean distance of a group's living fish to their centroid.
fn spread(world: &World, group: &[usize]) -> f64 {
    let alive: Vec<usize> = group
        .iter()
        .copied()
        .filter(|&f| world.fish.alive(f))
        .collect();
    let centre = metrics::centroid(world, &alive);
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let n = alive.len().max(1) as f64;
    alive
        .iter()
        .map(|&f| f64::from(world.fish.pos(f).distance(centre)))
        .sum::<f64>()
        / n
}

/// One step of an attack under way, at `now`, with the step's meals `ate`.
fn follow(world: &World, attack: &mut Attack, now: f64, ate: &[(usize, usize)]) {
    let predator = attack.predator;
    attack.hunting &= world.fish.alive(predator) && is_hunting(world, predator);
    for &(p, q) in ate {
        if let Some(k) = attack.group.iter().position(|&f| f == q) {
            attack.group.swap_remove(k);
            attack.catches += u64::from(attack.hunting && p == predator);
        }
    }
    if now - attack.start <= STRIKE_SECONDS {
        let spread_now = spread(world, &attack.group);
        // Keep the front the latest sample at least a window old.
        while attack
            .recent
            .get(1)
            .is_some_and(|&(t, _)| now - t >= EXPANSION_SECONDS - 1e-6)
        {
            attack.recent.pop_front();
        }
        if let Some(&(t, before)) = attack.recent.front()
            && now - t >= EXPANSION_SECONDS - 1e-6
        {
            let rate = (spread_now - before) / (now - t);
            attack.expansion_rate = Some(attack.expansion_rate.map_or(rate, |r| r.max(rate)));
        }
        attack.recent.push_back((now, spread_now));
    }
    let (at, heading) = (
        world.fish.pos(predator),
        world.fish.vel(predator).normalize_or_zero(),
    );
    if attack.hunting {
        for (f, passed) in &mut attack.ahead {
            let behind = (world.fish.pos(*f) - at).dot(heading) < 0.0;
            let back = world.fish.vel(*f).dot(heading) < 0.0;
            *passed |= world.fish.alive(*f) && behind && back;
        }
    }
    if attack.regroup_time.is_none() {
        let one = is_one_group(world, attack);
        match attack.split_at {
            None if !one => attack.split_at = Some(now),
            Some(_) if one => attack.regroup_time = Some(now - attack.start),
            _ => {}
        }
    }
}

/// Whether the attacked group's living fish are one group again.
fn is_one_group(world: &World, attack: &Attack) -> bool {
    let alive: Vec<usize> = attack
        .group
        .iter()
        .copied()
        .filter(|&f| world.fish.alive(f))
        .collect();
    let link = world.plan(attack.prey).species.file.perception.range;
    let largest = metrics::group_members(world, &alive, link)
        .first()
        .map_or(0, Vec::len);
    #[expect(clippy::cast_precision_loss, reason = "fish counts")]
    let share = largest as f64 / alive.len().max(1) as f64;
    share >= ONE_GROUP
}
