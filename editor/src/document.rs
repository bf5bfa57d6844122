//! One open species file: its text (the source of truth), validation, undo history, node
//! layout, and saving that is atomic and never loses an unsaved or external change.

use std::path::{Path, PathBuf};

use shoal_schema::{FileReport, Species};
use toml_edit::DocumentMut;

use crate::command::Side;
use crate::edit::{Edit, EditError};
use crate::journal::{self, Journal};
use crate::layout::Layout;
use crate::merge::{self, Conflict, Merged};

/// An open species file.
#[derive(Debug)]
pub struct SpeciesDoc {
    /// The file.
    pub path: PathBuf,
    /// The editable document, or `None` while the text is not valid TOML.
    doc: Option<DocumentMut>,
    /// The current text.
    text: String,
    /// The text as last read from or written to disk.
    saved: String,
    /// Diagnostics of the current text.
    pub report: FileReport,
    /// The species, when the text is valid.
    pub species: Option<Species>,
    /// Node positions.
    pub layout: Layout,
    /// Whether a node moved since the last save.
    layout_moved: bool,
    /// A drag of nodes is going on: its moves are one undo step.
    dragging: bool,
    /// Counts the times the layout was replaced from outside the graph (an auto-layout,
    /// an undo): the graph then places its nodes again.
    layout_revision: u64,
    undo: Vec<(Snapshot, Option<String>)>,
    redo: Vec<Snapshot>,
    /// A change on disk that clashes with unsaved edits, until the user settles it.
    pub conflict: Option<Conflict>,
    /// A recovery journal found on opening, until recovered or discarded.
    pub recovery: Option<journal::Found>,
    /// What the journal last written holds.
    journaled: Option<Journal>,
    /// When the journal was last written.
    journaled_at: Option<std::time::Instant>,
    /// For a species that `extends` another: what it inherits merged with what it writes,
    /// as shown (edits still go to this file's own text).
    view: Option<Inherited>,
}

/// What a variant shows: the merged document and, per merged transition written in
/// this file, its index here (the inherited ones follow them).
#[derive(Debug)]
struct Inherited {
    merged: DocumentMut,
    own_transitions: Vec<usize>,
    parent: String,
}

/// What undo goes back to: the text, the nodes' places and whether they were moved.
#[derive(Debug, Clone)]
struct Snapshot {
    text: String,
    layout: Layout,
    layout_moved: bool,
}

/// How often, at most, unsaved edits are journaled.
const JOURNAL_EVERY: std::time::Duration = std::time::Duration::from_secs(1);

/// The undo target of node moves.
const LAYOUT: &str = "layout";

fn layout_path(path: &Path) -> PathBuf {
    path.with_extension("layout.json")
}

impl SpeciesDoc {
    /// Opens a species file (a broken one opens too, showing its errors).
    ///
    /// # Errors
    /// The file cannot be read.
    pub fn open(path: &Path) -> std::io::Result<Self> {
        let text = std::fs::read_to_string(path)?;
        let layout = std::fs::read_to_string(layout_path(path))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        let mut doc = Self {
            path: path.to_owned(),
            doc: None,
            text: String::new(),
            saved: text.clone(),
            report: FileReport::new(path, "".into()),
            species: None,
            layout,
            layout_moved: false,
            dragging: false,
            layout_revision: 0,
            undo: Vec::new(),
            redo: Vec::new(),
            conflict: None,
            recovery: journal::find(path, &text),
            journaled: None,
            journaled_at: None,
            view: None,
        };
        doc.set_text(text);
        Ok(doc)
    }

    /// The species' name as the preview knows it: the `name` of its last valid version,
    /// else the file's stem (a file whose name differs from its species' is found too).
    #[must_use]
    pub fn species_name(&self) -> String {
        self.species
            .as_ref()
            .map_or_else(|| self.stem(), |s| s.name().to_owned())
    }

