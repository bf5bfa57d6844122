//! Copy and paste of states. A copy is a TOML fragment of a species file: the states
//! picked with their children, the transitions that leave them (and those from `any`
//! into them), and what those read that the species declares (behaviours, guards,
//! motivations), so that it pastes into the same species or another one and validates.
//!
//! Pasting renames a state whose name is taken (`flee` becomes `flee_2`, everywhere the
//! copy names it), keeps the target's own behaviour, guard or motivation of a name both
//! have, and leaves out a transition to a state the target lacks: each of these is said.

use std::collections::{BTreeSet, HashMap, HashSet};

use toml_edit::{ArrayOfTables, DocumentMut, Item, Table};

use crate::keys::{set_str as set, str_of};
use crate::nesting::family;

/// The first line of every copy: what it is, for whoever finds it in their clipboard.
const HEADER: &str = "# Shoal states, copied from species";

/// The sections a copy carries besides its states and transitions, in file order.
const DECLARED: [&str; 3] = ["motivations", "behaviours", "guards"];

/// Why a text cannot be pasted.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PasteError {
    /// The text is not TOML.
    #[error("the clipboard is not TOML ({0})")]
    NotToml(String),
    /// TOML without states.
    #[error("the clipboard holds no states (copy states in a graph first)")]
    NoStates,
    /// The target has no `states` table to add to.
    #[error("this file's `states` is not a table")]
    NoStateTable,
}

/// What a paste did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Pasted {
    /// The states added, by their new names, in the copy's order.
    pub states: Vec<String>,
    /// States renamed because the name was taken: old name, new name.
    pub renamed: Vec<(String, String)>,
    /// Declarations the target already had, kept as the target wrote them.
    pub kept: Vec<String>,
    /// Transitions left out, to states the target lacks: from, to.
    pub dropped: Vec<(String, String)>,
}

impl Pasted {
    /// One line saying what was pasted, renamed, kept and left out.
    #[must_use]
    pub fn summary(&self) -> String {
        let pairs = |list: &[(String, String)], sep: &str| {
            let items: Vec<String> = list.iter().map(|(a, b)| format!("{a}{sep}{b}")).collect();
            items.join(", ")
        };
        let mut parts = vec![format!("pasted {}", self.states.join(", "))];
        if !self.renamed.is_empty() {
            parts.push(format!(
                "renamed {} (the names were taken)",
                pairs(&self.renamed, " as ")
            ));
        }
        if !self.kept.is_empty() {
            parts.push(format!("this species' own {} kept", self.kept.join(", ")));
        }
        if !self.dropped.is_empty() {
            parts.push(format!(
                "left out {} (no such state here)",
                pairs(&self.dropped, " -> ")
            ));
        }
        parts.join("; ")
    }
}

/// The copy of `picked` (with their children) from `doc`, species `species`, as the
/// TOML text that goes on the clipboard.
#[must_use]
pub fn copy(doc: &DocumentMut, picked: &[String], species: &str) -> String {
    let names = family(doc, picked);
    let mut out = DocumentMut::new();
    let Some(states) = doc.get("states").and_then(Item::as_table) else {
        return out.to_string();
    };
    let copied: BTreeSet<&str> = names.iter().map(String::as_str).collect();
    let leaving: Vec<Table> = doc
        .get("transitions")
        .and_then(Item::as_array_of_tables)
        .into_iter()
        .flat_map(ArrayOfTables::iter)
        .filter(|t| {
            let (from, to) = (str_at(t, "from"), str_at(t, "to"));
            copied.contains(from) || (from == "any" && copied.contains(to))
        })
        .cloned()
        .collect();
    let mut seen: HashSet<String> = names.iter().cloned().collect();
    for name in &names {
        if let Some(t) = states.get(name) {
            seen.extend(words_of(&t.to_string()));
        }
    }
    for t in &leaving {
        seen.extend(words_of(&t.to_string()));
    }
    for (section, table) in declarations_read(doc, &mut seen) {
        out.insert(section, Item::Table(table));
    }
    let mut copied_states = Table::new();
    copied_states.set_implicit(true);
    for name in &names {
        if let Some(t) = states.get(name) {
            copied_states.insert(name, t.clone());
        }
    }
    out.insert("states", Item::Table(copied_states));
    if !leaving.is_empty() {
        out.insert(
            "transitions",
            Item::ArrayOfTables(leaving.into_iter().collect()),
        );
    }
    for (_, item) in out.iter_mut() {
        unplace(item);
    }
    format!("{HEADER} `{species}`\n{out}")
}

