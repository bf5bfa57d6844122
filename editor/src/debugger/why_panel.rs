//! Why (not): the selected fish's outgoing transitions at the step shown, each guard
//! evaluated part by part on what the fish read then.

use egui::{Color32, RichText};

use shoal_runtime::world::why;

use crate::preview::Preview;

/// Why (not): the selected fish's outgoing transitions at the step shown, each guard
/// evaluated part by part on what the fish read then.
pub fn show(ui: &mut egui::Ui, preview: &Preview) {
    let world = &preview.world;
    let Some(probe) = world
        .probed()
        .filter(|p| Some(p.fish as usize) == preview.selected)
    else {
        ui.label(RichText::new("why (not): step once to see the selected fish's guards").weak());
        return;
    };
    let species = world.fish.species(probe.fish as usize);
    let state = &world.plan(species).species.machine.states[usize::from(probe.state)].name;
    egui::CollapsingHeader::new(format!("Why (not), at step {} in `{state}`", probe.step))
        .default_open(true)
        .show(ui, |ui| {
            for exit in why::exits(world, probe) {
                let head = RichText::new(exit.headline()).strong();
                ui.label(if exit.fired {
                    head.color(Color32::LIGHT_GREEN)
                } else {
                    head
                });
                for line in exit.lines() {
                    // Full-size monospace: small text turns `>` into `=`.
                    ui.label(RichText::new(format!("    {line}")).monospace());
                }
            }
        });
}
