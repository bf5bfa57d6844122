//! Text as the editor's panels draw it.

/// A message as the editor's font can draw it: the arrows and signs of the command
/// line's messages that the font lacks written out.
#[must_use]
pub fn drawable(text: &str) -> String {
    text.replace('→', "->")
        .replace('←', "<-")
        .replace('∞', "inf")
        .replace('≤', "<=")
        .replace('≥', ">=")
        .replace('…', "...")
}

/// Text fields a share of their panel's width, not a fixed one, so a row with a label,
/// a field and a button fits a narrow panel instead of widening it.
pub fn fit_text_fields(ui: &mut egui::Ui) {
    let width = (ui.available_width() * 0.55).clamp(80.0, 280.0);
    ui.spacing_mut().text_edit_width = width;
}
