//! The editor's app: the open documents, the preview, and the wiring between them and
//! the panels. Panels draw and hand back [`Command`]s; the app carries them out.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};

use notify::Watcher as _;
use shoal_schema::validate::species::is_snake;

use crate::breakpoints::{self, Breakpoint};
use crate::command::Command;
use crate::debugger::breakpoints_panel::BreakpointsPanel;
use crate::debugger::{history, individual, plot, why_panel};
use crate::document::{SpeciesDoc, write_atomic};
use crate::edit::Edit;
use crate::graph::{GraphInfo, GraphView};
use crate::panels::close_prompt::{self, CloseChoice};
use crate::panels::scene::{PendingPopulation, ScenePanel};
use crate::panels::species_list::SpeciesList;
use crate::panels::{conflict, diagnostics, forms, graph_panel, preview_panel, recovery, toolbar};
use crate::preview::Preview;
use crate::scene_file;
use crate::split::Split;
use crate::text::{drawable, fit_text_fields};

/// Why the editor could not open.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] shoal_schema::LoadError),
    /// The species folder cannot be read.
    #[error("could not read the species folder `{}`", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// How many fish of a species created in the editor the scene gets.
const NEW_POPULATION: u32 = 20;

/// The whole editor.
pub struct EditorApp {
    species_dir: PathBuf,
    /// Every species file of the folder.
    pub docs: Vec<SpeciesDoc>,
    /// The document being edited.
    pub current: usize,
    /// The graph of the current document.
    pub graph: GraphView,
    /// The live preview.
    pub preview: Preview,
    species_list: SpeciesList,
    scene_panel: ScenePanel,
    breakpoints_panel: BreakpointsPanel,
    add: forms::AddForm,
    /// The new name typed for the selected state.
    rename: String,
    /// Populations of species made while the scene file could not be written.
    pub scene_pending: Vec<PendingPopulation>,
    /// The window was asked to close with unsaved edits: the prompt is up.
    pub closing: bool,
    /// The user chose to close without saving.
    discard: bool,
    /// How the window is shared between the graph and the preview.
    pub split: Split,
    /// The split and window width the panels were last sized for.
    split_applied: Option<(Split, f32)>,
    /// The last thing that happened, for the status bar.
    pub status: String,
    /// The recovery journal's last failure, said once in the status line.
    journal_failure: Option<String>,
    /// A key to mark in the species form at the next frame.
    pending_reveal: Option<String>,
    changes: Option<(
        notify::RecommendedWatcher,
        Receiver<notify::Result<notify::Event>>,
    )>,
}

impl std::fmt::Debug for EditorApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EditorApp")
            .field("species_dir", &self.species_dir)
            .field("current", &self.current)
            .finish_non_exhaustive()
    }
}

/// Watches the species folder for changes by other programs.
fn watch(
    folder: &Path,
) -> Option<(
    notify::RecommendedWatcher,
    Receiver<notify::Result<notify::Event>>,
)> {
    let (tx, rx) = channel();
    let mut watcher = notify::recommended_watcher(move |e| {
        let _ = tx.send(e);
    })
    .ok()?;
    watcher
        .watch(folder, notify::RecursiveMode::NonRecursive)
        .ok()?;
    Some((watcher, rx))
}

impl EditorApp {
    /// Opens the editor on a scene; every species file in the scene's species folder is
    /// listed (the folder of the scene's first species).
    ///
    /// # Errors
    /// The scene is invalid or the folder unreadable.
    pub fn open(scene_path: &Path) -> Result<Self, OpenError> {
        let scene = shoal_schema::load_scene(scene_path)?;
        let species_dir = scene
            .species
            .first()
            .and_then(|s| s.path.parent())
            .map_or_else(|| PathBuf::from("species"), Path::to_owned);
        let paths =
            scene_file::species_files(&species_dir).map_err(|source| OpenError::Folder {
                path: species_dir.clone(),
                source,
            })?;
        let docs: Vec<SpeciesDoc> = paths
            .iter()
            .filter_map(|p| SpeciesDoc::open(p).ok())
            .collect();
        // Kept from the last session, and off until turned on: the preview plays at once,
        // and a breakpoint nobody set in this session would pause it at its first step.
        let mut kept: Vec<Breakpoint> = paths.iter().flat_map(|p| breakpoints::load(p)).collect();
        let were_on = kept.iter().filter(|b| b.enabled).count();
        for b in &mut kept {
            b.enabled = false;
        }
        let changes = watch(&species_dir);
        let mut app = Self {
            species_dir,
            docs,
            current: 0,
            graph: GraphView::default(),
            preview: Preview::new(scene),
            species_list: SpeciesList::default(),
            scene_panel: ScenePanel::default(),
            breakpoints_panel: BreakpointsPanel::default(),
            add: forms::AddForm::default(),
            rename: String::new(),
            scene_pending: Vec::new(),
            closing: false,
            discard: false,
            split: Split::default(),
            split_applied: None,
            status: String::new(),
            journal_failure: None,
            pending_reveal: None,
            changes,
        };
        app.preview.breakpoints = kept;
        if were_on > 0 {
            app.status = format!(
                "{were_on} breakpoint(s) kept from the last session are off: turn them on in \
                 the debugger to pause at them"
            );
        }
        // A journal of unsaved edits is shown first: its species opens with the prompt.
        let first = app
            .docs
            .iter()
            .find(|d| d.recovery.is_some())
            .map(SpeciesDoc::stem)
            .or_else(|| app.preview.species.first().map(|s| s.name().to_owned()));
        if let Some(first) = first {
            app.select_species(&first);
        }
        Ok(app)
    }

