//! Go to definition (across `extends`, and from a path to the file it names), find
//! references, and rename: every place a name is written changes, nothing else does, so
//! comments and layout are kept.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use lsp_types::{Location, TextEdit, Uri, WorkspaceEdit};
use shoal_schema::source::SourceDoc;
use shoal_schema::validate::assets;
use shoal_schema::{MAX_EXTENDS, MAX_FILE_BYTES, read_capped};

use crate::document::Document;
use crate::names::{NameIndex, NameKind, string_content};
use crate::position::{Encoding, LineIndex};
use crate::uri;

/// Another file's text: the editor's, when it has the file open, else the disk's.
pub trait Texts {
    /// The text of `path`.
    fn text(&self, path: &Path) -> Option<String>;
}

/// Every file from disk only.
pub struct Disk;

impl Texts for Disk {
    fn text(&self, _: &Path) -> Option<String> {
        None
    }
}

/// A file read for navigation.
#[derive(Debug, Clone)]
pub struct Other {
    /// Where it is.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
}

fn read(texts: &dyn Texts, path: &Path) -> Option<Other> {
    let text = texts.text(path).or_else(|| {
        read_capped(path, MAX_FILE_BYTES)
            .ok()
            .and_then(|b| String::from_utf8(b).ok())
    })?;
    Some(Other {
        path: path.to_owned(),
        text,
    })
}

/// A file a species `extends`, read, with its names.
#[derive(Debug, Clone)]
pub struct Parent {
    /// The file.
    pub file: Other,
    /// Its names.
    pub names: NameIndex,
}

/// The chain of files `names` (of the file at `path`) extends, nearest first, as far
/// as each can be read and parsed.
pub fn extends_chain(path: &Path, names: &NameIndex, texts: &dyn Texts) -> Vec<Parent> {
    let mut out: Vec<Parent> = Vec::new();
    let (mut path, mut extends) = (path.to_owned(), names.extends.clone());
    while out.len() < MAX_EXTENDS {
        let Some((written, _)) = extends.take() else {
            break;
        };
        let Some(file) = assets::resolve(&path, &written)
            .ok()
            .and_then(|p| read(texts, &p))
        else {
            break;
        };
        let Ok(doc) = SourceDoc::parse(&file.text) else {
            break;
        };
        let names = NameIndex::species(&doc);
        path.clone_from(&file.path);
        extends.clone_from(&names.extends);
        out.push(Parent { file, names });
    }
    out
}

fn location(path: &Path, text: &str, span: &Range<usize>, encoding: Encoding) -> Option<Location> {
    Some(Location {
        uri: uri::from_path(&std::path::absolute(path).ok()?)?,
        range: LineIndex::new(text, encoding).range(text, span),
    })
}

/// Where the name at `offset` is declared, or the file a path at `offset` names.
#[must_use]
pub fn definition(
    document: &Document,
    offset: usize,
    texts: &dyn Texts,
    encoding: Encoding,
) -> Option<Location> {
    if let Some(path) = named_file(document, offset) {
        let other = read(texts, &path)?;
        return location(&other.path, &other.text, &(0..0), encoding);
    }
    let (kind, name, _) = document.names.at(offset)?;
    if let Some(def) = document.names.def(kind, name) {
        return Some(Location {
            uri: document.uri.clone(),
            range: document.range(&def.keys[0]),
        });
    }
    // Parents as the editor has them (an open parent's unsaved text counts).
    // A use read as a motivation may be a guard the parent declares, and back.
    let kinds = match kind {
        NameKind::Motivation | NameKind::Guard => [NameKind::Motivation, NameKind::Guard],
        other => [other, other],
    };
    extends_chain(&document.path, &document.names, texts)
        .iter()
        .find_map(|p| {
            let def = kinds.iter().find_map(|k| p.names.def(*k, name))?;
            location(&p.file.path, &p.file.text, &def.keys[0], encoding)
        })
}

