//! Hover: a key's documentation (the same text as the reference), and what a name means
//! where it is used (a state's description, a guard's expression, a motivation's model).

use std::fmt::Write as _;

use shoal_schema::expr::{Builtin, Function};
use shoal_schema::key_schema;
use shoal_schema::source::{KeyPath, SourceDoc};

use crate::document::Document;
use crate::names::NameKind;

/// What a guard function does: its signature and meaning, from the guard language's
/// table.
#[must_use]
pub fn function_doc(name: &str) -> Option<String> {
    Function::named(name).map(|f| format!("{}: {}", f.signature(), f.meaning()))
}

/// The hover text (Markdown) at byte `offset`, and the span it is about.
#[must_use]
pub fn hover(document: &Document, offset: usize) -> Option<(String, std::ops::Range<usize>)> {
    if let Some((kind, name, span)) = document.names.at(offset) {
        return Some((name_text(document, kind, name), span));
    }
    let doc = document.doc()?;
    let path = doc.path_at(offset);
    if is_guard(&path)
        && let Some((word, span)) = word_at(&document.text, offset)
    {
        if let Some(text) = function_doc(word) {
            return Some((format!("`{text}`"), span));
        }
        if let Some(builtin) = Builtin::named(word) {
            return Some((format!("**`{word}`**: {}", builtin.meaning()), span));
        }
    }
    let key = path.last_key()?;
    if let Some(text) = distribution_key(document, doc, &path, key) {
        let span = doc.key_span(&path).unwrap_or(offset..offset);
        return Some((text, span));
    }
    let found = key_schema(document.kind, Some(doc), &path)?;
    // A tag (`kind`, `model`) has no text of its own: its table's kind says what it is.
    let mut parent = path.clone();
    parent.0.pop();
    let description = found
        .description
        .or_else(|| key_schema(document.kind, Some(doc), &parent).and_then(|p| p.description))?;
    let span = doc.key_span(&path).unwrap_or(offset..offset);
    let drawn = drawn_from(doc, &path)
        .map(|d| {
            let when = if path.keys().take(2).eq(["body", "gait"]) {
                "at each kick"
            } else {
                "once for each fish when it spawns"
            };
            format!(
                "\n\nDrawn {when} from `{d}`, clamped into the key's range; the species as a whole stands at its central value."
            )
        })
        .unwrap_or_default();
    Some((
        format!("**`{key}`** (`{path}`)\n\n{description}{drawn}"),
        span,
    ))
}

/// A key of a distribution (`sd` in `cruise_speed = { mean = 1, sd = 0.2 }`): what it is,
/// and which number it is drawn for.
fn distribution_key(
    document: &Document,
    doc: &SourceDoc,
    path: &KeyPath,
    key: &str,
) -> Option<String> {
    let (_, meaning) = shoal_schema::DISTRIBUTION_KEYS
        .iter()
        .find(|(k, _)| *k == key)?;
    let mut number = path.clone();
    number.0.pop();
    let schema = key_schema(document.kind, Some(doc), &number)?;
    let is_number = matches!(
        schema
            .schema
            .get("type")
            .and_then(serde_json::Value::as_str),
        Some("number")
    );
    is_number.then(|| format!("**`{key}`**: {meaning}, which each fish's `{number}` is drawn from"))
}

/// The distribution written at `path`, as its text, if the value there is one.
fn drawn_from(doc: &SourceDoc, path: &KeyPath) -> Option<String> {
    let at = doc.locate(path);
    let raw = doc.text().get(at.value?)?.trim();
    let table: toml_edit::Value = raw.parse().ok()?;
    table
        .as_inline_table()
        .filter(|t| {
            t.iter()
                .all(|(k, _)| shoal_schema::DISTRIBUTION_KEYS.iter().any(|(d, _)| *d == k))
        })
        .map(|_| raw.split_whitespace().collect::<Vec<_>>().join(" "))
}

/// Whether the value at `path` is a guard expression.
fn is_guard(path: &KeyPath) -> bool {
    let keys: Vec<&str> = path.keys().collect();
    matches!(
        keys.as_slice(),
        ["transitions", "when"] | ["guards", _] | ["motivations", _, "rate"]
    )
}

/// The identifier around `offset`.
fn word_at(text: &str, offset: usize) -> Option<(&str, std::ops::Range<usize>)> {
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) {
        return None;
    }
    let start = text[..offset]
        .char_indices()
        .rev()
        .find(|(_, c)| !is_word(*c))
        .map_or(0, |(i, c)| i + c.len_utf8());
    let end = text[offset..]
        .find(|c| !is_word(c))
        .map_or(text.len(), |i| offset + i);
    (start < end).then(|| (&text[start..end], start..end))
}

/// What a declared name means, read from its table.
fn name_text(document: &Document, kind: NameKind, name: &str) -> String {
    let mut out = format!("**{} `{name}`**", kind.word());
    let Some(doc) = document.doc() else {
        return out;
    };
    let Some(table) = kind.table() else {
        if kind == NameKind::Event
            && let Some(event) = shoal_schema::species::BuiltinEvent::named(name)
        {
            let _ = write!(out, " (built in): {}", event.meaning());
        }
        return out;
    };
    let path = KeyPath::parse(table).key(name);
    if !doc.locate(&path).exact {
        let parent = document.names.extends.as_ref().map(|(p, _)| p.as_str());
        let _ = match parent {
            Some(p) => write!(out, " (inherited from `{p}`)"),
            None => write!(out, " (not declared in this file)"),
        };
        return out;
    }
    let text = |key: &str| string_at(doc, &path.key(key));
    let detail = match kind {
        NameKind::State => [
            text("description"),
            text("parent").map(|p| format!("nested in `{p}`")),
            text("initial").map(|i| format!("initial child `{i}`")),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join("; "),
        NameKind::Behaviour => text("kind")
            .map(|k| format!("kind `{k}`"))
            .unwrap_or_default(),
        NameKind::Motivation => [
            text("model").map(|m| format!("model `{m}`")),
            text("rate").map(|r| format!("rate `{r}`")),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(", "),
        NameKind::Guard => string_at(doc, &path)
            .map(|e| format!("`{e}`"))
            .unwrap_or_default(),
        NameKind::Tag | NameKind::Event => String::new(),
    };
    if !detail.is_empty() {
        out.push_str("\n\n");
        out.push_str(&detail);
    }
    out
}

fn string_at(doc: &SourceDoc, path: &KeyPath) -> Option<String> {
    let at = doc.locate(path);
    if !at.exact {
        return None;
    }
    let raw = doc.text().get(at.value?)?;
    let value: toml_edit::Value = raw.parse().ok()?;
    value.as_str().map(str::to_owned)
}
