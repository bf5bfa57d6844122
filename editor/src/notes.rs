//! Notes on the canvas, kept in the species file as comments: the lines `# note: ...`
//! just above a state's `[states.NAME]` header are its note, so a note travels with
//! the file, shows in any text editor and is ignored by every tool that reads TOML.

use std::collections::HashMap;

use toml_edit::{DocumentMut, Item};

/// What starts a comment line that is part of a note.
const MARK: &str = "# note:";

/// Each state's note, by state.
#[must_use]
pub fn notes(doc: &DocumentMut) -> HashMap<String, String> {
    doc.get("states")
        .and_then(Item::as_table)
        .map(|states| {
            states
                .iter()
                .filter_map(|(name, item)| {
                    let prefix = item.as_table()?.decor().prefix()?.as_str()?;
                    note_in(prefix).map(|n| (name.to_owned(), n))
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Sets `state`'s note to `text` (an empty text removes it); the file's other comments
/// above the state stay.
///
/// # Errors
/// There is no such state.
pub fn set_note(doc: &mut DocumentMut, state: &str, text: &str) -> Result<(), String> {
    let table = doc
        .get_mut("states")
        .and_then(Item::as_table_mut)
        .and_then(|s| s.get_mut(state))
        .and_then(Item::as_table_mut)
        .ok_or_else(|| format!("there is no state `{state}`"))?;
    let before = table
        .decor()
        .prefix()
        .and_then(|p| p.as_str())
        .unwrap_or("\n")
        .to_owned();
    let mut kept: String = before
        .split_inclusive('\n')
        .filter(|line| !line.trim_start().starts_with(MARK))
        .collect();
    // Split on every newline, so a line just begun with Enter is kept while typing.
    let lines = text.split('\n').filter(|_| !text.is_empty());
    // Kept as typed (a space just typed is the start of the next word).
    for line in lines {
        kept.push_str(MARK);
        if !line.is_empty() {
            kept.push(' ');
            kept.push_str(line);
        }
        kept.push('\n');
    }
    table.decor_mut().set_prefix(kept);
    Ok(())
}

/// The note in the comments above a header, if they hold one.
fn note_in(prefix: &str) -> Option<String> {
    let lines: Vec<&str> = prefix
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix(MARK))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect();
    (!lines.is_empty()).then(|| lines.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\n\n# Calm: the parent.\n[states.calm]\nbehaviours = {}\n\n[states.flee]\nspeed = 2.0\n";

    #[test]
    fn a_note_is_the_note_comments_above_a_state_and_the_rest_stay() {
        let mut doc: DocumentMut = TEXT.parse().expect("toml");
        set_note(&mut doc, "calm", "tune with the shark scene\nsee issue 12").expect("set");
        let text = doc.to_string();
        assert!(
            text.contains("# Calm: the parent.\n# note: tune with the shark scene\n# note: see issue 12\n[states.calm]"),
            "{text}"
        );
        let doc: DocumentMut = text.parse().expect("still TOML");
        assert_eq!(
            notes(&doc).get("calm").map(String::as_str),
            Some("tune with the shark scene\nsee issue 12")
        );
        assert!(!notes(&doc).contains_key("flee"));
        let mut doc = doc;
        set_note(&mut doc, "calm", "").expect("cleared");
        assert_eq!(doc.to_string(), TEXT, "an empty note gives the bytes back");
        assert!(set_note(&mut doc, "nowhere", "x").is_err());
        // A line begun with Enter is still there at the next frame.
        set_note(&mut doc, "flee", "first\n").expect("set");
        assert_eq!(notes(&doc)["flee"], "first\n");
    }
}
