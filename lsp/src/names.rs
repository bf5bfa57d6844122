//! Every name a species file declares (states, behaviours, motivations, named guards)
//! and every place it is used, with byte spans: what go-to-definition, references,
//! rename, hover and symbols all read.

use std::ops::Range;

use shoal_schema::expr::{Expr, ExprKind, parse};
use shoal_schema::source::{KeyPath, Node, Seg, SourceDoc};

/// What a name names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NameKind {
    /// A state, `[states.NAME]`.
    State,
    /// A behaviour, `[behaviours.NAME]`.
    Behaviour,
    /// A motivation, `[motivations.NAME]`.
    Motivation,
    /// A named guard, `guards.NAME = "..."`.
    Guard,
    /// A tag in `visible(TAG)` or `nearest(TAG)` (declared by other species).
    Tag,
    /// An event, in `on` or `emit`.
    Event,
}

impl NameKind {
    /// The table the kind is declared in, for the kinds a file declares.
    #[must_use]
    pub fn table(self) -> Option<&'static str> {
        match self {
            Self::State => Some("states"),
            Self::Behaviour => Some("behaviours"),
            Self::Motivation => Some("motivations"),
            Self::Guard => Some("guards"),
            Self::Tag | Self::Event => None,
        }
    }

    /// A word for messages.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::State => "state",
            Self::Behaviour => "behaviour",
            Self::Motivation => "motivation",
            Self::Guard => "guard",
            Self::Tag => "tag",
            Self::Event => "event",
        }
    }
}

/// The kinds declared in tables, in the order symbols list them.
pub const DECLARED: [NameKind; 4] = [
    NameKind::State,
    NameKind::Behaviour,
    NameKind::Motivation,
    NameKind::Guard,
];

/// A declaration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Def {
    /// What it declares.
    pub kind: NameKind,
    /// The name.
    pub name: String,
    /// Every place the name is written as a key: its table header or entry, and any
    /// later header under it (`[[states.flee.on_enter]]`). The first is the declaration.
    pub keys: Vec<Range<usize>>,
    /// The whole declaration, from its key to the end of its table or value.
    pub region: Range<usize>,
}

/// A use of a name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Use {
    /// What it names.
    pub kind: NameKind,
    /// The name.
    pub name: String,
    /// Where the name is written.
    pub span: Range<usize>,
}

/// The names of one file.
#[derive(Debug, Clone, Default)]
pub struct NameIndex {
    /// Declarations, in file order within each kind.
    pub defs: Vec<Def>,
    /// Uses, in no particular order.
    pub uses: Vec<Use>,
    /// The `extends` value and its span (the string's content).
    pub extends: Option<(String, Range<usize>)>,
}

/// One `[header]` line: its key segments with their spans, and where the line starts.
#[derive(Debug, Clone)]
pub struct Header {
    /// Where the line starts.
    pub line_start: usize,
    /// The dotted keys, each with its span.
    pub keys: Vec<(String, Range<usize>)>,
    /// `[[...]]`, an entry of an array of tables.
    pub array: bool,
}

/// A key assigned at the start of a line (`rest.parent = "calm"` under `[states]`), with
/// the header it is under.
#[derive(Debug, Clone)]
pub struct KeyLine {
    /// The dotted keys before `=`, each with its span.
    pub keys: Vec<(String, Range<usize>)>,
    /// The header above it, an index into [`Layout::headers`].
    pub header: Option<usize>,
}

/// Where a file's table headers and line-start keys are, read line by line (so a file
/// that does not parse still has them), skipping lines inside multi-line strings and
/// arrays.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    /// The `[header]` lines, in order.
    pub headers: Vec<Header>,
    /// The `key = value` lines outside any value, in order.
    pub key_lines: Vec<KeyLine>,
}

/// Tracks what the scanner is inside across lines.
#[derive(Default)]
struct Scan {
    /// The closing quotes of a multi-line string being read.
    string: Option<&'static str>,
    /// Open brackets and braces of a value being read.
    depth: usize,
}

