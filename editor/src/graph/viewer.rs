//! The graph widget's viewer: how each state's node, its pins and menus are drawn, and
//! what a click, a drag or a drop on them asks for.

use std::collections::HashMap;

use egui::{Color32, Painter, Pos2, Rect, RichText, Stroke};
use egui_snarl::ui::{AnyPins, BackgroundPattern, PinInfo, SnarlStyle, SnarlViewer};
use egui_snarl::{InPin, NodeId, OutPin, OutPinId, Snarl};

use super::frames::GroupFrame;
use super::wires::{Pin, PinSpot, PinSpots};
use super::{ClipAsk, GraphInfo, MAX_SCALE, NO_COLOUR, StateNode, connect_edits, new_group_name};
use crate::edit::Edit;
use crate::layout;

/// Makes a clipboard action of the states it is on.
type Ask = fn(Vec<String>) -> ClipAsk;

pub(super) struct Viewer<'a> {
    pub(super) info: &'a GraphInfo,
    /// The output pin a wire is being dragged from: its wire shows while it moves.
    pub(super) dragging: Option<OutPinId>,
    pub(super) edits: Vec<Edit>,
    /// A copy, cut or duplicate asked for from a state's menu.
    pub(super) clip: Option<ClipAsk>,
    /// The states picked (a box, shift-clicks), as of last frame.
    pub(super) picked: &'a [String],

    pub(super) selected: &'a mut Option<String>,
    /// The canvas to fit every node into this frame, if asked.
    pub(super) fit: Option<egui::Rect>,
    /// A zoom asked for this frame: its factor and the point it keeps in place.
    pub(super) zoom: Option<(f32, Pos2)>,
    /// A state to bring to the middle of this canvas this frame (a search's hit).
    pub(super) frame: Option<(String, Rect)>,
    /// Where each state was drawn last frame (its real size, for a fit).
    pub(super) drawn_before: &'a HashMap<String, Rect>,
    /// How wide the guard fields are.
    pub(super) guards: &'a GuardFields,
    /// How many characters the species' longest guard has (the layout's width).
    pub(super) guard_chars: usize,
    /// What the wires covered last frame (a fit keeps them in the canvas too).
    pub(super) wire_bounds: Option<Rect>,
    /// Whether the primary button was released over a state this frame (a wire dropped
    /// there is connected to it, with no menu).
    pub(super) released_over_state: bool,
    /// New states and where they go, in graph coordinates.
    pub(super) placements: Vec<(String, egui::Pos2)>,
    /// The groups' frames, painted under the nodes.
    pub(super) frames: &'a [GroupFrame],
    /// Each state's colour.
    pub(super) colours: &'a HashMap<String, Color32>,
    /// Where the pins were drawn this frame.
    pub(super) spots: PinSpots,
    /// Where the nodes were drawn this frame.
    pub(super) rects: HashMap<NodeId, Rect>,
    /// The view's transform this frame, as the user left it.
    pub(super) seen: Option<egui::emath::TSTransform>,
    /// The transform a fit gave this frame.
    pub(super) fitted_to: Option<egui::emath::TSTransform>,
}

