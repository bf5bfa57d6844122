//! The prompt shown when the window is closed with unsaved edits.

/// What the user chose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CloseChoice {
    /// Save every unsaved file, then close.
    SaveAll,
    /// Close without saving.
    Discard,
    /// Go on editing.
    Cancel,
}

/// Asks what to do with the edits to `unsaved` (file names).
pub fn show(ctx: &egui::Context, unsaved: &[String]) -> Option<CloseChoice> {
    egui::Modal::new(egui::Id::new("unsaved on close"))
        .show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!(
                "These files have edits that are not saved: {}",
                unsaved.join(", ")
            ));
            ui.horizontal(|ui| {
                let mut choice = None;
                for (text, c) in [
                    ("Save all and close", CloseChoice::SaveAll),
                    ("Discard and close", CloseChoice::Discard),
                    ("Cancel", CloseChoice::Cancel),
                ] {
                    if ui.button(text).clicked() {
                        choice = Some(c);
                    }
                }
                choice
            })
            .inner
        })
        .inner
}
