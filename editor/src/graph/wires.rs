//! The transitions' wires: routed around the nodes from where the pins were drawn, and
//! drawn with their arrowheads and labels over the graph.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use egui::{Color32, LayerId, Painter, Pos2, Rect, Shape, Stroke, Vec2, vec2};
use egui_snarl::ui::{PinInfo, PinWireInfo, SnarlPin, SnarlStyle};
use egui_snarl::{InPinId, NodeId, OutPinId};

use super::{GraphView, NO_COLOUR};
use crate::route::{self, Routed};

/// Where a pin was drawn this frame, for the labels painted over the wires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) enum PinSpot {
    Out(OutPinId),
    In(InPinId),
}

/// Where the pins were drawn this frame, in graph coordinates.
pub(super) type PinSpots = Rc<RefCell<HashMap<PinSpot, Pos2>>>;

/// A pin that remembers where it was drawn (the routed wires start at the output pins).
pub(super) struct Pin {
    pub(super) info: PinInfo,
    pub(super) spot: PinSpot,
    pub(super) spots: PinSpots,
}

impl SnarlPin for Pin {
    fn draw(
        self,
        snarl_style: &SnarlStyle,
        style: &egui::Style,
        rect: Rect,
        painter: &Painter,
    ) -> PinWireInfo {
        self.spots.borrow_mut().insert(self.spot, rect.center());
        self.info.draw(snarl_style, style, rect, painter)
    }
}

/// A transition's wire as drawn: routed around the nodes, into its target.
#[derive(Debug, Clone)]
pub(super) struct DrawnWire {
    routed: Routed,
    /// Its transition's index in the file.
    index: usize,
    /// Its full label.
    label: String,
    source: String,
    target: String,
}

/// What the routes were computed from: the nodes' and frames' rects, the pins and the
/// labels.
pub(super) type RouteKey = (Vec<[i32; 4]>, Vec<(i32, i32, usize, usize, String)>);

impl GraphView {
    /// Every transition's wire between two nodes as drawn this frame, routed around the
    /// nodes and across the groups' `frames` (the ones painted this frame), routed again
    /// only when a node, a frame, a pin or a label changed.
    pub(super) fn wires(
        &mut self,
        drawn: &HashMap<NodeId, Rect>,
        frames: &[Rect],
        spots: &HashMap<PinSpot, Pos2>,
    ) -> Vec<DrawnWire> {
        let mut ids: Vec<NodeId> = drawn.keys().copied().collect();
        ids.sort_unstable();
        let rects: Vec<Rect> = ids.iter().map(|id| drawn[id]).collect();
        let slot = |id: NodeId| ids.iter().position(|&i| i == id);
        let mut wires = Vec::new();
        let mut names = Vec::new();
        let mut pairs: Vec<(OutPinId, InPinId)> = self.snarl.wires().collect();
        pairs.sort_unstable();
        for (out, inp) in pairs {
            let (Some(&from), Some(source), Some(target)) = (
                spots.get(&PinSpot::Out(out)),
                slot(out.node),
                slot(inp.node),
            ) else {
                continue;
            };
            let Some(edge) = self.snarl[out.node].out.get(out.output) else {
                continue;
            };
            // A self-transition says so in its row.
            if source == target {
                continue;
            }
            wires.push(route::Wire {
                from,
                source,
                target,
                edge: edge.index,
                label: edge.label(),
            });
            names.push((
                self.snarl[out.node].name.clone(),
                self.snarl[inp.node].name.clone(),
            ));
        }
        #[expect(clippy::cast_possible_truncation, reason = "canvas coordinates")]
        let key: RouteKey = (
            rects
                .iter()
                .chain(frames)
                .map(|r| [r.min.x, r.min.y, r.max.x, r.max.y].map(|v| v.round() as i32))
                .collect(),
            wires
                .iter()
                .map(|w| {
                    (
                        w.from.x.round() as i32,
                        w.from.y.round() as i32,
                        w.target,
                        w.edge,
                        w.label.clone(),
                    )
                })
                .collect(),
        );
        if self.routes.as_ref().is_none_or(|(k, _)| *k != key) {
            let routed = route::route(&rects, frames, &wires, &label_size);
            self.wire_bounds = bounds(&routed);
            self.routes = Some((key, routed));
        }
        let routed = self
            .routes
            .as_ref()
            .map(|(_, r)| r.clone())
            .unwrap_or_default();
        wires
            .into_iter()
            .zip(routed)
            .zip(names)
            .map(|((w, routed), (source, target))| DrawnWire {
                routed,
                index: w.edge,
                label: w.label,
                source,
                target,
            })
            .collect()
    }
}

