//! The state machine interpreter: one active state per fish, transitions tried in
//! priority order, `any` transitions, compiled guards.

use shoal_schema::Machine;
use shoal_schema::expr::GuardInputs;

/// The transition that fires for a fish in `state`, if any: `(target, transition index)`.
#[must_use]
pub fn next_state(
    machine: &Machine,
    state: usize,
    inputs: &impl GuardInputs,
) -> Option<(usize, usize)> {
    machine
        .transitions
        .iter()
        .enumerate()
        .find(|(_, t)| {
            let applies = match t.from {
                Some(from) => from == state,
                None => t.to != state,
            };
            applies && t.guard.holds(inputs)
        })
        .map(|(i, t)| (t.to, i))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
