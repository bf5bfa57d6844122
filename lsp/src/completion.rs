//! Completion: the keys a table may hold, and the names a value may take (states in
//! `from` and `to`, behaviours in a state's `behaviours`, motivations, guards, tags and
//! functions inside guards, events in `on`).

use lsp_types::{
    CompletionItem, CompletionItemKind, Documentation, InsertTextFormat, MarkupContent, MarkupKind,
};
use serde_json::Value as Json;
use shoal_schema::expr::{Argument, Builtin, Function};
use shoal_schema::source::KeyPath;
use shoal_schema::species::{ANY_STATE, BuiltinEvent, FOOD_TAG, KIN_TAG};
use shoal_schema::{FileKind, key_schema};

use crate::context::{Cursor, cursor, guard_word};
use crate::document::Document;
use crate::hover::function_doc;
use crate::names::NameKind;

/// The completions at byte `offset` of `document`.
#[must_use]
pub fn complete(document: &Document, offset: usize) -> Vec<CompletionItem> {
    match cursor(&document.text, offset) {
        Some(Cursor::Key {
            table,
            present,
            written: _,
        }) => keys(document, &table, &present),
        Some(Cursor::String { key, written }) => values(document, &key, &written),
        None => Vec::new(),
    }
}

fn item(label: &str, kind: CompletionItemKind, detail: Option<String>) -> CompletionItem {
    CompletionItem {
        label: label.to_owned(),
        kind: Some(kind),
        detail,
        ..Default::default()
    }
}

/// Keys of the table at `table` not yet written, from the schema; a state's
/// `behaviours` table takes the species' behaviour names.
fn keys(document: &Document, table: &KeyPath, present: &[String]) -> Vec<CompletionItem> {
    if document.kind == FileKind::Species
        && table.keys().next() == Some("states")
        && table.last_key() == Some("behaviours")
    {
        return document
            .known_names(NameKind::Behaviour)
            .into_iter()
            .filter(|n| !present.iter().any(|p| p == n))
            .map(|n| {
                let mut i = item(n, CompletionItemKind::FUNCTION, Some("behaviour".into()));
                i.insert_text = Some(format!("{n} = 1.0"));
                i
            })
            .collect();
    }
    let Some(schema) = key_schema(document.kind, document.best_doc(), table) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (name, prop) in properties(schema.schema) {
        if present.iter().any(|p| p == name) {
            continue;
        }
        let mut i = item(name, CompletionItemKind::PROPERTY, type_name(prop));
        if let Some(text) = prop.get("description").and_then(Json::as_str) {
            i.documentation = Some(Documentation::MarkupContent(MarkupContent {
                kind: MarkupKind::Markdown,
                value: text.to_owned(),
            }));
        }
        i.insert_text = Some(format!("{name} = $0"));
        i.insert_text_format = Some(InsertTextFormat::SNIPPET);
        out.push(i);
    }
    out
}

/// The properties of an object schema, or of every branch of a tagged one.
fn properties(schema: &Json) -> Vec<(&str, &Json)> {
    let branches = schema.get("oneOf").and_then(Json::as_array);
    let mut out: Vec<(&str, &Json)> = Vec::new();
    for s in std::iter::once(schema).chain(branches.into_iter().flatten()) {
        for (k, v) in s
            .get("properties")
            .and_then(Json::as_object)
            .into_iter()
            .flatten()
        {
            if !out.iter().any(|(o, _)| o == k) {
                out.push((k.as_str(), v));
            }
        }
    }
    out
}

fn type_name(schema: &Json) -> Option<String> {
    match schema.get("type")? {
        Json::String(t) => Some(t.clone()),
        Json::Array(ts) => ts
            .iter()
            .filter_map(Json::as_str)
            .find(|t| *t != "null")
            .map(str::to_owned),
        _ => None,
    }
}