/// The file a path value at `offset` names: `extends`, or a scene's `species`.
fn named_file(document: &Document, offset: usize) -> Option<PathBuf> {
    let doc = document.doc()?;
    let path = doc.path_at(offset);
    let written = path.to_string();
    let names_a_file = written == "extends"
        || (written.starts_with("population[") && written.ends_with("].species"));
    if !names_a_file {
        return None;
    }
    let node = {
        let mut node = doc.root();
        for seg in &path.0 {
            node = node.child(seg)?.1;
        }
        node
    };
    let (value, span) = string_content(doc.text(), node)?;
    (span.start <= offset && offset <= span.end)
        .then(|| assets::resolve(&document.path, &value).ok())
        .flatten()
}

/// Every place the name at `offset` is written in the file.
#[must_use]
pub fn references(document: &Document, offset: usize, declaration: bool) -> Vec<Location> {
    let Some((kind, name, _)) = document.names.at(offset) else {
        return Vec::new();
    };
    document
        .names
        .occurrences(kind, name, declaration)
        .iter()
        .map(|span| Location {
            uri: document.uri.clone(),
            range: document.range(span),
        })
        .collect()
}

/// Why a rename cannot be done.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RenameError {
    /// Nothing renameable at the cursor.
    #[error("there is no state, behaviour, motivation or guard name here")]
    NothingHere,
    /// The name is declared in the parent file.
    #[error("`{name}` is declared in `{parent}`: rename it there")]
    Inherited {
        /// The name.
        name: String,
        /// The parent file as written.
        parent: String,
    },
    /// The new name is not `snake_case`.
    #[error(
        "`{0}` is not a valid name: use lowercase letters, digits and underscores, starting with a letter"
    )]
    BadName(String),
    /// The new name is taken.
    #[error("there is already a {kind} named `{name}`")]
    Taken {
        /// What kind of name.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// The new name means something already (a keyword, a built-in, `any`).
    #[error("`{0}` is reserved: it already means something in a species file")]
    Reserved(String),
    /// The renamed file would not validate where the original did.
    #[error("renaming to `{name}` would make the file invalid: {why}")]
    Invalid {
        /// The new name.
        name: String,
        /// The validator's first new error.
        why: String,
    },
}

/// Names a state, behaviour, motivation or guard cannot take: the guard language's
/// words and built-ins, and `any`.
fn reserved(name: &str) -> bool {
    ["and", "or", "not", shoal_schema::species::ANY_STATE].contains(&name)
        || shoal_schema::expr::is_reserved(name)
        || shoal_schema::expr::Function::named(name).is_some()
}

/// The errors of `text` validated as the species at `path`: each one's code and message.
fn errors(path: &Path, text: &str) -> Vec<(&'static str, String)> {
    let (report, _) = shoal_schema::parse_species(path, text);
    report
        .diagnostics
        .into_iter()
        .filter(shoal_schema::Diagnostic::is_error)
        .map(|d| (d.code, d.message))
        .collect()
}

/// The name at `offset` that a rename would change, and its span.
///
/// # Errors
/// Nothing renameable is there, or it is declared in a parent file.
pub fn prepare_rename(document: &Document, offset: usize) -> Result<Range<usize>, RenameError> {
    let (kind, name, span) = document.names.at(offset).ok_or(RenameError::NothingHere)?;
    kind.table().ok_or(RenameError::NothingHere)?;
    if !document.names.declared(kind, name) {
        return Err(RenameError::Inherited {
            name: name.to_owned(),
            parent: document
                .names
                .extends
                .as_ref()
                .map_or_else(|| "no file".to_owned(), |(p, _)| p.clone()),
        });
    }
    Ok(span)
}

