//! Grouping states into a new parent, and ungrouping a parent, so that fish do exactly
//! what they did: a new parent has no behaviours, movement or actions of its own and no
//! transition names it; ungrouping gives each child its parent's blend under its own and
//! its parent's transitions, and sends the transitions into the parent to its initial
//! child. What ungrouping cannot carry down (movement, actions, history, a guard that
//! asks about the parent) is refused, by name.

use shoal_schema::species::MAX_STATE_DEPTH;
use toml_edit::{DocumentMut, Item, Table, value};

use crate::keys::set_str as set;

/// The keys of a parent that ungrouping cannot give its children unchanged.
const KEPT_BY_PARENT: [&str; 7] = [
    "speed",
    "max_speed",
    "force",
    "kick_interval",
    "on_enter",
    "on_exit",
    "history",
];

/// The states `picked` and every state under them (a parent brings its children), in
/// the file's order.
#[must_use]
pub fn family(doc: &DocumentMut, picked: &[String]) -> Vec<String> {
    let Some(states) = doc.get("states").and_then(Item::as_table_like) else {
        return Vec::new();
    };
    let parent_of = |name: &str| {
        states
            .get(name)
            .and_then(Item::as_table_like)
            .and_then(|t| t.get("parent"))
            .and_then(Item::as_str)
            .map(str::to_owned)
    };
    let under_picked = |name: &str| {
        let mut at = Some(name.to_owned());
        let mut hops = 0;
        while let Some(n) = at {
            if picked.contains(&n) {
                return true;
            }
            hops += 1;
            // A cycle of parents (an invalid file) ends the walk.
            at = parent_of(&n).filter(|_| hops <= states.len());
        }
        false
    };
    states
        .iter()
        .map(|(name, _)| name.to_owned())
        .filter(|name| under_picked(name))
        .collect()
}

/// Puts `states` (siblings: the same parent, or none) under a new parent `parent`,
/// placed where they were; its initial child is the first of them in the file.
///
/// # Errors
/// A state is missing, they are not siblings, the name is taken, or the nesting would
/// be deeper than the validator allows.
pub fn group(doc: &mut DocumentMut, states: &[String], parent: &str) -> Result<(), String> {
    let table = state_table(doc)?;
    if table.contains_key(parent) || parent == "any" {
        return Err(format!("there is already a state `{parent}`"));
    }
    let mut above = None;
    for s in states {
        let t = table
            .get(s)
            .and_then(Item::as_table)
            .ok_or_else(|| format!("there is no state `{s}`"))?;
        let p = t.get("parent").and_then(Item::as_str).map(str::to_owned);
        match &above {
            None => above = Some(p),
            Some(q) if *q != p => {
                return Err("only states with the same parent group together".into());
            }
            Some(_) => {}
        }
    }
    let Some(above) = above else {
        return Err("pick the states to group first".into());
    };
    let deepest = family(doc, states)
        .iter()
        .map(|s| depth(table, s))
        .max()
        .unwrap_or(1);
    if deepest + 1 > MAX_STATE_DEPTH {
        return Err(format!(
            "grouping would nest states {} deep; at most {MAX_STATE_DEPTH} levels",
            deepest + 1
        ));
    }
    // It starts where its parent (or the species) started among them, else in the first.
    let started = above
        .as_ref()
        .and_then(|p| table.get(p))
        .and_then(|t| t.get("initial"))
        .or_else(|| doc.get("initial_state"))
        .and_then(Item::as_str)
        .filter(|s| states.iter().any(|x| x == s))
        .map(str::to_owned);
    let first = started.clone().unwrap_or_else(|| {
        table
            .iter()
            .map(|(k, _)| k.to_owned())
            .find(|k| states.contains(k))
            .unwrap_or_default()
    });
    let mut new = Table::new();
    if let Some(p) = &above {
        new.insert("parent", value(p.as_str()));
    }
    new.insert("initial", value(first.as_str()));
    let table = state_table_mut(doc)?;
    table.insert(parent, Item::Table(new));
    // A parent that started in one of them starts in the group.
    if let Some(t) = above
        .as_ref()
        .and_then(|p| table.get_mut(p))
        .and_then(Item::as_table_mut)
        && started.is_some()
    {
        set(t, "initial", parent);
    }
    for s in states {
        if let Some(t) = table.get_mut(s).and_then(Item::as_table_mut) {
            set(t, "parent", parent);
        }
    }
    Ok(())
}

