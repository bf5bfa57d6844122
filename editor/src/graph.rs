//! The state machine as a node graph (egui-snarl): states are nodes, each transition is
//! an output pin labelled with its editable guard and priority and wired to its target;
//! the last pin of every node makes a new transition when dragged onto a state.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use egui::{Color32, LayerId, Painter, Pos2, Rect, RichText, Shape, Stroke, Vec2, vec2};
use egui_snarl::ui::{
    AnyPins, BackgroundPattern, PinInfo, PinWireInfo, SnarlPin, SnarlStyle, SnarlViewer,
    SnarlWidget, WireStyle,
};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use toml_edit::{DocumentMut, Item};

use super::document::SpeciesDoc;
use super::edit::{Edit, NEW_GUARD};
use super::layout;
use super::layout::Layout;
use super::machine::{OutEdge, read_machine, state_strings};
use super::route::{self, Routed};

/// A node: a state, or the `any` pseudo-state.
#[derive(Debug, Clone, PartialEq)]
pub struct StateNode {
    /// State name (`any` for the pseudo-state).
    pub name: String,
    /// Whether this is `any`.
    pub any: bool,
    /// Transitions out of it, in file order.
    pub out: Vec<OutEdge>,
}

/// What the graph shows besides the file: live state of the preview, diagnostics.
#[derive(Debug, Default)]
pub struct GraphInfo {
    /// Active state of the selected fish.
    pub active: Option<String>,
    /// Fish per state in the preview.
    pub counts: HashMap<String, usize>,
    /// The transition that just fired for the selected fish.
    pub flash: Option<usize>,
    /// Diagnostics per transition index.
    pub transition_errors: HashMap<usize, String>,
    /// Diagnostics per state.
    pub state_errors: HashMap<String, String>,
    /// The initial state.
    pub initial: String,
}

/// The graph view of one document, rebuilt whenever its text changes.
#[derive(Default)]
pub struct GraphView {
    snarl: Snarl<StateNode>,
    built_from: String,
    /// The document's layout revision the nodes were placed from.
    built_revision: u64,
    /// The state picked in the graph, for the inspector.
    pub selected_state: Option<String>,
    /// Whether the user moved a node in the last frame.
    pub moved: bool,
    /// Fit every node in the view at the next frame (on opening, on `F` or the button).
    pub fit_pending: bool,
    /// Zoom by this factor about the view's centre at the next frame.
    pub zoom_pending: Option<f32>,
    /// Each state's parent, for the group frames.
    nesting: HashMap<String, String>,
    /// Each state's colour (its `color`, as the preview tints its fish), for its wires.
    colours: HashMap<String, Color32>,
    /// Where each node was drawn last frame, in graph coordinates.
    rects: HashMap<String, Rect>,
    /// The view last fitted and the transform the fit gave, until the user pans or
    /// zooms: a canvas resized meanwhile is fitted again.
    fitted: Option<(egui::emath::TSTransform, Rect)>,
    /// From graph to screen coordinates, as last drawn.
    to_screen: egui::emath::TSTransform,
    /// The routed wires, and what they were routed from.
    routes: Option<(RouteKey, Vec<Routed>)>,
    /// Where the output pins were drawn last frame.
    out_pins: Vec<(OutPinId, Pos2)>,
    /// The output pin a wire is being dragged from, when the drag began on one.
    wire_from: Option<OutPinId>,
}

impl std::fmt::Debug for GraphView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GraphView")
            .field("selected_state", &self.selected_state)
            .finish_non_exhaustive()
    }
}

impl GraphView {
    /// The transform from graph to screen coordinates the graph was last drawn with
    /// (what the graph's widgets report is in graph coordinates).
    #[must_use]
    pub fn to_screen(&self) -> egui::emath::TSTransform {
        self.to_screen
    }

    /// Where, on screen, the output pin of row `row` of `state` was drawn last frame
    /// (its transitions in file order, then the "new transition" pin).
    #[must_use]
    pub fn output_pin(&self, state: &str, row: usize) -> Option<Pos2> {
        let node = self.snarl.node_ids().find(|(_, n)| n.name == state)?.0;
        self.out_pins
            .iter()
            .find(|(pin, _)| pin.node == node && pin.output == row)
            .map(|(_, at)| self.to_screen * *at)
    }

