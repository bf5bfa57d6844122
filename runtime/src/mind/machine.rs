//! The state machine interpreter: one active leaf state per fish (nested in its
//! ancestors), transitions tried in priority order, `any` transitions, events, compiled
//! guards.

use shoal_schema::Machine;
use shoal_schema::expr::GuardInputs;

use super::guard::Guard;

/// Per state, the transitions that can leave it, in the order they are tried: resolved
/// once per species, so a step tries only those. A fish is always in a leaf; a leaf's
/// exits are its own, its ancestors' and the `any` ones that do not lead into a state
/// it is in. They are tried by priority, highest first; among equal priorities the
/// innermost level first (the leaf's own and `any`, then its parent's, and so on out,
/// as `XState` and `StateTree` do: the more specific state decides), then in file order.
/// Priority comes first because it is what a designer writes to say "fear before
/// hunger", whichever level each transition sits on.
#[must_use]
pub fn exits(machine: &Machine) -> Vec<Vec<u16>> {
    let n = machine.states.len();
    let mut own: Vec<Vec<u16>> = vec![Vec::new(); n];
    let mut any = Vec::new();
    // In transition (priority) order, so each list is too.
    for (i, t) in machine.transitions.iter().enumerate() {
        let Ok(i) = u16::try_from(i) else { break };
        match t.from {
            Some(from) => own[from].push(i),
            None => any.push(i),
        }
    }
    let nested = machine.states.iter().any(|s| s.parent.is_some());
    (0..n)
        .map(|leaf| {
            if !machine.is_leaf(leaf) {
                return Vec::new();
            }
            let any = any
                .iter()
                .filter(|&&i| !machine.within(leaf, machine.transitions[usize::from(i)].target));
            if !nested {
                // One level: the two lists merged in transition order.
                let mut list: Vec<u16> = own[leaf].iter().chain(any).copied().collect();
                list.sort_unstable();
                return list;
            }
            let mut list: Vec<(u16, usize)> = any.map(|&i| (i, 0)).collect();
            for (level, state) in machine.chain(leaf).enumerate() {
                list.extend(own[state].iter().map(|&i| (i, level)));
            }
            let key = |&(i, level): &(u16, usize)| {
                (
                    std::cmp::Reverse(machine.transitions[usize::from(i)].priority),
                    level,
                    i,
                )
            };
            list.sort_by_key(key);
            list.into_iter().map(|(i, _)| i).collect()
        })
        .collect()
}

/// One way out of a state as the pass tries it: the guard beside the event it waits for
/// and where it lands, so that trying it reads one record.
#[derive(Debug, Clone, PartialEq)]
pub struct Exit {
    /// The transition's guard, in the runtime's form.
    pub guard: Guard,
    /// The scene-wide bit of the event it waits for, 0 for none.
    pub wait: u32,
    /// The state it targets.
    pub to: u16,
    /// Its index among the machine's transitions.
    pub transition: u16,
}

/// Per state, its ways out in priority order (the [`exits`] with their guards, in the
/// runtime's form, and targets beside them); `waits` holds each transition's event bit.
#[must_use]
pub fn ways_out(machine: &Machine, waits: &[u32]) -> Vec<Box<[Exit]>> {
    exits(machine)
        .into_iter()
        .map(|list| {
            list.into_iter()
                .map(|t| {
                    let i = usize::from(t);
                    Exit {
                        guard: Guard::new(&machine.transitions[i].guard),
                        wait: waits.get(i).copied().unwrap_or(0),
                        to: u16::try_from(machine.transitions[i].to).unwrap_or(u16::MAX),
                        transition: t,
                    }
                })
                .collect()
        })
        .collect()
}

/// The transition that fires among one state's `exits` (from [`ways_out`]), if any:
/// `(target leaf, transition index)`. A transition that waits for an event fires only
/// with that event's bit in `inbox`.
#[must_use]
#[inline]
pub(crate) fn fire(
    exits: &[Exit],
    inbox: u32,
    inputs: &impl GuardInputs,
) -> Option<(usize, usize)> {
    exits
        .iter()
        .find(|e| inbox & e.wait == e.wait && e.guard.holds(inputs))
        .map(|e| (usize::from(e.to), usize::from(e.transition)))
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
        let waits = vec![0; machine.transitions.len()];
        ways_out(machine, &waits)
            .get(state)
            .and_then(|exits| fire(exits, 0, inputs))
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