impl Scan {
    /// Reads `text` (the rest of a line) for strings, brackets and comments.
    fn read(&mut self, text: &str) {
        let mut rest = text;
        while !rest.is_empty() {
            if let Some(close) = self.string {
                match rest.find(close) {
                    Some(i) => {
                        rest = &rest[i + close.len()..];
                        self.string = None;
                    }
                    None => return,
                }
                continue;
            }
            let Some(c) = rest.chars().next() else { return };
            if rest.starts_with("\"\"\"") || rest.starts_with("'''") {
                self.string = Some(if c == '"' { "\"\"\"" } else { "'''" });
                rest = &rest[3..];
                continue;
            }
            match c {
                '#' => return,
                '"' | '\'' => {
                    // A one-line string: skip to its closing quote (escapes in basic ones).
                    let body = &rest[1..];
                    let mut end = None;
                    let mut escaped = false;
                    for (i, ch) in body.char_indices() {
                        if c == '"' && ch == '\\' && !escaped {
                            escaped = true;
                            continue;
                        }
                        if ch == c && !escaped {
                            end = Some(i);
                            break;
                        }
                        escaped = false;
                    }
                    rest = end.map_or("", |i| &body[i + 1..]);
                    continue;
                }
                '[' | '{' => self.depth += 1,
                ']' | '}' => self.depth = self.depth.saturating_sub(1),
                _ => {}
            }
            rest = &rest[c.len_utf8()..];
        }
    }
}

/// The layout of `text`.
#[must_use]
pub fn layout(text: &str) -> Layout {
    let mut out = Layout::default();
    let mut scan = Scan::default();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let indent = line.len() - line.trim_start().len();
        let body = &line[indent..];
        let outside = scan.string.is_none() && scan.depth == 0;
        if outside && body.starts_with('[') {
            let array = body.starts_with("[[");
            let open = if array { 2 } else { 1 };
            let inner_end = body.find(']').unwrap_or(body.trim_end().len());
            let inner = &body[open.min(inner_end)..inner_end];
            out.headers.push(Header {
                line_start,
                keys: dotted_keys(inner, line_start + indent + open),
                array,
            });
        } else if outside && let Some(eq) = assignment(body) {
            out.key_lines.push(KeyLine {
                keys: dotted_keys(&body[..eq], line_start + indent),
                header: out.headers.len().checked_sub(1),
            });
            scan.read(&body[eq + 1..]);
        } else {
            scan.read(body);
        }
        line_start += line.len();
    }
    out
}

/// Where the `=` of a `key = value` line is, when the line starts with a key.
fn assignment(line: &str) -> Option<usize> {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '=') => return (i > 0).then_some(i),
            (None, c) if !(c.is_ascii_alphanumeric() || "_-. \t".contains(c)) => return None,
            _ => {}
        }
    }
    None
}

/// Every table header of `text` (see [`layout`]).
#[must_use]
pub fn headers(text: &str) -> Vec<Header> {
    layout(text).headers
}

/// The keys of a dotted key (`states.flee`), each with its span from `base`; quoted keys
/// lose their quotes.
fn dotted_keys(text: &str, base: usize) -> Vec<(String, Range<usize>)> {
    let mut out = Vec::new();
    let mut at = 0;
    for part in text.split('.') {
        let lead = part.len() - part.trim_start().len();
        let key = part.trim();
        let start = base + at + lead;
        let (name, span) = match key.strip_prefix('"').and_then(|k| k.strip_suffix('"')) {
            Some(inner) => (inner.to_owned(), start + 1..start + 1 + inner.len()),
            None => (key.to_owned(), start..start + key.len()),
        };
        out.push((name, span));
        at += part.len() + 1;
    }
    out
}

/// A key's span without its quotes (`"cruise"` → `cruise`).
fn unquoted(text: &str, span: Range<usize>) -> Range<usize> {
    match text.get(span.clone()) {
        Some(raw) if raw.len() >= 2 && (raw.starts_with('"') || raw.starts_with('\'')) => {
            span.start + 1..span.end - 1
        }
        _ => span,
    }
}

