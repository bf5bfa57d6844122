//! The species loader is total: whatever a user's editor leaves in a file (a deleted range,
//! a duplicated or swapped line, a number replaced by NaN, infinity or something huge, a
//! renamed key, stray ASCII or UTF-8, a truncated tail), `shoal_schema::parse_species`
//! returns a report instead of panicking. A file it refuses always carries at least one
//! error, a file it accepts carries none, and every diagnostic's span lies inside the text
//! on character boundaries, so it can be rendered. Loading is also a pure function of the
//! file: the same text gives the same species and the same report, every time.

mod common;

use std::ops::Range;
use std::path::Path;
use std::sync::LazyLock;

use proptest::prelude::*;
use shoal_schema::{FileReport, parse_species};

/// Every shipped species, as `(file name, text)`, in name order.
static SHIPPED: LazyLock<Vec<(String, String)>> = LazyLock::new(|| {
    let mut out: Vec<_> = common::toml_files_to_depth("species", 1)
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("a readable species file");
            let name = p
                .file_name()
                .and_then(|n| n.to_str())
                .expect("a UTF-8 file name")
                .to_owned();
            (name, text)
        })
        .collect();
    out.sort();
    assert!(
        out.len() >= 3,
        "expected the three shipped species: {out:?}"
    );
    out
});

/// Where mutants pretend to live: inside the repository, so asset paths resolve as they
/// would for a real species file.
const MUTANT: &str = "species/mutant.toml";

/// One edit to a file's text. Positions are taken modulo the text's length.
#[derive(Debug, Clone)]
enum Mutation {
    /// Delete `len` bytes from `at`.
    Delete { at: usize, len: usize },
    /// Repeat a line right after itself.
    DuplicateLine(usize),
    /// Swap two lines.
    SwapLines(usize, usize),
    /// Replace the `nth` number literal with `value`.
    Number { nth: usize, value: String },
    /// Replace the `nth` key with `name`.
    Key { nth: usize, name: String },
    /// Insert `text` at `at`.
    Insert { at: usize, text: String },
    /// Insert `text` at the start of the `nth` `= "…"` string value, so that escapes such as
    /// `\t` end up inside values, where decoded and source offsets part ways.
    InString { nth: usize, text: String },
    /// Cut the text at `at`.
    Truncate(usize),
}

/// The largest char boundary at or below `at`.
fn floor_boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// A byte position in `text`, from any `usize`, on a char boundary.
fn position(text: &str, raw: usize) -> usize {
    floor_boundary(text, raw % (text.len() + 1))
}

/// Byte ranges of the number literals in `text`: a digit run (with `.`, `_`, exponents and
/// signs) that does not continue an identifier.
fn numbers(text: &str) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let continues_word =
            i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if bytes[i].is_ascii_digit() && !continues_word {
            let start = if i > 0 && matches!(bytes[i - 1], b'-' | b'+') {
                i - 1
            } else {
                i
            };
            let mut end = i;
            while end < bytes.len()
                && (bytes[end].is_ascii_digit()
                    || matches!(bytes[end], b'.' | b'_' | b'e' | b'E')
                    || (matches!(bytes[end], b'-' | b'+') && matches!(bytes[end - 1], b'e' | b'E')))
            {
                end += 1;
            }
            out.push(start..end);
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the keys in `text`: a bare identifier followed by `=` (not `==`).
fn keys(text: &str) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let is_key = |b: u8| b.is_ascii_alphanumeric() || b == b'_' || b == b'-';
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if is_key(bytes[i]) && (i == 0 || !is_key(bytes[i - 1])) {
            let start = i;
            while i < bytes.len() && is_key(bytes[i]) {
                i += 1;
            }
            let mut j = i;
            while j < bytes.len() && bytes[j] == b' ' {
                j += 1;
            }
            if bytes.get(j) == Some(&b'=') && bytes.get(j + 1) != Some(&b'=') {
                out.push(start..i);
            }
        } else {
            i += 1;
        }
    }
    out
}

/// The text's lines, each with its line break.
fn lines(text: &str) -> Vec<&str> {
    text.split_inclusive('\n').collect()
}

