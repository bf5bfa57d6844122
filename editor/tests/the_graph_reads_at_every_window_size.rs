//! The state graph as the editor draws it, for every shipped species fitted at 1280×720
//! and at 1920×1080, measured from the painter's shapes: every text run is at least the
//! theme's body size, none is cut by its own widget (a guard shows whole in its field)
//! and none overlaps another, and where the graph fits the canvas its wires do too; and a
//! state's rows line up by their pins.

use egui::{Pos2, Rect, Shape};
use egui_kittest::Harness;
use shoal_editor::EditorApp;

mod common;
use common::scratch;

/// The two window sizes the graph is read at.
const SIZES: [egui::Vec2; 2] = [egui::vec2(1280.0, 720.0), egui::vec2(1920.0, 1080.0)];

/// A row of text drawn in the graph's canvas.
struct TextRow {
    /// Where its glyphs are, on screen.
    rect: Rect,
    /// What it was clipped to (its widget's own rect, or the canvas').
    clip: Rect,
    /// Its height on screen.
    height: f32,
    text: String,
}

impl TextRow {
    /// The part of it that shows.
    fn visible(&self, canvas: Rect) -> Rect {
        self.rect.intersect(self.clip).intersect(canvas)
    }
}

/// Runs `check` on the graph of every shipped species, as fitted when it is first
/// shown, at each of [`SIZES`].
fn for_every_species(mut check: impl FnMut(&Harness<'_, EditorApp>, &str, egui::Vec2)) {
    let tmp = scratch();
    for size in SIZES {
        let mut h = common::editor(&tmp.path().join("species/scenes/default.toml"), size.y);
        h.set_size(size);
        h.state_mut().preview.playing = false;
        h.run_steps(2);
        let names: Vec<String> = h
            .state()
            .docs
            .iter()
            .map(shoal_editor::SpeciesDoc::stem)
            .collect();
        assert!(names.len() >= 7, "{names:?}");
        for name in &names {
            h.state_mut().select_species(name);
            h.run_steps(4);
            check(&h, name, size);
        }
    }
}

/// The height of a row of the theme's body text on screen: the floor of the graph's type.
fn body_row_height(h: &Harness<'_, EditorApp>) -> f32 {
    let font = h.ctx.global_style().text_styles[&egui::TextStyle::Body].clone();
    h.ctx.fonts_mut(|f| f.row_height(&font))
}

/// Every shape drawn last frame with what it was clipped to, groups opened.
fn shapes<'h>(h: &'h Harness<'_, EditorApp>) -> Vec<(Rect, &'h Shape)> {
    let mut out = Vec::new();
    for clipped in &h.output().shapes {
        let mut open = vec![&clipped.shape];
        while let Some(shape) = open.pop() {
            match shape {
                Shape::Vec(inner) => open.extend(inner.iter()),
                other => out.push((clipped.clip_rect, other)),
            }
        }
    }
    out
}

/// Every row of text drawn in the graph's canvas last frame that shows there.
fn graph_text(h: &Harness<'_, EditorApp>) -> Vec<TextRow> {
    let canvas = h.state().graph.canvas();
    let mut rows = Vec::new();
    for (clip, shape) in shapes(h) {
        let Shape::Text(t) = shape else { continue };
        for placed in &t.galley.rows {
            let row = TextRow {
                rect: placed.rect().translate(t.pos.to_vec2()),
                clip,
                height: placed.size.y,
                text: placed.glyphs.iter().map(|g| g.chr).collect(),
            };
            let visible = row.visible(canvas);
            if row.text.trim().is_empty()
                || !canvas.contains(row.rect.center())
                || visible.width() <= 0.0
                || visible.height() <= 0.0
            {
                continue;
            }
            rows.push(row);
        }
    }
    rows
}

#[test]
fn every_text_in_the_graph_is_at_least_the_body_size() {
    for_every_species(|h, name, size| {
        let floor = body_row_height(h);
        let rows = graph_text(h);
        assert!(!rows.is_empty(), "{name} at {size:?}: no text in the graph");
        for row in &rows {
            assert!(
                row.height >= floor - 0.01,
                "{name} at {size:?}: `{}` is {:.1} px tall at {:?} (floor {floor:.1})",
                row.text,
                row.height,
                row.rect
            );
        }
    });
}