/// The motivations, behaviours and guards of `doc` named in `seen`, and those they
/// name in turn, each section as a table (only the sections with something in them).
fn declarations_read(doc: &DocumentMut, seen: &mut HashSet<String>) -> Vec<(&'static str, Table)> {
    let mut found: Vec<(&'static str, Table)> = DECLARED
        .iter()
        .map(|s| {
            let mut t = Table::new();
            t.set_implicit(*s != "guards");
            (*s, t)
        })
        .collect();
    loop {
        let mut more = Vec::new();
        for (section, taken) in &mut found {
            let Some(table) = doc.get(section).and_then(Item::as_table) else {
                continue;
            };
            for (name, item) in table {
                if seen.contains(name) && !taken.contains_key(name) {
                    taken.insert(name, item.clone());
                    more.extend(words_of(&item.to_string()));
                }
            }
        }
        let before = seen.len();
        seen.extend(more);
        if seen.len() == before {
            break;
        }
    }
    found.retain(|(_, t)| !t.is_empty());
    found
}

/// Pastes a copy into `doc`.
///
/// # Errors
/// The text is not TOML, holds no states, or `doc`'s `states` is not a table.
pub fn paste(doc: &mut DocumentMut, text: &str) -> Result<Pasted, PasteError> {
    let copy: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| PasteError::NotToml(e.message().to_owned()))?;
    let copied = copy
        .get("states")
        .and_then(Item::as_table)
        .filter(|t| !t.is_empty())
        .ok_or(PasteError::NoStates)?;
    let mut pasted = Pasted::default();
    let names = new_names(doc, copied, &mut pasted);
    let mut kept = Vec::new();
    for section in DECLARED {
        if let Some(table) = copy.get(section).and_then(Item::as_table) {
            add_declarations(doc, section, table, &mut kept);
        }
    }
    pasted.kept = kept;
    let mut add = Vec::new();
    for (name, item) in copied {
        let Some(mut table) = item.as_table().cloned() else {
            continue;
        };
        for key in ["parent", "initial"] {
            let referenced = str_at(&table, key).to_owned();
            match names.get(&referenced) {
                Some(new) => set(&mut table, key, new),
                // A child copied without its parent joins the top level.
                None if key == "parent"
                    && !referenced.is_empty()
                    && !has_state(doc, &referenced) =>
                {
                    table.remove("parent");
                }
                None => {}
            }
        }
        table.set_position(None);
        add.push((names[name].clone(), table));
    }
    let states = doc
        .entry("states")
        .or_insert_with(|| {
            let mut t = Table::new();
            t.set_implicit(true);
            Item::Table(t)
        })
        .as_table_mut()
        .ok_or(PasteError::NoStateTable)?;
    for (name, table) in add {
        pasted.states.push(name.clone());
        states.insert(&name, Item::Table(table));
    }
    paste_transitions(doc, &copy, &names, &mut pasted);
    Ok(pasted)
}

