//! An open file: its text as the editor has it, and what was last read from it.

use std::path::PathBuf;

use lsp_types::Uri;
use shoal_schema::source::{KeyPath, SourceDoc};
use shoal_schema::{FileKind, detect_kind};

use crate::names::{NameIndex, NameKind};
use crate::navigate::{Disk, Parent, extends_chain};
use crate::position::{Encoding, LineIndex};

/// One open species or scene file.
#[derive(Debug)]
pub struct Document {
    /// The editor's name for it.
    pub uri: Uri,
    /// Its path on disk (files that `extends` or `species` name are relative to it).
    pub path: PathBuf,
    /// The text as the editor has it, saved or not.
    pub text: String,
    /// Species or scene.
    pub kind: FileKind,
    /// Line starts of `text`.
    pub lines: LineIndex,
    /// The most of a text that could be read: this one, whole or with its broken lines
    /// blanked, or failing that the last one that could.
    readable: Option<SourceDoc>,
    /// Whether `readable` is this text exactly.
    exact: bool,
    /// The names of this text, with spans in it (empty when it cannot be read).
    pub names: NameIndex,
    /// The names of the last text that could be read, for completing.
    last_names: NameIndex,
    /// The files it `extends`, read from disk, nearest first.
    parents: Vec<Parent>,
}

impl Document {
    /// A document for `text`.
    #[must_use]
    pub fn new(uri: Uri, path: PathBuf, text: String, encoding: Encoding) -> Self {
        let mut document = Self {
            uri,
            path,
            lines: LineIndex::new("", encoding),
            text: String::new(),
            kind: FileKind::Species,
            readable: None,
            exact: false,
            names: NameIndex::default(),
            last_names: NameIndex::default(),
            parents: Vec::new(),
        };
        document.set_text(text, encoding);
        document
    }

    /// Replaces the text. When it does not parse (a half-written line), the lines with
    /// syntax errors are blanked and the rest is read, so names and tables are still
    /// known; failing that, the last version that could be read is kept. The parents
    /// are read again only when `extends` changes (or on [`Document::reload_parents`]).
    pub fn set_text(&mut self, text: String, encoding: Encoding) {
        self.lines = LineIndex::new(&text, encoding);
        let whole = SourceDoc::parse(&text).ok();
        self.exact = whole.is_some();
        let readable = whole.or_else(|| without_broken_lines(&text));
        // Spans are only ever those of the current text: stale ones would point at the
        // wrong bytes (a rename would corrupt the file).
        self.names = NameIndex::default();
        if let Some(doc) = readable {
            self.kind = detect_kind(doc.text());
            if self.kind == FileKind::Species {
                self.names = NameIndex::species(&doc);
                let extends_changed = self.names.extends.as_ref().map(|(e, _)| e)
                    != self.last_names.extends.as_ref().map(|(e, _)| e);
                self.last_names = self.names.clone();
                if extends_changed {
                    self.reload_parents();
                }
            } else {
                self.last_names = NameIndex::default();
                self.parents.clear();
            }
            self.readable = Some(doc);
        }
        self.text = text;
    }

    /// Reads the files it `extends` again (one was saved).
    pub fn reload_parents(&mut self) {
        self.parents = extends_chain(&self.path, &self.last_names, &Disk);
    }

    /// The names of `kind` to offer: this file's and its parents', each once.
    pub fn known_names(&self, kind: NameKind) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for index in self.known() {
            for name in index.names(kind) {
                if !out.contains(&name) {
                    out.push(name);
                }
            }
        }
        out
    }

    /// The names to offer when completing: those of the last text that could be read,
    /// then those of each file it `extends`, nearest first.
    pub fn known(&self) -> impl Iterator<Item = &NameIndex> {
        std::iter::once(&self.last_names).chain(self.parents.iter().map(|p| &p.names))
    }

    /// The raw text of the value at `path`, from this file or, where it does not write
    /// it, from the nearest file it `extends` that does.
    #[must_use]
    pub fn value_in_chain(&self, path: &KeyPath) -> Option<String> {
        let own = self.best_doc().and_then(|doc| {
            let node = doc.locate(path);
            node.value
                .filter(|_| node.exact)
                .and_then(|s| doc.text().get(s))
                .map(str::to_owned)
        });
        own.or_else(|| {
            self.parents.iter().find_map(|p| {
                let doc = SourceDoc::parse(&p.file.text).ok()?;
                let node = doc.locate(path);
                node.value
                    .filter(|_| node.exact)
                    .and_then(|s| doc.text().get(s))
                    .map(str::to_owned)
            })
        })
    }

    /// The text parsed, when it parses as it is.
    #[must_use]
    pub fn doc(&self) -> Option<&SourceDoc> {
        self.readable.as_ref().filter(|_| self.exact)
    }

    /// The parsed text, or the most of it that could be read.
    #[must_use]
    pub fn best_doc(&self) -> Option<&SourceDoc> {
        self.readable.as_ref()
    }

    /// The range of a byte span.
    #[must_use]
    pub fn range(&self, span: &std::ops::Range<usize>) -> lsp_types::Range {
        self.lines.range(&self.text, span)
    }

    /// The byte offset of a position.
    #[must_use]
    pub fn offset(&self, position: lsp_types::Position) -> usize {
        self.lines.offset(&self.text, position)
    }
}

/// Most lines a half-written file may have blanked to read the rest.
const MAX_BLANKED: usize = 8;

/// `text` with each line holding a syntax error replaced by spaces (so every offset
/// still points where it did), parsed, when that makes it parse.
fn without_broken_lines(text: &str) -> Option<SourceDoc> {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..MAX_BLANKED {
        let current = String::from_utf8(bytes.clone()).ok()?;
        let error = match SourceDoc::parse(&current) {
            Ok(doc) => return Some(doc),
            Err(e) => e,
        };
        let at = error.span()?.start.min(current.len());
        let start = current[..at].rfind('\n').map_or(0, |i| i + 1);
        let end = current[at..].find('\n').map_or(current.len(), |i| at + i);
        if bytes[start..end].iter().all(|b| *b == b' ') {
            return None;
        }
        for b in &mut bytes[start..end] {
            // Keep multi-byte characters' bytes valid: spaces replace whole lines.
            *b = b' ';
        }
    }
    None
}