    /// Makes the species file with this stem the current one, and selects one of its fish.
    pub fn select_species(&mut self, stem: &str) {
        if let Some(i) = self.docs.iter().position(|d| d.stem() == stem) {
            self.current = i;
            self.graph = GraphView::default();
            let fish = self
                .preview
                .species_index(&self.docs[i].species_name())
                .and_then(|s| self.preview.world.members(s).first().copied());
            self.preview.select(fish);
        }
    }

    /// The current document.
    #[must_use]
    pub fn doc(&self) -> &SpeciesDoc {
        &self.docs[self.current]
    }

    /// The states the current species' graph shows.
    #[must_use]
    pub fn graph_states(&self) -> Vec<String> {
        self.graph.state_names()
    }
}

mod frame;

impl EditorApp {
    /// Carries out what a panel asked for.
    pub fn run(&mut self, command: Command) {
        match command {
            Command::Edit(edit) => self.apply(&edit),
            Command::Save => self.save(),
            Command::Undo => self.undo(),
            Command::Redo => self.redo(),
            Command::SelectSpecies(stem) => self.select_species(&stem),
            Command::CreateSpecies { name, template } => self.create_species(&name, template),
            Command::SelectState(state) => self.graph.selected_state = Some(state),
            Command::SetPopulation { index, count } => {
                self.status = match self.set_population(index, count) {
                    Ok(path) => {
                        format!("{} has {count} fish in population {index}", path.display())
                    }
                    Err(e) => e,
                };
            }
            Command::SaveScene => self.save_scene(),
            Command::GoTo(key) => self.go_to(&key),
            Command::AutoLayout(aspect) => {
                self.graph.auto_layout(&mut self.docs[self.current], aspect);
            }
            Command::Resolve { index, side } => {
                self.docs[self.current].resolve(index, side);
                self.push_to_preview();
                self.say_if_settled();
            }
            Command::ResolveAll(side) => {
                self.docs[self.current].resolve_all(side);
                self.push_to_preview();
                self.say_if_settled();
            }
            Command::Recover => {
                self.docs[self.current].recover();
                self.status = format!(
                    "recovered the unsaved edits of {}",
                    self.doc().path.display()
                );
                self.push_to_preview();
            }
            Command::DiscardRecovery => self.docs[self.current].discard_recovery(),
            Command::Say(line) => self.status = line,
        }
    }

    /// Once the last clash is settled, the status line says so (a "could not save" of
    /// the clash is no longer true).
    fn say_if_settled(&mut self) {
        if self.doc().conflict.is_none() {
            self.status = format!(
                "settled the clash with the file on disk: {} is ready to save",
                self.doc().path.display()
            );
        }
    }

