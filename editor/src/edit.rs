//! Edits to a species file, applied with `toml_edit` so everything the user did not touch
//! (comments, order, spacing) stays byte for byte.

use shoal_schema::species::{Behaviour, BehaviourKind, Motivation, MotivationModel};
use toml_edit::{DocumentMut, Item, Table, Value, value};

use crate::keys::{replace, set_str, str_of};

/// One change the editor can make to a species file.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Add an empty state.
    AddState(String),
    /// Add a behaviour of a built-in kind with every key at its default
    /// ([`Behaviour::template`]).
    AddBehaviour {
        /// Its name.
        name: String,
        /// A [`BehaviourKind`] as written in files.
        kind: String,
    },
    /// Add a motivation of a model with its starting values ([`Motivation::template`]).
    AddMotivation {
        /// Its name.
        name: String,
        /// A [`MotivationModel`] as written in files.
        model: String,
    },
    /// Paste states copied as TOML (from this species or another): taken names renamed,
    /// the target's own behaviours, guards and motivations kept, transitions to states
    /// it lacks left out.
    Paste {
        /// The copy, as TOML.
        fragment: String,
    },
    /// Remove a state and every transition into or out of it.
    RemoveState(String),
    /// Remove several states at once (a cut): one undo step.
    RemoveStates(Vec<String>),
    /// Put sibling states under a new parent, changing nothing the fish do.
    Group {
        /// The states.
        states: Vec<String>,
        /// The new parent's name.
        parent: String,
    },
    /// Take a parent away, its children in its place with its blend and transitions
    /// (refused where they could not carry what it holds).
    Ungroup(String),
    /// Set a state's note, kept as `# note:` comments above it (empty: none).
    SetNote {
        /// The state.
        state: String,
        /// The note.
        text: String,
    },
    /// Rename a state everywhere it is named.
    RenameState {
        /// Old name.
        from: String,
        /// New name.
        to: String,
    },
    /// Make a state the initial one.
    SetInitial(String),
    /// Set (or add) a behaviour's weight in a state.
    SetWeight {
        /// The state.
        state: String,
        /// The behaviour.
        behaviour: String,
        /// The weight.
        weight: f32,
    },
    /// Take a behaviour out of a state.
    RemoveWeight {
        /// The state.
        state: String,
        /// The behaviour.
        behaviour: String,
    },
    /// Append a transition.
    AddTransition {
        /// From (a state or `any`).
        from: String,
        /// To.
        to: String,
        /// Guard.
        when: String,
    },
    /// Delete the transition at this index of `[[transitions]]`.
    RemoveTransition(usize),
    /// Point a transition at another state.
    Retarget {
        /// Index in `[[transitions]]`.
        index: usize,
        /// New target.
        to: String,
    },
    /// Change a transition's guard text.
    SetGuard {
        /// Index in `[[transitions]]`.
        index: usize,
        /// New guard.
        when: String,
    },
    /// Change a transition's priority.
    SetPriority {
        /// Index in `[[transitions]]`.
        index: usize,
        /// New priority.
        priority: i32,
    },
    /// Set a number at a dotted key path, e.g. `body.max_speed`.
    SetNumber {
        /// Dotted path.
        key: String,
        /// New value.
        number: f32,
    },
    /// Set a string at a dotted key path, e.g. `display_name`.
    SetString {
        /// Dotted path.
        key: String,
        /// New value.
        text: String,
    },
    /// Replace a list of strings at a dotted key path, e.g. `tags`.
    SetList {
        /// Dotted path.
        key: String,
        /// New items.
        items: Vec<String>,
    },
}

/// The guard of a transition just drawn: false, so it does nothing until its guard is
/// written (a live preview would otherwise move fish along it while it is typed).
pub const NEW_GUARD: &str = "false";

/// Why an edit could not be applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct EditError(pub String);

impl Edit {
    /// A key identifying what the edit changes, so typing in one field is one undo step.
    #[must_use]
    pub fn target(&self) -> Option<String> {
        match self {
            Self::SetWeight {
                state, behaviour, ..
            } => Some(format!("w:{state}.{behaviour}")),
            Self::SetGuard { index, .. } => Some(format!("g:{index}")),
            Self::SetNote { state, .. } => Some(format!("n:{state}")),
            Self::SetPriority { index, .. } => Some(format!("p:{index}")),
            Self::SetNumber { key, .. }
            | Self::SetString { key, .. }
            | Self::SetList { key, .. } => Some(format!("k:{key}")),
            _ => None,
        }
    }