/// The span of a string value's content, where the text holds it as written (no escapes
/// to shift offsets).
#[must_use]
pub fn string_content(text: &str, node: Node<'_>) -> Option<(String, Range<usize>)> {
    let value = node.value()?;
    let content = value.as_str()?;
    let span = node.span()?;
    let raw = text.get(span.clone())?;
    for delim in ["\"\"\"", "'''", "\"", "'"] {
        if raw.starts_with(delim) && raw.len() >= 2 * delim.len() {
            let mut start = span.start + delim.len();
            let end = span.end - delim.len();
            // A multi-line string drops the newline right after its opening quotes.
            if delim.len() == 3 && text[start..end].starts_with('\n') {
                start += 1;
            }
            return (text.get(start..end) == Some(content))
                .then(|| (content.to_owned(), start..end));
        }
    }
    None
}

impl NameIndex {
    /// The index of a parsed species file.
    #[must_use]
    pub fn species(doc: &SourceDoc) -> Self {
        let text = doc.text();
        let layout = layout(text);
        let mut index = Self::default();
        for kind in DECLARED {
            index.declare(doc, &layout, kind);
        }
        let root = doc.root();
        index.extends = root
            .child(&Seg::Key("extends".into()))
            .and_then(|(_, n)| string_content(text, n));
        index.state_uses(doc);
        index.action_and_weight_uses(doc);
        index.guard_uses(doc);
        index
    }

    fn declare(&mut self, doc: &SourceDoc, layout: &Layout, kind: NameKind) {
        let Some(table) = kind.table() else { return };
        let Some((_, node)) = doc.root().child(&Seg::Key(table.into())) else {
            return;
        };
        let text = doc.text();
        let headers = &layout.headers;
        for (key, child) in node.entries() {
            let name = key.get().to_owned();
            let named = |keys: &[(String, Range<usize>)]| match keys {
                [(t, _), (n, span), ..] if t == table && *n == name => Some(span.clone()),
                _ => None,
            };
            // Where the name is a header's second key (`[states.flee]`, and below it
            // `[[states.flee.on_enter]]`), or a line's key under `[states]`.
            let mut own = None;
            let mut keys: Vec<Range<usize>> = Vec::new();
            for (i, h) in headers.iter().enumerate() {
                if let Some(span) = named(&h.keys) {
                    if h.keys.len() == 2 && !h.array {
                        own = Some((i, span.clone()));
                    }
                    keys.push(span);
                }
            }
            for line in &layout.key_lines {
                let above = line.header.map_or(&[][..], |h| headers[h].keys.as_slice());
                let full: Vec<(String, Range<usize>)> =
                    above.iter().chain(&line.keys).cloned().collect();
                if above.len() < 2
                    && let Some(span) = named(&full)
                {
                    keys.push(span);
                }
            }
            if keys.is_empty() {
                keys.extend(key.span().map(|s| unquoted(text, s)));
            }
            keys.sort_by_key(|k| k.start);
            keys.dedup();
            // The declaration: the name's own `[table.NAME]` header where it has one.
            if let Some((_, span)) = &own
                && let Some(at) = keys.iter().position(|k| k == span)
            {
                let primary = keys.remove(at);
                keys.insert(0, primary);
            }
            let Some(first) = keys.first().cloned() else {
                continue;
            };
            let region = match own
                .as_ref()
                .map(|(i, _)| *i)
                .filter(|_| child.value().is_none())
            {
                Some(i) => {
                    let start = headers[i].line_start;
                    let end = headers[i + 1..]
                        .iter()
                        .find(|h| named(&h.keys).is_none())
                        .map_or(text.len(), |h| h.line_start);
                    start..end.max(first.end)
                }
                None => first.start..child.span().map_or(first.end, |s| s.end.max(first.end)),
            };
            self.defs.push(Def {
                kind,
                name,
                keys,
                region,
            });
        }
    }