/// Takes `parent` away: its children take its place (and its parent), each with its
/// blend under their own and a copy of each transition out of it; transitions into it
/// go to its initial child.
///
/// # Errors
/// It is not a parent, or it holds what its children could not carry (see
/// [`KEPT_BY_PARENT`]), or a guard asks about it.
pub fn ungroup(doc: &mut DocumentMut, parent: &str) -> Result<(), String> {
    let table = state_table(doc)?;
    let own = table
        .get(parent)
        .and_then(Item::as_table)
        .ok_or_else(|| format!("there is no state `{parent}`"))?
        .clone();
    let children: Vec<String> = table
        .iter()
        .filter(|(_, t)| t.get("parent").and_then(Item::as_str) == Some(parent))
        .map(|(k, _)| k.to_owned())
        .collect();
    if children.is_empty() {
        return Err(format!("`{parent}` has no children to ungroup"));
    }
    let lost: Vec<&str> = KEPT_BY_PARENT
        .into_iter()
        .filter(|k| own.contains_key(k))
        .collect();
    if !lost.is_empty() {
        return Err(format!(
            "ungrouping `{parent}` would lose its {}: move them to its children first",
            lost.join(", ")
        ));
    }
    if asks_about(doc, parent) {
        return Err(format!(
            "a guard asks about `{parent}` (`in({parent})` or `time_in({parent})`): change it first"
        ));
    }
    let initial = own
        .get("initial")
        .and_then(Item::as_str)
        .unwrap_or(&children[0])
        .to_owned();
    let above = own.get("parent").and_then(Item::as_str).map(str::to_owned);
    let blend = own.get("behaviours").and_then(Item::as_table_like);
    let table = state_table_mut(doc)?;
    for child in &children {
        let Some(t) = table.get_mut(child).and_then(Item::as_table_mut) else {
            continue;
        };
        match &above {
            Some(p) => set(t, "parent", p),
            None => {
                t.remove("parent");
            }
        }
        if let Some(blend) = blend {
            inherit_blend(t, blend);
        }
    }
    table.remove(parent);
    if let Some(t) = above
        .as_ref()
        .and_then(|p| table.get_mut(p))
        .and_then(Item::as_table_mut)
        && t.get("initial").and_then(Item::as_str) == Some(parent)
    {
        set(t, "initial", &initial);
    }
    rewire(doc, parent, &children, &initial);
    if doc.get("initial_state").and_then(Item::as_str) == Some(parent) {
        set(doc.as_table_mut(), "initial_state", &initial);
    }
    Ok(())
}

/// Gives a child its parent's weights where it has none of its own.
fn inherit_blend(child: &mut Table, blend: &dyn toml_edit::TableLike) {
    if blend.is_empty() {
        return;
    }
    if !child.contains_key("behaviours") {
        child.insert("behaviours", value(toml_edit::InlineTable::new()));
    }
    if let Some(mine) = child
        .get_mut("behaviours")
        .and_then(Item::as_table_like_mut)
    {
        for (name, weight) in blend.iter() {
            if !mine.contains_key(name) {
                mine.insert(name, weight.clone());
            }
        }
    }
}

/// Each transition out of `parent` becomes one per child, in its place; each into it
/// goes to `initial`.
fn rewire(doc: &mut DocumentMut, parent: &str, children: &[String], initial: &str) {
    let Some(list) = doc
        .get_mut("transitions")
        .and_then(Item::as_array_of_tables_mut)
    else {
        return;
    };
    let mut out = toml_edit::ArrayOfTables::new();
    for t in list.iter() {
        let from = t.get("from").and_then(Item::as_str);
        let mut copies = if from == Some(parent) {
            children
                .iter()
                .map(|c| {
                    let mut copy = t.clone();
                    set(&mut copy, "from", c);
                    copy
                })
                .collect()
        } else {
            vec![t.clone()]
        };
        for copy in &mut copies {
            if copy.get("to").and_then(Item::as_str) == Some(parent) {
                set(copy, "to", initial);
            }
            out.push(copy.clone());
        }
    }
    *list = out;
}

/// Whether a guard (named or a transition's) asks `in(state)` or `time_in(state)`.
fn asks_about(doc: &DocumentMut, state: &str) -> bool {
    let asks = |text: &str| {
        shoal_schema::expr::parse(text)
            .is_ok_and(|e| e.states_asked().iter().any(|(s, _)| *s == state))
    };
    let guards = doc
        .get("guards")
        .and_then(Item::as_table_like)
        .is_some_and(|g| g.iter().any(|(_, v)| v.as_str().is_some_and(asks)));
    let transitions = doc
        .get("transitions")
        .and_then(Item::as_array_of_tables)
        .is_some_and(|l| {
            l.iter()
                .any(|t| t.get("when").and_then(Item::as_str).is_some_and(asks))
        });
    guards || transitions
}

