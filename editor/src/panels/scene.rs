//! The scene's populations, each count editable: written to the scene file (its format
//! kept) when the user lets go of the number, and the preview restarts. Populations of a
//! species made while the scene could not be written wait here, unsaved.

use egui::{Color32, RichText};
use shoal_schema::Scene;

use crate::command::Command;

/// A population the scene file does not have yet: the species file was written, the
/// scene could not be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PendingPopulation {
    /// The species file, as the scene writes it (relative to the scene's folder).
    pub species: String,
    /// How many fish.
    pub count: u32,
}

/// A count being typed or dragged, not yet written, kept between frames.
#[derive(Debug, Default)]
pub struct ScenePanel {
    /// `(population, count)`.
    typing: Option<(usize, u32)>,
}

impl ScenePanel {
    /// Draws the populations of `scene`, then those `pending`.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        scene: &Scene,
        pending: &[PendingPopulation],
    ) -> Option<Command> {
        let file = scene
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let title = if pending.is_empty() {
            format!("Scene: {file}")
        } else {
            format!("Scene: {file} (unsaved)")
        };
        let mut asked = None;
        egui::CollapsingHeader::new(title)
            .id_salt("scene")
            // Work waiting to be written stays in sight.
            .open((!pending.is_empty()).then_some(true))
            .show(ui, |ui| {
                for (i, (p, s)) in scene.file.population.iter().zip(&scene.species).enumerate() {
                    if let Some(c) = self.count_row(ui, i, s.name(), p.count) {
                        asked = Some(c);
                    }
                }
                if !pending.is_empty() && Self::pending_rows(ui, pending) {
                    asked = Some(Command::SaveScene);
                }
                ui.label(
                    RichText::new(
                        "written to the scene file when you let go; the preview restarts",
                    )
                    .weak()
                    .small(),
                );
            });
        asked
    }

    /// One population's count; a command once the user lets go of a changed one.
    fn count_row(
        &mut self,
        ui: &mut egui::Ui,
        index: usize,
        species: &str,
        count: u32,
    ) -> Option<Command> {
        ui.horizontal(|ui| {
            let mut value = match self.typing {
                Some((typed, v)) if typed == index => v,
                _ => count,
            };
            let name = ui.label(species);
            let r = ui
                .add(
                    egui::DragValue::new(&mut value)
                        .range(0..=10_000_000)
                        .suffix(" fish"),
                )
                .labelled_by(name.id)
                .on_hover_text("fish of this species at the start of the scene");
            if r.changed() {
                self.typing = Some((index, value));
            }
            let let_go = r.drag_stopped()
                || r.lost_focus()
                || (r.changed() && !r.dragged() && !r.has_focus());
            match self.typing {
                Some((typed, v)) if let_go && typed == index => {
                    self.typing = None;
                    (v != count).then_some(Command::SetPopulation { index, count: v })
                }
                _ => None,
            }
        })
        .inner
    }

    /// The populations waiting to be written, and a button that writes them; whether it
    /// was clicked.
    fn pending_rows(ui: &mut egui::Ui, pending: &[PendingPopulation]) -> bool {
        for p in pending {
            ui.label(
                RichText::new(format!(
                    "{}: {} fish, not yet in the scene file",
                    p.species, p.count
                ))
                .color(Color32::YELLOW),
            );
        }
        ui.button("Save scene")
            .on_hover_text("write these populations into the scene file")
            .clicked()
    }
}
