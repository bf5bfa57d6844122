//! The toolbar: Save, Undo, Redo, the file's name and validity, the status line and the
//! view's split.

use egui::{Color32, RichText};

use crate::command::Command;
use crate::document::SpeciesDoc;
use crate::split::Split;

/// Draws the toolbar's row for `doc`; `split` is the view's, changed in place.
pub fn show(ui: &mut egui::Ui, doc: &SpeciesDoc, split: &mut Split, status: &str) -> Vec<Command> {
    let mut asked = Vec::new();
    ui.horizontal(|ui| {
        // The modifiers held at the press, not at the frame's end.
        let save_key = ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::S));
        if ui
            .button("Save")
            .on_hover_text("write the species file (ctrl+S)")
            .clicked()
            || save_key
        {
            asked.push(Command::Save);
        }
        if ui
            .add_enabled(doc.can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            asked.push(Command::Undo);
        }
        if ui
            .add_enabled(doc.can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            asked.push(Command::Redo);
        }
        ui.separator();
        file_state(ui, doc);
        // The split at the right end, where messages on the left never move it.
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            for choice in Split::ALL.into_iter().rev() {
                ui.selectable_value(split, choice, choice.label())
                    .on_hover_text("how the graph and the preview share the window");
            }
            ui.label("View");
            if !status.is_empty() {
                ui.separator();
                ui.add(egui::Label::new(status).truncate())
                    .on_hover_text(status);
            }
        });
    });
    asked
}

/// The file's name, whether it is saved, and whether it is valid.
fn file_state(ui: &mut egui::Ui, doc: &SpeciesDoc) {
    let name = doc
        .path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = if doc.is_dirty() {
        format!("{name} (unsaved)")
    } else {
        name
    };
    ui.label(RichText::new(name).monospace());
    let errors = doc.report.error_count();
    if errors > 0 {
        ui.label(
            RichText::new(format!(
                "{errors} error(s): the preview keeps the last valid version"
            ))
            .color(Color32::LIGHT_RED),
        );
    } else {
        ui.label(RichText::new("valid").color(Color32::LIGHT_GREEN));
    }
}
