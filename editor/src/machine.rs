//! The state machine as written in a species document, read leniently (a file with
//! semantic errors still has states and transitions to draw and to edit).

use std::collections::HashMap;

use toml_edit::{DocumentMut, Item};

/// One transition leaving a node.
#[derive(Debug, Clone, PartialEq)]
pub struct OutEdge {
    /// Index in `[[transitions]]`.
    pub index: usize,
    /// Target state.
    pub to: String,
    /// Guard text being edited.
    pub when: String,
    /// The event it waits for (empty: none).
    pub on: String,
    /// Priority.
    pub priority: i32,
}

impl OutEdge {
    /// What its wire is labelled with: the event and the guard.
    #[must_use]
    pub fn label(&self) -> String {
        let when = self.when.trim();
        match (self.on.as_str(), when) {
            ("", w) => w.to_owned(),
            (on, "" | "true") => format!("on {on}"),
            (on, w) => format!("on {on} if {w}"),
        }
    }
}

/// States and transitions as written, read leniently from the TOML document so that a
/// file with semantic errors still draws.
#[must_use]
pub fn read_machine(doc: &DocumentMut) -> (Vec<String>, Vec<(String, OutEdge)>) {
    let states: Vec<String> = doc
        .get("states")
        .and_then(Item::as_table_like)
        .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
        .unwrap_or_default();
    let mut transitions = Vec::new();
    if let Some(list) = doc.get("transitions").and_then(Item::as_array_of_tables) {
        for (index, t) in list.iter().enumerate() {
            let s = |k: &str| {
                t.get(k)
                    .and_then(Item::as_str)
                    .unwrap_or_default()
                    .to_owned()
            };
            let priority = t
                .get("priority")
                .and_then(Item::as_integer)
                .and_then(|p| i32::try_from(p).ok())
                .unwrap_or(0);
            transitions.push((
                s("from"),
                OutEdge {
                    index,
                    to: s("to"),
                    when: s("when"),
                    on: s("on"),
                    priority,
                },
            ));
        }
    }
    (states, transitions)
}

/// The string value of `key` of each state that has one (`parent`, `color`, ...).
pub fn state_strings(doc: &DocumentMut, key: &str) -> HashMap<String, String> {
    doc.get("states")
        .and_then(Item::as_table_like)
        .map(|states| {
            states
                .iter()
                .filter_map(|(name, st)| {
                    let value = st.as_table_like()?.get(key)?.as_str()?;
                    Some((name.to_owned(), value.to_owned()))
                })
                .collect()
        })
        .unwrap_or_default()
}