/// A name for each copied state: its own, or the first `name_N` free in `doc` and in
/// the copy.
fn new_names(doc: &DocumentMut, copied: &Table, pasted: &mut Pasted) -> HashMap<String, String> {
    let mut taken: HashSet<String> = doc
        .get("states")
        .and_then(Item::as_table_like)
        .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
        .unwrap_or_default();
    taken.insert("any".into());
    taken.extend(copied.iter().map(|(k, _)| k.to_owned()));
    let mut names = HashMap::new();
    for (name, _) in copied {
        let new = if has_state(doc, name) {
            // Among this many suffixes one is free.
            let new = (2..=taken.len() + 2)
                .map(|n| format!("{name}_{n}"))
                .find(|n| !taken.contains(n))
                .unwrap_or_else(|| format!("{name}_copy"));
            taken.insert(new.clone());
            pasted.renamed.push((name.to_owned(), new.clone()));
            new
        } else {
            name.to_owned()
        };
        names.insert(name.to_owned(), new);
    }
    names
}

/// Adds the copy's declarations of `section` that `doc` lacks; a name `doc` has is kept
/// as `doc` wrote it (and listed in `kept`).
fn add_declarations(doc: &mut DocumentMut, section: &str, copied: &Table, kept: &mut Vec<String>) {
    let target = doc.entry(section).or_insert_with(|| {
        let mut t = Table::new();
        t.set_implicit(section != "guards");
        Item::Table(t)
    });
    let Some(target) = target.as_table_like_mut() else {
        return;
    };
    for (name, item) in copied {
        if target.contains_key(name) {
            kept.push(format!("{section}.{name}"));
        } else {
            let mut item = item.clone();
            unplace(&mut item);
            target.insert(name, item);
        }
    }
}

/// Appends the copy's transitions, renamed; one to a state neither copied nor in `doc`
/// is left out.
fn paste_transitions(
    doc: &mut DocumentMut,
    copy: &DocumentMut,
    names: &HashMap<String, String>,
    pasted: &mut Pasted,
) {
    let renamed: HashMap<String, String> = names
        .iter()
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (a.clone(), b.clone()))
        .collect();
    let mut add = Vec::new();
    for t in copy
        .get("transitions")
        .and_then(Item::as_array_of_tables)
        .into_iter()
        .flat_map(ArrayOfTables::iter)
    {
        let (from, to) = (str_at(t, "from"), str_at(t, "to"));
        let new_from = names.get(from).map_or(from, String::as_str);
        let Some(new_to) = names
            .get(to)
            .map(String::as_str)
            .or_else(|| has_state(doc, to).then_some(to))
        else {
            pasted.dropped.push((new_from.to_owned(), to.to_owned()));
            continue;
        };
        let mut t = t.clone();
        set(&mut t, "from", new_from);
        set(&mut t, "to", new_to);
        // A guard that asks about a renamed state (`time_in(flee)`) asks about its copy.
        if let Some(when) = t.get("when").and_then(Item::as_str) {
            let when = rename_states_asked(when, &renamed);
            set(&mut t, "when", &when);
        }
        t.set_position(None);
        add.push(t);
    }
    if add.is_empty() {
        return;
    }
    match doc
        .get_mut("transitions")
        .and_then(Item::as_array_of_tables_mut)
    {
        Some(list) => list.extend(add),
        None => {
            doc.insert(
                "transitions",
                Item::ArrayOfTables(add.into_iter().collect()),
            );
        }
    }
}

/// The text at `key` of `t`, or "".
fn str_at<'a>(t: &'a Table, key: &str) -> &'a str {
    str_of(t, key).unwrap_or_default()
}

/// Clears the file positions of a table and the tables in it, so that they are written
/// after what the target has already (a pasted table keeps the place it had in its
/// own file otherwise).
fn unplace(item: &mut Item) {
    if let Some(t) = item.as_table_mut() {
        t.set_position(None);
        for (_, inner) in t.iter_mut() {
            unplace(inner);
        }
    }
}

/// The names in a text: runs of letters, digits and `_`.
fn words_of(text: &str) -> impl Iterator<Item = String> + '_ {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .map(str::to_owned)
}

/// Whether `doc` has the state `name`.
fn has_state(doc: &DocumentMut, name: &str) -> bool {
    doc.get("states")
        .and_then(Item::as_table_like)
        .is_some_and(|t| t.contains_key(name))
}

