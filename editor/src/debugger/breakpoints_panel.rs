//! The breakpoints panel: the current species' breakpoints, each switchable and
//! removable, and a row to add one. They are kept beside the species file.

use egui::RichText;
use shoal_schema::Machine;

use crate::breakpoints::{self, Breakpoint, Trigger};
use crate::document::SpeciesDoc;
use crate::preview::Preview;

/// The kinds of breakpoint, as the form lists them.
const KINDS: [&str; 4] = ["enters", "leaves", "fires", "condition"];

/// A breakpoint in words.
fn describe(trigger: &Trigger) -> String {
    match trigger {
        Trigger::Enter(s) => format!("enters `{s}`"),
        Trigger::Leave(s) => format!("leaves `{s}`"),
        Trigger::Fire(k) => format!("fires transitions[{k}]"),
        Trigger::When(c) => format!("when `{c}`"),
    }
}

/// The "add a breakpoint" row, kept between frames.
#[derive(Debug, Default)]
pub struct BreakpointsPanel {
    kind: usize,
    state: String,
    transition: usize,
    condition: String,
    selected_only: bool,
}

impl BreakpointsPanel {
    /// Draws the breakpoints of `doc`'s species; returns what went wrong keeping them.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        preview: &mut Preview,
        doc: &SpeciesDoc,
    ) -> Option<String> {
        let species = doc.stem();
        // While the file has errors, the breakpoints stay on the version the preview runs.
        let running = preview
            .species_index(&doc.species_name())
            .map(|i| preview.species[i].machine.clone());
        let machine = doc
            .species
            .as_ref()
            .map(|s| s.machine.clone())
            .or(running)?;
        let mut changed = false;
        egui::CollapsingHeader::new("Breakpoints").show(ui, |ui| {
            changed |= list(ui, &mut preview.breakpoints, &species);
            if let Some(b) = self.form(ui, &machine, &species) {
                preview.breakpoints.push(b);
                changed = true;
            }
        });
        if !changed {
            return None;
        }
        preview.breakpoints_changed();
        let mine: Vec<Breakpoint> = preview
            .breakpoints
            .iter()
            .filter(|b| b.species == species)
            .cloned()
            .collect();
        breakpoints::save(&doc.path, &mine)
            .err()
            .map(|e| format!("could not keep the breakpoints: {e}"))
    }

    /// The row that adds a breakpoint; the one added.
    fn form(&mut self, ui: &mut egui::Ui, machine: &Machine, species: &str) -> Option<Breakpoint> {
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt("break on")
                .selected_text(KINDS[self.kind])
                .show_ui(ui, |ui| {
                    for (k, name) in KINDS.iter().enumerate() {
                        ui.selectable_value(&mut self.kind, k, *name);
                    }
                });
            match self.kind {
                0 | 1 => {
                    egui::ComboBox::from_id_salt("break state")
                        .selected_text(self.state.clone())
                        .show_ui(ui, |ui| {
                            for s in &machine.states {
                                ui.selectable_value(&mut self.state, s.name.clone(), &s.name);
                            }
                        });
                }
                2 => {
                    ui.add(egui::DragValue::new(&mut self.transition).prefix("transitions["));
                }
                _ => {
                    let l = ui.label("when");
                    ui.text_edit_singleline(&mut self.condition)
                        .labelled_by(l.id);
                }
            }
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.selected_only, "selected fish only");
            ui.button("Add breakpoint").clicked().then(|| Breakpoint {
                species: species.to_owned(),
                trigger: match self.kind {
                    0 => Trigger::Enter(self.state.clone()),
                    1 => Trigger::Leave(self.state.clone()),
                    2 => Trigger::Fire(self.transition),
                    _ => Trigger::When(self.condition.clone()),
                },
                selected_only: self.selected_only,
                enabled: true,
            })
        })
        .inner
    }
}

/// The breakpoints of `species` in `all`, each with a switch and a remove button;
/// whether any changed.
fn list(ui: &mut egui::Ui, all: &mut Vec<Breakpoint>, species: &str) -> bool {
    let mut changed = false;
    let mut remove = None;
    for (i, b) in all
        .iter_mut()
        .enumerate()
        .filter(|(_, b)| b.species == species)
    {
        ui.horizontal(|ui| {
            changed |= ui.checkbox(&mut b.enabled, describe(&b.trigger)).changed();
            if b.selected_only {
                ui.label(RichText::new("(selected fish)").weak());
            }
            if ui.small_button("x").on_hover_text("remove").clicked() {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        all.remove(i);
        changed = true;
    }
    changed
}
