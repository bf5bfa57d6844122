//! Checks driven by the JSON Schema: unknown keys (with "did you mean"), numbers out of
//! range, and NaN or infinity. Walking the schema keeps one source of truth for the
//! species reference, editor completion and validation.

use serde_json::{Map, Value as Json};
use toml_edit::Value;

use crate::diagnostic::Diagnostic;
use crate::expr::suggest;
use crate::source::{KeyPath, Node, Seg, SourceDoc};

/// The schema's `type`, ignoring the `null` of optional values.
#[must_use]
pub fn primary_type(schema: &Json) -> Option<&str> {
    match schema.get("type")? {
        Json::String(t) => Some(t),
        Json::Array(ts) => ts.iter().filter_map(Json::as_str).find(|t| *t != "null"),
        _ => None,
    }
}

/// Merges each `$ref` that has sibling `properties` (how schemars writes the variants of
/// an internally tagged enum) into one object schema, so a walk sees the tag and the
/// variant's own keys together.
#[must_use]
pub fn normalise(schema: &Json) -> Json {
    fn go(node: &Json, defs: Option<&Map<String, Json>>) -> Json {
        match node {
            Json::Object(map) => {
                let mut out: Map<String, Json> =
                    map.iter().map(|(k, v)| (k.clone(), go(v, defs))).collect();
                let target = map
                    .get("$ref")
                    .and_then(Json::as_str)
                    .and_then(|r| r.strip_prefix("#/$defs/"))
                    .and_then(|name| defs.and_then(|d| d.get(name)));
                if let (Some(target), true) = (target, map.contains_key("properties")) {
                    out.remove("$ref");
                    let target = go(target, defs);
                    for key in ["properties", "required"] {
                        merge(&mut out, &target, key);
                    }
                }
                Json::Object(out)
            }
            Json::Array(items) => Json::Array(items.iter().map(|v| go(v, defs)).collect()),
            other => other.clone(),
        }
    }
    fn merge(out: &mut Map<String, Json>, from: &Json, key: &str) {
        match (out.get_mut(key), from.get(key)) {
            (Some(Json::Object(a)), Some(Json::Object(b))) => {
                for (k, v) in b {
                    a.entry(k.clone()).or_insert_with(|| v.clone());
                }
            }
            (Some(Json::Array(a)), Some(Json::Array(b))) => a.extend(b.iter().cloned()),
            (None, Some(b)) => {
                out.insert(key.to_owned(), b.clone());
            }
            _ => {}
        }
    }
    go(schema, schema.get("$defs").and_then(Json::as_object))
}

/// Follows `$ref`s into `defs` and drops the `null` branch of optional values.
#[must_use]
pub fn resolve<'s>(defs: Option<&'s Map<String, Json>>, mut schema: &'s Json) -> &'s Json {
    for _ in 0..16 {
        if let Some(name) = schema
            .get("$ref")
            .and_then(Json::as_str)
            .and_then(|r| r.strip_prefix("#/$defs/"))
            && let Some(target) = defs.and_then(|d| d.get(name))
        {
            schema = target;
            continue;
        }
        if let Some(any) = schema.get("anyOf").and_then(Json::as_array) {
            let real: Vec<_> = any
                .iter()
                .filter(|s| primary_type(s) != Some("null"))
                .collect();
            if let [only] = real.as_slice() {
                schema = only;
                continue;
            }
        }
        break;
    }
    schema
}

/// Walks `doc` against `schema` and reports every unknown key, bad number and missing
/// required key (all of them, in every table, in one run).
#[must_use]
pub fn check(doc: &SourceDoc, schema: &Json) -> Vec<Diagnostic> {
    walk(doc, schema, true)
}

/// [`check`] for a file that only overrides another (a species that `extends` one):
/// nothing is required of it.
#[must_use]
pub fn check_overrides(doc: &SourceDoc, schema: &Json) -> Vec<Diagnostic> {
    walk(doc, schema, false)
}

fn walk(doc: &SourceDoc, schema: &Json, required: bool) -> Vec<Diagnostic> {
    let mut walker = Walker {
        defs: schema.get("$defs").and_then(Json::as_object),
        out: Vec::new(),
        doc: required.then_some(doc),
    };
    walker.node(doc.root(), schema, &KeyPath::root());
    walker.out
}

