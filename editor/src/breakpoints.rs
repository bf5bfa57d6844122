//! Breakpoints: pause the preview when a fish (the selected one, or any of a species)
//! enters or leaves a state, fires a transition, or when a guard-language condition
//! becomes true of it. They belong to the debugging session, not the species: they are
//! kept beside the file as `NAME.debug.json`, as the layout is.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use shoal_runtime::{Event, World};
use shoal_schema::Machine;
use shoal_schema::expr::{self, GuardInputs, Program};
use shoal_schema::validate::species::Names;

/// What a breakpoint waits for.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trigger {
    /// A fish enters this state (a leaf, or a parent any of whose leaves it enters from
    /// outside).
    Enter(String),
    /// A fish leaves this state.
    Leave(String),
    /// A fish fires the `[[transitions]]` entry with this index.
    Fire(usize),
    /// This condition, in the guard language, becomes true of a fish (`hunger > 0.9`).
    /// Perception (`visible`, `nearest`) reads as nothing in view.
    When(String),
}

/// One breakpoint.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Breakpoint {
    /// The species it watches, by name.
    pub species: String,
    /// What it waits for.
    pub trigger: Trigger,
    /// Only the selected fish (else any fish of the species).
    pub selected_only: bool,
    /// Whether it is on.
    pub enabled: bool,
}

/// Where a breakpoint stopped the run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hit {
    /// The fish.
    pub fish: usize,
    /// The step (the world's step count after it).
    pub step: u64,
    /// What happened, in words.
    pub what: String,
}

/// The file beside a species file that keeps its breakpoints.
#[must_use]
pub fn file_for(species: &Path) -> PathBuf {
    species.with_extension("debug.json")
}

/// The breakpoints kept beside `species` (none when there is no such file).
#[must_use]
pub fn load(species: &Path) -> Vec<Breakpoint> {
    std::fs::read_to_string(file_for(species))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default()
}

/// Keeps `list` beside `species`.
///
/// # Errors
/// The file cannot be written.
pub fn save(species: &Path, list: &[Breakpoint]) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(list).map_err(std::io::Error::other)?;
    shoal_schema::write_atomic(&file_for(species), text.as_bytes())
}

/// The guard-language condition of a breakpoint, compiled for one species.
///
/// # Errors
/// The text does not parse, or names what the species does not have.
pub fn condition(world: &World, species: usize, text: &str) -> Result<Program, String> {
    let ast = expr::parse(text).map_err(|e| e.message)?;
    let names = Names::new(&world.plan(species).species.file);
    expr::compile(&ast, &names).map_err(|e| e.message)
}

impl Breakpoint {
    /// Whether this breakpoint stops the run after the step `world` just took, and
    /// where. `was` holds, per fish, whether its condition held before the step (for
    /// `When`: it stops when one becomes true).
    #[must_use]
    pub fn check(
        &self,
        world: &World,
        selected: Option<usize>,
        condition: Option<&Program>,
        was: &mut Vec<bool>,
    ) -> Option<Hit> {
        if !self.enabled {
            return None;
        }
        let species = world.species().position(|s| s.name() == self.species)?;
        let machine = &world.plan(species).species.machine;
        let watched = |fish: usize| {
            world.fish.species(fish) == species && (!self.selected_only || selected == Some(fish))
        };
        let hit = |fish: usize, what: String| Hit {
            fish,
            step: world.steps(),
            what,
        };
        if let Trigger::When(text) = &self.trigger {
            let program = condition?;
            was.resize(world.fish_count(), true);
            let mut found = None;
            for fish in (0..world.fish_count()).filter(|&f| watched(f) && world.fish.alive(f)) {
                let holds = program.holds(&FishInputs { world, fish });
                if holds && !was[fish] && found.is_none() {
                    found = Some(hit(fish, format!("`{text}` became true")));
                }
                was[fish] = holds;
            }
            return found;
        }
        world.events().iter().find_map(|e| {
            let Event::StateChanged {
                fish,
                from,
                to,
                transition,
            } = *e
            else {
                return None;
            };
            let (fish, from, to) = (fish as usize, usize::from(from), usize::from(to));
            if !watched(fish) {
                return None;
            }
            let name = |s: usize| machine.states[s].name.clone();
            let t = machine.transitions.get(usize::from(transition))?;
            let fired = format!(
                "{} -> {} (transitions[{}])",
                name(from),
                name(to),
                t.source_index
            );
            let matches = match &self.trigger {
                Trigger::Enter(s) => entered(machine, s, from, to),
                Trigger::Leave(s) => entered(machine, s, to, from),
                Trigger::Fire(k) => t.source_index == *k,
                Trigger::When(_) => false,
            };
            matches.then(|| hit(fish, fired))
        })
    }
}

/// Whether going from leaf `from` to leaf `to` enters the state named `state`.
fn entered(machine: &Machine, state: &str, from: usize, to: usize) -> bool {
    machine
        .state(state)
        .is_some_and(|s| machine.within(to, s) && (!machine.within(from, s) || from == to))
}

/// What a breakpoint condition reads of one fish after a step.
struct FishInputs<'a> {
    world: &'a World,
    fish: usize,
}

impl GuardInputs for FishInputs<'_> {
    fn motivation(&self, index: usize) -> f32 {
        self.world.motivation(self.fish, index)
    }
    fn visible(&self, _: usize) -> f32 {
        0.0
    }
    fn nearest(&self, _: usize) -> f32 {
        f32::INFINITY
    }
    fn time_in_state(&self) -> f32 {
        self.world.fish.get(self.fish).time_in_state
    }
    fn speed(&self) -> f32 {
        self.world.fish.vel(self.fish).length()
    }
    fn size(&self) -> f32 {
        2.0 * self.world.individual_species(self.fish).file.body.radius
    }
    fn heard(&self, event: usize) -> f32 {
        let plan = self.world.plan(self.world.fish.species(self.fish));
        match (self.world.heard(self.fish), plan.event_bits.get(event)) {
            (Some(h), Some(&bit)) if h.events & bit != 0 => {
                self.world.fish.pos(self.fish).distance(h.from)
            }
            _ => f32::INFINITY,
        }
    }
    fn in_state(&self, state: usize) -> bool {
        let s = self.world.fish.species(self.fish);
        let machine = &self.world.plan(s).species.machine;
        machine.within(self.world.fish.state(self.fish), state)
    }
    fn time_in(&self, state: usize) -> f32 {
        self.world.time_in(self.fish, state)
    }
}
