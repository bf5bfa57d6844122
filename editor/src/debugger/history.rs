//! The history of the selected fish: its transitions so far, each with the drives it had
//! then; a click goes to that step.

use shoal_runtime::world::why;

use crate::preview::Preview;
use crate::timeline;

use super::motivation_names;

/// The selected fish's transitions so far; clicking one goes to that step.
pub fn show(ui: &mut egui::Ui, preview: &mut Preview) {
    let Some(fish) = preview.selected else {
        return;
    };
    let world = &preview.world;
    let species = world.fish.species(fish);
    let machine = world.plan(species).species.machine.clone();
    let motivations = motivation_names(world, species);
    let dt = f64::from(preview.scene.file.dt);
    let changes: Vec<timeline::Change> = preview
        .timeline
        .changes()
        .iter()
        .filter(|c| c.fish as usize == fish)
        .rev()
        .take(30)
        .cloned()
        .collect();
    let mut go = None;
    egui::CollapsingHeader::new(format!(
        "History of fish #{fish} ({} transitions)",
        changes.len()
    ))
    .show(ui, |ui| {
        for c in &changes {
            let t = machine.transitions.get(usize::from(c.transition));
            let name = |s: u16| {
                machine
                    .states
                    .get(usize::from(s))
                    .map_or("?", |s| s.name.as_str())
            };
            let drives: Vec<String> = motivations
                .iter()
                .zip(&c.motivations)
                .map(|(n, v)| format!("{n} {}", why::number(*v)))
                .collect();
            #[expect(clippy::cast_precision_loss, reason = "step counts")]
            let time = c.step as f64 * dt;
            let text = format!(
                "step {} ({time:.2} s): {} -> {} by transitions[{}]; {}",
                c.step,
                name(c.from),
                name(c.to),
                t.map_or(usize::MAX, |t| t.source_index),
                drives.join(", ")
            );
            if ui.link(text).on_hover_text("go to this step").clicked() {
                go = Some(c.step);
            }
        }
    });
    if let Some(step) = go {
        preview.seek(step);
    }
}
