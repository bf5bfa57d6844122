//! The state machine as a node graph (egui-snarl): states are nodes, each transition is
//! an output pin labelled with its editable guard and priority and wired to its target;
//! the last pin of every node makes a new transition when dragged onto a state.
//!
//! Three jobs, one file each: this module is the view model (the nodes and wires built
//! from the document, fitting, zooming, placing, what a drop connects); `viewer.rs` is
//! the graph widget's viewer (how each node, pin and menu is drawn); `wires.rs` routes
//! and draws the wires and their labels; `frames.rs` makes the parents' frames.

mod frames;
mod viewer;
mod wires;

use std::collections::HashMap;

use egui::{Color32, Pos2, Rect};
use egui_snarl::ui::{SnarlStyle, SnarlWidget, WireStyle};
use egui_snarl::{InPinId, NodeId, OutPinId, Snarl};
use toml_edit::{DocumentMut, Item};

use super::document::SpeciesDoc;
use super::edit::{Edit, NEW_GUARD};
use super::layout;
use super::layout::Layout;
use super::machine::{OutEdge, read_machine, state_strings};
use super::route::Routed;

use frames::group_frames;
use viewer::{GuardFields, Viewer};
use wires::{PinSpot, PinSpots, RouteKey, draw_wires};

/// The largest zoom.
const MAX_SCALE: f32 = 2.0;
/// The wires and frame of a state without a `color`.
const NO_COLOUR: Color32 = Color32::from_rgb(120, 140, 175);

/// A node: a state, or the `any` pseudo-state.
#[derive(Debug, Clone, PartialEq)]
pub struct StateNode {
    /// State name (`any` for the pseudo-state).
    pub name: String,
    /// Whether this is `any`.
    pub any: bool,
    /// Transitions out of it, in file order.
    pub out: Vec<OutEdge>,
    /// Its note (`# note:` comments above it in the file), shown under its rows.
    pub note: Option<String>,
}

/// The transitions of `machine` (`(from, edge)`, as read) that leave `name`.
fn leaving<'a>(
    machine: &'a [(String, OutEdge)],
    name: &'a str,
) -> impl Iterator<Item = &'a OutEdge> + 'a {
    machine
        .iter()
        .filter(move |(f, _)| f == name)
        .map(|(_, e)| e)
}

/// How many characters the longest guard of `edges` has.
fn longest_guard<'a>(edges: impl IntoIterator<Item = &'a OutEdge>) -> usize {
    edges
        .into_iter()
        .map(|e| e.when.chars().count())
        .max()
        .unwrap_or(0)
}

/// What the graph shows besides the file: live state of the preview, diagnostics.
#[derive(Debug, Default)]
pub struct GraphInfo {
    /// Active state of the selected fish.
    pub active: Option<String>,
    /// Fish per state in the preview; a parent counts the fish in any of its children.
    pub counts: HashMap<String, usize>,
    /// The transition that just fired for the selected fish.
    pub flash: Option<usize>,
    /// Diagnostics per transition index.
    pub transition_errors: HashMap<usize, String>,
    /// Diagnostics per state.
    pub state_errors: HashMap<String, String>,
    /// The initial state.
    pub initial: String,
    /// The states their parents start in (each parent's `initial`).
    pub initial_children: std::collections::HashSet<String>,
    /// The states with children.
    pub parents: std::collections::HashSet<String>,
}

/// A clipboard action asked for in the graph, on these states (the graph panel carries
/// it out).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ClipAsk {
    /// Copy them to the clipboard.
    Copy(Vec<String>),
    /// Copy them, then remove them.
    Cut(Vec<String>),
    /// Paste a copy of them beside them.
    Duplicate(Vec<String>),
    /// Paste this text from the clipboard.
    Paste(String),
}