    fn add_string_use(&mut self, doc: &SourceDoc, node: Node<'_>, kind: NameKind) {
        if let Some((name, span)) = string_content(doc.text(), node)
            && !(kind == NameKind::State && name == shoal_schema::species::ANY_STATE)
        {
            self.uses.push(Use { kind, name, span });
        }
    }

    fn state_uses(&mut self, doc: &SourceDoc) {
        let root = doc.root();
        if let Some((_, n)) = root.child(&Seg::Key("initial_state".into())) {
            self.add_string_use(doc, n, NameKind::State);
        }
        if let Some((_, states)) = root.child(&Seg::Key("states".into())) {
            for (_, state) in states.entries() {
                for key in ["parent", "initial"] {
                    if let Some((_, n)) = state.child(&Seg::Key(key.into())) {
                        self.add_string_use(doc, n, NameKind::State);
                    }
                }
            }
        }
        for transition in transitions(doc) {
            for key in ["from", "to"] {
                if let Some((_, n)) = transition.child(&Seg::Key(key.into())) {
                    self.add_string_use(doc, n, NameKind::State);
                }
            }
            if let Some((_, n)) = transition.child(&Seg::Key("on".into())) {
                self.add_string_use(doc, n, NameKind::Event);
            }
        }
        // A `source` behaviour's event.
        if let Some((_, behaviours)) = root.child(&Seg::Key("behaviours".into())) {
            for (_, behaviour) in behaviours.entries() {
                let kind = behaviour.child(&Seg::Key("kind".into()));
                if kind.and_then(|(_, k)| k.value()).and_then(|v| v.as_str()) == Some("source")
                    && let Some((_, n)) = behaviour.child(&Seg::Key("event".into()))
                {
                    self.add_string_use(doc, n, NameKind::Event);
                }
            }
        }
    }

    fn action_and_weight_uses(&mut self, doc: &SourceDoc) {
        let mut action_lists = Vec::new();
        if let Some((_, states)) = doc.root().child(&Seg::Key("states".into())) {
            for (_, state) in states.entries() {
                if let Some((_, weights)) = state.child(&Seg::Key("behaviours".into())) {
                    for (key, _) in weights.entries() {
                        if let Some(span) = key.span().map(|s| unquoted(doc.text(), s)) {
                            self.uses.push(Use {
                                kind: NameKind::Behaviour,
                                name: key.get().to_owned(),
                                span,
                            });
                        }
                    }
                }
                for list in ["on_enter", "on_exit"] {
                    if let Some((_, n)) = state.child(&Seg::Key(list.into())) {
                        action_lists.push(n);
                    }
                }
            }
        }
        for transition in transitions(doc) {
            if let Some((_, n)) = transition.child(&Seg::Key("actions".into())) {
                action_lists.push(n);
            }
        }
        for action in action_lists.into_iter().flat_map(Node::elements) {
            for (verb, kind) in [
                ("set", NameKind::Motivation),
                ("add", NameKind::Motivation),
                ("restart", NameKind::State),
                ("emit", NameKind::Event),
            ] {
                if let Some((_, n)) = action.child(&Seg::Key(verb.into())) {
                    self.add_string_use(doc, n, kind);
                }
            }
        }
    }

    /// Names inside guard expressions: transitions' `when`, named guards, and level
    /// motivations' `rate`.
    fn guard_uses(&mut self, doc: &SourceDoc) {
        let mut guards = Vec::new();
        for transition in transitions(doc) {
            if let Some((_, n)) = transition.child(&Seg::Key("when".into())) {
                guards.push(n);
            }
        }
        let root = doc.root();
        if let Some((_, named)) = root.child(&Seg::Key("guards".into())) {
            guards.extend(named.entries().into_iter().map(|(_, n)| n));
        }
        if let Some((_, motivations)) = root.child(&Seg::Key("motivations".into())) {
            for (_, m) in motivations.entries() {
                if let Some((_, n)) = m.child(&Seg::Key("rate".into())) {
                    guards.push(n);
                }
            }
        }
        for node in guards {
            let Some((text, span)) = string_content(doc.text(), node) else {
                continue;
            };
            if let Ok(expr) = parse(&text) {
                self.expr_uses(&expr, span.start);
            }
        }
    }

