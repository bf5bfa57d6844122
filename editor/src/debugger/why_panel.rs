//! Why (not): the selected fish's outgoing transitions at the step shown, each guard
//! evaluated part by part on what the fish read then.

use egui::{Color32, RichText};

use crate::preview::Preview;
use crate::why;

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
                let head = format!(
                    "{} [{}] p {}{}",
                    exit.label,
                    exit.source_index,
                    exit.priority,
                    exit.event
                        .as_ref()
                        .map(|(e, had)| format!(
                            ", on {e} ({})",
                            if *had { "received" } else { "not received" }
                        ))
                        .unwrap_or_default()
                );
                let verdict = if exit.fired {
                    RichText::new(format!("{head}: fired")).color(Color32::LIGHT_GREEN)
                } else {
                    RichText::new(format!("{head}: {}", why::truth(exit.value)))
                };
                ui.label(verdict.strong());
                for part in &exit.parts {
                    let detail = part
                        .detail
                        .as_ref()
                        .map(|d| format!(" -> {d}"))
                        .unwrap_or_default();
                    ui.label(
                        RichText::new(format!(
                            "    `{}`{detail} -> {}",
                            part.text,
                            if exit.parts.len() == 1 || part.detail.is_some() {
                                why::truth(part.value).to_owned()
                            } else {
                                why::number(part.value)
                            }
                        ))
                        // Full-size monospace: small text turns `>` into `=`.
                        .monospace(),
                    );
                }
            }
        });
}