impl Viewer<'_> {
    /// A state's menu: make it initial, duplicate it, delete it.
    fn state_menu(&mut self, node: NodeId, ui: &mut egui::Ui, snarl: &mut Snarl<StateNode>) {
        let name = snarl[node].name.clone();
        if ui.button("Set as initial state").clicked() {
            self.edits.push(Edit::SetInitial(name.clone()));
            ui.close();
        }
        // On a state among the picked ones, the menu acts on all of them.
        let states = if self.picked.contains(&name) {
            self.picked.to_vec()
        } else {
            vec![name.clone()]
        };
        let asks: [(&str, Ask, &str); 3] = [
            (
                "Copy",
                ClipAsk::Copy,
                "Ctrl+C: with its children, transitions and what they read, as TOML",
            ),
            ("Cut", ClipAsk::Cut, "Ctrl+X"),
            (
                "Duplicate",
                ClipAsk::Duplicate,
                "Ctrl+D: a copy beside it, transitions kept",
            ),
        ];
        for (label, ask, hint) in asks {
            if ui.button(label).on_hover_text(hint).clicked() {
                self.clip = Some(ask(states.clone()));
                ui.close();
            }
        }
        if ui
            .button("Group into a new parent")
            .on_hover_text("Ctrl+G: the picked states (siblings) under a new parent state")
            .clicked()
        {
            self.edits.push(Edit::Group {
                parent: new_group_name(snarl),
                states,
            });
            ui.close();
        }
        if self.info.parents.contains(&name)
            && ui
                .button("Ungroup")
                .on_hover_text("Ctrl+Shift+G: its children take its place, with its transitions")
                .clicked()
        {
            self.edits.push(Edit::Ungroup(name.clone()));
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

/// How wide the guard fields are drawn, and which guards are wider still.
#[derive(Debug, Default)]
pub(super) struct GuardFields {
    /// Every guard field's width: the species' widest guard in the theme's body font
    /// with the field's margins, within the layout's bounds.
    pub(super) width: f32,
    /// The transitions whose guard is wider than that (cut in its field; its hover shows
    /// it whole).
    pub(super) cut: Vec<usize>,
}

impl GuardFields {
    /// The guard fields of `edges`, measured as `ui` draws text.
    pub(super) fn measure<'e>(
        ui: &egui::Ui,
        edges: impl IntoIterator<Item = &'e crate::machine::OutEdge>,
    ) -> Self {
        let font = egui::TextStyle::Body.resolve(ui.style());
        let widths: Vec<(usize, f32)> = edges
            .into_iter()
            .map(|e| {
                let text =
                    ui.painter()
                        .layout_no_wrap(e.when.clone(), font.clone(), Color32::WHITE);
                (e.index, text.size().x + layout::GUARD_MARGIN)
            })
            .collect();
        let widest = widths.iter().map(|(_, w)| *w).fold(0.0, f32::max);
        let width = widest.clamp(layout::GUARD_FIELD, layout::GUARD_FIELD_MAX);
        let cut = widths
            .into_iter()
            .filter(|(_, w)| *w > width)
            .map(|(i, _)| i)
            .collect();
        Self { width, cut }
    }
}

const FLASH: Color32 = Color32::from_rgb(250, 210, 60);
/// A note's slip, and its text.
const NOTE_SLIP: Color32 = Color32::from_rgb(240, 214, 110);
const NOTE_INK: Color32 = Color32::from_rgb(40, 34, 20);
/// Most lines of a note its node shows (the form and the hover hold all of it).
const NOTE_LINES: usize = 3;
const ACTIVE: Color32 = Color32::from_rgb(90, 200, 120);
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
        if n.name == self.info.initial || self.info.initial_children.contains(&n.name) {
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
        let selected =
            self.selected.as_deref() == Some(n.name.as_str()) || self.picked.contains(&n.name);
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
            ui.label(RichText::new(format!("{count} fish")).weak())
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
        let width = self.guards.width;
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
            .desired_width(width)
            .hint_text("guard");
        if error.is_some() {
            field = field.text_color(Color32::LIGHT_RED);
        }
        // Every row's field as wide as the node's widest guard, so the rows line up by
        // the pins and no guard is cut (but one longer than the widest field).
        let guard = ui.add_sized([width, ui.spacing().interact_size.y], field);
        if guard.changed() {
            self.edits.push(Edit::SetGuard {
                index: edge.index,
                when: edge.when.clone(),
            });
        }
        if let Some(e) = error {
            guard.on_hover_text(e);
            ui.label(RichText::new("⚠").color(Color32::LIGHT_RED));
        } else if self.guards.cut.contains(&edge.index) {
            guard.on_hover_text(edge.when.as_str());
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

    fn has_footer(&mut self, node: &StateNode) -> bool {
        node.note.is_some()
    }

    /// The state's note, on a yellow slip under its rows.
    fn show_footer(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        let Some(written) = &snarl[node].note else {
            return;
        };
        let lines: Vec<&str> = written.lines().take(NOTE_LINES).collect();
        let mut text = lines.join("\n");
        if written.lines().count() > NOTE_LINES {
            text.push_str(" …");
        }
        egui::Frame::new()
            .fill(NOTE_SLIP)
            .corner_radius(3.0)
            .inner_margin(egui::Margin::symmetric(6, 3))
            .show(ui, |ui| {
                ui.set_max_width(layout::node_size(0, 0).x - 24.0);
                ui.add(egui::Label::new(RichText::new(text).color(NOTE_INK)).wrap())
                    .on_hover_text(written.as_str());
            });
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
        if let Some((name, view)) = self.frame.take()
            && let Some((p, n)) = snarl.nodes_pos().find(|(_, n)| n.name == name)
        {
            // Where it was drawn (in graph coordinates), else where the layout puts it.
            let rect = self.drawn_before.get(&n.name).copied().unwrap_or_else(|| {
                layout::node_rect([p.x, p.y], layout::node_size(n.out.len(), self.guard_chars))
            });
            // Near enough to read it.
            let scaling = to_global.scaling.max(1.0);
            *to_global = egui::emath::TSTransform {
                scaling,
                translation: view.center().to_vec2() - rect.center().to_vec2() * scaling,
            };
        }
        if let Some(view) = self.fit.take() {
            // Each node at its size as drawn, with its group's frame and the wires
            // around them.
            let rects: Vec<egui::Rect> = snarl
                .nodes_pos()
                .map(|(p, n)| {
                    let estimate = layout::node_rect(
                        [p.x, p.y],
                        layout::node_size(n.out.len(), self.guard_chars),
                    );
                    self.drawn_before
                        .get(&n.name)
                        .map_or(estimate, |r| Rect::from_min_size(p, r.size()))
                })
                .chain(self.frames.iter().map(|f| f.rect))
                .chain(self.wire_bounds)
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
        matches!(src, AnyPins::Out(_)) && !self.released_over_state
    }

    /// A wire dropped on empty canvas offers the states to connect to, and makes nothing
    /// until one is chosen. (One dropped on a state connects without a menu; where the
    /// menu itself stands says nothing of where the wire was dropped.)
    fn show_dropped_wire_menu(
        &mut self,
        _pos: egui::Pos2,
        ui: &mut egui::Ui,
        src: AnyPins,
        snarl: &mut Snarl<StateNode>,
    ) {
        let AnyPins::Out(pins) = src else {
            ui.close();
            return;
        };
        let pins = pins.to_vec();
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
