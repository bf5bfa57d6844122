//! The conflict panel: the file changed on disk in lines the unsaved edits changed too.
//! Each clash is shown side by side (yours, the disk's) to choose from; what only one
//! side changed is merged already.

use egui::{Color32, RichText};

use crate::command::{Command, Side};
use crate::merge::{Conflict, Part};

/// Draws the clashes of `conflict`.
pub fn show(ui: &mut egui::Ui, conflict: &Conflict) -> Vec<Command> {
    let mut asked = Vec::new();
    ui.horizontal_wrapped(|ui| {
        ui.label(
            RichText::new(format!(
                "This file changed on disk. {} change(s) clash with your unsaved edits; the rest is merged. Choose in each clash before saving.",
                conflict.open()
            ))
            .color(Color32::YELLOW),
        );
        if ui.button("Keep mine in every clash").clicked() {
            asked.push(Command::ResolveAll(Side::Mine));
        }
        if ui.button("Take the disk's in every clash").clicked() {
            asked.push(Command::ResolveAll(Side::Disk));
        }
    });
    let clashes = conflict.parts.iter().filter_map(|p| match p {
        Part::Clash { mine, disk, chosen } => Some((mine, disk, chosen)),
        Part::Agreed(_) => None,
    });
    for (index, (mine, disk, chosen)) in clashes.enumerate() {
        ui.columns(2, |cols| {
            for (col, side, text, title) in [
                (0, Side::Mine, mine, "yours"),
                (1, Side::Disk, disk, "on disk"),
            ] {
                let ui = &mut cols[col];
                let picked = *chosen == Some(side);
                if ui
                    .selectable_label(picked, format!("Use {title}"))
                    .clicked()
                {
                    asked.push(Command::Resolve { index, side });
                }
                ui.label(RichText::new(text.trim_end()).monospace());
            }
        });
        ui.separator();
    }
    asked
}
