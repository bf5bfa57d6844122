//! The recovery prompt: a journal of unsaved edits was found beside a species file (the
//! editor did not close the last time). It shows what differs and asks; nothing is
//! written to the file without the user's word.

use egui::RichText;

use crate::command::Command;
use crate::journal::Found;

/// Asks whether to recover `found`, the journal of `file` (its name) whose text on disk
/// is `on_disk`.
pub fn show(ctx: &egui::Context, file: &str, on_disk: &str, found: &Found) -> Option<Command> {
    let patch = diffy::create_patch(on_disk, &found.journal.text).to_string();
    egui::Modal::new(egui::Id::new("recover journal"))
        .show(ctx, |ui| {
            ui.heading("Recover unsaved edits?");
            let when = if found.newer {
                "written after the file was last saved"
            } else {
                "older than the file, which changed since"
            };
            ui.label(format!(
                "{file} has unsaved edits from a session that did not close ({when}). What they change:"
            ));
            egui::ScrollArea::vertical().max_height(320.0).show(ui, |ui| {
                ui.label(RichText::new(patch.trim_end()).monospace());
            });
            ui.horizontal(|ui| {
                if ui
                    .button("Recover")
                    .on_hover_text("open them as unsaved edits; the file changes when you save")
                    .clicked()
                {
                    return Some(Command::Recover);
                }
                ui.button("Discard")
                    .on_hover_text("throw the journal away; the file stays as it is")
                    .clicked()
                    .then_some(Command::DiscardRecovery)
            })
            .inner
        })
        .inner
}
