//! The motivations plot: the selected fish's drives over the recorded run, up to the
//! step shown.

use egui::Color32;

use crate::preview::Preview;

use super::motivation_names;

/// Plots the selected fish's motivations.
pub fn show(ui: &mut egui::Ui, p: &Preview) {
    let Some(f) = p.selected else { return };
    let names = motivation_names(&p.world, p.world.fish.species(f));
    egui_plot::Plot::new("motivations")
        .height(120.0)
        .include_y(0.0)
        .include_y(1.0)
        .legend(egui_plot::Legend::default())
        .show(ui, |plot| {
            for (m, name) in names.iter().enumerate() {
                let points: Vec<[f64; 2]> = p
                    .plotted()
                    .filter_map(|(t, v)| v.get(m).map(|v| [*t, f64::from(*v)]))
                    .collect();
                plot.line(egui_plot::Line::new(
                    name.clone(),
                    egui_plot::PlotPoints::from(points),
                ));
            }
            // The step shown: scrubbed back, the plot ends there.
            plot.vline(
                egui_plot::VLine::new("", p.world.time()).color(Color32::from_white_alpha(90)),
            );
        });
}