/// Names a string value may take, by its key.
fn values(document: &Document, key: &KeyPath, written: &str) -> Vec<CompletionItem> {
    let states = |any: bool| {
        let mut out: Vec<CompletionItem> = document
            .known_names(NameKind::State)
            .into_iter()
            .map(|n| item(n, CompletionItemKind::CLASS, Some("state".into())))
            .collect();
        if any {
            out.push(item(
                ANY_STATE,
                CompletionItemKind::KEYWORD,
                Some("every state but `to`".into()),
            ));
        }
        out
    };
    let table = key.keys().next();
    match (table, key.last_key()) {
        (Some("transitions"), Some("from")) => states(true),
        (_, Some("to" | "initial" | "parent" | "initial_state" | "restart")) => states(false),
        (_, Some("set" | "add")) => document
            .known_names(NameKind::Motivation)
            .into_iter()
            .map(|n| item(n, CompletionItemKind::VARIABLE, Some("motivation".into())))
            .collect(),
        (_, Some("on" | "emit")) => events(document),
        (Some("behaviours"), Some("event")) => heeded_events(document),
        (Some("transitions"), Some("when"))
        | (Some("guards"), _)
        | (Some("motivations"), Some("rate")) => guard(document, written),
        (_, Some("sees")) => tags(document, true),
        (_, Some("tags")) => tags(document, false),
        (_, Some("fears" | "from" | "targets" | "prey")) => seen_tags(document),
        _ => enumerated(document, key),
    }
}

/// The values the schema lists for the key (`kind`, `model`, `preset`...): its enum or
/// its choices of constants, and for a tag (`kind`, `model`) every branch's.
fn enumerated(document: &Document, key: &KeyPath) -> Vec<CompletionItem> {
    let Some(name) = key.last_key() else {
        return Vec::new();
    };
    let mut parent = key.clone();
    parent.0.pop();
    let mut values: Vec<String> = Vec::new();
    // Read without the document, a tagged table keeps all its branches.
    if let Some(table) = key_schema(document.kind, None, &parent) {
        let branches = table.schema.get("oneOf").and_then(Json::as_array);
        for branch in std::iter::once(table.schema).chain(branches.into_iter().flatten()) {
            if let Some(prop) = branch.get("properties").and_then(|p| p.get(name)) {
                choices(prop, &mut values);
            }
        }
    }
    if let Some(own) = key_schema(document.kind, None, key) {
        choices(own.schema, &mut values);
    }
    values
        .iter()
        .map(|v| item(v, CompletionItemKind::ENUM_MEMBER, None))
        .collect()
}

/// The string values a schema allows by name: `enum`, `const`, or `oneOf` constants.
fn choices(schema: &Json, out: &mut Vec<String>) {
    let mut push = |v: Option<&str>| {
        if let Some(v) = v
            && !out.iter().any(|o| o == v)
        {
            out.push(v.to_owned());
        }
    };
    for v in schema
        .get("enum")
        .and_then(Json::as_array)
        .into_iter()
        .flatten()
    {
        push(v.as_str());
    }
    push(schema.get("const").and_then(Json::as_str));
    for branch in schema
        .get("oneOf")
        .and_then(Json::as_array)
        .into_iter()
        .flatten()
    {
        push(branch.get("const").and_then(Json::as_str));
    }
}

fn events(document: &Document) -> Vec<CompletionItem> {
    let mut out: Vec<CompletionItem> = BuiltinEvent::all()
        .map(|e| {
            item(
                e.name(),
                CompletionItemKind::EVENT,
                Some(e.meaning().into()),
            )
        })
        .collect();
    for u in document.known().flat_map(|k| &k.uses) {
        if u.kind == NameKind::Event && !out.iter().any(|i| i.label == u.name) {
            out.push(item(
                &u.name,
                CompletionItemKind::EVENT,
                Some("emitted".into()),
            ));
        }
    }
    out
}

/// The events this species names (waits for, emits or heeds): what `heard(` accepts.
fn species_events(document: &Document) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for u in document.known().flat_map(|k| &k.uses) {
        if u.kind == NameKind::Event && !out.contains(&u.name) {
            out.push(u.name.clone());
        }
    }
    out
}