    /// The names of the states on the graph, in node order.
    #[must_use]
    pub fn state_names(&self) -> Vec<String> {
        self.snarl
            .node_ids()
            .filter(|(_, n)| !n.any)
            .map(|(_, n)| n.name.clone())
            .collect()
    }

    /// Lays every state out again in layers from the initial state, for a canvas of
    /// `aspect` (width over height): an edit of the layout (undone like any), saved with
    /// it; and fits the view to it.
    pub fn auto_layout(&mut self, doc: &mut SpeciesDoc, aspect: f32) {
        let Some(shown) = doc.shown() else { return };
        let laid = layered_of(shown, aspect);
        doc.set_layout(laid);
        self.built_from.clear();
        // Where the nodes were is no guide to where they go.
        self.rects.clear();
        self.fit_pending = true;
    }

    /// Rebuilds the nodes and wires if the document changed since the last frame; states
    /// without a saved place are laid out for a canvas of `aspect`.
    pub fn sync(&mut self, doc: &SpeciesDoc, aspect: f32) {
        if self.built_from == doc.text() && self.built_revision == doc.layout_revision() {
            return;
        }
        self.built_revision = doc.layout_revision();
        // A species seen for the first time is fitted to the view.
        self.fit_pending |= self.built_from.is_empty();
        doc.text().clone_into(&mut self.built_from);
        // A variant's graph is the merged machine: its parent's states and transitions too.
        let Some(parsed) = doc.shown() else {
            return;
        };
        let (states, transitions) = read_machine(parsed);
        self.nesting = state_strings(parsed, "parent");
        self.colours = state_strings(parsed, "color")
            .into_iter()
            .filter_map(|(k, c)| {
                shoal_schema::Color::parse(&c)
                    .map(|c| (k, Color32::from_rgb(c.0[0], c.0[1], c.0[2])))
            })
            .collect();
        let mut snarl = Snarl::new();
        let mut ids: HashMap<String, NodeId> = HashMap::new();
        let any_used = transitions.iter().any(|(f, _)| f == "any");
        let names: Vec<(String, bool)> = states
            .iter()
            .map(|s| (s.clone(), false))
            .chain(any_used.then(|| ("any".to_owned(), true)))
            .collect();
        let rows = |name: &str| transitions.iter().filter(|(f, _)| f == name).count();
        // Only states without a saved place need the layered layout.
        let unplaced = names.iter().any(|(n, _)| !doc.layout.contains_key(n));
        let layered = if unplaced {
            layered_of(parsed, aspect)
        } else {
            Layout::new()
        };
        for (name, any) in &names {
            let out = transitions
                .iter()
                .filter(|(f, _)| f == name)
                .map(|(_, e)| e.clone())
                .collect();
            // Without a saved place: its place in the layered layout, moved down until it
            // overlaps no placed node.
            let pos = doc.layout.get(name).map_or_else(
                || {
                    let wanted = layered.get(name).copied().unwrap_or([0.0, 0.0]);
                    let at = if doc.layout.is_empty() {
                        wanted
                    } else {
                        layout::free_spot(
                            &doc.layout,
                            rows,
                            egui::pos2(wanted[0], wanted[1]),
                            rows(name),
                        )
                    };
                    egui::pos2(at[0], at[1])
                },
                |p| egui::pos2(p[0], p[1]),
            );
            let id = snarl.insert_node(
                pos,
                StateNode {
                    name: name.clone(),
                    any: *any,
                    out,
                },
            );
            ids.insert(name.clone(), id);
        }
        for (id, node) in snarl
            .nodes_ids_data()
            .map(|(id, n)| (id, n.value.clone()))
            .collect::<Vec<_>>()
        {
            for (k, edge) in node.out.iter().enumerate() {
                if let Some(&target) = ids.get(&edge.to).filter(|_| edge.to != "any") {
                    snarl.connect(
                        OutPinId {
                            node: id,
                            output: k,
                        },
                        InPinId {
                            node: target,
                            input: 0,
                        },
                    );
                }
            }
        }
        self.snarl = snarl;
    }

