//! Every diagnostic code the validator emits, with what it means: one list that the
//! reference (`docs/species-reference.md`, "Diagnostic codes") and the SARIF rules
//! read.

/// What one diagnostic code means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CodeInfo {
    /// The code as printed (`shoal::CODE`), e.g. `unknown-key`.
    pub code: &'static str,
    /// One sentence: what is wrong when it is reported.
    pub summary: &'static str,
    /// How it is usually fixed.
    pub fix: &'static str,
}

const fn code(code: &'static str, summary: &'static str, fix: &'static str) -> CodeInfo {
    CodeInfo { code, summary, fix }
}

/// Every code, sorted by name.
pub const CODES: &[CodeInfo] = &[
    code(
        "asset-path",
        "A path in the file (a model, a species) is absolute, leaves the project, or is not a regular file.",
        "Write the path relative to the file that names it, to a file inside the project.",
    ),
    code(
        "bad-action",
        "An action has no verb, two verbs, or a verb without the value it needs.",
        "Write one verb per action: `{ set = \"fear\", value = 0 }`, `{ add = ..., value = ... }`, `{ emit = ..., range = ... }` or `{ restart = ... }`.",
    ),
    code(
        "bad-distribution",
        "A number is written as a table that is not a distribution, or at a key that cannot vary between individuals.",
        "Write `{ mean = M, sd = S }`, `{ min = A, max = B }` or `{ median = M, log_sd = S }` at a number under body, perception, motivations, behaviours or states.",
    ),
    code(
        "bad-initial",
        "A state's `initial` names a state that is not its child.",
        "Set `parent` in the child's table, or name one of the state's children.",
    ),
    code(
        "bad-model",
        "The species' `look.model` is not a glTF model Shoal can skin to the backbone.",
        "Point it at a `.glb` or `.gltf` file with a skin, or remove it to use the baked shape.",
    ),
    code(
        "bad-name",
        "A name (species, state, event) is not snake_case.",
        "Use lowercase letters, digits and underscores, starting with a letter.",
    ),
    code(
        "bad-remove",
        "`remove = true` on a transition that no inherited transition matches.",
        "Match the inherited transition's `from`, `to` and `when` (or `on`), or drop the entry.",
    ),
    code(
        "duplicate",
        "The same name, tag or transition is declared twice.",
        "Keep one of them.",
    ),
    code(
        "empty-machine",
        "The species declares no states.",
        "Add at least one `[states.NAME]` table and name it in `initial_state`.",
    ),
    code(
        "empty-population",
        "The scene has no `[[population]]` entry.",
        "Add a `[[population]]` with a `species` and a `count`.",
    ),
    code(
        "extends-cycle",
        "A species `extends` itself, directly or through other files, or the chain is too long.",
        "Break the chain: a variant extends a base that extends nothing (at most 8 files).",
    ),
    code(
        "fear-without-tag",
        "A `proximity` motivation fears no tag, so it stays 0.",
        "List the tags it fears, e.g. `fears = [\"predator\"]`.",
    ),
    code(
        "gait-order",
        "A burst-and-coast gait cannot be swum: its kick is no faster than `min_speed`, faster than `max_speed`, or lasts its whole interval.",
        "Keep min_speed < kick_speed ≤ max_speed and kick_duration < interval.",
    ),
    code(
        "guard-cycle",
        "Named guards refer to each other in a circle.",
        "Write one of them out without naming the others.",
    ),
    code(
        "guard-syntax",
        "A guard expression (or a level motivation's rate) does not parse.",
        "Check the operators: `and`, `or`, `not`, `==` (not `=`), and balanced parentheses.",
    ),
    code(
        "guard-too-large",
        "A guard, with its named guards written out, is over 4,096 operations or nests more than 32 deep.",
        "Split it into fewer, simpler named guards.",
    ),
    code(
        "history-on-leaf",
        "A state without children sets `history = true`, which only a parent can use.",
        "Remove `history`, or set it on the parent whose child should be resumed.",
    ),
    code(
        "invalid-parent",
        "The species this one `extends` has errors.",
        "Fix the parent file; its own findings are shown in it.",
    ),
    code(
        "invalid-species",
        "A scene names a species file that has errors.",
        "Fix that species file; its findings are shown in it.",
    ),
    code(
        "missing-asset",
        "A model file the species names does not exist.",
        "Fix the path, or run `shoal assets` to bake the shipped models.",
    ),
    code(
        "missing-key",
        "A required key is missing.",
        "Add the key; the reference lists what each table requires.",
    ),
    code(
        "missing-species",
        "A species file that a scene names (or a species `extends`) does not exist.",
        "Fix the path: it is relative to the file that names it.",
    ),
    code(
        "never-fires",
        "A transition's guard is always false, so it can never fire.",
        "Write the condition it should wait for.",
    ),
    code(
        "no-exit",
        "A state has no transition out while `require_exits` is on.",
        "Add a transition from it (or from one of its ancestors), or turn `require_exits` off.",
    ),
    code(
        "no-initial",
        "A state with children names no `initial` child.",
        "Set `initial` to the child entered when the parent is.",
    ),
    code(
        "no-target",
        "A behaviour that acts on tags (hunt, flee, mob...) lists none, so it never acts.",
        "List the tags it acts on, e.g. `from = [\"predator\"]`.",
    ),
    code(
        "not-finite",
        "A number is NaN or infinite.",
        "Write a finite number.",
    ),
    code(
        "not-utf8",
        "The file is not UTF-8 text.",
        "Save it as UTF-8: TOML is always UTF-8.",
    ),
    code(
        "out-of-range",
        "A number is outside the range its key allows.",
        "The reference gives each key's allowed range.",
    ),
    code(
        "outside-world",
        "Something in the scene (an obstacle, a population's start ball) lies outside the world box or the round tank.",
        "Move it inside the box, or make the box larger.",
    ),
    code(
        "per-step-noise",
        "A zone model's `noise` is written in radians per step, which makes the same fish another animal at another `dt`.",
        "Write `noise_rate` in radians per √second (σ / √dt); a scene converts a per-step `noise` at its own `dt` meanwhile.",
    ),
    code(
        "reserved-name",
        "A name Shoal reserves (`kin`, `food`, `any`, a built-in) is used for something else.",
        "Choose another name.",
    ),
    code(
        "speed-order",
        "The body's speeds are out of order: `min_speed` ≤ `cruise_speed` ≤ `max_speed` must hold.",
        "Reorder the three speeds.",
    ),
    code(
        "state-cycle",
        "States are nested in a circle (a state is its own ancestor).",
        "Give one of them no `parent`.",
    ),
    code(
        "syntax",
        "The file is not valid TOML.",
        "Fix the TOML at the place shown.",
    ),
    code(
        "too-deep",
        "States nest more than three levels deep.",
        "Flatten the machine: a leaf and at most two ancestors.",
    ),
    code(
        "too-many-histories",
        "More than four parent states set `history = true` (each is a slot in every fish's record).",
        "Keep `history` on the parents whose resumption matters.",
    ),
    code(
        "type",
        "A value has the wrong type (a string where a number is expected, and the like).",
        "The reference gives each key's type.",
    ),
    code(
        "unheard-event",
        "A species waits for an event that no species in the scene emits.",
        "Emit it with an action, e.g. `{ emit = \"alarm\", range = 5 }`, or wait for a built-in event.",
    ),
    code(
        "unknown-behaviour",
        "A state uses a behaviour that is not declared under `[behaviours]`.",
        "Declare the behaviour, or fix the name.",
    ),
    code(
        "unknown-key",
        "A key Shoal does not know (often a typo).",
        "Use the suggested key; the reference lists every key.",
    ),
    code(
        "unknown-name",
        "A guard names a motivation, guard, built-in or event that does not exist.",
        "Declare it, or fix the name.",
    ),
    code(
        "unknown-state",
        "A transition, `parent`, `initial` or `initial_state` names a state that is not declared.",
        "Declare the state under `[states.NAME]`, or fix the name.",
    ),
    code(
        "unknown-tag",
        "A tag is used that the species does not perceive (`perception.sees`).",
        "Add the tag to `perception.sees`, or fix the name.",
    ),
    code(
        "unreachable-state",
        "No chain of transitions leads to a state from the initial one.",
        "Add a transition into it, or remove it.",
    ),
    code(
        "unseen-tag",
        "A species sees a tag that no species in the scene has.",
        "Add a species with that tag to the scene, or drop it from `perception.sees`.",
    ),
    code(
        "unused-behaviour",
        "A behaviour is declared but no state uses it.",
        "Give it a weight in some state, or remove it.",
    ),
    code(
        "wide-spread",
        "A distribution's spread would draw more than 1 % of fish outside the key's range (clamped to its edge) or out of the body's speed order.",
        "Narrow the spread, draw between `min` and `max` inside the range, or move the speeds further apart.",
    ),
    code(
        "zero-weight",
        "A state gives a behaviour weight 0 where nothing inherited needs removing.",
        "Remove the entry, or give it a weight.",
    ),
];