/// What the schema says of one key: its own description (written beside a `$ref`, so
/// it is the key's, not its type's) and its resolved schema.
#[derive(Debug, Clone, Copy)]
pub struct KeyDoc<'s> {
    /// The key's documentation, when the schema has any.
    pub description: Option<&'s str>,
    /// The key's schema with references followed and the tagged branch chosen.
    pub schema: &'s Json,
}

/// The schema of the key at `path`, each tagged table's branch (a behaviour's `kind`, a
/// motivation's `model`) chosen as `doc` writes it; `None` when `path` names no key the
/// schema knows. Array indices step into the items' schema whatever their number.
#[must_use]
pub fn schema_at<'s>(
    schema: &'s Json,
    doc: Option<&SourceDoc>,
    path: &KeyPath,
) -> Option<KeyDoc<'s>> {
    let walker = Walker {
        defs: schema.get("$defs").and_then(Json::as_object),
        out: Vec::new(),
        doc: None,
    };
    let mut node = doc.map(SourceDoc::root);
    let mut current = walker.resolve(schema);
    let mut description = current.get("description").and_then(Json::as_str);
    for seg in &path.0 {
        if let Some(n) = node {
            current = walker.branch(current, n).unwrap_or(current);
        }
        let declared = match seg {
            Seg::Key(k) => current
                .get("properties")
                .and_then(|p| p.get(k))
                .or_else(|| {
                    current
                        .get("additionalProperties")
                        .filter(|a| a.is_object())
                })
                .or_else(|| walker.only_branch_with(current, k)),
            Seg::Index(_) => current.get("items"),
        }?;
        node = node.and_then(|n| n.child(seg)).map(|(_, child)| child);
        current = walker.resolve(declared);
        description = declared
            .get("description")
            .or_else(|| current.get("description"))
            .and_then(Json::as_str);
    }
    if let Some(n) = node {
        current = walker.branch(current, n).unwrap_or(current);
    }
    Some(KeyDoc {
        description,
        schema: current,
    })
}

struct Walker<'s, 'd> {
    defs: Option<&'s Map<String, Json>>,
    out: Vec<Diagnostic>,
    /// The document, when its required keys are checked (to locate their tables).
    doc: Option<&'d SourceDoc>,
}