    /// Shows the graph; returns the edits the user made and updates `layout`.
    pub fn ui(&mut self, ui: &mut egui::Ui, info: &GraphInfo, layout: &mut Layout) -> Vec<Edit> {
        if ui.input(|i| i.key_pressed(egui::Key::F)) && !ui.ctx().egui_wants_keyboard_input() {
            self.fit_pending = true;
        }
        // What is in sight of the canvas (a row above it may be wider than the panel).
        let view = ui.available_rect_before_wrap().intersect(ui.clip_rect());
        if self.fitted.is_some_and(|(_, v)| v != view) {
            self.fit_pending = true;
        }
        let (released, pointer) = self.watch_wire_drag(ui);
        let frames = group_frames(&self.nesting, &self.rects, &self.colours);
        let mut viewer = Viewer {
            info,
            dragging: self.wire_from,
            edits: Vec::new(),
            selected: &mut self.selected_state,
            fit: self.fit_pending.then_some(view),
            zoom: self.zoom_pending.take().map(|f| (f, view.center())),
            drawn_before: &self.rects,
            placements: Vec::new(),
            frames: &frames,
            colours: &self.colours,
            spots: PinSpots::default(),
            rects: HashMap::new(),
            seen: None,
            fitted_to: None,
        };
        SnarlWidget::new()
            .id_salt("state-graph")
            .style(graph_style())
            .show(&mut self.snarl, &mut viewer, ui);
        self.fit_pending = false;
        let Viewer {
            mut edits,
            placements,
            spots,
            rects: drawn,
            seen,
            fitted_to,
            ..
        } = viewer;
        self.to_screen = fitted_to.or(seen).unwrap_or_default();
        self.fitted = match (fitted_to, self.fitted) {
            (Some(t), _) => Some((t, view)),
            // Panned or zoomed since the fit: the view stays where the user put it.
            (None, Some((t, _))) if !seen.is_some_and(|s| same_view(s, t)) => None,
            (None, kept) => kept,
        };
        if released {
            self.drop_on_state(pointer, &drawn, &mut edits);
        }
        let spots = spots.borrow();
        self.out_pins = spots
            .iter()
            .filter_map(|(spot, at)| match spot {
                PinSpot::Out(pin) => Some((*pin, *at)),
                PinSpot::In(_) => None,
            })
            .collect();
        let wires = self.wires(&drawn, &spots);
        let colours = &self.colours;
        let selected = self.selected_state.as_deref();
        if let Some(index) = draw_wires(ui, &wires, colours, selected, (self.to_screen, view)) {
            edits.push(Edit::RemoveTransition(index));
        }
        let rects: HashMap<String, Rect> = drawn
            .iter()
            .filter_map(|(id, r)| self.snarl.get_node(*id).map(|n| (n.name.clone(), *r)))
            .collect();
        if rects != self.rects {
            // The frames around groups follow their states at the next frame.
            ui.ctx().request_repaint();
            self.rects = rects;
        }
        self.place(placements, layout);
        edits
    }

    /// Notes a press on an output pin (the start of a wire's drag); returns whether the
    /// primary button was released this frame, and where the pointer is, in graph
    /// coordinates.
    fn watch_wire_drag(&mut self, ui: &egui::Ui) -> (bool, Option<Pos2>) {
        let (pressed, released, pointer) = ui.input(|i| {
            (
                i.pointer.primary_pressed(),
                i.pointer.primary_released(),
                i.pointer.interact_pos(),
            )
        });
        let pointer = pointer.map(|p| self.to_screen.inverse() * p);
        if pressed {
            self.wire_from = pointer.and_then(|at| {
                self.out_pins
                    .iter()
                    .find(|(_, p)| p.distance(at) <= 10.0)
                    .map(|(pin, _)| *pin)
            });
        }
        (released, pointer)
    }

    /// The graph widget connects a wire dropped on a state's input pin, and offers a
    /// menu for one dropped on the canvas; one dropped anywhere else on a state (its
    /// title, its rows) connects to that state.
    fn drop_on_state(
        &mut self,
        pointer: Option<Pos2>,
        drawn: &HashMap<NodeId, Rect>,
        edits: &mut Vec<Edit>,
    ) {
        let (Some(pin), Some(at)) = (self.wire_from.take(), pointer) else {
            return;
        };
        let start = self
            .out_pins
            .iter()
            .find(|(p, _)| *p == pin)
            .map(|(_, a)| *a);
        // A click on a pin is not a drop, and the widget may have connected it already.
        let connected = edits
            .iter()
            .any(|e| matches!(e, Edit::Retarget { .. } | Edit::AddTransition { .. }));
        if connected || !start.is_some_and(|p| p.distance(at) > 20.0) {
            return;
        }
        let target = drawn
            .iter()
            .find(|(_, r)| r.contains(at))
            .and_then(|(id, _)| self.snarl.get_node(*id))
            .filter(|n| !n.any)
            .map(|n| n.name.clone());
        if let Some(target) = target {
            edits.extend(connect_edits(&[pin], &target, &self.snarl));
        }
    }

