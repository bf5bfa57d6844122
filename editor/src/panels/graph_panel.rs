//! The graph panel: the state graph of the current species, with its row of buttons
//! (fit, zoom, auto-layout) and a line of help.

use egui::RichText;

use crate::command::Command;
use crate::document::SpeciesDoc;
use crate::graph::{GraphInfo, GraphView};

/// Draws `doc`'s graph into the rest of `ui`; node moves go into `doc`'s layout, as an
/// edit that undo takes back.
pub fn show(
    ui: &mut egui::Ui,
    graph: &mut GraphView,
    doc: &mut SpeciesDoc,
    info: &GraphInfo,
) -> Vec<Command> {
    // A new layout is made to the canvas's shape.
    let canvas = ui.available_rect_before_wrap().intersect(ui.clip_rect());
    let aspect = canvas.width() / canvas.height().max(1.0);
    let mut asked = Vec::new();
    ui.horizontal(|ui| {
        if ui.button("Fit").on_hover_text("show every state (F)").clicked() {
            graph.fit_pending = true;
        }
        for (text, factor) in [("-", 0.8), ("+", 1.25)] {
            if ui
                .button(text)
                .on_hover_text("zoom the graph (or ctrl + scroll; scroll pans)")
                .clicked()
            {
                graph.zoom_pending = Some(factor);
            }
        }
        if ui
            .button("Auto-layout")
            .on_hover_text(
                "place the states in layers as the transitions run, with as few crossings as it finds (Undo puts them back)",
            )
            .clicked()
        {
            asked.push(Command::AutoLayout(aspect));
        }
        let help = "drag a state's \"new transition\" pin onto a state to add one; right-click a transition's pin or its wire to delete it; right-click a state or the canvas for more";
        ui.add(egui::Label::new(RichText::new(help).weak().small()).truncate())
            .on_hover_text(help);
    });
    graph.sync(doc, aspect);
    let before = doc.layout.clone();
    let edits = graph.ui(ui, info, &mut doc.layout);
    if graph.moved {
        // One drag is one undo step, however many frames it lasts.
        let dragging = ui.input(|i| i.pointer.any_down());
        doc.layout_moved(before, dragging);
    }
    asked.extend(edits.into_iter().map(Command::Edit));
    asked
}
