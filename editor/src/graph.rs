//! The state machine as a node graph (egui-snarl): states are nodes, each transition is
//! an output pin labelled with its editable guard and priority and wired to its target;
//! the last pin of every node makes a new transition when dragged onto a state.

use std::collections::HashMap;

use egui::{Color32, RichText};
use egui_snarl::ui::{PinInfo, SnarlViewer, SnarlWidget};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use toml_edit::{DocumentMut, Item};

use super::document::{Layout, SpeciesDoc};
use super::edit::{Edit, NEW_GUARD};
use super::layout;

/// One transition leaving a node.
#[derive(Debug, Clone, PartialEq)]
pub struct OutEdge {
    /// Index in `[[transitions]]`.
    pub index: usize,
    /// Target state.
    pub to: String,
    /// Guard text being edited.
    pub when: String,
    /// Priority.
    pub priority: i32,
}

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
    /// The state picked in the graph, for the inspector.
    pub selected_state: Option<String>,
    /// Whether the user moved a node in the last frame.
    pub moved: bool,
    /// Fit every node in the view at the next frame (on opening, on `F` or the button).
    pub fit_pending: bool,
}

impl std::fmt::Debug for GraphView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GraphView")
            .field("selected_state", &self.selected_state)
            .finish_non_exhaustive()
    }
}

/// States and transitions as written, read leniently from the TOML document so that a
/// file with semantic errors still draws.
#[must_use]
pub fn read_machine(doc: &DocumentMut) -> (Vec<String>, Vec<(String, OutEdge)>) {
    let states: Vec<String> = doc
        .get("states")
        .and_then(Item::as_table_like)
        .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
        .unwrap_or_default();
    let mut transitions = Vec::new();
    if let Some(list) = doc.get("transitions").and_then(Item::as_array_of_tables) {
        for (index, t) in list.iter().enumerate() {
            let s = |k: &str| {
                t.get(k)
                    .and_then(Item::as_str)
                    .unwrap_or_default()
                    .to_owned()
            };
            let priority = t
                .get("priority")
                .and_then(Item::as_integer)
                .and_then(|p| i32::try_from(p).ok())
                .unwrap_or(0);
            transitions.push((
                s("from"),
                OutEdge {
                    index,
                    to: s("to"),
                    when: s("when"),
                    priority,
                },
            ));
        }
    }
    (states, transitions)
}

impl GraphView {
    /// The names of the states on the graph, in node order.
    #[must_use]
    pub fn state_names(&self) -> Vec<String> {
        self.snarl
            .node_ids()
            .filter(|(_, n)| !n.any)
            .map(|(_, n)| n.name.clone())
            .collect()
    }

    /// Lays every state out again in layers from the initial state (an edit of the
    /// layout, saved with it), and fits the view to it.
    pub fn auto_layout(&mut self, doc: &mut SpeciesDoc) {
        let Some(shown) = doc.shown() else { return };
        doc.layout = layered_of(shown);
        doc.layout_changed();
        self.built_from.clear();
        self.fit_pending = true;
    }

