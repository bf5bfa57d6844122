//! Species that extend species: the child file's TOML merged over its parent's.
//!
//! Tables merge key by key. A named motivation or behaviour of another `model` or
//! `kind` than the inherited one replaces it whole (its keys would not fit). Lists are
//! replaced, but for `transitions`: the child's come first (so they win ties of
//! priority), then the parent's, less those a child entry with `remove = true` matches
//! by `from`, `to` and its `when` or `on`.

use std::path::Path;

use serde::Deserialize;
use toml::{Table, Value};

use crate::species::SpeciesFile;

/// Where each transition of a merged species came from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TransitionOrigins {
    /// Per merged transition written in the child, its index in the child file; the
    /// merged transitions past these are inherited.
    pub child: Vec<usize>,
}

/// The species file at `path` with what it `extends` merged in, typed but not
/// validated: for tools that need a species' keys before its assets exist (the model
/// baker). [`crate::parse_species`] is the validating loader.
///
/// # Errors
/// A file that cannot be read or typed, a parent outside the project, or a chain of
/// more than [`crate::MAX_EXTENDS`] files.
pub fn merged_species_file(path: &Path) -> Result<SpeciesFile, String> {
    let table = merged_table(path, 0)?;
    SpeciesFile::deserialize(Value::Table(table))
        .map_err(|e| format!("`{}`: {}", path.display(), e.message().trim_end()))
}

/// The TOML of a species file being edited, `text` at `path`, merged over the files it
/// `extends` (read from disk), with where each merged transition came from: what an
/// editor shows of a variant. `None` when the text extends nothing.
///
/// # Errors
/// As [`merged_species_file`], for the text or a parent.
pub fn merged_view(path: &Path, text: &str) -> Result<Option<(Table, TransitionOrigins)>, String> {
    let table: Table = toml::from_str(text).map_err(|e| e.message().trim_end().to_owned())?;
    let Some(parent) = table.get("extends").and_then(Value::as_str) else {
        return Ok(None);
    };
    let parent = crate::validate::assets::resolve(path, parent)
        .map_err(|_| "its `extends` names no species file in the project".to_owned())?;
    Ok(Some(merge(merged_table(&parent, 1)?, table)))
}

fn merged_table(path: &Path, depth: usize) -> Result<Table, String> {
    if depth >= crate::MAX_EXTENDS {
        return Err(format!(
            "`{}`: more than {} species files extend one another",
            path.display(),
            crate::MAX_EXTENDS
        ));
    }
    let bytes = crate::read_capped(path, crate::MAX_FILE_BYTES)
        .map_err(|e| format!("`{}`: {e}", path.display()))?;
    let text =
        String::from_utf8(bytes).map_err(|_| format!("`{}` is not UTF-8", path.display()))?;
    let table: Table = toml::from_str(&text)
        .map_err(|e| format!("`{}`: {}", path.display(), e.message().trim_end()))?;
    let Some(parent) = table.get("extends").and_then(Value::as_str) else {
        return Ok(table);
    };
    let parent = crate::validate::assets::resolve(path, parent).map_err(|_| {
        format!(
            "`{}`: its `extends` names no species file in the project",
            path.display()
        )
    })?;
    Ok(merge(merged_table(&parent, depth + 1)?, table).0)
}

/// `child` merged over `parent` (the parent's own `extends` dropped).
pub fn merge(mut parent: Table, child: Table) -> (Table, TransitionOrigins) {
    parent.remove("extends");
    let mut origins = TransitionOrigins::default();
    for (key, value) in child {
        if key == "transitions" {
            let inherited = parent.remove(&key);
            let (list, from_child) = transitions(inherited, value);
            origins.child = from_child;
            parent.insert(key, list);
            continue;
        }
        merge_entry(&mut parent, &[], key, value);
    }
    (parent, origins)
}

/// Merges `value` into `table[key]`, `path` being the keys above `table` in the file.
fn merge_entry(table: &mut Table, path: &[String], key: String, value: Value) {
    let mut here = path.to_vec();
    here.push(key.clone());
    match (table.get(&key), value) {
        (Some(Value::Table(old)), Value::Table(new)) if !replaces(&here, old, &new) => {
            let mut old = old.clone();
            for (k, v) in new {
                merge_entry(&mut old, &here, k, v);
            }
            table.insert(key, Value::Table(old));
        }
        (_, value) => {
            table.insert(key, value);
        }
    }
}

