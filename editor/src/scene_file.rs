//! Edits of the scene file and new species files, made as every edit is: through
//! `toml_edit`, the format kept, written atomically.

use std::path::{Path, PathBuf};

use crate::edit::Edit;

/// The scene's `[[population]]` list.
fn populations(doc: &mut toml_edit::DocumentMut) -> Result<&mut toml_edit::ArrayOfTables, String> {
    if !doc.contains_key("population") {
        doc.insert(
            "population",
            toml_edit::Item::ArrayOfTables(toml_edit::ArrayOfTables::new()),
        );
    }
    doc.get_mut("population")
        .and_then(toml_edit::Item::as_array_of_tables_mut)
        .ok_or_else(|| "`population` is not a list of tables".to_owned())
}

pub use shoal_schema::relative_path as relative;

/// Edits the scene file at `path` with its format kept, and loads it again. The file is
/// put back as it was when the scene does not load with the edit.
///
/// # Errors
/// The file cannot be read, parsed, edited or written, or does not load with the edit.
pub fn edit(
    path: &Path,
    edit: impl FnOnce(&mut toml_edit::DocumentMut) -> Result<(), String>,
) -> Result<shoal_schema::Scene, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("could not read {}: {e}", path.display()))?;
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e| format!("{} is not valid TOML: {e}", path.display()))?;
    edit(&mut doc).map_err(|e| format!("{e} in {}", path.display()))?;
    crate::document::write_atomic(path, &doc.to_string())
        .map_err(|e| format!("could not write {}: {e}", path.display()))?;
    shoal_schema::load_scene(path).map_err(|e| {
        // The file as it was: an edit the scene refuses is not kept.
        let _ = crate::document::write_atomic(path, &text);
        format!("the scene would not load with it: {e}")
    })
}

/// Appends populations `(species path as the scene writes it, count)` to a scene.
///
/// # Errors
/// As [`edit`].
pub fn add_populations(
    path: &Path,
    added: &[(String, u32)],
) -> Result<shoal_schema::Scene, String> {
    edit(path, |doc| {
        let list = populations(doc)?;
        for (species, count) in added {
            let mut entry = toml_edit::Table::new();
            entry.insert("species", toml_edit::value(species.clone()));
            entry.insert("count", toml_edit::value(i64::from(*count)));
            list.push(entry);
        }
        Ok(())
    })
}

/// Sets the count of population `index`, its comments and spacing kept.
///
/// # Errors
/// As [`edit`], or the scene has no such population.
pub fn set_count(path: &Path, index: usize, count: u32) -> Result<shoal_schema::Scene, String> {
    edit(path, |doc| {
        let entry = populations(doc)?
            .get_mut(index)
            .ok_or_else(|| format!("the scene has no population {index}"))?;
        let decor = entry
            .get("count")
            .and_then(toml_edit::Item::as_value)
            .map(|v| v.decor().clone());
        let mut value = toml_edit::Value::from(i64::from(count));
        if let Some(decor) = decor {
            *value.decor_mut() = decor;
        }
        entry.insert("count", toml_edit::Item::Value(value));
        Ok(())
    })
}

/// The text of a new species `name` made from `template`'s text: its name and display
/// name set, and without the template's model (the new species gets a body generated
/// from its own `look` until it has a model of its own).
///
/// # Errors
/// The template is not valid TOML.
pub fn species_from(template: &str, name: &str) -> Result<String, String> {
    let mut doc: toml_edit::DocumentMut = template
        .parse()
        .map_err(|_| "the template has a TOML syntax error".to_owned())?;
    let display = name
        .split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
                .unwrap_or_default()
        })
        .collect::<Vec<_>>()
        .join(" ");
    for e in [
        Edit::SetString {
            key: "name".into(),
            text: name.into(),
        },
        Edit::SetString {
            key: "display_name".into(),
            text: display,
        },
    ] {
        e.apply(&mut doc).map_err(|err| err.to_string())?;
    }
    if let Some(look) = doc
        .get_mut("look")
        .and_then(toml_edit::Item::as_table_like_mut)
    {
        look.remove("model");
    }
    Ok(doc.to_string())
}

/// The species folder's files, sorted.
///
/// # Errors
/// The folder cannot be read.
pub fn species_files(folder: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(folder)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    Ok(paths)
}