    /// Applies the edit to `doc`.
    ///
    /// # Errors
    /// The edit names something the file does not have.
    #[expect(
        clippy::too_many_lines,
        reason = "one arm per edit kind reads best as one match"
    )]
    pub fn apply(&self, doc: &mut DocumentMut) -> Result<(), EditError> {
        match self {
            Self::AddState(name) => {
                let states = states(doc)?;
                if states.contains_key(name) {
                    return Err(EditError(format!("there is already a state `{name}`")));
                }
                let mut table = Table::new();
                table.insert("behaviours", value(toml_edit::InlineTable::new()));
                states.insert(name, Item::Table(table));
            }
            Self::AddBehaviour { name, kind } => {
                let kind: BehaviourKind = kind
                    .parse()
                    .map_err(|_| EditError(format!("there is no behaviour kind `{kind}`")))?;
                insert_named(
                    doc,
                    "behaviours",
                    name,
                    table_of(&Behaviour::template(kind))?,
                )?;
            }
            Self::AddMotivation { name, model } => {
                let model: MotivationModel = model
                    .parse()
                    .map_err(|_| EditError(format!("there is no motivation model `{model}`")))?;
                let template = Motivation::template(model);
                insert_named(doc, "motivations", name, table_of(&template)?)?;
            }
            Self::Paste { fragment } => {
                crate::clip::paste(doc, fragment).map_err(|e| EditError(e.to_string()))?;
            }
            Self::Group { states, parent } => {
                crate::nesting::group(doc, states, parent).map_err(EditError)?;
            }
            Self::Ungroup(parent) => crate::nesting::ungroup(doc, parent).map_err(EditError)?,
            Self::SetNote { state, text } => {
                crate::notes::set_note(doc, state, text).map_err(EditError)?;
            }
            Self::RemoveStates(names) => {
                for name in names {
                    Self::RemoveState(name.clone()).apply(doc)?;
                }
            }
            Self::RemoveState(name) => {
                states(doc)?
                    .remove(name)
                    .ok_or_else(|| missing_state(name))?;
                if let Some(list) = transitions(doc) {
                    list.retain(|t| {
                        str_of(t, "from") != Some(name.as_str())
                            && str_of(t, "to") != Some(name.as_str())
                    });
                }
            }
            Self::RenameState { from, to } => {
                let states = states(doc)?;
                if states.contains_key(to) {
                    return Err(EditError(format!("there is already a state `{to}`")));
                }
                let table = states.remove(from).ok_or_else(|| missing_state(from))?;
                states.insert(to, table);
                if let Some(list) = transitions(doc) {
                    for t in list.iter_mut() {
                        for key in ["from", "to"] {
                            if str_of(t, key) == Some(from.as_str()) {
                                set_str(t, key, to);
                            }
                        }
                    }
                }
                if doc.get("initial_state").and_then(Item::as_str) == Some(from.as_str()) {
                    set_str(doc.as_table_mut(), "initial_state", to);
                }
            }
            Self::SetInitial(name) => set_str(doc.as_table_mut(), "initial_state", name),
            Self::SetWeight {
                state,
                behaviour,
                weight,
            } => {
                let blend = behaviours_of(doc, state)?;
                let number = Value::from(round(*weight));
                match blend.get_mut(behaviour).and_then(Item::as_value_mut) {
                    Some(v) => replace(v, number),
                    None => {
                        blend.insert(behaviour, Item::Value(number));
                    }
                }
            }
            Self::RemoveWeight { state, behaviour } => {
                behaviours_of(doc, state)?.remove(behaviour);
            }
            Self::AddTransition { from, to, when } => {
                let mut t = Table::new();
                t.insert("from", value(from.as_str()));
                t.insert("to", value(to.as_str()));
                t.insert("when", value(when.as_str()));
                if let Some(list) = doc
                    .get_mut("transitions")
                    .and_then(Item::as_array_of_tables_mut)
                {
                    list.push(t);
                } else {
                    {
                        let mut list = toml_edit::ArrayOfTables::new();
                        list.push(t);
                        doc.insert("transitions", Item::ArrayOfTables(list));
                    }
                }
            }
            Self::RemoveTransition(index) => {
                let list = transitions(doc).ok_or_else(|| missing_transition(*index))?;
                if *index >= list.len() {
                    return Err(missing_transition(*index));
                }
                list.remove(*index);
            }
            Self::Retarget { index, to } => set_str(transition(doc, *index)?, "to", to),
            Self::SetGuard { index, when } => set_str(transition(doc, *index)?, "when", when),
            Self::SetPriority { index, priority } => {
                let t = transition(doc, *index)?;
                match t.get_mut("priority").and_then(Item::as_value_mut) {
                    Some(v) => replace(v, Value::from(i64::from(*priority))),
                    None => {
                        t.insert("priority", value(i64::from(*priority)));
                    }
                }
            }
            Self::SetNumber { key, number } => set_at(doc, key, Value::from(round(*number)))?,
            Self::SetString { key, text } => set_at(doc, key, Value::from(text.as_str()))?,
            Self::SetList { key, items } => set_at(
                doc,
                key,
                Value::Array(items.iter().map(String::as_str).collect()),
            )?,
        }
        Ok(())
    }
}