    /// The species' machine name from the file name.
    #[must_use]
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("species")
            .to_owned()
    }

    /// The parsed document, while the text is valid TOML.
    #[must_use]
    pub fn document(&self) -> Option<&DocumentMut> {
        self.doc.as_ref()
    }

    /// The current text.
    #[must_use]
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether there are unsaved edits.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.text != self.saved || self.layout_moved
    }

    /// Nodes were moved from where `before` had them: an undo step (merged with the
    /// last while `dragging` goes on), and the layout is part of what is saved.
    pub fn layout_moved(&mut self, before: Layout, dragging: bool) {
        let same_drag = self.dragging
            && self
                .undo
                .last()
                .is_some_and(|(_, t)| t.as_deref() == Some(LAYOUT));
        if !same_drag {
            let mut snapshot = self.snapshot();
            snapshot.layout = before;
            self.undo.push((snapshot, Some(LAYOUT.to_owned())));
            self.redo.clear();
        }
        self.dragging = dragging;
        self.layout_moved = true;
    }

    /// Puts every node at a new place (an auto-layout): one undo step.
    pub fn set_layout(&mut self, layout: Layout) {
        self.undo.push((self.snapshot(), None));
        self.redo.clear();
        self.layout = layout;
        self.layout_moved = true;
        self.layout_revision += 1;
    }

    /// Changes each time the layout is replaced from outside the graph.
    #[must_use]
    pub fn layout_revision(&self) -> u64 {
        self.layout_revision
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            text: self.text.clone(),
            layout: self.layout.clone(),
            layout_moved: self.layout_moved,
        }
    }

    fn restore(&mut self, snapshot: Snapshot) {
        if self.layout != snapshot.layout {
            self.layout_revision += 1;
        }
        self.layout = snapshot.layout;
        self.layout_moved = snapshot.layout_moved;
        self.set_text(snapshot.text);
    }

    fn set_text(&mut self, text: String) {
        self.doc = text.parse().ok();
        let (report, species) = shoal_schema::parse_species(&self.path, &text);
        self.report = report;
        self.species = species;
        self.view = shoal_schema::merged_view(&self.path, &text)
            .ok()
            .flatten()
            .and_then(|(merged, origins)| {
                let parent = self
                    .doc
                    .as_ref()
                    .and_then(|d| d.get("extends"))
                    .and_then(toml_edit::Item::as_str)
                    .unwrap_or_default()
                    .to_owned();
                Some(Inherited {
                    merged: toml::to_string(&merged).ok()?.parse().ok()?,
                    own_transitions: origins.child,
                    parent,
                })
            });
        self.text = text;
    }

    /// What the editor shows: for a variant, its parent's keys with its own over them;
    /// otherwise the file itself. `None` while the text is not valid TOML.
    #[must_use]
    pub fn shown(&self) -> Option<&DocumentMut> {
        self.view.as_ref().map(|v| &v.merged).or(self.doc.as_ref())
    }

    /// The file a variant `extends`, as written, when it is one.
    #[must_use]
    pub fn parent(&self) -> Option<&str> {
        self.view.as_ref().map(|v| v.parent.as_str())
    }

    /// Whether the value at `path` is inherited: shown, but not written in this file.
    #[must_use]
    pub fn is_inherited(&self, path: &[&str]) -> bool {
        let (Some(view), Some(own)) = (&self.view, &self.doc) else {
            return false;
        };
        let find = |d: &DocumentMut| {
            path.iter()
                .try_fold(d.as_item(), |item, p| item.get(p))
                .is_some()
        };
        find(&view.merged) && !find(own)
    }

    /// Whether the shown transition `index` is inherited (not written in this file).
    #[must_use]
    pub fn transition_inherited(&self, index: usize) -> bool {
        self.view
            .as_ref()
            .is_some_and(|v| index >= v.own_transitions.len())
    }

    /// An edit made on what is shown, as it applies to this file: a shown transition's
    /// index becomes its index here; removing an inherited weight writes a weight of 0,
    /// which removes it. Changing an inherited transition is refused.
    fn own_edit(&self, edit: &Edit) -> Result<Edit, EditError> {
        let Some(view) = &self.view else {
            return Ok(edit.clone());
        };
        let own = |index: usize| {
            view.own_transitions.get(index).copied().ok_or_else(|| {
                EditError(format!(
                    "this transition is inherited from `{}`: add one here, with `remove = true` on a copy of it to drop the inherited one",
                    view.parent
                ))
            })
        };
        Ok(match edit {
            Edit::SetGuard { index, when } => Edit::SetGuard {
                index: own(*index)?,
                when: when.clone(),
            },
            Edit::SetPriority { index, priority } => Edit::SetPriority {
                index: own(*index)?,
                priority: *priority,
            },
            Edit::RemoveTransition(index) => Edit::RemoveTransition(own(*index)?),
            Edit::RemoveWeight { state, behaviour }
                if self.is_inherited(&["states", state, "behaviours", behaviour]) =>
            {
                Edit::SetWeight {
                    state: state.clone(),
                    behaviour: behaviour.clone(),
                    weight: 0.0,
                }
            }
            other => other.clone(),
        })
    }

    /// Applies an edit; it becomes one undo step (typing in one field merges).
    ///
    /// # Errors
    /// The edit does not fit the file, or the file is not valid TOML right now.
    pub fn apply(&mut self, edit: &Edit) -> Result<(), EditError> {
        let edit = &self.own_edit(edit)?;
        let Some(doc) = self.doc.as_mut() else {
            return Err(EditError("fix the TOML syntax error first".into()));
        };
        let mut draft = doc.clone();
        edit.apply(&mut draft)?;
        let target = edit.target();
        let merge = target.is_some() && self.undo.last().is_some_and(|(_, t)| *t == target);
        if !merge {
            self.undo.push((self.snapshot(), target));
        }
        self.redo.clear();
        self.set_text(draft.to_string());
        Ok(())
    }

    /// Undoes the last edit; `false` if there is none.
    pub fn undo(&mut self) -> bool {
        let Some((snapshot, _)) = self.undo.pop() else {
            return false;
        };
        self.redo.push(self.snapshot());
        self.restore(snapshot);
        true
    }

    /// Redoes the last undone edit; `false` if there is none.
    pub fn redo(&mut self) -> bool {
        let Some(snapshot) = self.redo.pop() else {
            return false;
        };
        self.undo.push((self.snapshot(), None));
        self.restore(snapshot);
        true
    }

    /// Whether there is something to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is something to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Writes the text (and the layout) atomically: a temporary file, then a rename.
    /// The journal goes once the edits are on disk.
    ///
    /// # Errors
    /// The file could not be written, or a change on disk still clashes with the edits
    /// (saving then would overwrite it).
    pub fn save(&mut self) -> std::io::Result<()> {
        if let Some(c) = &self.conflict {
            return Err(std::io::Error::other(format!(
                "the file changed on disk and {} change(s) clash with yours: choose in each clash first",
                c.open()
            )));
        }
        write_atomic(&self.path, &self.text)?;
        // Only the states the file has (and `any`): a removed or renamed state's place
        // is not kept.
        if let Some(doc) = self.shown() {
            let (states, _) = crate::machine::read_machine(doc);
            self.layout
                .retain(|name, _| name == "any" || states.contains(name));
        }
        // The places the graph laid out by itself are not the user's: a layout file is
        // written once a node was moved, and kept in step after that.
        let layout_file = layout_path(&self.path);
        if !self.layout.is_empty() && (self.layout_moved || layout_file.exists()) {
            let json = serde_json::to_string_pretty(&self.layout).unwrap_or_default();
            write_atomic(&layout_file, &(json + "\n"))?;
        }
        self.saved.clone_from(&self.text);
        self.layout_moved = false;
        self.forget_journal();
        Ok(())
    }

    /// Looks at the file on disk: reloads it when we have no unsaved edits, and merges
    /// it with them when we do (what only the disk changed is taken; lines both changed
    /// become a conflict to settle). Returns whether anything changed.
    pub fn check_disk(&mut self) -> bool {
        let Ok(disk) = std::fs::read_to_string(&self.path) else {
            return false;
        };
        let seen = self.conflict.as_ref().is_some_and(|c| c.disk == disk);
        if disk == self.saved || seen {
            return false;
        }
        if !self.is_dirty() {
            self.replace_text(disk.clone());
            self.saved = disk;
            return true;
        }
        match merge::three_way(&self.saved, &self.text, &disk) {
            Merged::Clean(text) => {
                self.conflict = None;
                self.replace_text(text);
                self.saved = disk;
            }
            Merged::Clashes(conflict) => self.conflict = Some(conflict),
        }
        true
    }

    /// The text becomes `text`, as one undo step.
    fn replace_text(&mut self, text: String) {
        self.undo.push((self.snapshot(), None));
        self.redo.clear();
        self.set_text(text);
    }

    /// Takes the disk's version whole, edits and all (they stay undoable).
    pub fn take_disk(&mut self) {
        if let Some(c) = self.conflict.take() {
            self.replace_text(c.disk.clone());
            self.saved = c.disk;
        }
    }

    /// Settles clash `index` of the conflict with `side`; once every clash is settled,
    /// the merge becomes the text (unsaved, undoable).
    pub fn resolve(&mut self, index: usize, side: Side) {
        if let Some(c) = &mut self.conflict {
            c.choose(index, side);
        }
        self.finish_merge();
    }

    /// Settles every clash of the conflict with `side`.
    pub fn resolve_all(&mut self, side: Side) {
        if let Some(c) = &mut self.conflict {
            c.choose_all(side);
        }
        self.finish_merge();
    }

    fn finish_merge(&mut self) {
        let Some(text) = self.conflict.as_ref().and_then(Conflict::resolved) else {
            return;
        };
        if let Some(c) = self.conflict.take() {
            self.replace_text(text);
            self.saved = c.disk;
        }
    }

    /// Writes the journal when there are unsaved edits it does not hold yet, at most
    /// once a second; removes it when there are none. Returns whether a write is still
    /// due (the caller looks again a little later).
    ///
    /// # Errors
    /// The journal could not be written.
    pub fn journal(&mut self) -> std::io::Result<bool> {
        if !self.is_dirty() {
            if self.journaled.is_some() {
                self.forget_journal();
            }
            return Ok(false);
        }
        // Called every frame: nothing is copied until there is something to write.
        let held = self
            .journaled
            .as_ref()
            .is_some_and(|j| j.text == self.text && j.layout == self.layout);
        if held {
            return Ok(false);
        }
        if self
            .journaled_at
            .is_some_and(|t| t.elapsed() < JOURNAL_EVERY)
        {
            return Ok(true);
        }
        let now = Journal {
            text: self.text.clone(),
            layout: self.layout.clone(),
        };
        // A failed write is tried again after the same wait, not every frame.
        self.journaled_at = Some(std::time::Instant::now());
        journal::write(&self.path, &now)?;
        self.journaled = Some(now);
        Ok(false)
    }

    /// Removes the journal: the edits were saved or thrown away.
    pub fn forget_journal(&mut self) {
        journal::remove(&self.path);
        self.journaled = None;
    }

    /// Takes the journal found on opening: its text and places become the unsaved
    /// edits (nothing is written to the file until the user saves).
    pub fn recover(&mut self) {
        if let Some(found) = self.recovery.take() {
            self.undo.push((self.snapshot(), None));
            self.redo.clear();
            // Only a journal whose places differ moved a node.
            self.layout_moved |= found.journal.layout != self.layout;
            self.layout = found.journal.layout;
            self.layout_revision += 1;
            self.set_text(found.journal.text);
        }
    }

    /// Throws the journal found on opening away; the file stays as it is.
    pub fn discard_recovery(&mut self) {
        if self.recovery.take().is_some() {
            journal::remove(&self.path);
        }
    }
}

