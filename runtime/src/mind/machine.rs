//! The state machine interpreter: one active state per fish, transitions tried in
//! priority order, `any` transitions, compiled guards.

use shoal_schema::Machine;
use shoal_schema::expr::GuardInputs;

use super::guard::Guard;

/// Per state, the transitions that can leave it (its own and the `any` ones that do
/// not target it), in priority order: resolved once per species, so a step tries only
/// those.
#[must_use]
pub fn exits(machine: &Machine) -> Vec<Vec<u16>> {
    let mut exits = vec![Vec::new(); machine.states.len()];
    // In transition (priority) order, so each state's list is too; one pass, plus one
    // entry per state for each `any` transition.
    for (i, t) in machine.transitions.iter().enumerate() {
        let Ok(i) = u16::try_from(i) else { break };
        match t.from {
            Some(from) => exits[from].push(i),
            None => {
                for (state, list) in exits.iter_mut().enumerate() {
                    if state != t.to {
                        list.push(i);
                    }
                }
            }
        }
    }
    exits
}

/// The transition that fires among `exits` (one state's, from [`exits`]), if any:
/// `(target, transition index)`. `guards` are the transitions' guards in the runtime's
/// form, one per transition of `machine`.
#[must_use]
pub(crate) fn fire(
    machine: &Machine,
    guards: &[Guard],
    exits: &[u16],
    inputs: &impl GuardInputs,
) -> Option<(usize, usize)> {
    exits.iter().find_map(|&i| {
        let i = usize::from(i);
        guards[i]
            .holds(inputs)
            .then_some((machine.transitions[i].to, i))
    })
}

/// The runtime's form of every transition's guard, in transition order.
#[must_use]
pub fn guards(machine: &Machine) -> Vec<Guard> {
    machine
        .transitions
        .iter()
        .map(|t| Guard::new(&t.guard))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The transition that fires for a fish in `state`, resolving exits and guards on
    /// every call: `(target, transition index)`.
    fn next_state(
        machine: &Machine,
        state: usize,
        inputs: &impl GuardInputs,
    ) -> Option<(usize, usize)> {
        exits(machine)
            .get(state)
            .and_then(|exits| fire(machine, &guards(machine), exits, inputs))
    }

    struct Fear(f32);
    impl GuardInputs for Fear {
        fn motivation(&self, _: usize) -> f32 {
            self.0
        }
        fn visible(&self, _: usize) -> f32 {
            1.0
        }
        fn nearest(&self, _: usize) -> f32 {
            1.0
        }
        fn time_in_state(&self) -> f32 {
            0.0
        }
        fn speed(&self) -> f32 {
            1.0
        }
    }

    #[test]
    fn priority_and_any_decide() {
        // The real path, so that the file's asset paths resolve.
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../species/neon_tetra.toml"
        ));
        let text = std::fs::read_to_string(path).expect("shipped tetra");
        let (report, species) = shoal_schema::parse_species(path, &text);
        let species = species.unwrap_or_else(|| panic!("{}", report.render(false)));
        let m = &species.machine;
        let (wander, school, flee) = (m.state("wander"), m.state("school"), m.state("flee"));
        let (wander, school, flee) = (wander.expect("w"), school.expect("s"), flee.expect("f"));
        // Scared: `any → flee` beats `wander → school` by priority.
        assert_eq!(next_state(m, wander, &Fear(0.9)).map(|t| t.0), Some(flee));
        // Calm with mates in view: wander → school.
        assert_eq!(next_state(m, wander, &Fear(0.0)).map(|t| t.0), Some(school));
        // `any` does not re-enter the state it targets.
        assert_eq!(next_state(m, flee, &Fear(0.9)), None);
    }
}