impl Mutation {
    fn apply(&self, text: &str) -> String {
        match self {
            Self::Delete { at, len } => {
                let start = position(text, *at);
                let end = floor_boundary(text, start.saturating_add(*len));
                format!("{}{}", &text[..start], &text[end..])
            }
            Self::DuplicateLine(n) => {
                let lines = lines(text);
                if lines.is_empty() {
                    return text.to_owned();
                }
                let n = n % lines.len();
                let mut out = String::with_capacity(text.len() * 2);
                for (i, line) in lines.iter().enumerate() {
                    out.push_str(line);
                    if i == n {
                        if !line.ends_with('\n') {
                            out.push('\n');
                        }
                        out.push_str(line);
                    }
                }
                out
            }
            Self::SwapLines(a, b) => {
                let mut lines: Vec<String> = lines(text)
                    .into_iter()
                    .map(|l| l.trim_end_matches('\n').to_owned())
                    .collect();
                if lines.is_empty() {
                    return text.to_owned();
                }
                let (a, b) = (a % lines.len(), b % lines.len());
                lines.swap(a, b);
                let mut s = lines.join("\n");
                if text.ends_with('\n') {
                    s.push('\n');
                }
                s
            }
            Self::Number { nth, value } => replace_nth(text, &numbers(text), *nth, value),
            Self::Key { nth, name } => replace_nth(text, &keys(text), *nth, name),
            Self::Insert { at, text: extra } => {
                let at = position(text, *at);
                format!("{}{extra}{}", &text[..at], &text[at..])
            }
            Self::InString { nth, text: extra } => {
                let quotes: Vec<_> = text
                    .match_indices("= \"")
                    .map(|(i, m)| i + m.len())
                    .collect();
                if quotes.is_empty() {
                    return text.to_owned();
                }
                let at = quotes[nth % quotes.len()];
                format!("{}{extra}{}", &text[..at], &text[at..])
            }
            Self::Truncate(at) => text[..position(text, *at)].to_owned(),
        }
    }
}

fn replace_nth(text: &str, ranges: &[Range<usize>], nth: usize, with: &str) -> String {
    if ranges.is_empty() {
        return text.to_owned();
    }
    let r = &ranges[nth % ranges.len()];
    format!("{}{with}{}", &text[..r.start], &text[r.end..])
}

/// TOML spelling of an `f64`: `nan`, `inf`, or Rust's shortest round-trip form.
fn toml_float(f: f64) -> String {
    if f.is_nan() {
        "nan".to_owned()
    } else if f.is_infinite() {
        if f > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{f:?}")
    }
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "nan",
            "+nan",
            "-nan",
            "inf",
            "+inf",
            "-inf",
            "0",
            "-0.0",
            "1e999",
            "-1e999",
            "1e-999",
            "99999999999999999999",
            "1_000",
            "0x10",
            "1.",
            ".5",
            "1e",
            "--1",
        ])
        .prop_map(str::to_owned),
        any::<f64>().prop_map(toml_float),
        (-1.0e3..1.0e3_f64).prop_map(toml_float),
        prop::sample::select(vec![
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            1e308,
            -1e308,
            1e-300,
            -1.0,
            -1e6,
            1e20,
        ])
        .prop_map(toml_float),
        any::<i64>().prop_map(|i| i.to_string()),
        (-5_i64..400).prop_map(|i| i.to_string()),
    ]
}

/// Names a key may be renamed to: real keys of other tables (which make duplicates and
/// misplaced keys), built-in guard names, and random identifiers.
fn identifier() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "name",
            "tags",
            "body",
            "radius",
            "mass",
            "max_speed",
            "min_speed",
            "kind",
            "model",
            "from",
            "to",
            "when",
            "fear",
            "hunger",
            "speed",
            "time_in_state",
            "any",
            "kin",
            "states",
            "behaviours",
            "guards",
            "population",
            "initial_state",
            "fov",
            "range",
        ])
        .prop_map(str::to_owned),
        "[a-z_][a-z0-9_]{0,12}",
        "[A-Za-z0-9_-]{1,6}",
    ]
}

/// Short runs of characters, biased towards those that matter to TOML and to spans.
fn noise() -> impl Strategy<Value = String> {
    let special = prop::sample::select(vec![
        '"', '\'', '[', ']', '{', '}', '=', ',', '.', '#', '\\', '\n', '\r', '\t', ' ', '\0', 'é',
        'ß', '→', '⇄', '§', '🐟', '\u{feff}', '\u{200b}', '\u{7f}',
    ]);
    prop::collection::vec(
        prop_oneof![special, any::<char>(), prop::char::range(' ', '~')],
        1..8,
    )
    .prop_map(|chars| chars.into_iter().collect())
}

