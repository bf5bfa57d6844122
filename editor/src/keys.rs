//! Keys of a species file's TOML, read and written so that what is around them (spaces,
//! comments) stays as the user wrote it.

use toml_edit::{Item, Table, TableLike, Value, value};

/// Replaces a value, keeping the spaces and comments around it.
pub fn replace(slot: &mut Value, mut new: Value) {
    *new.decor_mut() = slot.decor().clone();
    *slot = new;
}

/// Sets the string at `key` (adding the key if it is not there).
pub fn set_str(table: &mut dyn TableLike, key: &str, text: &str) {
    match table.get_mut(key).and_then(Item::as_value_mut) {
        Some(v) => replace(v, Value::from(text)),
        None => {
            table.insert(key, value(text));
        }
    }
}

/// The string at `key`, if there is one.
#[must_use]
pub fn str_of<'a>(table: &'a Table, key: &str) -> Option<&'a str> {
    table.get(key).and_then(Item::as_str)
}