/// A weight as a short decimal: 0.8, not 0.800000011920929.
fn round(x: f32) -> f64 {
    format!("{x}").parse().unwrap_or(f64::from(x))
}

fn missing_state(name: &str) -> EditError {
    EditError(format!("there is no state `{name}`"))
}

fn missing_transition(index: usize) -> EditError {
    EditError(format!("there is no transition {index}"))
}

fn states(doc: &mut DocumentMut) -> Result<&mut Table, EditError> {
    if !doc.contains_key("states") {
        let mut t = Table::new();
        t.set_implicit(true);
        doc.insert("states", Item::Table(t));
    }
    doc.get_mut("states")
        .and_then(Item::as_table_mut)
        .ok_or_else(|| EditError("`states` is not a table".into()))
}

/// Adds `[group.name]`, refusing a name already taken.
fn insert_named(
    doc: &mut DocumentMut,
    group: &str,
    name: &str,
    table: Table,
) -> Result<(), EditError> {
    if !doc.contains_key(group) {
        let mut t = Table::new();
        t.set_implicit(true);
        doc.insert(group, Item::Table(t));
    }
    let parent = doc
        .get_mut(group)
        .and_then(Item::as_table_mut)
        .ok_or_else(|| EditError(format!("`{group}` is not a table")))?;
    if parent.contains_key(name) {
        return Err(EditError(format!("there is already a `{group}.{name}`")));
    }
    parent.insert(name, Item::Table(table));
    Ok(())
}

fn transitions(doc: &mut DocumentMut) -> Option<&mut toml_edit::ArrayOfTables> {
    doc.get_mut("transitions")
        .and_then(Item::as_array_of_tables_mut)
}

fn transition(doc: &mut DocumentMut, index: usize) -> Result<&mut Table, EditError> {
    transitions(doc)
        .and_then(|l| l.get_mut(index))
        .ok_or_else(|| missing_transition(index))
}

fn behaviours_of<'a>(
    doc: &'a mut DocumentMut,
    state: &str,
) -> Result<&'a mut dyn toml_edit::TableLike, EditError> {
    let states = states(doc)?;
    // A variant writes the weights it changes of a state it inherits: its table here
    // holds only them.
    if !states.contains_key(state) {
        states.insert(state, Item::Table(Table::new()));
    }
    let table = states
        .get_mut(state)
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| missing_state(state))?;
    if !table.contains_key("behaviours") {
        table.insert("behaviours", value(toml_edit::InlineTable::new()));
    }
    table
        .get_mut("behaviours")
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| EditError(format!("`states.{state}.behaviours` is not a table")))
}

/// Sets a value at a dotted path, creating inline parents as needed.
fn set_at(doc: &mut DocumentMut, key: &str, new: Value) -> Result<(), EditError> {
    let parts: Vec<&str> = key.split('.').collect();
    let Some((last, parents)) = parts.split_last() else {
        return Err(EditError("empty key".into()));
    };
    let mut table: &mut dyn toml_edit::TableLike = doc.as_table_mut();
    for part in parents {
        if !table.contains_key(part) {
            table.insert(part, Item::Table(Table::new()));
        }
        table = table
            .get_mut(part)
            .and_then(Item::as_table_like_mut)
            .ok_or_else(|| EditError(format!("`{part}` in `{key}` is not a table")))?;
    }
    match table.get_mut(last).and_then(Item::as_value_mut) {
        Some(v) => replace(v, new),
        None => {
            table.insert(last, Item::Value(new));
        }
    }
    Ok(())
}

