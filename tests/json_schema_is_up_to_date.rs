//! The generated files on disk are what the code generates now: `schema/species.schema.json`
//! and `schema/scene.schema.json` (the JSON Schemas editors complete keys from) and
//! `docs/species-reference.md` (the key reference), byte for byte as `shoal schema` writes
//! them. Every shipped species and scene file starts with a `#:schema ` line naming a schema
//! file that exists, so editors pick the schema up.

mod common;

use std::path::PathBuf;

/// The JSON as `shoal schema` writes it: pretty-printed, with a final newline.
fn pretty(value: &serde_json::Value) -> String {
    serde_json::to_string_pretty(value).expect("a schema serialises") + "\n"
}

/// Fails, naming the first differing line, unless `rel` holds exactly `fresh`.
fn assert_up_to_date(rel: &str, fresh: &str) {
    let path = common::repo(rel);
    let current = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("could not read `{rel}`: {e}; run `cargo run -- schema`"));
    if current == fresh {
        return;
    }
    let first = current
        .lines()
        .zip(fresh.lines())
        .position(|(a, b)| a != b)
        .unwrap_or_else(|| current.lines().count().min(fresh.lines().count()));
    panic!(
        "`{rel}` is out of date: run `cargo run -- schema`\n\
         first difference at line {}:\n  on disk:   {:?}\n  generated: {:?}",
        first + 1,
        current.lines().nth(first).unwrap_or("<end of file>"),
        fresh.lines().nth(first).unwrap_or("<end of file>"),
    );
}

#[test]
fn species_schema_on_disk_is_generated() {
    assert_up_to_date(
        "schema/species.schema.json",
        &pretty(shoal_schema::species_schema()),
    );
}

#[test]
fn scene_schema_on_disk_is_generated() {
    assert_up_to_date(
        "schema/scene.schema.json",
        &pretty(shoal_schema::scene_schema()),
    );
}

#[test]
fn species_reference_on_disk_is_generated() {
    assert_up_to_date(
        "docs/species-reference.md",
        &shoal_schema::reference::markdown(),
    );
}

/// Every `.toml` file under `species/`, recursively, sorted.
fn shipped_files() -> Vec<PathBuf> {
    common::toml_files("species")
}

#[test]
fn every_shipped_file_names_an_existing_schema() {
    let files = shipped_files();
    assert!(
        files.len() >= 4,
        "expected three species and a scene: {files:?}"
    );
    for file in files {
        let text = std::fs::read_to_string(&file).expect("a readable species file");
        let first = text.lines().next().unwrap_or_default();
        let target = first.strip_prefix("#:schema ").unwrap_or_else(|| {
            panic!(
                "`{}` must start with a `#:schema ` line, not `{first}`",
                file.display()
            )
        });
        let schema = file
            .parent()
            .expect("a file inside species/")
            .join(target.trim());
        assert!(
            schema.is_file(),
            "`{}` names the schema `{}`, which does not exist",
            file.display(),
            target.trim()
        );
        let kind = shoal_schema::detect_kind(&text);
        let wanted = match kind {
            shoal_schema::FileKind::Species => "species.schema.json",
            shoal_schema::FileKind::Scene => "scene.schema.json",
        };
        assert!(
            target.trim().ends_with(wanted),
            "`{}` is a {kind:?} file but names the schema `{}`",
            file.display(),
            target.trim()
        );
    }
}