/// What a `source` behaviour may heed: an event fish emit (this species' own, as
/// written), or `kin_eaten`, the one built-in event that comes from a place.
fn heeded_events(document: &Document) -> Vec<CompletionItem> {
    let kin_eaten = BuiltinEvent::KinEaten;
    let mut out = vec![item(
        kin_eaten.name(),
        CompletionItemKind::EVENT,
        Some(kin_eaten.meaning().into()),
    )];
    for name in species_events(document) {
        if BuiltinEvent::named(&name).is_none() {
            out.push(item(
                &name,
                CompletionItemKind::EVENT,
                Some("emitted".into()),
            ));
        }
    }
    out
}

/// The tags of `perception.sees`: the only ones a guard's `visible(`/`nearest(`, a
/// behaviour's `from` and a motivation's `fears` may name.
fn seen_tags(document: &Document) -> Vec<CompletionItem> {
    let text = document
        .value_in_chain(&KeyPath::parse("perception.sees"))
        .unwrap_or_default();
    let mut seen: Vec<&str> = Vec::new();
    for tag in text.split('"').skip(1).step_by(2) {
        if !seen.contains(&tag) {
            seen.push(tag);
        }
    }
    seen.into_iter()
        .map(|t| item(t, CompletionItemKind::CONSTANT, Some("seen tag".into())))
        .collect()
}

/// Tags to offer in `sees` (`reserved`: with `kin` and `food`, which only a fish's
/// senses take) or in the species' own `tags` (without them).
fn tags(document: &Document, reserved: bool) -> Vec<CompletionItem> {
    let mut seen: Vec<String> = if reserved {
        vec![KIN_TAG.into(), FOOD_TAG.into()]
    } else {
        Vec::new()
    };
    if let Some(doc) = document.best_doc() {
        for path in ["tags", "perception.sees"] {
            let node = doc.locate(&KeyPath::parse(path));
            if !node.exact {
                continue;
            }
            let text = node
                .value
                .and_then(|s| doc.text().get(s))
                .unwrap_or_default();
            for tag in text.split('"').skip(1).step_by(2) {
                if !seen.iter().any(|s| s == tag) {
                    seen.push(tag.to_owned());
                }
            }
        }
    }
    for common in ["prey", "predator"] {
        if !seen.iter().any(|s| s == common) {
            seen.push(common.into());
        }
    }
    seen.iter()
        .map(|t| item(t, CompletionItemKind::CONSTANT, Some("tag".into())))
        .collect()
}

/// Inside a guard: tags after `visible(`, states after `in(`, else every name.
fn guard(document: &Document, written: &str) -> Vec<CompletionItem> {
    let (_, function) = guard_word(written);
    if let Some(f) = function {
        return match Function::named(f).map(Function::argument) {
            Some(Argument::State) => document
                .known_names(NameKind::State)
                .into_iter()
                .map(|n| item(n, CompletionItemKind::CLASS, Some("state".into())))
                .collect(),
            Some(Argument::Event) => species_events(document)
                .into_iter()
                .map(|n| item(&n, CompletionItemKind::EVENT, Some("event".into())))
                .collect(),
            Some(Argument::Tag) => seen_tags(document),
            None => Vec::new(),
        };
    }
    let mut out: Vec<CompletionItem> = document
        .known_names(NameKind::Motivation)
        .into_iter()
        .map(|n| item(n, CompletionItemKind::VARIABLE, Some("motivation".into())))
        .chain(
            document
                .known_names(NameKind::Guard)
                .into_iter()
                .map(|n| item(n, CompletionItemKind::FUNCTION, Some("guard".into()))),
        )
        .collect();
    for builtin in Builtin::ALL {
        out.push(item(
            builtin.name(),
            CompletionItemKind::CONSTANT,
            Some(builtin.meaning().into()),
        ));
    }
    for name in Function::ALL.map(Function::name) {
        let mut i = item(name, CompletionItemKind::FUNCTION, function_doc(name));
        i.insert_text = Some(format!("{name}($0)"));
        i.insert_text_format = Some(InsertTextFormat::SNIPPET);
        out.push(i);
    }
    for word in ["and", "or", "not", "true", "false"] {
        out.push(item(word, CompletionItemKind::KEYWORD, None));
    }
    out
}