    /// Puts new and duplicated states where they were asked for, on free ground, and
    /// records every node's place (a node dragged is a move of the layout).
    fn place(&mut self, placements: Vec<(String, Pos2)>, layout: &mut Layout) {
        let rows_of = |name: &str| {
            self.snarl
                .nodes()
                .find(|n| n.name == name)
                .map_or(0, |n| n.out.len())
        };
        for (name, at) in placements {
            let spot = layout::free_spot(layout, rows_of, at, 0);
            layout.insert(name, spot);
        }
        self.moved = false;
        for (pos, node) in self.snarl.nodes_pos() {
            let at = [pos.x.round(), pos.y.round()];
            // A node placed for the first time is not a move; one dragged is.
            if let Some(old) = layout.insert(node.name.clone(), at) {
                self.moved |= old.map(f32::to_bits) != at.map(f32::to_bits);
            }
        }
    }
}

/// The edits that wire `pins` to `target`: an existing transition's pin retargets it,
/// the "new transition" pin adds one (starting as `false`).
fn connect_edits(pins: &[OutPinId], target: &str, snarl: &Snarl<StateNode>) -> Vec<Edit> {
    pins.iter()
        .map(|pin| {
            let source = &snarl[pin.node];
            match source.out.get(pin.output) {
                Some(edge) => Edit::Retarget {
                    index: edge.index,
                    to: target.to_owned(),
                },
                None => Edit::AddTransition {
                    from: source.name.clone(),
                    to: target.to_owned(),
                    when: NEW_GUARD.into(),
                },
            }
        })
        .collect()
}

/// How the graph widget draws: cubic wires whose middle is halfway between their ends
/// (where the labels go), with handles a sixth of their length (as `wire_point` draws
/// them); zoomed out as far as a fit may go.
fn graph_style() -> SnarlStyle {
    let mut style = SnarlStyle::new();
    style.wire_style = Some(WireStyle::Bezier3);
    style.upscale_wire_frame = Some(true);
    style.downscale_wire_frame = Some(true);
    style.min_scale = Some(layout::MIN_SCALE);
    style.max_scale = Some(MAX_SCALE);
    style
}

/// Whether two transforms show the same view (the graph widget keeps its transform in
/// a form of its own, so a round trip is not bit for bit).
fn same_view(a: egui::emath::TSTransform, b: egui::emath::TSTransform) -> bool {
    (a.scaling - b.scaling).abs() <= 1e-4 * b.scaling
        && (a.translation - b.translation).length() <= 0.5
}

/// The layered layout of the machine written in `doc`: its states, `any` when a
/// transition leaves from it, each with its transition rows.
fn layered_of(doc: &DocumentMut, aspect: f32) -> Layout {
    let (states, transitions) = read_machine(doc);
    let rows = |name: &str| transitions.iter().filter(|(f, _)| f == name).count();
    let parents = state_strings(doc, "parent");
    let initials = state_strings(doc, "initial");
    let mut nodes: Vec<layout::Node> = states
        .iter()
        .map(|n| layout::Node {
            name: n.clone(),
            rows: rows(n),
            parent: parents.get(n).cloned(),
            initial: initials.get(n).cloned(),
        })
        .collect();
    if transitions.iter().any(|(f, _)| f == "any") {
        nodes.push(layout::Node::top("any", rows("any")));
    }
    let edges: Vec<(String, String)> = transitions
        .iter()
        .map(|(f, e)| (f.clone(), e.to.clone()))
        .collect();
    let initial = doc
        .get("initial_state")
        .and_then(Item::as_str)
        .unwrap_or_default();
    layout::layered(&nodes, &edges, initial, aspect)
}

/// A group's frame: where, and its parent's colour.
#[derive(Debug, Clone, Copy)]
struct GroupFrame {
    rect: Rect,
    colour: Color32,
}

