//! The graph panel: the state graph of the current species, with its row of buttons
//! (fit, zoom, auto-layout) and a line of help.

use egui::RichText;

use crate::command::Command;
use crate::document::SpeciesDoc;
use crate::edit::Edit;
use crate::find::{self, Found};
use crate::graph::{ClipAsk, GraphInfo, GraphView, ZOOM_STEP};
use crate::{clip, nesting};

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
        asked.extend(find_field(ui, graph, doc));
        if ui.button("Fit").on_hover_text("show every state (F)").clicked() {
            graph.fit_pending = true;
        }
        for (text, factor) in [("-", 1.0 / ZOOM_STEP), ("+", ZOOM_STEP)] {
            if ui
                .button(text)
                .on_hover_text("zoom the graph (or the - and + keys, or ctrl + scroll; scroll pans)")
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
        let help = "drag a state's \"new transition\" pin onto a state to add one; right-click a transition's pin or its wire to delete it; right-click a state or the canvas for more; shift-drag picks several states; Ctrl+C, X, V and D copy, cut, paste and duplicate them";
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
    if let Some(ask) = graph.clip.take() {
        asked.extend(carry_out(ui.ctx(), ask, doc));
    }
    asked
}

/// The search field (Ctrl+F) and its hits under it: a state or a guard picked is
/// selected and brought to the middle of the canvas, a key is gone to.
fn find_field(ui: &mut egui::Ui, graph: &mut GraphView, doc: &SpeciesDoc) -> Option<Command> {
    let id = egui::Id::new("graph-find");
    if ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::F)) {
        ui.memory_mut(|m| m.request_focus(id));
    }
    let field = ui.add(
        egui::TextEdit::singleline(&mut graph.query)
            .id(id)
            .hint_text("Find (Ctrl+F)")
            .desired_width(130.0),
    );
    if graph.query.trim().is_empty() {
        return None;
    }
    let hits = doc
        .shown()
        .map(|d| find::find(d, &graph.query))
        .unwrap_or_default();
    let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    let mut chosen = enter
        .then(|| hits.first().map(|h| h.found.clone()))
        .flatten();
    egui::Area::new(id.with("hits"))
        .fixed_pos(field.rect.left_bottom())
        .order(egui::Order::Foreground)
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                if hits.is_empty() {
                    ui.label(RichText::new("nothing found").weak());
                }
                for hit in &hits {
                    let label: String = hit.label.chars().take(70).collect();
                    if ui.button(label).on_hover_text(&hit.label).clicked() {
                        chosen = Some(hit.found.clone());
                    }
                }
            });
        });
    let found = chosen?;
    graph.query.clear();
    match found {
        Found::State(state) => {
            graph.selected_state = Some(state.clone());
            graph.frame_pending = Some(state);
            None
        }
        Found::Guard { from, .. } => {
            if from != "any" {
                graph.selected_state = Some(from.clone());
            }
            graph.frame_pending = Some(from);
            None
        }
        Found::Key(key) => Some(Command::GoTo(key)),
    }
}

/// Copies to the clipboard, or turns a cut, a duplicate or a paste into its edit.
fn carry_out(ctx: &egui::Context, ask: ClipAsk, doc: &SpeciesDoc) -> Vec<Command> {
    let Some(shown) = doc.shown() else {
        return vec![Command::Say("fix the TOML syntax error first".into())];
    };
    let copy_of = |states: &[String]| clip::copy(shown, states, &doc.species_name());
    let said = |what: &str, states: &[String]| {
        let family = nesting::family(shown, states);
        Command::Say(format!(
            "{what} {} to the clipboard, with their transitions and what they read, as TOML",
            family.join(", ")
        ))
    };
    match ask {
        ClipAsk::Paste(fragment) => vec![Command::Edit(Edit::Paste { fragment })],
        ClipAsk::Duplicate(states) => vec![Command::Edit(Edit::Paste {
            fragment: copy_of(&states),
        })],
        ClipAsk::Copy(states) => {
            ctx.copy_text(copy_of(&states));
            vec![said("copied", &states)]
        }
        ClipAsk::Cut(states) => {
            ctx.copy_text(copy_of(&states));
            vec![
                Command::Edit(Edit::RemoveStates(nesting::family(shown, &states))),
                said("cut", &states),
            ]
        }
    }
}