/// Whether a named motivation or behaviour in the child is of another model or kind
/// than the inherited one, and so replaces it.
fn replaces(path: &[String], old: &Table, new: &Table) -> bool {
    let tag = match path {
        [list, _] if list == "behaviours" => "kind",
        [list, _] if list == "motivations" => "model",
        _ => return false,
    };
    new.get(tag).is_some_and(|t| Some(t) != old.get(tag))
}

/// The merged transitions: the child's, then the inherited ones not removed.
fn transitions(inherited: Option<Value>, child: Value) -> (Value, Vec<usize>) {
    let inherited = match inherited {
        Some(Value::Array(list)) => list,
        _ => Vec::new(),
    };
    let Value::Array(child) = child else {
        // Not a list: the type check reports it.
        return (child, Vec::new());
    };
    let mut removed = vec![false; inherited.len()];
    let mut merged = Vec::new();
    let mut from_child = Vec::new();
    for (i, entry) in child.into_iter().enumerate() {
        let removal = entry
            .get("remove")
            .and_then(Value::as_bool)
            .unwrap_or(false);
        if removal {
            let hit = inherited
                .iter()
                .enumerate()
                .find(|(k, t)| !removed[*k] && matches(&entry, t));
            if let Some((k, _)) = hit {
                removed[k] = true;
                continue;
            }
            // Matches nothing: kept, so the validator says so where it is written.
        }
        merged.push(entry);
        from_child.push(i);
    }
    merged.extend(
        inherited
            .into_iter()
            .zip(removed)
            .filter(|(_, gone)| !gone)
            .map(|(t, _)| t),
    );
    (Value::Array(merged), from_child)
}

/// Whether the removing entry `remove` names the inherited transition `t`.
fn matches(remove: &Value, t: &Value) -> bool {
    let text = |v: &Value, k: &str| {
        v.get(k)
            .and_then(Value::as_str)
            .map(str::trim)
            .map(str::to_owned)
    };
    let same = |k: &str| text(remove, k) == text(t, k);
    let when = |v: &Value| text(v, "when").unwrap_or_else(|| "true".into());
    same("from")
        && same("to")
        && (remove.get("when").is_none() || when(remove) == when(t))
        && (remove.get("on").is_none() || same("on"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        toml::from_str(text).expect("valid TOML")
    }

    #[test]
    fn tables_merge_by_key_and_transitions_add_up() {
        let parent = table(
            r#"
            name = "neon"
            body = { radius = 0.1, mass = 1.0 }
            behaviours.flee = { kind = "flee", from = ["shark"] }
            behaviours.school = { kind = "school", spacing = 1.0 }
            [[transitions]]
            from = "a"
            to = "b"
            when = "x"
            [[transitions]]
            from = "b"
            to = "a"
            when = "y"
            "#,
        );
        let child = table(
            r#"
            name = "cardinal"
            body = { radius = 0.2 }
            behaviours.flee = { kind = "evade" }
            behaviours.school = { spacing = 2.0 }
            [[transitions]]
            from = "b"
            to = "a"
            when = " y "
            remove = true
            [[transitions]]
            from = "a"
            to = "c"
            when = "z"
            "#,
        );
        let (merged, origins) = merge(parent, child);
        assert_eq!(merged["name"].as_str(), Some("cardinal"));
        assert_eq!(merged["body"]["radius"].as_float(), Some(0.2));
        assert_eq!(merged["body"]["mass"].as_float(), Some(1.0));
        // Another kind replaces the behaviour whole; the same kind merges.
        assert!(merged["behaviours"]["flee"].get("from").is_none());
        assert_eq!(
            merged["behaviours"]["school"]["kind"].as_str(),
            Some("school")
        );
        assert_eq!(
            merged["behaviours"]["school"]["spacing"].as_float(),
            Some(2.0)
        );
        let t = merged["transitions"].as_array().expect("a list");
        let tos: Vec<_> = t.iter().map(|t| t["to"].as_str().unwrap_or("")).collect();
        assert_eq!(tos, ["c", "b"]);
        assert_eq!(origins.child, [1]);
    }
}