/// The frame of every parent state around its node and all its descendants' (as drawn
/// last frame), outermost first, so inner frames are painted over outer ones.
fn group_frames(
    nesting: &HashMap<String, String>,
    rects: &HashMap<String, Rect>,
    colours: &HashMap<String, Color32>,
) -> Vec<GroupFrame> {
    // A frame reaches out further the more levels it holds.
    fn frame(
        name: &str,
        nesting: &HashMap<String, String>,
        rects: &HashMap<String, Rect>,
        depth: usize,
    ) -> Option<Rect> {
        let own = *rects.get(name)?;
        let inner = nesting
            .iter()
            .filter(|(_, p)| p.as_str() == name)
            .filter_map(|(child, _)| {
                (depth < 8).then(|| frame(child, nesting, rects, depth + 1))?
            })
            .fold(own, Rect::union);
        let has_children = nesting.values().any(|p| p == name);
        Some(if has_children {
            inner.expand(layout::GROUP_PAD)
        } else {
            own
        })
    }
    let mut parents: Vec<&String> = nesting.values().collect();
    parents.sort();
    parents.dedup();
    let depth = |name: &String| {
        std::iter::successors(Some(name), |n| nesting.get(*n))
            .take(9)
            .count()
    };
    parents.sort_by_key(|p| depth(p));
    parents
        .into_iter()
        .filter_map(|p| {
            Some(GroupFrame {
                rect: frame(p, nesting, rects, 0)?,
                colour: colours.get(p).copied().unwrap_or(NO_COLOUR),
            })
        })
        .collect()
}

/// Where a pin was drawn this frame, for the labels painted over the wires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum PinSpot {
    Out(OutPinId),
    In(InPinId),
}

/// Where the pins were drawn this frame, in graph coordinates.
type PinSpots = Rc<RefCell<HashMap<PinSpot, Pos2>>>;

