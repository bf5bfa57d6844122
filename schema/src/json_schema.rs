//! The JSON Schemas of species and scene files, generated from the serde types: the
//! draft-07 ones shipped for editors, and the ones the loader walks and the reference is
//! written from.

use std::sync::OnceLock;

use serde_json::Value as Json;

use crate::scene::SceneFile;
use crate::source::{KeyPath, SourceDoc};
use crate::species::SpeciesFile;
use crate::validate::keys;

/// What kind of file a path holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A species file.
    Species,
    /// A scene file.
    Scene,
}

/// The JSON Schema of species files, as shipped for editors (`schema/species.schema.json`):
/// draft-07, which Taplo and most editor plugins read, so every `$ref` that has sibling
/// keywords is wrapped (a draft-07 validator ignores a `$ref`'s siblings, and every
/// `kind` branch would then match).
#[must_use]
pub fn species_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(|| {
        let mut schema = shipped::<SpeciesFile>();
        numbers_may_vary(&mut schema);
        required_unless_extends(&mut schema);
        schema
    })
}

/// Lets every number of the species schema be written as a distribution too (what may
/// vary where is the loader's to say, with a located error).
fn numbers_may_vary(schema: &mut Json) {
    fn go(node: &mut Json) {
        match node {
            Json::Object(map) => {
                let number = match map.get("type") {
                    Some(Json::String(t)) => t == "number",
                    Some(Json::Array(ts)) => ts.iter().any(|t| t == "number"),
                    _ => false,
                };
                if number {
                    let description = map.remove("description");
                    let plain = Json::Object(std::mem::take(map));
                    map.insert(
                        "anyOf".into(),
                        serde_json::json!([plain, { "$ref": "#/definitions/Distribution" }]),
                    );
                    if let Some(d) = description {
                        map.insert("description".into(), d);
                    }
                } else {
                    map.values_mut().for_each(go);
                }
            }
            Json::Array(items) => items.iter_mut().for_each(go),
            _ => {}
        }
    }
    go(schema);
    let strict = |keys: [&str; 2]| {
        serde_json::json!({
            "type": "object",
            "properties": { keys[0]: { "type": "number" }, keys[1]: { "type": "number", "minimum": 0 } },
            "required": keys,
            "additionalProperties": false,
        })
    };
    if let Some(Json::Object(defs)) = schema.get_mut("definitions") {
        defs.insert(
            "Distribution".into(),
            serde_json::json!({
                "description": "A number drawn for each fish: { mean, sd } (normal), { min, max } (uniform) or { median, log_sd } (log-normal).",
                "oneOf": [
                    strict(["mean", "sd"]),
                    {
                        "type": "object",
                        "properties": { "min": { "type": "number" }, "max": { "type": "number" } },
                        "required": ["min", "max"],
                        "additionalProperties": false,
                    },
                    strict(["median", "log_sd"]),
                ],
            }),
        );
    }
}

/// A species that `extends` another holds only what differs, so no key is required of
/// it at any depth: the schema's own properties become a relaxed copy (every type again
/// as `PartialNAME`, nothing required, one of several kinds any of them), and the full
/// schema applies, through draft-07 `if`/`else` (which Taplo reads), only to a file
/// that extends nothing.
fn required_unless_extends(schema: &mut Json) {
    let Some(root) = schema.as_object_mut() else {
        return;
    };
    let strict = root.get("properties").cloned().unwrap_or_default();
    let required = root.remove("required").unwrap_or_default();
    let defs = root
        .get("definitions")
        .and_then(Json::as_object)
        .cloned()
        .unwrap_or_default();
    let mut relaxed = strict.clone();
    relax(&mut relaxed);
    root.insert("properties".into(), relaxed);
    root.insert("if".into(), serde_json::json!({ "required": ["extends"] }));
    root.insert(
        "else".into(),
        serde_json::json!({ "properties": strict, "required": required }),
    );
    if let Some(Json::Object(all)) = root.get_mut("definitions") {
        for (name, mut def) in defs {
            relax(&mut def);
            all.insert(format!("Partial{name}"), def);
        }
    }
}

/// `schema` with nothing required, `oneOf` as `anyOf`, and references to the relaxed
/// copies of the definitions.
fn relax(schema: &mut Json) {
    match schema {
        Json::Object(map) => {
            map.remove("required");
            if let Some(branches) = map.remove("oneOf") {
                map.insert("anyOf".into(), branches);
            }
            if let Some(Json::String(r)) = map.get_mut("$ref")
                && let Some(name) = r.strip_prefix("#/definitions/")
            {
                *r = format!("#/definitions/Partial{name}");
            }
            map.values_mut().for_each(relax);
        }
        Json::Array(items) => items.iter_mut().for_each(relax),
        _ => {}
    }
}

/// The JSON Schema of scene files, as shipped for editors (`schema/scene.schema.json`).
#[must_use]
pub fn scene_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(shipped::<SceneFile>)
}

/// A type's schema in draft-07, numbers as written.
fn shipped<T: schemars::JsonSchema>() -> Json {
    let generator = schemars::generate::SchemaSettings::draft07().into_generator();
    let mut schema = generator.into_root_schema_for::<T>().to_value();
    shortest_numbers(&mut schema);
    schema
}

/// A type's schema as the loader and the reference read it (draft 2020-12: `$defs`, and
/// `$ref`s beside their siblings), numbers as written.
pub(crate) fn model_schema<T: schemars::JsonSchema>() -> Json {
    let mut schema = schemars::schema_for!(T).to_value();
    shortest_numbers(&mut schema);
    schema
}

/// Writes every non-integer number as the shortest decimal of the `f32` it came from
/// (`0.14`, not the `0.14000000059604645` of an `f32` widened to `f64`): the schema's
/// numbers are the file format's `f32` defaults and bounds.
fn shortest_numbers(value: &mut Json) {
    match value {
        Json::Number(n) if n.is_f64() => {
            #[expect(clippy::cast_possible_truncation, reason = "the numbers are f32s")]
            let narrow = n.as_f64().unwrap_or(0.0) as f32;
            if let Some(shortest) = narrow
                .to_string()
                .parse::<f64>()
                .ok()
                .and_then(serde_json::Number::from_f64)
            {
                *n = shortest;
            }
        }
        Json::Array(items) => items.iter_mut().for_each(shortest_numbers),
        Json::Object(fields) => fields.values_mut().for_each(shortest_numbers),
        _ => {}
    }
}

/// The species schema the loader walks and the reference is written from.
pub(crate) fn species_model_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(model_schema::<SpeciesFile>)
}

/// The scene schema the loader walks and the reference is written from.
pub(crate) fn scene_model_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(model_schema::<SceneFile>)
}

/// The species schema with tagged-enum variants merged, for the key walk.
pub(crate) fn species_walk_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(|| keys::normalise(species_model_schema()))
}

/// The scene schema with tagged-enum variants merged, for the key walk.
pub(crate) fn scene_walk_schema() -> &'static Json {
    static SCHEMA: OnceLock<Json> = OnceLock::new();
    SCHEMA.get_or_init(|| keys::normalise(scene_model_schema()))
}

/// What the schema says of the key at `path` in a file of `kind` (see
/// [`keys::schema_at`]): its documentation and its schema, for editors' hovers and
/// completion.
#[must_use]
pub fn key_schema(
    kind: FileKind,
    doc: Option<&SourceDoc>,
    path: &KeyPath,
) -> Option<keys::KeyDoc<'static>> {
    let schema = match kind {
        FileKind::Species => species_walk_schema(),
        FileKind::Scene => scene_walk_schema(),
    };
    keys::schema_at(schema, doc, path)
}