/// Writes through a temporary file in the same folder, flushed to disk and renamed into
/// place, so a crash never leaves a half-written species file.
///
/// # Errors
/// The write, the flush or the rename failed.
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    shoal_schema::write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A copy of the shipped tetra in a fresh temporary folder (removed when dropped).
    fn temp_copy() -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("neon_tetra.toml");
        let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/neon_tetra.toml");
        let text = std::fs::read_to_string(shipped).expect("shipped tetra");
        // Drop the model line: the copy lives outside the project's assets.
        let text: String = text
            .lines()
            .filter(|l| !l.starts_with("model ="))
            .flat_map(|l| {
                [
                    l, "
",
                ]
            })
            .collect();
        std::fs::write(&path, text).expect("write");
        (dir, path)
    }

    #[test]
    fn saving_writes_no_layout_file_until_a_node_is_moved() {
        let (_dir, path) = temp_copy();
        let mut doc = SpeciesDoc::open(&path).expect("opens");
        // What the graph does when it lays the states out by itself.
        doc.layout.insert("school".into(), [120.0, 40.0]);
        doc.save().expect("saves");
        assert!(
            !layout_path(&path).exists(),
            "no layout file without a move"
        );
        let before = doc.layout.clone();
        doc.layout.insert("school".into(), [300.0, 40.0]);
        doc.layout_moved(before, false);
        doc.save().expect("saves");
        assert!(layout_path(&path).exists(), "a moved node is saved");
    }

    #[test]
    fn undo_restores_the_text_exactly_and_typing_merges() {
        let (_dir, path) = temp_copy();
        let mut doc = SpeciesDoc::open(&path).expect("opens");
        let original = doc.text().to_owned();
        for w in [0.5, 0.55, 0.6] {
            doc.apply(&Edit::SetWeight {
                state: "school".into(),
                behaviour: "cruise".into(),
                weight: w,
            })
            .expect("applies");
        }
        doc.apply(&Edit::AddState("rest".into())).expect("applies");
        assert!(
            doc.undo() && doc.undo(),
            "two steps: the add and the merged slider drag"
        );
        assert_eq!(doc.text(), original);
        assert!(!doc.undo());
        assert!(doc.redo());
        assert!(doc.text().contains("cruise = 0.6"));
    }

    #[test]
    fn an_external_change_reloads_or_becomes_a_conflict() {
        let (_dir, path) = temp_copy();
        let mut doc = SpeciesDoc::open(&path).expect("opens");
        let edited = doc.text().replace("max_speed = 4.2", "max_speed = 4.4");
        std::fs::write(&path, &edited).expect("external write");
        assert!(doc.check_disk());
        assert_eq!(doc.text(), edited, "no unsaved edits: reloaded");
        doc.apply(&Edit::SetNumber {
            key: "body.mass".into(),
            number: 2.0,
        })
        .expect("edit");
        std::fs::write(
            &path,
            doc.text()
                .replace("mass = 2.0", "mass = 3.0")
                .replace("mass = 2", "mass = 3"),
        )
        .expect("write");
        assert!(doc.check_disk());
        assert!(
            doc.conflict.is_some(),
            "unsaved edits are never silently replaced"
        );
        assert!(doc.text().contains("mass = 2"));
        assert!(doc.save().is_err(), "a clash is never saved over");
        doc.resolve_all(Side::Mine);
        doc.save().expect("save");
        assert!(
            std::fs::read_to_string(&path)
                .expect("read")
                .contains("mass = 2")
        );
    }

    #[test]
    fn a_disk_change_to_another_key_merges_into_unsaved_edits() {
        let (_dir, path) = temp_copy();
        let mut doc = SpeciesDoc::open(&path).expect("opens");
        let original = doc.text().to_owned();
        doc.apply(&Edit::SetNumber {
            key: "body.max_speed".into(),
            number: 4.4,
        })
        .expect("edit");
        std::fs::write(
            &path,
            original.replace("cruise_speed = ", "cruise_speed = 1"),
        )
        .expect("write");
        assert!(doc.check_disk());
        assert!(doc.conflict.is_none(), "lines apart: no clash");
        doc.save().expect("save");
        let saved = std::fs::read_to_string(&path).expect("read");
        assert!(saved.contains("max_speed = 4.4"), "mine kept:\n{saved}");
        assert!(
            saved.contains("cruise_speed = 1"),
            "the disk's kept:\n{saved}"
        );
    }

    #[test]
    fn undo_and_redo_put_moved_nodes_back() {
        let (_dir, path) = temp_copy();
        let mut doc = SpeciesDoc::open(&path).expect("opens");
        doc.layout.insert("school".into(), [0.0, 0.0]);
        let start = doc.layout.clone();
        // A drag over three frames is one step.
        for x in [10.0, 20.0, 30.0] {
            let before = doc.layout.clone();
            doc.layout.insert("school".into(), [x, 0.0]);
            doc.layout_moved(before, x < 30.0);
        }
        let moved = doc.layout.clone();
        let mut laid = moved.clone();
        laid.insert("school".into(), [500.0, 500.0]);
        doc.set_layout(laid.clone());
        assert!(doc.undo());
        assert_eq!(doc.layout, moved, "undo takes the auto-layout back");
        assert!(doc.undo());
        assert_eq!(doc.layout, start, "and the whole drag");
        assert!(doc.redo() && doc.redo());
        assert_eq!(doc.layout, laid);
    }
}