    fn expr_uses(&mut self, expr: &Expr, base: usize) {
        match &expr.kind {
            ExprKind::Name(name) if !shoal_schema::expr::is_reserved(name) => {
                let kind = if self.declared(NameKind::Guard, name) {
                    NameKind::Guard
                } else {
                    // Motivations are the default reading (a parent may declare them).
                    NameKind::Motivation
                };
                self.uses.push(Use {
                    kind,
                    name: name.clone(),
                    span: base + expr.span.start..base + expr.span.end,
                });
            }
            ExprKind::Call {
                function,
                tag,
                tag_span,
            } => {
                self.uses.push(Use {
                    kind: match shoal_schema::expr::Function::named(function)
                        .map(shoal_schema::expr::Function::argument)
                    {
                        Some(shoal_schema::expr::Argument::State) => NameKind::State,
                        Some(shoal_schema::expr::Argument::Event) => NameKind::Event,
                        _ => NameKind::Tag,
                    },
                    name: tag.clone(),
                    span: base + tag_span.start..base + tag_span.end,
                });
            }
            ExprKind::Neg(inner) | ExprKind::Not(inner) => self.expr_uses(inner, base),
            ExprKind::Binary(_, a, b) => {
                self.expr_uses(a, base);
                self.expr_uses(b, base);
            }
            ExprKind::Name(_) | ExprKind::Number(_) => {}
        }
    }

    /// Whether this file declares `name` as a `kind`.
    #[must_use]
    pub fn declared(&self, kind: NameKind, name: &str) -> bool {
        self.def(kind, name).is_some()
    }

    /// The declaration of `name` as a `kind` in this file.
    #[must_use]
    pub fn def(&self, kind: NameKind, name: &str) -> Option<&Def> {
        self.defs.iter().find(|d| d.kind == kind && d.name == name)
    }

    /// The names of `kind` this file declares, in order.
    pub fn names(&self, kind: NameKind) -> impl Iterator<Item = &str> {
        self.defs
            .iter()
            .filter(move |d| d.kind == kind)
            .map(|d| d.name.as_str())
    }

    /// The name written at `offset`, as a declaration's key or a use.
    #[must_use]
    pub fn at(&self, offset: usize) -> Option<(NameKind, &str, Range<usize>)> {
        let inside = |s: &Range<usize>| s.start <= offset && offset <= s.end;
        self.uses
            .iter()
            .find(|u| inside(&u.span))
            .map(|u| (u.kind, u.name.as_str(), u.span.clone()))
            .or_else(|| {
                self.defs.iter().find_map(|d| {
                    d.keys
                        .iter()
                        .find(|k| inside(k))
                        .map(|k| (d.kind, d.name.as_str(), k.clone()))
                })
            })
    }

    /// Every span where `name` is written as a `kind`: its declaration's keys (with
    /// `declaration`) and its uses, in file order.
    #[must_use]
    pub fn occurrences(&self, kind: NameKind, name: &str, declaration: bool) -> Vec<Range<usize>> {
        let mut out: Vec<Range<usize>> = self
            .uses
            .iter()
            .filter(|u| u.kind == kind && u.name == name)
            .map(|u| u.span.clone())
            .collect();
        if declaration && let Some(def) = self.def(kind, name) {
            out.extend(def.keys.iter().cloned());
        }
        out.sort_by_key(|s| s.start);
        out.dedup();
        out
    }
}

/// The `[[transitions]]` entries.
fn transitions(doc: &SourceDoc) -> Vec<Node<'_>> {
    doc.root()
        .child(&Seg::Key("transitions".into()))
        .map(|(_, n)| n.elements())
        .unwrap_or_default()
}

