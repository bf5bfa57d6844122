//! The editor's modules import downward only: no two of them import each other, however
//! far round, and none reaches up into `lib.rs`; and the schema's `load.rs` is the parse
//! pipeline only (reading, JSON Schemas, `extends` merging and scene checks live in
//! modules of their own).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).expect("source folder") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out
}

/// A file's module path: `lib.rs` is `[]`, `app/frame.rs` is `["app", "frame"]`,
/// `panels/mod.rs` is `["panels"]`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Vec<String> = rel
        .with_extension("")
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("lib" | "mod")) {
        parts.pop();
    }
    parts
}

/// The paths a file names through `crate::` and `super::` (groups `{a, b}` expanded),
/// as written after the prefix, with the module they are relative to.
fn references(text: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (prefix, base) in [("crate::", Vec::new()), ("super::", parent(module))] {
        for (at, _) in text.match_indices(prefix) {
            let rest = &text[at + prefix.len()..];
            let group = rest.strip_prefix('{').and_then(|r| r.split('}').next());
            let items: Vec<&str> = match group {
                Some(g) => g.split(',').collect(),
                None => vec![rest],
            };
            for item in items {
                let path: Vec<String> = item
                    .trim()
                    .split("::")
                    .map(|s| {
                        s.chars()
                            .take_while(|c| c.is_alphanumeric() || *c == '_')
                            .collect::<String>()
                    })
                    .take_while(|s| !s.is_empty())
                    .collect();
                let mut full = base.clone();
                full.extend(path);
                out.push(full);
            }
        }
    }
    out
}

fn parent(module: &[String]) -> Vec<String> {
    module[..module.len().saturating_sub(1)].to_vec()
}

/// The deepest module among `modules` that `path` lies in.
fn resolve(path: &[String], modules: &BTreeSet<Vec<String>>) -> Vec<String> {
    (0..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|m| modules.contains(m))
        .unwrap_or_default()
}

/// A circle of imports among `edges`, if there is one.
fn circle(edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<Vec<String>>> {
    fn visit(
        at: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        stack: &mut Vec<Vec<String>>,
        done: &mut BTreeSet<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        if let Some(i) = stack.iter().position(|m| m == at) {
            return Some(stack[i..].to_vec());
        }
        if !done.insert(at.clone()) {
            return None;
        }
        stack.push(at.clone());
        for next in edges.get(at).into_iter().flatten() {
            if let Some(c) = visit(next, edges, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    edges
        .keys()
        .find_map(|m| visit(m, edges, &mut Vec::new(), &mut done))
}

#[test]
fn no_editor_module_imports_upward_or_in_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = sources(&src);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(&src, f)).collect();
    assert!(modules.len() > 20, "the editor's modules: {modules:?}");
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for file in &files {
        let module = module_of(&src, file);
        let text = std::fs::read_to_string(file).expect("source");
        // A file's unit tests (at its end) are a module inside it: their `super` is it.
        let text = text.split("#[cfg(test)]").next().unwrap_or_default();
        for reference in references(text, &module) {
            let target = resolve(&reference, &modules);
            assert!(
                module.is_empty() || !target.is_empty(),
                "{} reaches up into lib.rs for `{}`",
                file.display(),
                reference.join("::")
            );
            if target != module && !target.is_empty() {
                edges.entry(module.clone()).or_default().insert(target);
            }
        }
    }
    assert!(
        edges.values().map(BTreeSet::len).sum::<usize>() > 20,
        "the imports were read: {edges:?}"
    );
    if let Some(c) = circle(&edges) {
        let names: Vec<String> = c.iter().map(|m| m.join("::")).collect();
        panic!(
            "modules import each other in a circle: {}",
            names.join(" -> ")
        );
    }
}

#[test]
fn the_circle_finder_finds_a_circle() {
    let m = |s: &str| vec![s.to_owned()];
    let mut edges = BTreeMap::new();
    edges.insert(m("a"), BTreeSet::from([m("b")]));
    edges.insert(m("b"), BTreeSet::from([m("c")]));
    assert_eq!(circle(&edges), None);
    edges.insert(m("c"), BTreeSet::from([m("a")]));
    assert!(circle(&edges).is_some_and(|c| c.len() == 3));
}

#[test]
fn the_schemas_load_module_is_the_parse_pipeline_only() {
    let load = Path::new(env!("CARGO_MANIFEST_DIR")).join("../schema/src/load.rs");
    let text = std::fs::read_to_string(load).expect("load.rs");
    for (other_job, sign) in [
        ("reading files", "std::fs::"),
        ("reading files", "File::open"),
        ("JSON Schema generation", "schemars::"),
        ("merging `extends`", "fn merge"),
        ("checks across a scene's species", "fn check_scene"),
    ] {
        assert!(
            !text.contains(sign),
            "load.rs does {other_job} (`{sign}`), which has a module of its own"
        );
    }
}