    /// Rebuilds the nodes and wires if the document changed since the last frame.
    pub fn sync(&mut self, doc: &SpeciesDoc) {
        if self.built_from == doc.text() {
            return;
        }
        // A species seen for the first time is fitted to the view.
        self.fit_pending |= self.built_from.is_empty();
        doc.text().clone_into(&mut self.built_from);
        // A variant's graph is the merged machine: its parent's states and transitions too.
        let Some(parsed) = doc.shown() else {
            return;
        };
        let (states, transitions) = read_machine(parsed);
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
            layered_of(parsed)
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
        let view = ui.available_rect_before_wrap();
        let mut viewer = Viewer {
            info,
            edits: Vec::new(),
            selected: &mut self.selected_state,
            fit: self.fit_pending.then_some(view),
            placements: Vec::new(),
        };
        SnarlWidget::new()
            .id_salt("state-graph")
            .show(&mut self.snarl, &mut viewer, ui);
        self.fit_pending = false;
        let edits = viewer.edits;
        // New and duplicated states where they were asked for, on free ground.
        let rows_of = |name: &str| {
            self.snarl
                .nodes()
                .find(|n| n.name == name)
                .map_or(0, |n| n.out.len())
        };
        for (name, at) in viewer.placements {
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
        edits
    }
}

/// The layered layout of the machine written in `doc`: its states, `any` when a
/// transition leaves from it, each with its transition rows.
fn layered_of(doc: &DocumentMut) -> Layout {
    let (states, transitions) = read_machine(doc);
    let rows = |name: &str| transitions.iter().filter(|(f, _)| f == name).count();
    let mut sized: Vec<(String, usize)> = states.iter().map(|n| (n.clone(), rows(n))).collect();
    if transitions.iter().any(|(f, _)| f == "any") {
        sized.push(("any".into(), rows("any")));
    }
    let edges: Vec<(String, String)> = transitions
        .iter()
        .map(|(f, e)| (f.clone(), e.to.clone()))
        .collect();
    let initial = doc
        .get("initial_state")
        .and_then(Item::as_str)
        .unwrap_or_default();
    layout::layered(&sized, &edges, initial)
}

struct Viewer<'a> {
    info: &'a GraphInfo,
    edits: Vec<Edit>,
    selected: &'a mut Option<String>,
    /// The canvas to fit every node into this frame, if asked.
    fit: Option<egui::Rect>,
    /// New states and where they go, in graph coordinates.
    placements: Vec<(String, egui::Pos2)>,
}

const FLASH: Color32 = Color32::from_rgb(250, 210, 60);
const ACTIVE: Color32 = Color32::from_rgb(90, 200, 120);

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
        if ui.selectable_label(selected, text).clicked() && !n.any {
            *self.selected = Some(n.name.clone());
        }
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
        _pin: &InPin,
        _ui: &mut egui::Ui,
        _snarl: &mut Snarl<StateNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        PinInfo::circle()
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
        let node = &mut snarl[pin.id.node];
        let Some(edge) = node.out.get_mut(pin.id.output) else {
            ui.label(RichText::new("new transition ->").weak())
                .on_hover_text("drag from here onto a state");
            return PinInfo::triangle();
        };
        let flashing = self.info.flash == Some(edge.index);
        let error = self.info.transition_errors.get(&edge.index);
        // Outputs lay out right to left: the priority sits by the pin, the guard before it.
        let priority = ui.add(egui::DragValue::new(&mut edge.priority).prefix("p "));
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
        if edge.to == node.name {
            ui.label("self")
                .on_hover_text("a self-transition: re-enters the state, resetting time_in_state");
        }
        let pin_info = PinInfo::circle();
        if flashing {
            pin_info.with_fill(FLASH)
        } else {
            pin_info
        }
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<StateNode>) {
        let target = snarl[to.id.node].name.clone();
        let source = &snarl[from.id.node];
        match source.out.get(from.id.output) {
            Some(edge) => self.edits.push(Edit::Retarget {
                index: edge.index,
                to: target,
            }),
            None => self.edits.push(Edit::AddTransition {
                from: source.name.clone(),
                to: target,
                when: NEW_GUARD.into(),
            }),
        }
    }

    fn disconnect(&mut self, from: &OutPin, _to: &InPin, snarl: &mut Snarl<StateNode>) {
        if let Some(edge) = snarl[from.id.node].out.get(from.id.output) {
            self.edits.push(Edit::RemoveTransition(edge.index));
        }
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
        if let Some(view) = self.fit.take() {
            let rects: Vec<egui::Rect> = snarl
                .nodes_pos()
                .map(|(p, n)| layout::node_rect([p.x, p.y], n.out.len()))
                .collect();
            *to_global = layout::fit(&rects, view);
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