/// How many levels a state is at: 1 at the top.
fn depth(states: &Table, state: &str) -> usize {
    let mut at = state.to_owned();
    let mut levels = 1;
    while let Some(p) = states
        .get(&at)
        .and_then(|t| t.get("parent"))
        .and_then(Item::as_str)
    {
        levels += 1;
        if levels > states.len() {
            break;
        }
        at = p.to_owned();
    }
    levels
}

fn state_table(doc: &DocumentMut) -> Result<&Table, String> {
    doc.get("states")
        .and_then(Item::as_table)
        .ok_or_else(|| "the file has no `[states]`".to_owned())
}

fn state_table_mut(doc: &mut DocumentMut) -> Result<&mut Table, String> {
    doc.get_mut("states")
        .and_then(Item::as_table_mut)
        .ok_or_else(|| "the file has no `[states]`".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::species_file;
    use std::collections::BTreeSet;
    use std::path::Path;

    /// What every leaf does, as the validator compiles it: its blend, its movement, and
    /// the transitions it can take (from it, an ancestor or `any`) as target leaf,
    /// priority, event and guard text.
    fn what_leaves_do(path: &Path, text: &str) -> BTreeSet<String> {
        let (report, species) = shoal_schema::parse_species(path, text);
        assert!(!report.has_errors(), "{:#?}\n{text}", report.diagnostics);
        let m = species.expect("valid").machine;
        let doc: DocumentMut = text.parse().expect("toml");
        let whens = doc["transitions"]
            .as_array_of_tables()
            .expect("transitions");
        let ancestors = |mut i: usize| {
            let mut up = vec![i];
            while let Some(p) = m.states[i].parent {
                up.push(p);
                i = p;
            }
            up
        };
        let leaves = (0..m.states.len()).filter(|&i| m.states[i].entry == i);
        leaves
            .flat_map(|leaf| {
                let s = &m.states[leaf];
                let mut blend = s.behaviours.clone();
                blend.sort_by_key(|b| b.0);
                let mut said = vec![format!(
                    "{} blends {blend:?} moves {:?}",
                    s.name, s.movement
                )];
                let up = ancestors(leaf);
                for t in &m.transitions {
                    if t.from.is_none_or(|f| up.contains(&f)) {
                        let when = whens
                            .get(t.source_index)
                            .and_then(|w| w.get("when"))
                            .and_then(Item::as_str)
                            .unwrap_or_default();
                        said.push(format!(
                            "{} -> {} p{} on {:?} when {when}",
                            s.name, m.states[t.to].name, t.priority, t.on
                        ));
                    }
                }
                said
            })
            .collect()
    }

    #[test]
    fn grouping_changes_no_fish_and_ungrouping_it_gives_the_bytes_back() {
        let (path, tetra) = species_file("neon_tetra");
        let mut doc: DocumentMut = tetra.parse().expect("toml");
        let picked = ["wander".to_owned(), "school".to_owned()];
        group(&mut doc, &picked, "calm_group").expect("groups");
        let grouped = doc.to_string();
        assert!(grouped.contains("[states.calm_group]"), "{grouped}");
        assert_eq!(
            what_leaves_do(&path, &grouped),
            what_leaves_do(&path, &tetra)
        );
        ungroup(&mut doc, "calm_group").expect("ungroups");
        assert_eq!(doc.to_string(), tetra);
    }

    #[test]
    fn ungrouping_a_parent_gives_its_children_its_blend_and_its_transitions() {
        let (path, guppy) = species_file("guppy");
        let mut doc: DocumentMut = guppy.parse().expect("toml");
        ungroup(&mut doc, "calm").expect("ungroups");
        let flat = doc.to_string();
        assert!(!flat.contains("[states.calm]"));
        // The fish do what they did: every leaf blends, moves and leaves as before.
        assert_eq!(what_leaves_do(&path, &flat), what_leaves_do(&path, &guppy));
    }

    #[test]
    fn what_children_cannot_carry_is_refused_by_name() {
        let (_, guppy) = species_file("guppy");
        let mut doc: DocumentMut = guppy.parse().expect("toml");
        let refused = ungroup(&mut doc, "threatened").expect_err("refused");
        assert!(
            refused.contains("max_speed") && refused.contains("on_enter"),
            "{refused}"
        );
        let deep = group(&mut doc, &["flee".into(), "freeze".into()], "inner");
        assert!(deep.is_ok(), "three levels are allowed: {deep:?}");
        let deeper = group(&mut doc, &["flee".into()], "innermost").expect_err("too deep");
        assert!(deeper.contains("at most 3 levels"), "{deeper}");
        let mixed = group(&mut doc, &["shoal".into(), "threatened".into()], "g");
        assert_eq!(
            mixed,
            Err("only states with the same parent group together".into())
        );
    }
}