/// A pin that remembers where it was drawn (the routed wires start at the output pins).
struct Pin {
    info: PinInfo,
    spot: PinSpot,
    spots: PinSpots,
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
struct DrawnWire {
    routed: Routed,
    /// Its transition's index in the file.
    index: usize,
    /// Its full label.
    label: String,
    source: String,
    target: String,
}

/// What the routes were computed from: the nodes' rects, the pins and the labels.
type RouteKey = (Vec<[i32; 4]>, Vec<(i32, i32, usize, usize, String)>);

impl GraphView {
    /// Every transition's wire between two nodes as drawn this frame, routed around the
    /// nodes (routed again only when a node, a pin or a label changed).
    fn wires(
        &mut self,
        drawn: &HashMap<NodeId, Rect>,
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
            let routed = route::route(&rects, &wires, &label_size);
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

/// The size of a label at the graph's own scale (11 points of the proportional font,
/// about 6.2 points a character; the placing leaves a margin).
fn label_size(text: &str) -> Vec2 {
    #[expect(clippy::cast_precision_loss, reason = "short labels")]
    let chars = text.chars().count() as f32;
    vec2(chars * 6.2 + 4.0, 15.0)
}

/// Draws the routed wires, their arrowheads and their labels, in screen coordinates
/// (`to_screen` from the graph's), inside `view`, on a layer above the graph; the wires
/// of the selected state brighter than the rest. A shortened label shows its full text
/// on hover. Returns the transition whose wire was right-clicked, to remove it.
fn draw_wires(
    ui: &egui::Ui,
    wires: &[DrawnWire],
    colours: &HashMap<String, Color32>,
    selected: Option<&str>,
    (to_screen, view): (egui::emath::TSTransform, Rect),
) -> Option<usize> {
    let layer = LayerId::new(egui::Order::Middle, egui::Id::new("wires"));
    let canvas = ui.ctx().layer_painter(layer).with_clip_rect(view);
    let font = egui::FontId::proportional((11.0 * to_screen.scaling).max(5.0));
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

struct Viewer<'a> {
    info: &'a GraphInfo,
    /// The output pin a wire is being dragged from: its wire shows while it moves.
    dragging: Option<OutPinId>,
    edits: Vec<Edit>,
    selected: &'a mut Option<String>,
    /// The canvas to fit every node into this frame, if asked.
    fit: Option<egui::Rect>,
    /// A zoom asked for this frame: its factor and the point it keeps in place.
    zoom: Option<(f32, Pos2)>,
    /// Where each state was drawn last frame (its real size, for a fit).
    drawn_before: &'a HashMap<String, Rect>,
    /// New states and where they go, in graph coordinates.
    placements: Vec<(String, egui::Pos2)>,
    /// The groups' frames, painted under the nodes.
    frames: &'a [GroupFrame],
    /// Each state's colour.
    colours: &'a HashMap<String, Color32>,
    /// Where the pins were drawn this frame.
    spots: PinSpots,
    /// Where the nodes were drawn this frame.
    rects: HashMap<NodeId, Rect>,
    /// The view's transform this frame, as the user left it.
    seen: Option<egui::emath::TSTransform>,
    /// The transform a fit gave this frame.
    fitted_to: Option<egui::emath::TSTransform>,
}

impl Viewer<'_> {
    /// A state's menu: make it initial, duplicate it, delete it.
    fn state_menu(&mut self, node: NodeId, ui: &mut egui::Ui, snarl: &mut Snarl<StateNode>) {
        let name = snarl[node].name.clone();
        if ui.button("Set as initial state").clicked() {
            self.edits.push(Edit::SetInitial(name.clone()));
            ui.close();
        }
        if ui.button("Duplicate state").clicked() {
            let copy = format!("{name}_copy");
            let at = snarl
                .get_node_info(node)
                .map_or(egui::Pos2::ZERO, |n| n.pos);
            self.placements
                .push((copy.clone(), at + egui::vec2(40.0, 40.0)));
            self.edits.push(Edit::CopyState {
                from: name.clone(),
                to: copy,
            });
            ui.close();
        }
        if ui.button("Delete state").clicked() {
            self.edits.push(Edit::RemoveState(name));
            ui.close();
        }
    }

    fn connect_pins(&mut self, pins: &[OutPinId], target: &str, snarl: &Snarl<StateNode>) {
        self.edits.extend(connect_edits(pins, target, snarl));
    }

    fn pin(&self, info: PinInfo, spot: PinSpot) -> Pin {
        Pin {
            info,
            spot,
            spots: self.spots.clone(),
        }
    }
}

const FLASH: Color32 = Color32::from_rgb(250, 210, 60);
const ACTIVE: Color32 = Color32::from_rgb(90, 200, 120);
/// The largest zoom.
const MAX_SCALE: f32 = 2.0;
/// The wires and frame of a state without a `color`.
const NO_COLOUR: Color32 = Color32::from_rgb(120, 140, 175);
/// The colour a wire takes at its arrowhead end (a wire is the mean of its two ends').
const WIRE_IN: Color32 = Color32::from_gray(200);

impl SnarlViewer<StateNode> for Viewer<'_> {
    fn title(&mut self, node: &StateNode) -> String {
        node.name.clone()
    }

    fn show_header(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        let n = &snarl[node];
        let active = self.info.active.as_deref() == Some(n.name.as_str());
        let count = self.info.counts.get(&n.name).copied().unwrap_or(0);
        let mut title = if n.any {
            "any".to_owned()
        } else {
            n.name.clone()
        };
        if n.name == self.info.initial {
            title = format!("{title} (initial)");
        }
        let mut text = RichText::new(if active {
            format!("▶ {title}")
        } else {
            title
        })
        .strong();
        if active {
            text = text.color(ACTIVE);
        }
        let selected = self.selected.as_deref() == Some(n.name.as_str());
        let any = n.any;
        let title = ui.selectable_label(selected, text);
        if title.clicked() && !any {
            *self.selected = Some(snarl[node].name.clone());
        }
        // The state's menu opens from its title too, not only from the header around it.
        if !any {
            title.context_menu(|ui| self.state_menu(node, ui, snarl));
        }
        let n = &snarl[node];
        if !n.any {
            ui.label(RichText::new(format!("{count} fish")).small())
                .on_hover_text("fish in this state in the preview");
        }
        if let Some(err) = self.info.state_errors.get(&n.name) {
            ui.label(RichText::new("⚠").color(Color32::LIGHT_RED))
                .on_hover_text(err);
        }
    }

    fn inputs(&mut self, node: &StateNode) -> usize {
        usize::from(!node.any)
    }

    fn show_input(
        &mut self,
        pin: &InPin,
        _ui: &mut egui::Ui,
        _snarl: &mut Snarl<StateNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        self.pin(
            PinInfo::circle()
                .with_fill(WIRE_IN)
                .with_wire_color(Color32::TRANSPARENT),
            PinSpot::In(pin.id),
        )
    }

