//! The preview's recording, for rewinding: the world kept every so many steps (a
//! keyframe) within a memory budget, and any recorded step reached again by taking the
//! keyframe before it and stepping on. Runs are bit-identical for a seed, so the world
//! found this way is the world that ran, not an approximation of it.

use shoal_runtime::{Event, World};
use shoal_schema::Species;

/// What the recording may hold, in bytes of keyframes: 256 MiB.
pub const BUDGET: usize = 256 << 20;

/// Most transitions, and most events received, kept in the history.
const MAX_CHANGES: usize = 200_000;

/// One transition a fish took.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// The step it happened in (the world's step count after it).
    pub step: u64,
    /// The fish.
    pub fish: u32,
    /// The leaf it left.
    pub from: u16,
    /// The leaf it entered.
    pub to: u16,
    /// The `[[transitions]]` entry that fired.
    pub transition: u16,
    /// Its motivations just after.
    pub motivations: Vec<f32>,
}

/// The events a fish received in one step (the bits of its inbox, as the world's
/// `event_names` name them), to be read in the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal {
    /// The step they were delivered in.
    pub step: u64,
    /// The fish.
    pub fish: u32,
    /// The events, a bit each.
    pub events: u32,
}

/// The recorded run.
pub struct Timeline {
    /// `(step, world)` in step order; the first is where the run starts.
    keys: Vec<(u64, World)>,
    /// Steps between keyframes; doubles whenever the budget is reached.
    every: u64,
    budget: usize,
    dt: f32,
    /// The last step recorded.
    end: u64,
    /// Species edited during the run: `(step, index, species)`, applied when a replay
    /// reaches that step, so a replay runs the edits where they were made.
    edits: Vec<(u64, usize, Species)>,
    /// Every transition of every fish, in step order.
    changes: Vec<Change>,
    /// Every event every fish received, in step order.
    signals: Vec<Signal>,
}

impl std::fmt::Debug for Timeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Timeline")
            .field("keys", &self.keys.len())
            .field("every", &self.every)
            .field("end", &self.end)
            .finish_non_exhaustive()
    }
}

impl Timeline {
    /// A recording that starts at `world`, stepped by `dt`, keeping at most `budget`
    /// bytes of keyframes.
    #[must_use]
    pub fn new(world: &World, dt: f32, budget: usize) -> Self {
        Self {
            keys: vec![(world.steps(), world.clone())],
            every: 60,
            budget,
            dt,
            end: world.steps(),
            edits: Vec::new(),
            changes: Vec::new(),
            signals: Vec::new(),
        }
    }

    /// The first step recorded.
    #[must_use]
    pub fn start(&self) -> u64 {
        self.keys.first().map_or(0, |(s, _)| *s)
    }

    /// The last step recorded.
    #[must_use]
    pub fn end(&self) -> u64 {
        self.end
    }

    /// Steps between keyframes now.
    #[must_use]
    pub fn every(&self) -> u64 {
        self.every
    }

    /// Bytes the keyframes hold.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.keys.iter().map(|(_, w)| w.bytes()).sum()
    }

    /// The transitions recorded, in step order.
    #[must_use]
    pub fn changes(&self) -> &[Change] {
        &self.changes
    }

    /// The events received, in step order.
    #[must_use]
    pub fn signals(&self) -> &[Signal] {
        &self.signals
    }

    /// Records the live world after a step past the end; a world stepped again over
    /// recorded time (after a rewind) adds nothing.
    pub fn record(&mut self, world: &World) {
        let step = world.steps();
        if step <= self.end {
            return;
        }
        self.end = step;
        for e in world.events() {
            if let Event::StateChanged {
                fish,
                from,
                to,
                transition,
            } = *e
                && self.changes.len() < MAX_CHANGES
            {
                let species = world.fish.species(fish as usize);
                let n = world.plan(species).motivations.len();
                self.changes.push(Change {
                    step,
                    fish,
                    from,
                    to,
                    transition,
                    motivations: (0..n).map(|m| world.motivation(fish as usize, m)).collect(),
                });
            }
        }
        for f in world.fish.iter() {
            if f.inbox != 0 && self.signals.len() < MAX_CHANGES {
                self.signals.push(Signal {
                    step,
                    fish: f.id,
                    events: f.inbox,
                });
            }
        }
        if step.is_multiple_of(self.every) {
            self.keys.push((step, world.clone()));
            if self.bytes() > self.budget {
                self.thin();
            }
        }
    }

    /// Halves the keyframes (the first always kept): twice the steps between them.
    fn thin(&mut self) {
        self.every *= 2;
        let every = self.every;
        let start = self.start();
        self.keys
            .retain(|(s, _)| *s == start || (s - start).is_multiple_of(every));
    }

    /// The world as it was after `step` steps (clamped to the recording), with the edits
    /// applied on the way, probing `probe` (so the probe holds what that fish's guards
    /// read in the step that led there: at least that step is stepped again).
    #[must_use]
    pub fn world_at(&self, step: u64, probe: Option<usize>) -> World {
        self.world_at_each(step, probe, |_| {})
    }

    /// [`Timeline::world_at`], calling `each` with the world after every step it takes
    /// on the way.
    #[must_use]
    pub fn world_at_each(
        &self,
        step: u64,
        probe: Option<usize>,
        mut each: impl FnMut(&World),
    ) -> World {
        let step = step.clamp(self.start(), self.end);
        let before = step.saturating_sub(1).max(self.start());
        let at = self.keys.partition_point(|(s, _)| *s <= before).max(1) - 1;
        let (from, key) = &self.keys[at];
        let mut world = key.clone();
        world.set_probe(probe);
        let mut now = *from;
        while now < step {
            self.apply_edits(&mut world, now);
            world.step(self.dt);
            each(&world);
            now = world.steps();
        }
        world
    }

    /// Applies the edits made at `step` to `world` (which is at that step).
    pub fn apply_edits(&self, world: &mut World, step: u64) {
        for (_, index, species) in self.edits.iter().filter(|(s, _, _)| *s == step) {
            // A species that does not fit was refused when it was made; the world keeps
            // the one it had, as the live run did.
            let _ = world.replace_species(*index, species);
        }
    }

    /// An edit made while the world shows `step`: the recording after it is dropped,
    /// and the run goes on from there with the edit.
    pub fn edit_at(&mut self, step: u64, index: usize, species: Species) {
        self.keys.retain(|(s, _)| *s <= step);
        self.edits.retain(|(s, _, _)| *s < step);
        self.changes.retain(|c| c.step <= step);
        self.signals.retain(|c| c.step <= step);
        self.edits.push((step, index, species));
        self.end = step;
    }
}