/// TOML escapes and line continuations, each followed by a character a guard cannot
/// contain: where the decoded string is shorter than its source, an offset into the value
/// no longer points at the same character of the file.
fn escapes() -> impl Strategy<Value = String> {
    let escape = prop::sample::select(vec![
        "\\t",
        "\\n",
        "\\\\",
        "\\\"",
        "\\u00e9",
        "\\U0001F41F",
        "\\u0041",
        "\\x41",
        "\\e",
        "\\q",
        "\\\n   ",
        "",
    ]);
    let odd = prop::sample::select(vec![
        "é", "→", "🐟", "ß", "\u{feff}", "?", "$", "=", "(", " fear", " > ", "",
    ]);
    prop::collection::vec((escape, odd), 1..4).prop_map(|pieces| {
        pieces
            .into_iter()
            .flat_map(|(escape, odd)| [escape, odd])
            .collect()
    })
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1_usize..200).prop_map(|(at, len)| Mutation::Delete { at, len }),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (any::<usize>(), number()).prop_map(|(nth, value)| Mutation::Number { nth, value }),
        (any::<usize>(), number()).prop_map(|(nth, value)| Mutation::Number { nth, value }),
        (any::<usize>(), identifier()).prop_map(|(nth, name)| Mutation::Key { nth, name }),
        (any::<usize>(), noise()).prop_map(|(at, text)| Mutation::Insert { at, text }),
        (any::<usize>(), escapes()).prop_map(|(nth, text)| Mutation::InString { nth, text }),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

