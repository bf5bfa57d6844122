//! Search over a species: its states by name, the guards of its transitions and its
//! named guards by text, and its keys by dotted path (`body.max_speed`).

use toml_edit::{DocumentMut, Item};

/// Most hits listed.
pub const MOST_HITS: usize = 12;

/// Where a hit is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Found {
    /// A state, by name.
    State(String),
    /// A transition's guard: the transition's index and the state it leaves (`any`
    /// included), whose node shows it.
    Guard {
        /// Index in `[[transitions]]`.
        index: usize,
        /// The state it leaves.
        from: String,
    },
    /// A key, by dotted path (a named guard is `guards.NAME`).
    Key(String),
}

/// One hit: what to show in the list, and where it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hit {
    /// The line the list shows.
    pub label: String,
    /// Where it is.
    pub found: Found,
}

/// The hits of `query` in `doc` (case does not matter): states first, then guards,
/// then keys, at most [`MOST_HITS`].
#[must_use]
pub fn find(doc: &DocumentMut, query: &str) -> Vec<Hit> {
    let query = query.trim().to_lowercase();
    if query.is_empty() {
        return Vec::new();
    }
    let has = |text: &str| text.to_lowercase().contains(&query);
    let mut hits = Vec::new();
    if let Some(states) = doc.get("states").and_then(Item::as_table_like) {
        hits.extend(
            states
                .iter()
                .filter(|(name, _)| has(name))
                .map(|(name, _)| Hit {
                    label: format!("state {name}"),
                    found: Found::State(name.to_owned()),
                }),
        );
    }
    let transitions = doc
        .get("transitions")
        .and_then(Item::as_array_of_tables)
        .into_iter()
        .flat_map(toml_edit::ArrayOfTables::iter);
    for (index, t) in transitions.enumerate() {
        let text = |key: &str| t.get(key).and_then(Item::as_str).unwrap_or_default();
        if has(text("when")) {
            hits.push(Hit {
                label: format!("{} -> {} when {}", text("from"), text("to"), text("when")),
                found: Found::Guard {
                    index,
                    from: text("from").to_owned(),
                },
            });
        }
    }
    let mut keys = Vec::new();
    dotted_keys(doc.as_item(), "", &mut keys);
    hits.extend(
        keys.into_iter()
            .filter(|(path, value)| has(path) || (path.starts_with("guards.") && has(value)))
            .map(|(path, value)| Hit {
                label: format!("{path} = {value}"),
                found: Found::Key(path),
            }),
    );
    hits.truncate(MOST_HITS);
    hits
}

/// Every key with a value under `item`, as its dotted path and its value's text
/// (transitions are found by their guards, not here).
fn dotted_keys(item: &Item, prefix: &str, out: &mut Vec<(String, String)>) {
    let Some(table) = item.as_table_like() else {
        if let Some(v) = item.as_value() {
            out.push((prefix.to_owned(), v.to_string().trim().to_owned()));
        }
        return;
    };
    for (key, inner) in table.iter() {
        if prefix.is_empty() && key == "transitions" {
            continue;
        }
        let path = if prefix.is_empty() {
            key.to_owned()
        } else {
            format!("{prefix}.{key}")
        };
        dotted_keys(inner, &path, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guppy() -> DocumentMut {
        crate::shipped::species_file("guppy")
            .1
            .parse()
            .expect("toml")
    }

    #[test]
    fn states_guards_and_keys_are_found_in_that_order() {
        let doc = guppy();
        let hits = find(&doc, "FREEZE");
        assert_eq!(hits[0].found, Found::State("freeze".into()));
        assert!(
            hits.iter()
                .any(|h| h.found == Found::Key("states.freeze.speed".into())),
            "{hits:#?}"
        );
        let guards = find(&doc, "time_in(threatened)");
        assert_eq!(
            guards.iter().map(|h| &h.found).collect::<Vec<_>>(),
            [&Found::Guard {
                index: 4,
                from: "threatened".into()
            }]
        );
        let named = find(&doc, "libido > 0.7");
        assert_eq!(named[0].found, Found::Key("guards.in_the_mood".into()));
        assert!(find(&doc, "   ").is_empty());
        assert!(find(&doc, "no such thing anywhere").is_empty());
    }
}
