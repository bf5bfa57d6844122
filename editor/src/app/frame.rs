//! One frame of the editor: the panels laid out and drawn, their commands carried out,
//! the disk watched and the journals written.

use std::collections::HashMap;

use super::{Command, EditorApp, GraphInfo, SpeciesList, Split};
use super::{conflict, diagnostics, drawable, fit_text_fields, forms};
use super::{graph_panel, history, individual, plot, preview_panel, recovery, toolbar, why_panel};

impl EditorApp {
    /// Draws one frame of the editor into `ui`; `wgpu` is eframe's render state, when it
    /// runs on wgpu, so the preview shares its device.
    pub fn frame(&mut self, ui: &mut egui::Ui, wgpu: Option<&egui_wgpu::RenderState>) {
        self.close_prompt(ui);
        self.poll_disk();
        // Discarded on close: nothing is journaled in the frames before the window goes.
        if !self.discard {
            self.write_journals(ui.ctx());
        }
        if let Some(key) = self.pending_reveal.take() {
            forms::reveal(ui.ctx(), &key);
        }
        let dt = ui.input(|i| i.stable_dt).min(0.1);
        self.preview.advance(dt);
        if self.preview.playing {
            ui.ctx().request_repaint();
        }
        let mut asked = Vec::new();
        egui::Panel::top("toolbar").show(ui, |ui| {
            let doc = &self.docs[self.current];
            asked.extend(toolbar::show(ui, doc, &mut self.split, &self.status));
        });
        // A clash floats over the panels (under the toolbar): the panels stay where the
        // pointer left them.
        if let Some(c) = &self.docs[self.current].conflict {
            egui::Window::new("This file changed on disk")
                .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 36.0))
                .collapsible(false)
                .resizable(false)
                .default_width(ui.available_width() * 0.6)
                .show(ui.ctx(), |ui| asked.extend(conflict::show(ui, c)));
        }
        asked.extend(self.recovery_prompt(ui.ctx()));
        let width = ui.available_width();
        // A new split, or a resized window, sets the panels' widths from the window's;
        // in between they keep whatever the user dragged them to.
        let resize = self.split_applied != Some((self.split, width));
        self.split_applied = Some((self.split, width));
        let sized = |panel: egui::Panel, size: f32| {
            if resize {
                panel.exact_size(size)
            } else {
                panel.default_size(size)
            }
        };
        // Rows wrap or are cut to the panel (a long finding is truncated at its field),
        // and a panel grows no further than its range.
        sized(
            egui::Panel::left("species").size_range(160.0..=(width * 0.4).max(200.0)),
            Split::forms_width(width),
        )
        .resizable(true)
        .show(ui, |ui| asked.extend(self.left_panel(ui)));
        let (preview_width, range) = self.split.preview_width(width);
        sized(
            egui::Panel::right("preview").size_range(range),
            preview_width,
        )
        .resizable(true)
        .show(ui, |ui| {
            fit_text_fields(ui);
            egui::ScrollArea::vertical().show(ui, |ui| asked.extend(self.right_panel(ui, wgpu)));
        });
        self.follow_selection();
        egui::CentralPanel::default().show(ui, |ui| {
            let info = self.graph_info();
            asked.extend(graph_panel::show(
                ui,
                &mut self.graph,
                &mut self.docs[self.current],
                &info,
            ));
        });
        // Each key press with the modifiers held at that press (a quick Ctrl+Z tap may
        // release Ctrl before the frame ends).
        let (z, y) = ui.input_mut(|i| {
            (
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z),
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y),
            )
        });
        if z {
            asked.push(Command::Undo);
        } else if y {
            asked.push(Command::Redo);
        }
        for command in asked {
            self.run(command);
        }
    }

    /// The species list, the scene, the forms of the species, and its diagnostics kept in
    /// sight below them.
    fn left_panel(&mut self, ui: &mut egui::Ui) -> Vec<Command> {
        let mut asked = Vec::new();
        if !self.doc().report.diagnostics.is_empty() {
            egui::Panel::bottom("diagnostics")
                .resizable(true)
                .default_size(160.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .id_salt("diagnostics")
                        .show(ui, |ui| {
                            asked.extend(diagnostics::show(ui, &self.doc().report));
                        });
                });
        }
        fit_text_fields(ui);
        egui::ScrollArea::vertical().show(ui, |ui| {
            asked.extend(SpeciesList::show(ui, &self.docs, self.current));
            asked.extend(
                self.scene_panel
                    .show(ui, &self.preview.scene, &self.scene_pending),
            );
            asked.extend(self.species_list.new_species(ui, &self.docs));
            ui.separator();
            asked.extend(self.species_list.new_state(ui));
            ui.separator();
            let file = &self.docs[self.current];
            if let Some(doc) = file.shown() {
                let mut edits = Vec::new();
                forms::species_form(ui, doc, file, &mut self.add, &mut edits);
                asked.extend(edits.into_iter().map(Command::Edit));
            }
        });
        asked
    }

    /// The preview and its controls, the selected state's form, and the debugger.
    fn right_panel(
        &mut self,
        ui: &mut egui::Ui,
        wgpu: Option<&egui_wgpu::RenderState>,
    ) -> Vec<Command> {
        let shown = self.preview.species_index(&self.doc().species_name());
        preview_panel::show(ui, &mut self.preview, wgpu, shown);
        if self.preview.selected.is_some() {
            plot::show(ui, &self.preview);
        }
        ui.separator();
        let mut edits = Vec::new();
        if let Some(state) = self.graph.selected_state.clone()
            && let Some(doc) = self.docs[self.current].shown()
        {
            let errors = self.transition_errors();
            let file = &self.docs[self.current];
            forms::state_form(ui, doc, file, &state, &errors, &mut self.rename, &mut edits);
        } else {
            ui.label("click a state's title in the graph to edit its weights and transitions");
        }
        ui.separator();
        // The debugger: why the selected fish did what it did, its history, breakpoints.
        if self.preview.selected.is_some() {
            individual::show(ui, &self.preview);
            why_panel::show(ui, &self.preview);
            history::show(ui, &mut self.preview);
        }
        let doc = &self.docs[self.current];
        if let Some(e) = self.breakpoints_panel.show(ui, &mut self.preview, doc) {
            self.status = e;
        }
        edits.into_iter().map(Command::Edit).collect()
    }

    /// The recovery prompt of the current document, while it has a journal to offer.
    fn recovery_prompt(&self, ctx: &egui::Context) -> Option<Command> {
        let doc = self.doc();
        let found = doc.recovery.as_ref()?;
        let name = doc
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        recovery::show(ctx, &name, doc.text(), found)
    }

    /// Journals every document with unsaved edits (at most a second behind them).
    fn write_journals(&mut self, ctx: &egui::Context) {
        let mut due = false;
        for doc in &mut self.docs {
            match doc.journal() {
                Ok(later) => {
                    due |= later;
                    if !later && doc.is_dirty() {
                        self.journal_failure = None;
                    }
                }
                Err(e) => {
                    due = true;
                    let said = format!(
                        "could not keep a recovery journal of {}: {e}",
                        doc.path.display()
                    );
                    // Said once: a save's message on screen is not overwritten while the
                    // journal keeps failing.
                    if self.journal_failure.as_ref() != Some(&said) {
                        self.status.clone_from(&said);
                        self.journal_failure = Some(said);
                    }
                }
            }
        }
        if due {
            ctx.request_repaint_after(std::time::Duration::from_millis(300));
        }
    }

    /// Shows the graph of the selected fish's species when a fish of another is picked.
    fn follow_selection(&mut self) {
        let world = &self.preview.world;
        let Some(fish) = self.preview.selected.filter(|&f| f < world.fish_count()) else {
            return;
        };
        let name = world.plan(world.fish.species(fish)).species.name();
        let Some(doc) = self.docs.iter().position(|d| {
            d.species
                .as_ref()
                .map_or(d.stem() == name, |s| s.name() == name)
        }) else {
            return;
        };
        if doc != self.current {
            self.current = doc;
            self.graph = super::GraphView::default();
        }
    }

    /// Picks up files changed on disk (by another editor, git…): reloaded, or merged
    /// into unsaved edits.
    fn poll_disk(&mut self) {
        let Some((_, rx)) = &self.changes else {
            return;
        };
        let mut changed = false;
        while let Ok(event) = rx.try_recv() {
            changed |= event.is_ok();
        }
        if !changed {
            return;
        }
        for i in 0..self.docs.len() {
            if self.docs[i].check_disk() && i == self.current {
                self.status = match &self.docs[i].conflict {
                    None => format!(
                        "took in the change on disk to {}",
                        self.docs[i].path.display()
                    ),
                    Some(c) => format!("{} change(s) on disk clash with your edits", c.open()),
                };
                self.push_to_preview();
            }
        }
    }

    /// The first diagnostic of each `[[transitions]]` entry, by index.
    fn transition_errors(&self) -> HashMap<usize, String> {
        let mut out = HashMap::new();
        for d in &self.doc().report.diagnostics {
            let index = d
                .key
                .strip_prefix("transitions[")
                .and_then(|rest| rest.split(']').next())
                .and_then(|n| n.parse().ok());
            if let Some(i) = index {
                out.entry(i).or_insert_with(|| drawable(&d.message));
            }
        }
        out
    }

    /// What the graph shows of the preview (fish per state, the selected fish's state
    /// and last transition) and of the diagnostics.
    pub(super) fn graph_info(&self) -> GraphInfo {
        let doc = self.doc();
        let mut info = GraphInfo::default();
        let world = &self.preview.world;
        if let Some(s) = self.preview.species_index(&doc.species_name()) {
            // A fish is in its leaf and in each of the leaf's ancestors.
            let machine = &world.plan(s).species.machine;
            for i in world.members(s) {
                let mut at = Some(world.fish.state(i));
                while let Some(k) = at.and_then(|k| machine.states.get(k)) {
                    *info.counts.entry(k.name.clone()).or_default() += 1;
                    at = k.parent;
                }
            }
            if let Some(f) = self
                .preview
                .selected
                .filter(|&f| world.fish.species(f) == s && world.fish.alive(f))
            {
                info.active = Some(world.state_name(f).to_owned());
                info.flash = self
                    .preview
                    .last_transition
                    .filter(|(_, t)| world.time() - t < 0.6)
                    .map(|(k, _)| {
                        world
                            .plan(s)
                            .species
                            .machine
                            .transitions
                            .get(k)
                            .map_or(usize::MAX, |t| t.source_index)
                    });
            }
        }
        info.transition_errors = self.transition_errors();
        for d in &doc.report.diagnostics {
            let parts: Vec<&str> = d.key.split('.').collect();
            if parts.first() == Some(&"states") && parts.len() > 1 {
                info.state_errors
                    .entry(parts[1].to_owned())
                    .or_insert_with(|| drawable(&d.message));
            }
        }
        if let Some(d) = doc.shown() {
            info.initial_children = crate::machine::state_strings(d, "initial")
                .into_values()
                .collect();
            info.parents = crate::machine::state_strings(d, "parent")
                .into_values()
                .collect();
        }
        // The initial state as written, even while the file has an error elsewhere.
        info.initial = doc
            .shown()
            .and_then(|d| d.get("initial_state"))
            .and_then(toml_edit::Item::as_str)
            .map(str::to_owned)
            .or_else(|| doc.species.as_ref().map(|s| s.file.initial_state.clone()))
            .unwrap_or_default();
        info
    }
}