impl<'s> Walker<'s, '_> {
    fn resolve(&self, schema: &'s Json) -> &'s Json {
        resolve(self.defs, schema)
    }

    /// The schema of `key` in the one branch of a tagged table that declares it: a file
    /// that `extends` another may leave the tag (`kind`) to its parent.
    fn only_branch_with(&self, schema: &'s Json, key: &str) -> Option<&'s Json> {
        let mut declaring = schema
            .get("oneOf")?
            .as_array()?
            .iter()
            .filter_map(|b| self.resolve(b).get("properties")?.get(key));
        let first = declaring.next()?;
        declaring.next().is_none().then_some(first)
    }

    /// Picks the branch of an internally tagged enum that the node's tag names.
    fn branch(&self, schema: &'s Json, node: Node<'_>) -> Option<&'s Json> {
        let branches = schema.get("oneOf")?.as_array()?;
        let table = node.table()?;
        branches.iter().map(|b| self.resolve(b)).find(|b| {
            b.get("properties")
                .and_then(Json::as_object)
                .is_some_and(|props| {
                    props.iter().any(|(key, prop)| {
                        let wanted = prop.get("const").and_then(Json::as_str);
                        wanted.is_some()
                            && table
                                .get(key)
                                .and_then(|i| i.as_str())
                                .is_some_and(|v| Some(v) == wanted)
                    })
                })
        })
    }

    fn node(&mut self, node: Node<'_>, schema: &'s Json, path: &KeyPath) {
        let schema = self.resolve(schema);
        let schema = self.branch(schema, node).unwrap_or(schema);
        if let Some(value) = node.value() {
            self.number(value, schema, path);
        }
        if node.table().is_some() {
            self.table(node, schema, path);
        }
        if let Some(items) = schema.get("items") {
            for (i, element) in node.elements().into_iter().enumerate() {
                self.node(element, items, &path.index(i));
            }
        }
    }

    fn table(&mut self, node: Node<'_>, schema: &'s Json, path: &KeyPath) {
        let props = schema.get("properties").and_then(Json::as_object);
        let extra = schema.get("additionalProperties").filter(|s| s.is_object());
        for (key, child) in node.entries() {
            let name = key.get();
            let child_path = path.key(name);
            if let Some(prop) = props.and_then(|p| p.get(name)) {
                self.node(child, prop, &child_path);
            } else if let Some(extra) = extra {
                self.node(child, extra, &child_path);
            } else if let Some(props) = props {
                let help = suggest(name, props.keys().map(String::as_str)).or_else(|| {
                    let keys: Vec<_> = props.keys().map(|k| format!("`{k}`")).collect();
                    Some(format!("known keys here: {}", keys.join(", ")))
                });
                let place = if path.0.is_empty() {
                    "at the top level".to_owned()
                } else {
                    format!("in `{path}`")
                };
                self.out.push(
                    Diagnostic::error(
                        "unknown-key",
                        child_path.to_string(),
                        format!("unknown key `{name}` {place}"),
                    )
                    .at(key.span())
                    .label("not a key Shoal knows")
                    .help(help),
                );
            }
        }
        self.required(node, schema, path);
    }

    /// Reports each required key the table lacks, unless a misspelling of it was
    /// reported already ("did you mean `it`?").
    fn required(&mut self, node: Node<'_>, schema: &'s Json, path: &KeyPath) {
        let Some(doc) = self.doc else { return };
        let Some(table) = node.table() else { return };
        let props = schema.get("properties").and_then(Json::as_object);
        for key in schema
            .get("required")
            .and_then(Json::as_array)
            .into_iter()
            .flatten()
            .filter_map(Json::as_str)
        {
            let suggested = Some(format!("did you mean `{key}`?"));
            if table.contains_key(key) || self.out.iter().any(|d| d.help == suggested) {
                continue;
            }
            let meaning = props
                .and_then(|p| p.get(key))
                .and_then(|p| {
                    p.get("description")
                        .or_else(|| self.resolve(p).get("description"))
                })
                .and_then(Json::as_str)
                .map(|d| d.split_whitespace().collect::<Vec<_>>().join(" "));
            let place = if path.0.is_empty() {
                "the file".to_owned()
            } else {
                format!("`{path}`")
            };
            let span = doc.key_span(path).or(Some(0..0));
            self.out.push(
                Diagnostic::error(
                    "missing-key",
                    path.to_string(),
                    format!("{place} is missing the required key `{key}`"),
                )
                .at(span)
                .label(format!("add `{key}` here"))
                .help(meaning.map(|m| format!("`{key}`: {m}"))),
            );
        }
    }

    fn number(&mut self, value: &Value, schema: &Json, path: &KeyPath) {
        let n = match value {
            Value::Float(f) => *f.value(),
            #[expect(clippy::cast_precision_loss, reason = "only compared against bounds")]
            Value::Integer(i) => *i.value() as f64,
            _ => return,
        };
        let is_number = matches!(
            crate::validate::keys::primary_type(schema),
            Some("number" | "integer")
        );
        if !is_number {
            return;
        }
        let span = value.span();
        if !n.is_finite() {
            self.out.push(
                Diagnostic::error(
                    "not-finite",
                    path.to_string(),
                    format!("`{path}` must be a finite number, not {n}"),
                )
                .at(span)
                .label("not a finite number"),
            );
            return;
        }
        let bound = |k: &str| schema.get(k).and_then(Json::as_f64);
        let problem = if let Some(min) = bound("minimum").filter(|m| n < *m) {
            Some(format!("at least {min}"))
        } else if let Some(min) = bound("exclusiveMinimum").filter(|m| n <= *m) {
            Some(format!("greater than {min}"))
        } else if let Some(max) = bound("maximum").filter(|m| n > *m) {
            Some(format!("at most {max}"))
        } else {
            bound("exclusiveMaximum")
                .filter(|m| n >= *m)
                .map(|max| format!("less than {max}"))
        };
        if let Some(problem) = problem {
            self.out.push(
                Diagnostic::error(
                    "out-of-range",
                    path.to_string(),
                    format!("`{path}` is {n}, but must be {problem}"),
                )
                .at(span)
                .label(format!("must be {problem}")),
            );
        }
    }
}