/// A schema value as a TOML table, numbers written as the `f32`s they are (`0.1`, not
/// the `0.10000000149011612` a widening to `f64` would print).
fn table_of(template: &impl serde::Serialize) -> Result<Table, EditError> {
    let json = serde_json::to_value(template)
        .map_err(|e| EditError(format!("could not write the template: {e}")))?;
    let serde_json::Value::Object(fields) = json else {
        return Err(EditError("a template is not a table".to_owned()));
    };
    let mut t = Table::new();
    for (key, v) in fields {
        t.insert(&key, value(toml_value(&v)));
    }
    Ok(t)
}

/// One JSON value of a template as a TOML value.
fn toml_value(v: &serde_json::Value) -> Value {
    match v {
        serde_json::Value::Bool(b) => (*b).into(),
        serde_json::Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into()
            } else {
                #[expect(
                    clippy::cast_possible_truncation,
                    reason = "the schema's numbers are f32"
                )]
                let shortest = (n.as_f64().unwrap_or(0.0) as f32).to_string();
                shortest.parse::<f64>().unwrap_or(0.0).into()
            }
        }
        serde_json::Value::String(s) => s.as_str().into(),
        serde_json::Value::Array(items) => Value::Array(items.iter().map(toml_value).collect()),
        serde_json::Value::Object(_) | serde_json::Value::Null => "".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"# a comment that must survive
name = "x"   # trailing comment
initial_state = "a"

[states.a]
behaviours = { cruise = 1.0, school = 0.5 }   # blend

[states.b]
behaviours = { cruise = 1.0 }

[[transitions]]
from = "a"
to = "b"
when = "fear > 0.5"
"#;

    fn apply(edits: &[Edit]) -> String {
        let mut doc: DocumentMut = TEXT.parse().expect("parses");
        for e in edits {
            e.apply(&mut doc).expect("applies");
        }
        doc.to_string()
    }

    #[test]
    fn a_weight_change_touches_one_number() {
        let out = apply(&[Edit::SetWeight {
            state: "a".into(),
            behaviour: "school".into(),
            weight: 0.8,
        }]);
        assert_eq!(out, TEXT.replace("school = 0.5", "school = 0.8"));
    }

    #[test]
    fn renaming_a_state_renames_its_transitions_and_the_initial_state() {
        let out = apply(&[Edit::RenameState {
            from: "a".into(),
            to: "calm".into(),
        }]);
        assert!(out.contains("initial_state = \"calm\""));
        assert!(out.contains("from = \"calm\""));
        assert!(out.contains("[states.calm]"));
        assert!(
            out.starts_with("# a comment that must survive\nname = \"x\"   # trailing comment\n")
        );
    }

    #[test]
    fn adding_and_removing_keeps_the_rest() {
        let out = apply(&[
            Edit::AddState("c".into()),
            Edit::AddTransition {
                from: "b".into(),
                to: "c".into(),
                when: "time_in_state > 2".into(),
            },
            Edit::SetPriority {
                index: 1,
                priority: 3,
            },
        ]);
        // toml_edit files the new state beside the others; every old line stays, in order.
        let mut lines = out.lines();
        for line in TEXT.lines() {
            assert!(lines.any(|l| l == line), "lost {line:?} in\n{out}");
        }
        assert!(out.contains("[states.c]") && out.contains("priority = 3"));
        let removed = apply(&[Edit::RemoveState("b".into())]);
        assert!(!removed.contains("[[transitions]]") && !removed.contains("[states.b]"));
        assert!(removed.contains("# a comment that must survive"));
    }

    #[test]
    fn bad_edits_are_refused() {
        let mut doc: DocumentMut = TEXT.parse().expect("parses");
        assert!(Edit::RemoveTransition(7).apply(&mut doc).is_err());
        assert!(Edit::AddState("a".into()).apply(&mut doc).is_err());
        assert!(
            Edit::RenameState {
                from: "zz".into(),
                to: "y".into()
            }
            .apply(&mut doc)
            .is_err()
        );
        assert_eq!(doc.to_string(), TEXT);
    }
}