/// How much one press of `+` (or the button) zooms in, and `-` out.
pub const ZOOM_STEP: f32 = 1.25;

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
    /// Bring this state to the middle of the canvas at the next frame.
    pub frame_pending: Option<String>,
    /// What the search field holds.
    pub query: String,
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
    /// What the routed wires cover, in graph coordinates: a fit shows them too.
    wire_bounds: Option<Rect>,
    /// How many characters the species' longest guard has: every node's guard fields
    /// are as wide as it.
    guard_chars: usize,
    /// Where the output pins were drawn last frame.
    out_pins: Vec<(OutPinId, Pos2)>,
    /// The output pin a wire is being dragged from, when the drag began on one.
    wire_from: Option<OutPinId>,
    /// The canvas, on screen, as last drawn (none before the first frame).
    canvas: Option<Rect>,
    /// The states picked in the widget (a box drawn with shift, a shift-click on a
    /// node's body), by name.
    picked: Vec<String>,

    /// The clipboard action asked for this frame, for the panel to carry out.
    pub clip: Option<ClipAsk>,
    /// Edits asked for from the keyboard this frame (group, ungroup).
    key_edits: Vec<Edit>,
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

    /// Where, on screen, `state` was drawn last frame.
    #[must_use]
    pub fn state_rect(&self, state: &str) -> Option<Rect> {
        let r = self.rects.get(state)?;
        Some(Rect::from_min_max(
            self.to_screen * r.min,
            self.to_screen * r.max,
        ))
    }

    /// The note shown in a state's node, if it has one.
    #[must_use]
    pub fn note(&self, state: &str) -> Option<&str> {
        self.snarl
            .nodes()
            .find(|n| n.name == state)
            .and_then(|n| n.note.as_deref())
    }

    /// The graph's canvas, on screen, as last drawn.
    #[must_use]
    pub fn canvas(&self) -> Rect {
        self.canvas.unwrap_or(Rect::NOTHING)
    }

    /// The size a node of `rows` transitions takes on the canvas, at most.
    fn node_size(&self, rows: usize) -> egui::Vec2 {
        layout::node_size(rows, self.guard_chars)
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
        // Where each node is on the canvas now: a layout that moves none is no edit.
        let now: Layout = self
            .snarl
            .nodes_pos()
            .map(|(pos, node)| (node.name.clone(), [pos.x, pos.y]))
            .collect();
        let moves = laid.iter().any(|(name, to)| {
            now.get(name)
                .is_some_and(|at| (at[0] - to[0]).abs() > 0.5 || (at[1] - to[1]).abs() > 0.5)
        });
        self.fit_pending = true;
        if !moves {
            return;
        }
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
        let mut notes = crate::notes::notes(parsed);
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
        self.guard_chars = longest_guard(transitions.iter().map(|(_, e)| e));
        let guard_chars = self.guard_chars;
        let size = |name: &str| layout::node_size(leaving(&transitions, name).count(), guard_chars);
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
                            size,
                            egui::pos2(wanted[0], wanted[1]),
                            size(name),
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
                    note: notes.remove(name),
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
        self.read_keys(ui);
        // What is in sight of the canvas (a row above it may be wider than the panel).
        let view = ui.available_rect_before_wrap().intersect(ui.clip_rect());
        if self.fitted.is_some_and(|(_, v)| v != view) {
            self.fit_pending = true;
        }
        let (released, pointer) = self.watch_wire_drag(ui);
        // A wire released over a state is connected by `drop_on_state` below: the
        // widget must not also open its menu for a drop on the canvas.
        let released_over_state = released
            && pointer.is_some_and(|at| {
                self.rects
                    .iter()
                    .any(|(name, r)| name != "any" && r.contains(at))
            });
        self.canvas = Some(view);
        let frames = group_frames(&self.nesting, &self.rects, &self.colours);
        let guards = GuardFields::measure(ui, self.snarl.nodes().flat_map(|n| &n.out));
        let mut viewer = Viewer {
            info,
            dragging: self.wire_from,
            edits: Vec::new(),
            clip: None,
            picked: &self.picked,

            selected: &mut self.selected_state,
            fit: self.fit_pending.then_some(view),
            zoom: self.zoom_pending.take().map(|f| (f, view.center())),
            frame: self.frame_pending.take().map(|s| (s, view)),
            drawn_before: &self.rects,
            wire_bounds: self.wire_bounds,
            guards: &guards,
            guard_chars: self.guard_chars,
            released_over_state,
            placements: Vec::new(),
            frames: &frames,
            colours: &self.colours,
            spots: PinSpots::default(),
            rects: HashMap::new(),
            seen: None,
            fitted_to: None,
        };
        let widget = SnarlWidget::new()
            .id_salt("state-graph")
            .style(graph_style());
        widget.show(&mut self.snarl, &mut viewer, ui);
        self.fit_pending = false;
        let Viewer {
            edits: mut from_viewer,
            clip,
            placements,
            spots,
            rects: drawn,
            seen,
            fitted_to,
            ..
        } = viewer;
        self.clip = self.clip.take().or(clip);
        let mut edits = std::mem::take(&mut self.key_edits);
        edits.append(&mut from_viewer);
        self.picked = widget
            .get_selected_nodes(ui)
            .into_iter()
            .filter_map(|id| self.snarl.get_node(id))
            .filter(|n| !n.any)
            .map(|n| n.name.clone())
            .collect();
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
        let frames: Vec<Rect> = frames.iter().map(|f| f.rect).collect();
        let wires = self.routed_wires(ui, (&drawn, &frames), &spots, view);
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

    /// The wires as routed this frame; a view still as fitted is fitted again when they
    /// reach out of the canvas `view` (a fit takes them in).
    fn routed_wires(
        &mut self,
        ui: &egui::Ui,
        (drawn, frames): (&HashMap<NodeId, Rect>, &[Rect]),
        spots: &HashMap<PinSpot, Pos2>,
        view: Rect,
    ) -> Vec<wires::DrawnWire> {
        let covered = self.wire_bounds;
        let wires = self.wires(drawn, frames, spots);
        let outside = self.wire_bounds.is_some_and(|b| {
            !view.contains_rect(Rect::from_min_max(
                self.to_screen * b.min,
                self.to_screen * b.max,
            ))
        });
        if self.fitted.is_some() && self.wire_bounds != covered && outside {
            self.fit_pending = true;
            ui.ctx().request_repaint();
        }
        wires
    }

    /// The graph's keys, when no text field has the keyboard: `F` fits, `+`/`=` and `-`
    /// zoom, and the clipboard's.
    fn read_keys(&mut self, ui: &egui::Ui) {
        if !ui.ctx().egui_wants_keyboard_input() {
            let (fit, zoom_in, zoom_out) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::F),
                    i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals),
                    i.key_pressed(egui::Key::Minus),
                )
            });
            self.fit_pending |= fit;
            self.clip = self.clip.take().or_else(|| self.clip_keys(ui));
            self.group_keys(ui);
            if zoom_in {
                self.zoom_pending = Some(ZOOM_STEP);
            } else if zoom_out {
                self.zoom_pending = Some(1.0 / ZOOM_STEP);
            }
        }
    }

    /// The states a copy takes: those picked in the widget, unless a state outside them
    /// was selected (clicked) since, which is then taken alone.
    #[must_use]
    pub fn picked(&self) -> Vec<String> {
        match &self.selected_state {
            Some(s) if !self.picked.contains(s) => vec![s.clone()],
            _ => self.picked.clone(),
        }
    }

    /// Ctrl+G groups the picked states under a new parent; Ctrl+Shift+G ungroups the
    /// selected parent.
    fn group_keys(&mut self, ui: &egui::Ui) {
        let (group, ungroup) = ui.input_mut(|i| {
            let ungroup = i.consume_key(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::G,
            );
            (
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::G),
                ungroup,
            )
        });
        let picked = self.picked();
        if group && !picked.is_empty() {
            self.key_edits.push(Edit::Group {
                states: picked,
                parent: new_group_name(&self.snarl),
            });
        } else if ungroup && let Some(parent) = self.selected_state.clone() {
            self.key_edits.push(Edit::Ungroup(parent));
        }
    }

    /// Copy, cut and paste from the keyboard (the platform's Copy, Cut and Paste
    /// events) and Ctrl+D, for the graph when no text field has the keyboard.
    fn clip_keys(&self, ui: &egui::Ui) -> Option<ClipAsk> {
        let picked = self.picked();
        ui.input_mut(|i| {
            if i.consume_key(egui::Modifiers::COMMAND, egui::Key::D) && !picked.is_empty() {
                return Some(ClipAsk::Duplicate(picked.clone()));
            }
            i.events.iter().find_map(|e| match e {
                egui::Event::Copy if !picked.is_empty() => Some(ClipAsk::Copy(picked.clone())),
                egui::Event::Cut if !picked.is_empty() => Some(ClipAsk::Cut(picked.clone())),
                egui::Event::Paste(text) => Some(ClipAsk::Paste(text.clone())),
                _ => None,
            })
        })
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
        let size_of = |name: &str| {
            let rows = self
                .snarl
                .nodes()
                .find(|n| n.name == name)
                .map_or(0, |n| n.out.len());
            self.node_size(rows)
        };
        for (name, at) in placements {
            let spot = layout::free_spot(layout, size_of, at, self.node_size(0));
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

/// A name for a new parent no state has: `group_1`, `group_2`, ...
fn new_group_name(snarl: &Snarl<StateNode>) -> String {
    let taken: Vec<&str> = snarl.nodes().map(|n| n.name.as_str()).collect();
    (1..=taken.len() + 1)
        .map(|i| format!("group_{i}"))
        .find(|n| !taken.contains(&n.as_str()))
        .unwrap_or_default()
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
    // Pins on the frame's edge: placed inside it, the widget (egui-snarl 0.12) reserves
    // each output pin's room to the right of its row, which pushes every row after the
    // first under its pin (the second row's priority box was cut).
    style.pin_placement = Some(egui_snarl::ui::PinPlacement::Edge);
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
    let rows = |name: &str| leaving(&transitions, name).count();
    let guard_chars = longest_guard(transitions.iter().map(|(_, e)| e));
    let parents = state_strings(doc, "parent");
    let initials = state_strings(doc, "initial");
    let mut nodes: Vec<layout::Node> = states
        .iter()
        .map(|n| layout::Node {
            name: n.clone(),
            rows: rows(n),
            guard_chars,
            parent: parents.get(n).cloned(),
            initial: initials.get(n).cloned(),
        })
        .collect();
    if transitions.iter().any(|(f, _)| f == "any") {
        nodes.push(layout::Node {
            guard_chars,
            ..layout::Node::top("any", rows("any"))
        });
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

#[cfg(test)]
mod tests {
    //! The view model on its own: what it builds from a document, what a drop asks for,
    //! and when a layout is an edit.

    use super::*;

    const MACHINE: &str = r#"
initial_state = "calm"

[states.calm]
[states.alert]
[states.flee]
parent = "alert"
[states.hide]
parent = "alert"

[states.alert_group]

[[transitions]]
from = "calm"
to = "flee"
when = "fear > 0.5"

[[transitions]]
from = "flee"
to = "hide"
when = "time_in_state > 2"

[[transitions]]
from = "any"
to = "calm"
when = "fear < 0.1"
"#;

    fn doc(text: &str) -> DocumentMut {
        text.parse().expect("a TOML document")
    }

    #[test]
    fn every_state_gets_a_place_and_any_only_when_a_transition_leaves_it() {
        let laid = layered_of(&doc(MACHINE), 1.6);
        for name in ["calm", "alert", "flee", "hide", "alert_group", "any"] {
            assert!(laid.contains_key(name), "{name} placed: {laid:?}");
        }
        let without_any = MACHINE.replace("from = \"any\"", "from = \"hide\"");
        assert!(!layered_of(&doc(&without_any), 1.6).contains_key("any"));
    }

    #[test]
    fn a_new_transition_pin_adds_a_false_transition_and_a_wired_one_retargets() {
        let mut snarl = Snarl::new();
        let calm = snarl.insert_node(
            Pos2::ZERO,
            StateNode {
                name: "calm".into(),
                any: false,
                out: vec![OutEdge {
                    index: 0,
                    to: "flee".into(),
                    when: "fear > 0.5".into(),
                    on: String::new(),
                    priority: 0,
                }],
                note: None,
            },
        );
        let wired = OutPinId {
            node: calm,
            output: 0,
        };
        let new = OutPinId {
            node: calm,
            output: 1,
        };
        assert_eq!(
            connect_edits(&[wired], "hide", &snarl),
            vec![Edit::Retarget {
                index: 0,
                to: "hide".into()
            }]
        );
        assert_eq!(
            connect_edits(&[new], "hide", &snarl),
            vec![Edit::AddTransition {
                from: "calm".into(),
                to: "hide".into(),
                when: NEW_GUARD.into()
            }]
        );
    }

    #[test]
    fn two_views_are_the_same_within_the_widget_s_round_trip() {
        let a = egui::emath::TSTransform::new(egui::vec2(10.0, 20.0), 1.5);
        let nudged = egui::emath::TSTransform::new(egui::vec2(10.2, 20.1), 1.500_01);
        let moved = egui::emath::TSTransform::new(egui::vec2(12.0, 20.0), 1.5);
        let zoomed = egui::emath::TSTransform::new(egui::vec2(10.0, 20.0), 1.6);
        assert!(same_view(a, nudged));
        assert!(!same_view(a, moved));
        assert!(!same_view(a, zoomed));
    }

    #[test]
    fn an_auto_layout_is_an_edit_only_when_it_moves_a_node() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let path = dir.path().join("machine.toml");
        std::fs::write(&path, MACHINE).expect("written");
        let mut doc = SpeciesDoc::open(&path).expect("opened");
        let mut graph = GraphView::default();
        graph.sync(&doc, 1.6);
        // The nodes stand where the layered layout put them: laying out again moves none.
        graph.auto_layout(&mut doc, 1.6);
        assert!(!doc.is_dirty(), "nothing moved, nothing to save");
        // A node placed elsewhere (as a saved layout would): the layout puts it back, as
        // an edit.
        doc.layout.insert("calm".into(), [900.0, 900.0]);
        let mut graph = GraphView::default();
        graph.sync(&doc, 1.6);
        graph.auto_layout(&mut doc, 1.6);
        assert!(doc.is_dirty(), "the moved node was put back");
    }
}