/// The guard `when` with each state it asks about (`in(..)`, `time_in(..)`) that is a key
/// of `renamed` written as its new name; a guard that does not parse is left as it is
/// (the validator says what is wrong with it). A guard or motivation that shares a
/// renamed state's name stays.
fn rename_states_asked(when: &str, renamed: &HashMap<String, String>) -> String {
    let Ok(expr) = shoal_schema::expr::parse(when) else {
        return when.to_owned();
    };
    let mut out = when.to_owned();
    for (state, span) in expr.states_asked().into_iter().rev() {
        if let Some(new) = renamed.get(state) {
            out.replace_range(span, new);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::species_file;
    use std::path::Path;

    /// Who nests in whom, and the transitions with their priorities.
    type Structure = (BTreeSet<(String, String)>, BTreeSet<(String, String, i32)>);

    /// The nesting (child, parent) and the transitions (from, named target, priority)
    /// among `states` of a species that validates, with names through `rename`.
    fn structure(
        path: &Path,
        text: &str,
        states: &[&str],
        rename: &dyn Fn(&str) -> String,
    ) -> Structure {
        let (report, species) = shoal_schema::parse_species(path, text);
        assert!(!report.has_errors(), "{:#?}\n{text}", report.diagnostics);
        let machine = species.expect("valid").machine;
        let name = |i: usize| rename(&machine.states[i].name);
        let within = |n: &str| states.iter().any(|s| rename(s) == n);
        let nesting = machine
            .states
            .iter()
            .filter_map(|s| Some((rename(&s.name), name(s.parent?))))
            .filter(|(c, _)| within(c))
            .collect();
        let edges = machine
            .transitions
            .iter()
            .map(|t| {
                (
                    t.from.map_or("any".into(), name),
                    name(t.target),
                    t.priority,
                )
            })
            .filter(|(f, t, _)| within(t) && (within(f) || f == "any"))
            .collect();
        (nesting, edges)
    }

    #[test]
    fn a_parent_is_copied_with_its_children_their_transitions_and_what_they_read() {
        let (_, text) = species_file("guppy");
        let doc: DocumentMut = text.parse().expect("toml");
        let copy = copy(&doc, &["threatened".into()], "guppy");
        assert!(copy.starts_with("# Shoal states, copied from species `guppy`"));
        let copied: DocumentMut = copy.parse().expect("a copy is TOML");
        let names = |section: &str| -> Vec<String> {
            copied
                .get(section)
                .and_then(Item::as_table)
                .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
                .unwrap_or_default()
        };
        assert_eq!(names("states"), ["threatened", "flee", "freeze"]);
        assert_eq!(names("behaviours"), ["school", "display", "escape"]);
        assert_eq!(names("guards"), ["afraid", "safe"]);
        assert_eq!(names("motivations"), ["fear"]);
        let edges: Vec<(String, String)> = copied["transitions"]
            .as_array_of_tables()
            .expect("transitions")
            .iter()
            .map(|t| (str_at(t, "from").to_owned(), str_at(t, "to").to_owned()))
            .collect();
        let edge = |a: &str, b: &str| (a.to_owned(), b.to_owned());
        assert_eq!(
            edges,
            [
                edge("any", "threatened"),
                edge("any", "threatened"),
                edge("flee", "freeze"),
                edge("freeze", "flee"),
                edge("threatened", "calm"),
            ]
        );
    }

    #[test]
    fn a_parent_pasted_into_another_species_validates_with_the_same_structure() {
        let (guppy_path, guppy) = species_file("guppy");
        let (tetra_path, tetra) = species_file("neon_tetra");
        let copy = copy(
            &guppy.parse().expect("toml"),
            &["threatened".into()],
            "guppy",
        );
        let mut doc: DocumentMut = tetra.parse().expect("toml");
        let pasted = paste(&mut doc, &copy).expect("pastes");
        // The tetra has a `flee` of its own: the copy's is renamed, everywhere.
        assert_eq!(pasted.renamed, [("flee".to_owned(), "flee_2".to_owned())]);
        assert_eq!(pasted.states, ["threatened", "flee_2", "freeze"]);
        assert_eq!(
            pasted.dropped,
            [("threatened".to_owned(), "calm".to_owned())],
            "the tetra has no `calm` state"
        );
        let rename = |s: &str| {
            if s == "flee" {
                "flee_2".into()
            } else {
                s.to_owned()
            }
        };
        let family = ["threatened", "flee", "freeze"];
        let before = structure(&guppy_path, &guppy, &family, &rename);
        let same = |s: &str| s.to_owned();
        let new = ["threatened", "flee_2", "freeze"];
        let after = structure(&tetra_path, &doc.to_string(), &new, &same);
        assert_eq!(after, before);
        assert!(!before.0.is_empty() && !before.1.is_empty());
        // What the tetra had comes first, in its order: each of its lines is found, after
        // the one before.
        let text = doc.to_string();
        let mut rest = text.as_str();
        for line in tetra.lines().filter(|l| !l.trim().is_empty()) {
            let at = rest
                .find(line)
                .unwrap_or_else(|| panic!("lost `{line}`:\n{text}"));
            rest = &rest[at + line.len()..];
        }
    }

    #[test]
    fn a_duplicate_in_its_own_species_renames_every_state_and_the_guards_that_name_them() {
        let (path, guppy) = species_file("guppy");
        let mut doc: DocumentMut = guppy.parse().expect("toml");
        let copy = copy(&doc, &["threatened".into()], "guppy");
        let pasted = paste(&mut doc, &copy).expect("pastes");
        assert_eq!(pasted.states, ["threatened_2", "flee_2", "freeze_2"]);
        assert!(pasted.dropped.is_empty());
        let text = doc.to_string();
        assert!(
            text.contains("when = \"safe and time_in(threatened_2) > 3\""),
            "{text}"
        );
        let family = ["threatened", "flee", "freeze"];
        let same = |s: &str| s.to_owned();
        let renamed = |s: &str| {
            if family.contains(&s) {
                format!("{s}_2")
            } else {
                s.to_owned()
            }
        };
        let original = structure(&path, &guppy, &family, &renamed);
        let copies = family.map(|s| format!("{s}_2"));
        let copies: Vec<&str> = copies.iter().map(String::as_str).collect();
        assert_eq!(structure(&path, &text, &copies, &same), original);
    }

    #[test]
    fn a_renamed_copy_renames_what_guards_ask_about_it_not_a_guard_of_its_name() {
        // A guard and a state both called `calm`: the copy's guard still reads the guard.
        let text = "[guards]\ncalm = \"fear < 0.1\"\n\n[states.calm]\n\n[[transitions]]\n\
                    from = \"calm\"\nto = \"calm\"\nwhen = \"calm and time_in(calm) > 1\"\n";
        let mut doc: DocumentMut = text.parse().expect("toml");
        let copy = copy(&doc, &["calm".into()], "x");
        paste(&mut doc, &copy).expect("pastes");
        let pasted = doc.to_string();
        assert!(
            pasted.contains(
                "from = \"calm_2\"\nto = \"calm_2\"\nwhen = \"calm and time_in(calm_2) > 1\""
            ),
            "{pasted}"
        );
    }

    #[test]
    fn text_that_holds_no_states_is_refused_and_changes_nothing() {
        let (_, tetra) = species_file("neon_tetra");
        let mut doc: DocumentMut = tetra.parse().expect("toml");
        assert!(matches!(
            paste(&mut doc, "hello there"),
            Err(PasteError::NotToml(_))
        ));
        assert_eq!(
            paste(&mut doc, "[body]\nradius = 1.0\n"),
            Err(PasteError::NoStates)
        );
        assert_eq!(doc.to_string(), tetra);
    }
}