    fn final_node_rect(
        &mut self,
        node: NodeId,
        rect: Rect,
        _ui: &mut egui::Ui,
        _snarl: &mut Snarl<StateNode>,
    ) {
        self.rects.insert(node, rect);
    }

    fn draw_background(
        &mut self,
        background: Option<&BackgroundPattern>,
        viewport: &Rect,
        snarl_style: &SnarlStyle,
        style: &egui::Style,
        painter: &Painter,
        _snarl: &Snarl<StateNode>,
    ) {
        if let Some(background) = background {
            background.draw(viewport, snarl_style, style, painter);
        }
        for f in self.frames {
            painter.rect(
                f.rect,
                8.0,
                f.colour.gamma_multiply(0.12),
                Stroke::new(1.5, f.colour.gamma_multiply(0.8)),
                egui::StrokeKind::Outside,
            );
        }
    }

    fn outputs(&mut self, node: &StateNode) -> usize {
        node.out.len() + 1
    }

    fn show_output(
        &mut self,
        pin: &OutPin,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        let spot = PinSpot::Out(pin.id);
        let node = &mut snarl[pin.id.node];
        let colour = self.colours.get(&node.name).copied().unwrap_or(NO_COLOUR);
        let Some(edge) = node.out.get_mut(pin.id.output) else {
            ui.label(RichText::new("new transition ->").weak())
                .on_hover_text("drag from here onto a state");
            return self.pin(PinInfo::triangle(), spot);
        };
        let flashing = self.info.flash == Some(edge.index);
        let error = self.info.transition_errors.get(&edge.index);
        // Outputs lay out right to left: the priority sits by the pin, the guard before it.
        let priority = ui.add(
            egui::DragValue::new(&mut edge.priority)
                .prefix("p ")
                .update_while_editing(false),
        );
        if priority.changed() {
            self.edits.push(Edit::SetPriority {
                index: edge.index,
                priority: edge.priority,
            });
        }
        let mut field = egui::TextEdit::singleline(&mut edge.when)
            .desired_width(150.0)
            .hint_text("guard");
        if error.is_some() {
            field = field.text_color(Color32::LIGHT_RED);
        }
        let guard = ui.add(field);
        if guard.changed() {
            self.edits.push(Edit::SetGuard {
                index: edge.index,
                when: edge.when.clone(),
            });
        }
        if let Some(e) = error {
            guard.on_hover_text(e);
            ui.label(RichText::new("⚠").color(Color32::LIGHT_RED));
        }
        // Laid out right to left: the event reads before the guard.
        if !edge.on.is_empty() {
            ui.label(RichText::new(format!("on {}", edge.on)).italics())
                .on_hover_text("fires when the fish receives this event and its guard holds");
        }
        if edge.to == node.name {
            ui.label("self")
                .on_hover_text("a self-transition: re-enters the state, resetting time_in_state");
        }
        // The graph widget's own wires are not drawn (the routed ones are), but for the
        // one being dragged to a new target.
        let wire = if self.dragging == Some(pin.id) {
            colour
        } else {
            Color32::TRANSPARENT
        };
        let pin_info = PinInfo::circle().with_wire_color(wire);
        let pin_info = if flashing {
            pin_info.with_fill(FLASH)
        } else {
            pin_info.with_fill(colour)
        };
        self.pin(pin_info, spot)
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<StateNode>) {
        let target = snarl[to.id.node].name.clone();
        self.connect_pins(&[from.id], &target, snarl);
    }

    fn disconnect(&mut self, _from: &OutPin, _to: &InPin, _snarl: &mut Snarl<StateNode>) {
        // The widget's wires are hidden under the routed ones, which take right-clicks
        // themselves (`draw_wires`): a hidden wire under the pointer removes nothing.
    }

    fn drop_outputs(&mut self, pin: &OutPin, snarl: &mut Snarl<StateNode>) {
        if let Some(edge) = snarl[pin.id.node].out.get(pin.id.output) {
            self.edits.push(Edit::RemoveTransition(edge.index));
        }
    }