#[test]
fn no_text_in_the_graph_is_cut_by_its_widget_or_covers_another() {
    for_every_species(|h, name, size| {
        let canvas = h.state().graph.canvas();
        let rows = graph_text(h);
        // A row the canvas's edge cuts (a graph too big to fit, shown from its start) is
        // cut by the view; any other its own widget (a guard's field) must show whole.
        let inside = canvas.shrink(4.0);
        for row in rows.iter().filter(|r| inside.contains_rect(r.rect)) {
            assert!(
                row.clip.expand(1.0).contains_rect(row.rect),
                "{name} at {size:?}: `{}` at {:?} is cut by its widget {:?} (canvas {canvas:?})",
                row.text,
                row.rect,
                row.clip
            );
        }
        for (i, a) in rows.iter().enumerate() {
            for b in &rows[i + 1..] {
                let both = a.visible(canvas).intersect(b.visible(canvas));
                assert!(
                    both.width() <= 1.0 || both.height() <= 1.0,
                    "{name} at {size:?}: `{}` at {:?} and `{}` at {:?} overlap",
                    a.text,
                    a.rect,
                    b.text,
                    b.rect
                );
            }
        }
    });
}

/// Whether a stroke's colour shows (the graph widget's own wires are transparent).
fn visible(colour: &egui::epaint::ColorMode) -> bool {
    match colour {
        egui::epaint::ColorMode::Solid(c) => c.a() > 0,
        egui::epaint::ColorMode::UV(_) => true,
    }
}

/// The wires drawn last frame: the open, coloured paths painted over the canvas.
fn wires(h: &Harness<'_, EditorApp>) -> Vec<Vec<Pos2>> {
    let canvas = h.state().graph.canvas();
    shapes(h)
        .into_iter()
        .filter_map(|(clip, shape)| match shape {
            Shape::Path(p) if !p.closed && visible(&p.stroke.color) && clip == canvas => {
                Some(p.points.clone())
            }
            _ => None,
        })
        .collect()
}

#[test]
fn where_the_graph_fits_the_canvas_its_wires_stay_inside_it() {
    let (mut fitted, mut drawn) = (0, 0);
    for_every_species(|h, name, size| {
        let graph = &h.state().graph;
        let canvas = graph.canvas();
        let fits = graph
            .state_names()
            .iter()
            .all(|s| graph.state_rect(s).is_some_and(|r| canvas.contains_rect(r)));
        if !fits {
            return;
        }
        fitted += 1;
        let wires = wires(h);
        drawn += wires.len();
        for points in &wires {
            for p in points {
                assert!(
                    canvas.contains(*p),
                    "{name} at {size:?}: a wire runs out of the canvas {canvas:?} at {p:?}"
                );
            }
        }
    });
    assert!(fitted >= 7, "only {fitted} graphs fit their canvas");
    assert!(drawn >= 20, "only {drawn} wires drawn in them");
}

#[test]
fn every_rows_priority_box_lines_up_and_stands_clear_of_its_pin() {
    let tmp = scratch();
    let mut h = common::editor(&tmp.path().join("species/scenes/default.toml"), 900.0);
    h.state_mut().preview.playing = false;
    h.run_steps(2);
    // `flee` has two transitions out: the second row was pushed under its pin.
    let rect = h.state().graph.state_rect("flee").expect("drawn");
    let pins: Vec<egui::Pos2> = (0..2)
        .map(|row| h.state().graph.output_pin("flee", row).expect("a pin"))
        .collect();
    // The priority boxes' text as drawn, in flee's node, top to bottom.
    let mut boxes: Vec<egui::Rect> = graph_text(&h)
        .into_iter()
        .filter(|row| row.text.starts_with("p ") && rect.contains(row.rect.center()))
        .map(|row| row.rect)
        .collect();
    boxes.sort_by(|a, b| a.min.y.total_cmp(&b.min.y));
    assert_eq!(boxes.len(), 2, "flee's two priority boxes: {boxes:?}");
    assert!(
        (boxes[0].max.x - boxes[1].max.x).abs() < 1.0,
        "the rows line up by their pins: {boxes:?}"
    );
    for (b, pin) in boxes.iter().zip(&pins) {
        assert!(
            b.max.x + 4.0 < pin.x - 4.0,
            "a priority box {b:?} runs under its pin at {pin:?}"
        );
    }
}