/// The edits that rename the name at `offset` to `new_name` everywhere in the file.
///
/// # Errors
/// As [`prepare_rename`], or a new name that is not `snake_case` or is taken.
pub fn rename(
    document: &Document,
    offset: usize,
    new_name: &str,
) -> Result<WorkspaceEdit, RenameError> {
    prepare_rename(document, offset)?;
    let (kind, name, _) = document.names.at(offset).ok_or(RenameError::NothingHere)?;
    if !shoal_schema::validate::species::is_snake(new_name) {
        return Err(RenameError::BadName(new_name.to_owned()));
    }
    if new_name == name {
        return Ok(WorkspaceEdit::default());
    }
    if reserved(new_name) {
        return Err(RenameError::Reserved(new_name.to_owned()));
    }
    // Motivations and guards share one namespace: a guard reads either by name.
    let clashes = match kind {
        NameKind::Motivation | NameKind::Guard => vec![NameKind::Motivation, NameKind::Guard],
        other => vec![other],
    };
    if let Some(taken) = clashes
        .into_iter()
        .find(|k| document.known_names(*k).contains(&new_name))
    {
        return Err(RenameError::Taken {
            kind: taken.word(),
            name: new_name.to_owned(),
        });
    }
    let spans = document.names.occurrences(kind, name, true);
    let mut renamed = document.text.clone();
    for span in spans.iter().rev() {
        renamed.replace_range(span.clone(), new_name);
    }
    // The validator has the last word: no error the file did not have before.
    let before = errors(&document.path, &document.text);
    let after = errors(&document.path, &renamed);
    let count =
        |list: &[(&str, String)], code: &str| list.iter().filter(|(c, _)| *c == code).count();
    if let Some((_, why)) = after
        .iter()
        .find(|(code, _)| count(&after, code) > count(&before, code))
        .cloned()
    {
        return Err(RenameError::Invalid {
            name: new_name.to_owned(),
            why,
        });
    }
    let edits: Vec<TextEdit> = spans
        .iter()
        .map(|span| TextEdit::new(document.range(span), new_name.to_owned()))
        .collect();
    #[expect(
        clippy::mutable_key_type,
        reason = "lsp-types' Uri caches its parse in a cell; hashing and equality read only its text"
    )]
    let changes: HashMap<Uri, Vec<TextEdit>> = HashMap::from([(document.uri.clone(), edits)]);
    Ok(WorkspaceEdit::new(changes))
}

#[cfg(test)]
mod tests {
    use std::str::FromStr as _;

    use super::*;
    use crate::position::Encoding;

    const FISH: &str = r#"name = "fish"
tags = ["prey"]
body = { radius = 0.1, mass = 1.0, max_force = 2.0, max_speed = 2.0, cruise_speed = 1.0, min_speed = 0.3 }
perception = { range = 3.0, fov = 270, sees = ["predator"] }
initial_state = "calm"

[motivations.fear]
model = "proximity"
comfort_zone = 1.0
fears = ["predator"]

[guards]
afraid = "fear > 0.4"

[behaviours.cruise]
kind = "wander"

[states.calm]
behaviours = { cruise = 1.0 }

[states.freeze]
behaviours = { cruise = 0.1 }

[[transitions]]
from = "calm"
to = "freeze"
when = "afraid"

[[transitions]]
from = "freeze"
to = "calm"
when = "not afraid and time_in_state > 2"
"#;

    fn document(text: &str) -> Document {
        let dir = std::env::temp_dir().join("shoal-lsp-rename-test");
        let uri = Uri::from_str("file:///tmp/shoal-lsp-rename-test/fish.toml").expect("a uri");
        Document::new(uri, dir.join("fish.toml"), text.to_owned(), Encoding::Utf8)
    }

    fn at(text: &str, needle: &str) -> usize {
        text.find(needle).expect("in the text") + 1
    }

    #[test]
    fn a_rename_that_would_change_meaning_or_break_the_file_is_refused() {
        let doc = document(FISH);
        let fear = at(FISH, "[motivations.fear]") + "[motivations.".len();
        let freeze = at(FISH, "[states.freeze]") + "[states.".len();
        let afraid = at(FISH, "afraid =");
        for (offset, name) in [
            (fear, "afraid"),
            (afraid, "fear"),
            (freeze, "any"),
            (fear, "speed"),
            (fear, "and"),
            (fear, "visible"),
            (freeze, "calm"),
        ] {
            assert!(
                rename(&doc, offset, name).is_err(),
                "renaming to `{name}` was allowed"
            );
        }
        assert!(rename(&doc, fear, "dread").is_ok());
        assert!(rename(&doc, freeze, "hide").is_ok());
    }

    #[test]
    fn a_file_that_cannot_be_read_offers_nothing_to_rename() {
        let mut doc = document(FISH);
        let broken = FISH
            .replacen("display", "x", 0)
            .replace("[guards]", "notes = \"\"\"\n[guards]");
        doc.set_text(broken.clone(), Encoding::Utf8);
        let fear = at(&broken, "fear > 0.4");
        assert!(doc.names.defs.is_empty(), "no stale names");
        assert!(prepare_rename(&doc, fear).is_err());
    }
}