/// What `code` means, when it is one of Shoal's.
#[must_use]
pub fn code_info(code: &str) -> Option<&'static CodeInfo> {
    CODES.iter().find(|c| c.code == code)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_sorted_and_unique() {
        for pair in CODES.windows(2) {
            assert!(
                pair[0].code < pair[1].code,
                "{} then {}",
                pair[0].code,
                pair[1].code
            );
        }
    }

    /// Every code the validator's source passes to `Diagnostic::error` or `warning` as a
    /// literal is catalogued (computed codes are checked when they are made).
    #[test]
    fn every_code_written_in_the_validator_is_catalogued() {
        let mut missing = Vec::new();
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        for entry in walk(&src) {
            let text = std::fs::read_to_string(&entry).unwrap_or_default();
            for (i, _) in text.match_indices("Diagnostic::") {
                let rest = &text[i..];
                let Some(open) = rest.find('(') else { continue };
                let verb = &rest["Diagnostic::".len()..open];
                if verb != "error" && verb != "warning" {
                    continue;
                }
                let arg = rest[open + 1..].trim_start();
                if let Some(lit) = arg.strip_prefix('"').and_then(|a| a.split('"').next())
                    && code_info(lit).is_none()
                {
                    missing.push(format!("{}: {lit}", entry.display()));
                }
            }
        }
        assert!(missing.is_empty(), "not in CODES: {missing:?}");
    }

    fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
        let mut out = Vec::new();
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                out.extend(walk(&path));
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
        out
    }
}