/// What the routed wires cover: their paths, arrowheads and labels.
fn bounds(routed: &[Routed]) -> Option<Rect> {
    routed
        .iter()
        .flat_map(|r| {
            let points = r.points.iter().chain(&r.arrow).map(|p| Rect::from_pos(*p));
            points.chain(r.label.as_ref().map(|(at, _)| *at))
        })
        .reduce(Rect::union)
}

/// The size of a label at the graph's own scale (the theme's body size, 12.5 points of
/// the proportional font, about 7 points a character; the placing leaves a margin).
fn label_size(text: &str) -> Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "short labels")]
    let chars = text.chars().count() as f32;
    vec2(chars * 7.0 + 4.0, 17.0)
}

/// Draws the routed wires, their arrowheads and their labels, in screen coordinates
/// (`to_screen` from the graph's), inside `view`, on a layer above the graph; the wires
/// of the selected state brighter than the rest. A shortened label shows its full text
/// on hover. Returns the transition whose wire was right-clicked, to remove it.
pub(super) fn draw_wires(
    ui: &egui::Ui,
    wires: &[DrawnWire],
    colours: &HashMap<String, Color32>,
    selected: Option<&str>,
    (to_screen, view): (egui::emath::TSTransform, Rect),
) -> Option<usize> {
    let layer = LayerId::new(egui::Order::Middle, egui::Id::new("wires"));
    let canvas = ui.ctx().layer_painter(layer).with_clip_rect(view);
    // The theme's body size (or larger, zoomed in): never below it.
    let body = ui.style().text_styles[&egui::TextStyle::Body].size;
    let font = egui::FontId::proportional(body * to_screen.scaling.max(1.0));
    let width = (2.0 * to_screen.scaling).clamp(1.0, 3.0);
    let pointer = ui
        .input(|i| i.pointer.hover_pos())
        .filter(|p| view.contains(*p));
    let mut removed = None;
    for w in wires {
        let touches = selected.is_some_and(|s| s == w.source || s == w.target);
        let base = colours.get(&w.source).copied().unwrap_or(NO_COLOUR);
        let (colour, text, fill) = if touches || selected.is_none() {
            (
                base,
                Color32::from_gray(235),
                Color32::from_black_alpha(210),
            )
        } else {
            (
                base.gamma_multiply(0.45),
                Color32::from_gray(150),
                Color32::from_black_alpha(140),
            )
        };
        let points: Vec<Pos2> = w.routed.points.iter().map(|p| to_screen * *p).collect();
        let near = pointer.is_some_and(|p| {
            points.windows(2).any(|s| {
                egui::emath::Rect::from_two_pos(s[0], s[1])
                    .expand(5.0)
                    .contains(p)
            })
        });
        let stroke = Stroke::new(if near { width + 1.5 } else { width }, colour);
        canvas.add(Shape::line(points, stroke));
        canvas.add(Shape::convex_polygon(
            w.routed.arrow.iter().map(|p| to_screen * *p).collect(),
            colour,
            Stroke::NONE,
        ));
        if near && ui.input(|i| i.pointer.secondary_clicked()) {
            removed = Some(w.index);
        }
        let Some((at, shown)) = &w.routed.label else {
            continue;
        };
        let galley = canvas.layout_no_wrap(shown.clone(), font.clone(), text);
        let on_screen = Rect::from_min_max(to_screen * at.min, to_screen * at.max);
        canvas.rect_filled(on_screen, 3.0, fill);
        canvas.galley(on_screen.center() - galley.size() / 2.0, galley, text);
        if shown != &w.label && pointer.is_some_and(|p| on_screen.contains(p)) {
            egui::Tooltip::always_open(
                ui.ctx().clone(),
                layer,
                egui::Id::new(("wire label", w.index)),
                egui::PopupAnchor::Pointer,
            )
            .show(|ui| ui.label(&w.label));
        }
    }
    removed
}