    /// Applies an edit to the current document and pushes the result into the preview.
    pub fn apply(&mut self, edit: &Edit) {
        let named = match edit {
            Edit::AddState(name) | Edit::RenameState { to: name, .. } => Some(name),
            _ => None,
        };
        if let Some(name) = named.filter(|n| !is_snake(n)) {
            self.status = format!(
                "a state name is snake_case (lowercase letters, digits and `_`), not `{name}`"
            );
            return;
        }
        // A deletion is said, so that a stray right-click on a wire is not silent.
        let said = match edit {
            Edit::RemoveTransition(i) => self.docs[self.current]
                .shown()
                .and_then(|d| crate::machine::read_machine(d).1.get(*i).cloned())
                .map(|(from, e)| {
                    format!(
                        "removed the transition {from} -> {} (Undo brings it back)",
                        e.to
                    )
                }),
            // What a paste will rename, keep and leave out, said before it is made.
            Edit::Paste { fragment } => self.docs[self.current].shown().map(|d| {
                let mut probe = d.clone();
                crate::clip::paste(&mut probe, fragment)
                    .map_or_else(|e| e.to_string(), |p| p.summary())
            }),
            _ => None,
        };
        let doc = &mut self.docs[self.current];
        match doc.apply(edit) {
            Ok(()) => {
                if let Edit::RenameState { from, to } = edit {
                    // The node stays where it was, under its new name.
                    if let Some(at) = doc.layout.remove(from) {
                        doc.layout.insert(to.clone(), at);
                    }
                    if self.graph.selected_state.as_deref() == Some(from.as_str()) {
                        self.graph.selected_state = Some(to.clone());
                    }
                }
                self.status = said.unwrap_or_default();
                self.push_to_preview();
            }
            Err(e) => self.status = format!("could not apply: {e}"),
        }
    }

    /// A state that no longer exists (undone, removed, reloaded) is not shown.
    fn forget_missing_state(&mut self) {
        let Some(doc) = self.docs[self.current].shown() else {
            return;
        };
        let gone = self
            .graph
            .selected_state
            .as_deref()
            .is_some_and(|s| doc.get("states").and_then(|t| t.get(s)).is_none());
        if gone {
            self.graph.selected_state = None;
        }
    }

    fn push_to_preview(&mut self) {
        self.forget_missing_state();
        if let Some(species) = self.docs[self.current].species.clone()
            && self.preview.update_species(&species)
        {
            // Said: the fish were not asked for, and the scene file does not get them.
            self.status = format!(
                "`{}` is not in the scene: the preview swims {} of it to show the edit \
                 (not saved to the scene; add it there to keep them)",
                species.name(),
                crate::preview::UNLISTED_FISH
            );
        }
    }

    /// Undo in the current document (its text and its nodes' places).
    pub fn undo(&mut self) {
        if self.docs[self.current].undo() {
            self.push_to_preview();
        }
    }

    /// Redo in the current document.
    pub fn redo(&mut self) {
        if self.docs[self.current].redo() {
            self.push_to_preview();
        }
    }

    /// Saves the current document (an invalid one too, flagged in the status).
    pub fn save(&mut self) {
        let doc = &mut self.docs[self.current];
        let errors = doc.report.error_count();
        self.status = match doc.save() {
            Ok(()) if errors > 0 => format!(
                "saved {} with {errors} error(s): it will not load until fixed",
                doc.path.display()
            ),
            Ok(()) => format!("saved {}", doc.path.display()),
            Err(e) => format!("could not save {}: {e}", doc.path.display()),
        };
    }

    /// Creates a species from a template: its file with a new name, written to the
    /// folder, and a population of it in the scene. When the scene cannot be written,
    /// the population waits in the scene panel, unsaved, until it can.
    pub fn create_species(&mut self, name: &str, template: usize) {
        let name = name.trim();
        if !is_snake(name) {
            self.status = "a species name is snake_case: lowercase letters, digits and `_`".into();
            return;
        }
        let path = self.species_dir.join(format!("{name}.toml"));
        if path.exists() {
            self.status = format!("{} already exists", path.display());
            return;
        }
        let Some(source) = self.docs.get(template) else {
            return;
        };
        let text = match scene_file::species_from(source.text(), name) {
            Ok(text) => text,
            Err(e) => {
                self.status = e;
                return;
            }
        };
        if let Err(e) = write_atomic(&path, &text) {
            self.status = format!("could not write {}: {e}", path.display());
            return;
        }
        let new = match SpeciesDoc::open(&path) {
            Ok(new) => new,
            Err(e) => {
                self.status = format!("could not open {}: {e}", path.display());
                return;
            }
        };
        self.docs.push(new);
        self.current = self.docs.len() - 1;
        self.graph = GraphView::default();
        let folder = self.preview.scene.path.parent().unwrap_or(Path::new("."));
        self.scene_pending.push(PendingPopulation {
            species: scene_file::relative(folder, &path),
            count: NEW_POPULATION,
        });
        self.save_scene();
        let status = if self.scene_pending.is_empty() {
            format!(
                "created {} and added {NEW_POPULATION} of it to the scene",
                path.display()
            )
        } else {
            format!(
                "created {}; the scene keeps its new population unsaved: {}",
                path.display(),
                self.status
            )
        };
        self.push_to_preview();
        // Its fish are the ones shown: the graph stays on it.
        self.select_species(name);
        self.status = status;
    }