/// The key path of a header, indices of arrays of tables as their last entry so far.
#[must_use]
pub fn header_path(header: &Header) -> KeyPath {
    let mut path = KeyPath(
        header
            .keys
            .iter()
            .map(|(k, _)| Seg::Key(k.clone()))
            .collect(),
    );
    if header.array {
        path.0.push(Seg::Index(0));
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUPPY: &str = r#"name = "guppy"
initial_state = "calm"

[motivations.fear]
model = "proximity"

[guards]
scared = "fear > 0.5"

[behaviours.cruise]
kind = "wander"

[states.calm]
behaviours = { cruise = 1.0 }

[states.flee]
behaviours = { cruise = 0.2 }

[[states.flee.on_enter]]
restart = "flee"

[[transitions]]
from = "calm"
to = "flee"
when = "scared and time_in(calm) > 2"
"#;

    fn index() -> NameIndex {
        NameIndex::species(&SourceDoc::parse(GUPPY).expect("parses"))
    }

    fn spans_text(spans: &[Range<usize>]) -> Vec<&str> {
        spans.iter().map(|s| &GUPPY[s.clone()]).collect()
    }

    #[test]
    fn every_use_of_a_state_is_found_with_its_exact_span() {
        let index = index();
        let flee = index.occurrences(NameKind::State, "flee", true);
        assert_eq!(spans_text(&flee), ["flee"; 4], "{flee:?}");
        let calm = index.occurrences(NameKind::State, "calm", true);
        // initial_state, the header, `from` and `time_in(calm)`.
        assert_eq!(calm.len(), 4, "{calm:?}");
        let scared = index.occurrences(NameKind::Guard, "scared", true);
        assert_eq!(scared.len(), 2);
        let fear = index.occurrences(NameKind::Motivation, "fear", true);
        assert_eq!(fear.len(), 2);
        let cruise = index.occurrences(NameKind::Behaviour, "cruise", true);
        assert_eq!(cruise.len(), 3);
    }

    #[test]
    fn headers_inside_strings_are_not_headers_and_every_key_is_found_once() {
        let text = "initial_state = \"calm\"\n\
            [states.calm]\n\
            description = \"\"\"\n\
            [states.calm] is where a fish starts\n\
            \"\"\"\n\
            [behaviours.\"cruise\"]\n\
            kind = \"wander\"\n\
            [states]\n\
            rest.behaviours = { cruise = 1.0 }\n\
            rest.parent = \"calm\"\n";
        let index = NameIndex::species(&SourceDoc::parse(text).expect("parses"));
        let calm = index.occurrences(NameKind::State, "calm", true);
        assert_eq!(calm.len(), 3, "initial_state, the header, parent: {calm:?}");
        let cruise = index.occurrences(NameKind::Behaviour, "cruise", true);
        assert!(
            cruise.iter().all(|s| &text[s.clone()] == "cruise"),
            "{cruise:?}"
        );
        assert_eq!(
            cruise.len(),
            2,
            "the quoted header and the weight: {cruise:?}"
        );
        let rest = index
            .def(NameKind::State, "rest")
            .expect("declared by dotted keys");
        assert_eq!(rest.keys.len(), 2, "both `rest.` lines");
    }

    #[test]
    fn a_states_own_header_is_its_declaration_even_after_a_sub_table() {
        let text =
            "[[states.panic.on_enter]]\nrestart = \"panic\"\n\n[states.panic]\nbehaviours = {}\n";
        let index = NameIndex::species(&SourceDoc::parse(text).expect("parses"));
        let panic = index.def(NameKind::State, "panic").expect("declared");
        let line = text[..panic.keys[0].start].matches('\n').count();
        assert_eq!(line, 3, "the [states.panic] line");
    }

    #[test]
    fn a_header_states_region_runs_to_the_next_unrelated_header() {
        let index = index();
        let flee = index.def(NameKind::State, "flee").expect("declared");
        let region = &GUPPY[flee.region.clone()];
        assert!(region.starts_with("[states.flee]"), "{region}");
        assert!(region.contains("restart"), "{region}");
        assert!(!region.contains("[[transitions]]"), "{region}");
    }
}
