//! The species list: every species file of the folder, a row to create a species from a
//! template, and a row to add a state to the current one.

use egui::{Color32, RichText};

use crate::command::Command;
use crate::document::SpeciesDoc;
use crate::edit::Edit;

/// What is being typed in the list's forms, kept between frames.
#[derive(Debug, Default)]
pub struct SpeciesList {
    new_name: String,
    template: usize,
    new_state: String,
}

impl SpeciesList {
    /// Draws the list of `docs`, `current` highlighted, and its forms.
    pub fn show(ui: &mut egui::Ui, docs: &[SpeciesDoc], current: usize) -> Vec<Command> {
        let mut asked = Vec::new();
        ui.heading("Species");
        for (i, doc) in docs.iter().enumerate() {
            let stem = doc.stem();
            let text = if doc.report.has_errors() {
                RichText::new(format!("{stem} ⚠")).color(Color32::LIGHT_RED)
            } else {
                RichText::new(&stem)
            };
            ui.horizontal(|ui| {
                if ui.selectable_label(i == current, text).clicked() {
                    asked.push(Command::SelectSpecies(stem.clone()));
                }
                if doc.is_dirty() {
                    ui.label(RichText::new("unsaved").small().color(Color32::YELLOW))
                        .on_hover_text("this file has edits not yet saved");
                }
            });
        }
        asked
    }

    /// The "new species" form: a name and the species it starts as a copy of.
    pub fn new_species(&mut self, ui: &mut egui::Ui, docs: &[SpeciesDoc]) -> Option<Command> {
        let mut asked = None;
        egui::CollapsingHeader::new("New species")
            .default_open(true)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    let l = ui.label("Name");
                    ui.text_edit_singleline(&mut self.new_name)
                        .labelled_by(l.id);
                });
                let names: Vec<String> = docs.iter().map(SpeciesDoc::stem).collect();
                egui::ComboBox::from_label("Template")
                    .selected_text(names.get(self.template).cloned().unwrap_or_default())
                    .show_ui(ui, |ui| {
                        for (i, n) in names.iter().enumerate() {
                            ui.selectable_value(&mut self.template, i, n);
                        }
                    });
                if ui.button("Create species").clicked() {
                    asked = Some(Command::CreateSpecies {
                        name: self.new_name.clone(),
                        template: self.template,
                    });
                }
            });
        asked
    }

    /// The "new state" row.
    pub fn new_state(&mut self, ui: &mut egui::Ui) -> Vec<Command> {
        ui.horizontal(|ui| {
            let l = ui.label("New state");
            ui.text_edit_singleline(&mut self.new_state)
                .labelled_by(l.id);
        });
        let name = self.new_state.trim().to_owned();
        if ui.button("Add state").clicked() && !name.is_empty() {
            self.new_state.clear();
            return vec![
                Command::Edit(Edit::AddState(name.clone())),
                Command::SelectState(name),
            ];
        }
        Vec::new()
    }
}