/// Checks what must hold of any load result; `Err` says what did not.
fn check(text: &str, report: &FileReport, accepted: bool) -> Result<(), String> {
    if !accepted && !report.has_errors() {
        return Err(format!(
            "the species was refused without an error: {:?}",
            report.diagnostics
        ));
    }
    if accepted && report.has_errors() {
        return Err(format!(
            "the species was accepted despite errors: {:?}",
            report.diagnostics
        ));
    }
    if &*report.source != text {
        return Err("the report does not hold the text it was given".into());
    }
    for d in &report.diagnostics {
        if d.message.trim().is_empty() {
            return Err(format!("`{}` has no message", d.code));
        }
        let Some(span) = &d.span else {
            continue;
        };
        let fits = span.start <= span.end
            && span.end <= text.len()
            && text.is_char_boundary(span.start)
            && text.is_char_boundary(span.end);
        if !fits {
            return Err(format!(
                "`{}` at `{}` has span {span:?}, not inside the {} bytes of text on char boundaries",
                d.code,
                d.key,
                text.len()
            ));
        }
        let at = report
            .start_of(d)
            .ok_or_else(|| format!("`{}` has a span but no line", d.code))?;
        if at.line > text.split('\n').count() || at.line == 0 || at.column == 0 {
            return Err(format!(
                "`{}` is located at {at:?}, not in the text",
                d.code
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn mutated_species_files_give_reports_not_panics(
        which in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..=4),
    ) {
        let (name, original) = &SHIPPED[which % SHIPPED.len()];
        let text = mutations.iter().fold(original.clone(), |t, m| m.apply(&t));
        let (report, species) = parse_species(Path::new(MUTANT), &text);
        if let Err(why) = check(&text, &report, species.is_some()) {
            return Err(TestCaseError::fail(format!("{name} after {mutations:?}: {why}\n--- text\n{text}")));
        }
        // Rendering the report must not panic either, whatever the spans.
        let rendered = report.render(false);
        prop_assert!(report.diagnostics.is_empty() || !rendered.is_empty());
    }
}

#[test]
fn mutation_helpers_find_numbers_and_keys() {
    let text = "a = 1.5\nb_c = -2e-3 # x2\n[t]\nd=7\nwhen = \"x == 1\"\n";
    let found: Vec<_> = numbers(text).into_iter().map(|r| &text[r]).collect();
    assert_eq!(found, ["1.5", "-2e-3", "7", "1"]);
    let found: Vec<_> = keys(text).into_iter().map(|r| &text[r]).collect();
    assert_eq!(found, ["a", "b_c", "d", "when"]);
    assert_eq!(Mutation::Truncate(3).apply("héllo"), "hé");
    assert_eq!(Mutation::DuplicateLine(1).apply("a\nb\nc"), "a\nb\nb\nc");
    assert_eq!(Mutation::DuplicateLine(2).apply("a\nb\nc"), "a\nb\nc\nc");
    assert_eq!(Mutation::SwapLines(0, 2).apply("a\nb\nc\n"), "c\nb\na\n");
}

#[test]
fn loading_is_a_pure_function_of_the_file() {
    for (name, text) in SHIPPED.iter() {
        let path = Path::new("species").join(name);
        let (first_report, first) = parse_species(&path, text);
        let (second_report, second) = parse_species(&path, text);
        assert!(
            !first_report.has_errors(),
            "{name}: {}",
            first_report.render(false)
        );
        assert!(first.is_some(), "{name} is refused");
        assert_eq!(first, second, "{name}: two loads give different species");
        assert_eq!(
            first_report, second_report,
            "{name}: two loads give different reports"
        );
    }
}

#[test]
fn spans_inside_strings_with_escapes_stay_on_char_boundaries() {
    let (_, tetra) = SHIPPED
        .iter()
        .find(|(name, _)| name == "neon_tetra.toml")
        .expect("the neon tetra ships");
    let guard = "scared = \"fear > 0.4\"";
    assert!(tetra.contains(guard), "the tetra's `scared` guard changed");
    for broken in [
        r#"scared = "\t→ fear > 0.4""#,
        r#"scared = "\u0066ear > 0.4 é""#,
        "scared = \"\"\"\nfear > \\\n   → 0.4\"\"\"",
        "scared = '''\nfear > 0.4 →'''",
    ] {
        let text = tetra.replace(guard, broken);
        let (report, species) = parse_species(Path::new(MUTANT), &text);
        assert!(species.is_none(), "`{broken}` is accepted");
        if let Err(why) = check(&text, &report, false) {
            panic!("`{broken}`: {why}");
        }
        let d = report
            .diagnostics
            .iter()
            .find(|d| d.key == "guards.scared")
            .unwrap_or_else(|| panic!("`{broken}`: no diagnostic at the guard"));
        let span = d.span.clone().expect("located");
        let value = text.find(broken).expect("present") + "scared = ".len();
        assert!(
            span.start >= value && span.end <= value + broken.len() - "scared = ".len(),
            "`{broken}`: span {span:?} is not inside the string"
        );
    }
}

#[test]
fn an_offset_inside_a_character_is_located_at_that_character() {
    let text = "a = 1\nb = \"→\"\nc = 2\n";
    let arrow = text.find('→').expect("present");
    let at = shoal_schema::line_col(text, arrow + 1);
    assert_eq!((at.line, at.column), (2, 6));
    assert_eq!(shoal_schema::line_col(text, usize::MAX).line, 4);
}

/// A scratch project to load mutated scenes and models in (their species and buffers
/// resolve inside it).
static PROJECT: LazyLock<tempfile::TempDir> = LazyLock::new(common::scratch_project);

/// The shipped default scene's text.
static SCENE: LazyLock<String> = LazyLock::new(|| {
    std::fs::read_to_string(common::repo("species/scenes/default.toml")).expect("the scene")
});

/// A small glTF document, as text, naming a buffer of its own folder and a data URI.
const GLTF: &str = r#"{"asset":{"version":"2.0"},"buffers":[{"uri":"../assets/neon_tetra.glb","byteLength":64},{"uri":"data:application/octet-stream;base64,AAAA","byteLength":3}],"images":[{"uri":"skin.png"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]}"#;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn mutated_scene_files_give_reports_not_panics(
        mutations in prop::collection::vec(mutation(), 1..=4),
    ) {
        let text = mutations.iter().fold(SCENE.clone(), |t, m| m.apply(&t));
        let path = PROJECT.path().join("species/scenes/mutant.toml");
        std::fs::write(&path, &text).expect("write");
        let mut loader = shoal_schema::Loader::new();
        let scene = loader.scene(&path);
        let report = loader
            .reports()
            .iter()
            .find(|r| r.path == path)
            .cloned()
            .expect("the scene has a report");
        if let Err(why) = check(&text, &report, scene.is_ok()) {
            return Err(TestCaseError::fail(format!("after {mutations:?}: {why}\n--- text\n{text}")));
        }
        prop_assert!(report.diagnostics.is_empty() || !report.render(false).is_empty());
    }

    #[test]
    fn mutated_models_are_checked_without_panics_or_escapes(
        mutations in prop::collection::vec(mutation(), 1..=3),
    ) {
        let text = mutations.iter().fold(GLTF.to_owned(), |t, m| m.apply(&t));
        let model = PROJECT.path().join("assets/mutant.gltf");
        std::fs::write(&model, &text).expect("write");
        // Whatever the text, checking it returns; a model it accepts names nothing
        // outside the project.
        if shoal_schema::validate::model::check(&model).is_ok() {
            let json: Result<serde_json::Value, _> = serde_json::from_str(&text);
            if let Ok(json) = json {
                for uri in json["buffers"].as_array().into_iter().flatten().filter_map(|b| b["uri"].as_str()) {
                    prop_assert!(
                        uri.starts_with("data:") || shoal_schema::validate::model::resolve_uri(&model, uri).is_ok(),
                        "accepted `{uri}`"
                    );
                }
            }
        }
    }
}