    /// Writes the pending populations into the scene file and runs the scene again with
    /// them; they stay pending when it cannot be written.
    pub fn save_scene(&mut self) {
        if self.scene_pending.is_empty() {
            return;
        }
        let added: Vec<(String, u32)> = self
            .scene_pending
            .iter()
            .map(|p| (p.species.clone(), p.count))
            .collect();
        let path = self.preview.scene.path.clone();
        match scene_file::add_populations(&path, &added) {
            Ok(scene) => {
                self.scene_pending.clear();
                self.status = format!("saved {}", path.display());
                self.restart_with(scene);
            }
            Err(e) => self.status = e,
        }
    }

    /// Sets the count of the scene's population `index`, in the scene file.
    ///
    /// # Errors
    /// The scene file cannot be read, edited or written, or does not load with it.
    pub fn set_population(&mut self, index: usize, count: u32) -> Result<PathBuf, String> {
        let path = self.preview.scene.path.clone();
        let scene = scene_file::set_count(&path, index, count)?;
        self.restart_with(scene);
        Ok(path)
    }

    /// Runs the preview again from the start on `scene`.
    fn restart_with(&mut self, scene: shoal_schema::Scene) {
        self.preview.scene = scene;
        self.preview.species.clone_from(&self.preview.scene.species);
        self.preview.reset();
    }

    /// Opens the form that holds the value at `key`: a state's for `states.NAME…`, the
    /// source state's for `transitions[i]…`; other keys are marked in the species form.
    fn go_to(&mut self, key: &str) {
        let state = if let Some(rest) = key.strip_prefix("states.") {
            rest.split('.').next().map(str::to_owned)
        } else if let Some(i) = key
            .strip_prefix("transitions[")
            .and_then(|r| r.split(']').next())
            .and_then(|n| n.parse::<usize>().ok())
        {
            self.doc()
                .shown()
                .and_then(|d| d.get("transitions"))
                .and_then(toml_edit::Item::as_array_of_tables)
                .and_then(|list| list.get(i))
                .and_then(|t| t.get("from"))
                .and_then(toml_edit::Item::as_str)
                .filter(|f| *f != "any")
                .map(str::to_owned)
        } else {
            None
        };
        if let Some(s) = state {
            self.graph.selected_state = Some(s);
        } else {
            self.pending_reveal = Some(key.to_owned());
            self.status = format!("`{key}` is marked in the species form on the left");
        }
    }
}

impl EditorApp {
    /// The files with unsaved edits (the scene, while it has pending populations).
    #[must_use]
    pub fn unsaved(&self) -> Vec<String> {
        let name = |p: &Path| {
            p.file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        };
        let mut files: Vec<String> = self
            .docs
            .iter()
            .filter(|d| d.is_dirty())
            .map(|d| name(&d.path))
            .collect();
        if !self.scene_pending.is_empty() {
            files.push(name(&self.preview.scene.path));
        }
        files
    }

    /// Closing the window with unsaved edits asks first: save them all, discard them, or
    /// cancel and go on editing.
    fn close_prompt(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if ctx.input(|i| i.viewport().close_requested()) && !self.discard {
            if self.unsaved().is_empty() {
                return;
            }
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.closing = true;
        }
        if !self.closing {
            return;
        }
        match close_prompt::show(&ctx, &self.unsaved()) {
            Some(CloseChoice::SaveAll) => {
                for i in 0..self.docs.len() {
                    if self.docs[i].is_dirty() {
                        self.current = i;
                        self.save();
                    }
                }
                self.save_scene();
                if self.unsaved().is_empty() {
                    self.discard = true;
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                self.closing = false;
            }
            Some(CloseChoice::Discard) => {
                // Thrown away on purpose: nothing to recover next time.
                for doc in &mut self.docs {
                    doc.forget_journal();
                }
                self.discard = true;
                self.closing = false;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            Some(CloseChoice::Cancel) => self.closing = false,
            None => {}
        }
    }

    /// Statistics of fish per state for tests and tools.
    #[must_use]
    pub fn state_counts(&self) -> HashMap<String, usize> {
        self.graph_info().counts
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame(ui, frame.wgpu_render_state());
    }
}
