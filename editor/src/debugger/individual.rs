//! The selected fish as an individual: each of its species' distributions and the value
//! this fish drew from it.

use egui::RichText;

use crate::preview::Preview;

/// The selected fish's own values of its species' varying keys, beside what each is
/// drawn from; nothing for a species whose fish are all alike.
pub fn show(ui: &mut egui::Ui, preview: &Preview) {
    let Some(fish) = preview.selected else {
        return;
    };
    let world = &preview.world;
    let species = &world.plan(world.fish.species(fish)).species;
    if species.variation.is_empty() {
        return;
    }
    egui::CollapsingHeader::new(format!("Individual: fish {fish} of {}", species.name()))
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("individual").striped(true).show(ui, |ui| {
                ui.label(RichText::new("key").strong());
                ui.label(RichText::new("drawn from").strong());
                ui.label(RichText::new("this fish").strong());
                ui.end_row();
                for (varying, (_, value)) in species.variation.iter().zip(world.drawn(fish)) {
                    ui.monospace(varying.key.to_string());
                    ui.monospace(varying.distribution.to_toml());
                    ui.monospace(format!("{value:.4}"));
                    ui.end_row();
                }
            });
        });
}
