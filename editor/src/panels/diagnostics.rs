//! The diagnostics list: the current file's findings, each a link to its field.

use egui::{Color32, RichText};
use shoal_schema::{FileReport, Severity};

use crate::command::Command;
use crate::text::drawable;

/// Lists the findings of `report`; a click on one asks to go to its key.
pub fn show(ui: &mut egui::Ui, report: &FileReport) -> Option<Command> {
    if report.diagnostics.is_empty() {
        return None;
    }
    ui.label(RichText::new("Diagnostics").strong());
    let mut go = None;
    for d in &report.diagnostics {
        let at = report
            .start_of(d)
            .map(|lc| format!("{}:{}", lc.line, lc.column))
            .unwrap_or_default();
        let colour = if d.severity == Severity::Error {
            Color32::LIGHT_RED
        } else {
            Color32::YELLOW
        };
        let entry = ui.add(
            egui::Label::new(
                RichText::new(format!("{at} {}: {}", d.key, drawable(&d.message)))
                    .color(colour)
                    .small(),
            )
            .sense(egui::Sense::click()),
        );
        if entry.on_hover_text("click to go to it").clicked() {
            go = Some(Command::GoTo(d.key.clone()));
        }
    }
    go
}