    fn drop_inputs(&mut self, pin: &InPin, snarl: &mut Snarl<StateNode>) {
        let mut indices: Vec<usize> = pin
            .remotes
            .iter()
            .filter_map(|r| snarl[r.node].out.get(r.output).map(|e| e.index))
            .collect();
        // Highest first, so earlier removals do not shift later indices.
        indices.sort_unstable_by(|a, b| b.cmp(a));
        self.edits
            .extend(indices.into_iter().map(Edit::RemoveTransition));
    }

    fn has_node_menu(&mut self, node: &StateNode) -> bool {
        !node.any
    }

    fn current_transform(
        &mut self,
        to_global: &mut egui::emath::TSTransform,
        snarl: &mut Snarl<StateNode>,
    ) {
        self.seen = Some(*to_global);
        if let Some((factor, about)) = self.zoom.take() {
            let scaling = (to_global.scaling * factor).clamp(layout::MIN_SCALE, MAX_SCALE);
            let keep = to_global.inverse() * about;
            *to_global = egui::emath::TSTransform {
                scaling,
                translation: about.to_vec2() - keep.to_vec2() * scaling,
            };
        }
        if let Some(view) = self.fit.take() {
            // Each node at its size as drawn (a long guard makes it wider than the
            // layout's estimate), with its group's frame.
            let rects: Vec<egui::Rect> = snarl
                .nodes_pos()
                .map(|(p, n)| {
                    let estimate = layout::node_rect([p.x, p.y], n.out.len());
                    self.drawn_before
                        .get(&n.name)
                        .map_or(estimate, |r| Rect::from_min_size(p, r.size()))
                })
                .chain(self.frames.iter().map(|f| f.rect))
                .collect();
            *to_global = layout::fit(&rects, view);
            self.fitted_to = Some(*to_global);
        }
    }

    fn show_node_menu(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        self.state_menu(node, ui, snarl);
    }

    fn has_dropped_wire_menu(&mut self, src: AnyPins, _snarl: &mut Snarl<StateNode>) -> bool {
        matches!(src, AnyPins::Out(_))
    }

    /// A wire dropped on a state (not only on its input pin) connects to it; dropped on
    /// empty canvas, it offers the states to connect to.
    fn show_dropped_wire_menu(
        &mut self,
        pos: egui::Pos2,
        ui: &mut egui::Ui,
        src: AnyPins,
        snarl: &mut Snarl<StateNode>,
    ) {
        let AnyPins::Out(pins) = src else {
            ui.close();
            return;
        };
        let pins = pins.to_vec();
        let on = self
            .drawn_before
            .iter()
            .find(|(name, r)| name.as_str() != "any" && r.expand(4.0).contains(pos))
            .map(|(name, _)| name.clone());
        if let Some(target) = on {
            self.connect_pins(&pins, &target, snarl);
            ui.close();
            return;
        }
        ui.label(RichText::new("Transition to").weak());
        let mut names: Vec<String> = snarl
            .nodes()
            .filter(|n| !n.any)
            .map(|n| n.name.clone())
            .collect();
        names.sort();
        for name in names {
            if ui.button(&name).clicked() {
                self.connect_pins(&pins, &name, snarl);
                ui.close();
            }
        }
        let existing: Vec<usize> = pins
            .iter()
            .filter_map(|p| snarl[p.node].out.get(p.output).map(|e| e.index))
            .collect();
        if !existing.is_empty() {
            ui.separator();
            if ui.button("Delete the transition").clicked() {
                let mut indices = existing;
                // Highest first, so earlier removals do not shift later indices.
                indices.sort_unstable_by(|a, b| b.cmp(a));
                self.edits
                    .extend(indices.into_iter().map(Edit::RemoveTransition));
                ui.close();
            }
        }
    }

    fn has_graph_menu(&mut self, _pos: egui::Pos2, _snarl: &mut Snarl<StateNode>) -> bool {
        true
    }

    fn show_graph_menu(
        &mut self,
        pos: egui::Pos2,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        if ui.button("Add state").clicked() {
            let taken: Vec<String> = snarl.nodes().map(|n| n.name.clone()).collect();
            let name = (1..=taken.len() + 1)
                .map(|i| format!("state_{i}"))
                .find(|n| !taken.contains(n))
                .unwrap_or_default();
            // At the cursor, where the menu was opened.
            self.placements.push((name.clone(), pos));
            self.edits.push(Edit::AddState(name));
            ui.close();
        }
    }
}
