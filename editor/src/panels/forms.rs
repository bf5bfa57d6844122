//! Forms for the selected species and state: every number of the body, perception,
//! motivations and behaviours; tags; state weights as sliders; transitions.

use egui::{Color32, RichText};
use shoal_schema::species::{BehaviourKind, MotivationModel};
use strum::IntoEnumIterator as _;
use toml_edit::{DocumentMut, Item, Value};

use crate::document::SpeciesDoc;
use crate::edit::{Edit, NEW_GUARD};
use crate::machine::read_machine;
use crate::text::drawable;

/// The items of a comma-separated list as typed, blanks dropped.
fn comma_separated(text: &str) -> Vec<String> {
    text.split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The hover text of a value a variant inherits.
fn inherited_note(file: &SpeciesDoc) -> String {
    format!(
        "inherited from `{}`; a change is written here, in this file, and overrides it",
        file.parent().unwrap_or("its parent")
    )
}

/// Where the key to reveal (a finding clicked) is kept until its field is drawn.
fn reveal_id() -> egui::Id {
    egui::Id::new("inspector-reveal")
}

/// Asks the forms to open the section holding `key` and scroll its field into sight.
pub fn reveal(ctx: &egui::Context, key: &str) {
    ctx.data_mut(|d| d.insert_temp(reveal_id(), key.to_owned()));
}

/// Whether the field to reveal is inside `section` (a section's header opens for it).
fn revealing(ui: &egui::Ui, section: &str) -> Option<bool> {
    let key: Option<String> = ui.data(|d| d.get_temp(reveal_id()));
    key.filter(|k| k.split('.').next() == Some(section))
        .map(|_| true)
}

/// A row's label, greyed with a note when the value is inherited; the field asked to be
/// revealed is scrolled into sight.
fn row_label(ui: &mut egui::Ui, text: &str, file: &SpeciesDoc, key: &str) -> egui::Response {
    let label = row_label_text(ui, text, file, key);
    let wanted: Option<String> = ui.data(|d| d.get_temp(reveal_id()));
    if wanted.as_deref() == Some(key) {
        label.scroll_to_me(Some(egui::Align::Center));
        ui.data_mut(|d| d.remove::<String>(reveal_id()));
    }
    label
}

fn row_label_text(ui: &mut egui::Ui, text: &str, file: &SpeciesDoc, key: &str) -> egui::Response {
    let path: Vec<&str> = key.split('.').collect();
    // A field with a finding says so where it is: its label in red, the finding beside
    // it (the help on hover).
    if let Some(d) = file.report.diagnostics.iter().find(|d| d.key == key) {
        let colour = if d.is_error() {
            Color32::LIGHT_RED
        } else {
            Color32::YELLOW
        };
        let label = ui.label(RichText::new(text).color(colour));
        // Cut to the room there is (the whole finding on hover and in the list below),
        // so that a long one never widens the panel.
        let message = drawable(&d.message);
        let note = ui.add(
            egui::Label::new(RichText::new(format!("⚠ {message}")).color(colour).small())
                .truncate(),
        );
        let hover = match &d.help {
            Some(help) => format!("{message}\n{}", drawable(help)),
            None => message,
        };
        note.on_hover_text(hover);
        return label;
    }
    if file.is_inherited(&path) {
        ui.label(RichText::new(format!("{text} (inherited)")).weak())
            .on_hover_text(inherited_note(file))
    } else {
        ui.label(text)
    }
}

/// The table at a key path, if there is one.
fn table_at<'d>(doc: &'d DocumentMut, path: &[&str]) -> Option<&'d dyn toml_edit::TableLike> {
    path.iter()
        .try_fold(doc.as_item(), |item, p| item.get(p))?
        .as_table_like()
}

/// Number fields of one table, as `(dotted key, value)`.
fn numbers(doc: &DocumentMut, path: &[&str]) -> Vec<(String, f64)> {
    let Some(table) = table_at(doc, path) else {
        return Vec::new();
    };
    table
        .iter()
        .filter_map(|(k, v)| {
            let n = match v.as_value()? {
                Value::Float(f) => *f.value(),
                #[expect(
                    clippy::cast_precision_loss,
                    reason = "small integers in species files"
                )]
                Value::Integer(i) => *i.value() as f64,
                _ => return None,
            };
            Some((format!("{}.{k}", path.join(".")), n))
        })
        .collect()
}

/// The numbers of the table at `path` that each fish draws for itself, as `(dotted key,
/// distribution)`, from the species as last validated (its own and those it inherits).
fn drawn_numbers(file: &SpeciesDoc, path: &[&str]) -> Vec<(String, String)> {
    let prefix = path.join(".");
    file.species
        .iter()
        .flat_map(|s| &s.variation)
        .filter_map(|v| {
            let key = v.key.to_string();
            let (parent, _) = key.rsplit_once('.')?;
            (parent == prefix).then(|| (key, v.distribution.to_toml()))
        })
        .collect()
}

/// The number fields and the numbers drawn per fish of the table at `path`.
fn number_rows(
    ui: &mut egui::Ui,
    doc: &DocumentMut,
    file: &SpeciesDoc,
    path: &[&str],
    edits: &mut Vec<Edit>,
) {
    let drawn = drawn_numbers(file, path);
    for (key, v) in numbers(doc, path) {
        if !drawn.iter().any(|(k, _)| *k == key) {
            number_row(ui, file, &key, v, edits);
        }
    }
    for (key, text) in &drawn {
        distribution_row(ui, file, key, text);
    }
}

/// A number drawn per fish: its distribution, as written (edited in the file).
fn distribution_row(ui: &mut egui::Ui, file: &SpeciesDoc, key: &str, text: &str) {
    let label = key.rsplit('.').next().unwrap_or(key);
    ui.horizontal(|ui| {
        row_label(ui, label, file, key);
        ui.monospace(format!("~ {text}")).on_hover_text(
            "drawn for each fish when it spawns; pick a fish in the preview to see its own value",
        );
    });
}

/// String-list fields of one table (`sees`, `fears`, `eats`…), as `(dotted key, items)`.
fn lists(doc: &DocumentMut, path: &[&str]) -> Vec<(String, String)> {
    let Some(table) = table_at(doc, path) else {
        return Vec::new();
    };
    table
        .iter()
        .filter_map(|(k, v)| {
            let array = v.as_array()?;
            if array.iter().any(|x| x.as_str().is_none()) && !array.is_empty() {
                return None;
            }
            let text = array
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join(", ");
            Some((format!("{}.{k}", path.join(".")), text))
        })
        .collect()
}

fn list_row(
    ui: &mut egui::Ui,
    file: &SpeciesDoc,
    key: &str,
    mut text: String,
    edits: &mut Vec<Edit>,
) {
    let label = key.rsplit('.').next().unwrap_or(key);
    ui.horizontal(|ui| {
        let l = row_label(ui, label, file, key);
        if ui
            .text_edit_singleline(&mut text)
            .labelled_by(l.id)
            .on_hover_text("tags, comma separated")
            .changed()
        {
            let items = comma_separated(&text);
            edits.push(Edit::SetList {
                key: key.to_owned(),
                items,
            });
        }
    });
}

/// The named guards, each an editable expression.
fn guards_section(ui: &mut egui::Ui, doc: &DocumentMut, file: &SpeciesDoc, edits: &mut Vec<Edit>) {
    egui::CollapsingHeader::new("guards")
        .open(revealing(ui, "guards"))
        .show(ui, |ui| {
            let names: Vec<String> = doc
                .get("guards")
                .and_then(Item::as_table_like)
                .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
                .unwrap_or_default();
            for name in names {
                let text = string_at(doc, &["guards", &name]);
                text_row(ui, file, &name, &format!("guards.{name}"), text, edits);
            }
        });
}

/// A one-line text field for the string at `key`.
fn text_row(
    ui: &mut egui::Ui,
    file: &SpeciesDoc,
    label: &str,
    key: &str,
    mut text: String,
    edits: &mut Vec<Edit>,
) {
    ui.horizontal(|ui| {
        let l = row_label(ui, label, file, key);
        if ui
            .text_edit_singleline(&mut text)
            .labelled_by(l.id)
            .changed()
        {
            edits.push(Edit::SetString {
                key: key.to_owned(),
                text: text.clone(),
            });
        }
    });
}

/// The state's note (kept in the file as `# note:` comments above it, shown on the
/// canvas over its node).
fn note_row(ui: &mut egui::Ui, doc: &DocumentMut, state: &str, edits: &mut Vec<Edit>) {
    let mut text = crate::notes::notes(doc).remove(state).unwrap_or_default();
    ui.horizontal(|ui| {
        let l = ui.label("Note");
        let field = egui::TextEdit::multiline(&mut text)
            .desired_rows(1)
            .hint_text("shown on the canvas, saved as # note: comments");
        if ui.add(field).labelled_by(l.id).changed() {
            edits.push(Edit::SetNote {
                state: state.to_owned(),
                text: text.clone(),
            });
        }
    });
}

/// The string at a dotted key path of `doc`, or empty.
fn string_at(doc: &DocumentMut, path: &[&str]) -> String {
    path.iter()
        .try_fold(doc.as_item(), |item, p| item.get(p))
        .and_then(Item::as_str)
        .unwrap_or_default()
        .to_owned()
}

/// The kinds of behaviour the schema declares, as written in files.
fn behaviour_kinds() -> Vec<&'static str> {
    BehaviourKind::iter().map(<&str>::from).collect()
}

/// The models of motivation the schema declares, as written in files.
fn motivation_models() -> Vec<&'static str> {
    MotivationModel::iter().map(<&str>::from).collect()
}

/// State of the "add a behaviour / motivation" rows, kept between frames.
#[derive(Debug, Default)]
pub struct AddForm {
    /// Name typed for a new behaviour.
    pub behaviour: String,
    /// Its kind.
    pub kind: usize,
    /// Name typed for a new motivation.
    pub motivation: String,
    /// Its model.
    pub model: usize,
}

fn number_row(ui: &mut egui::Ui, file: &SpeciesDoc, key: &str, value: f64, edits: &mut Vec<Edit>) {
    let label = key.rsplit('.').next().unwrap_or(key);
    #[expect(clippy::cast_possible_truncation, reason = "species numbers are f32")]
    let mut v = value as f32;
    ui.horizontal(|ui| {
        let l = row_label(ui, label, file, key);
        let speed = (v.abs() * 0.01).max(0.001);
        if ui
            .add(
                egui::DragValue::new(&mut v)
                    .speed(speed)
                    // What is typed stays until Enter or leaving the field, however
                    // invalid on the way (`0` on the way to `0.7`).
                    .update_while_editing(false),
            )
            .labelled_by(l.id)
            .changed()
        {
            edits.push(Edit::SetNumber {
                key: key.to_owned(),
                number: v,
            });
        }
    });
}

/// The "add a behaviour / motivation" row of one group.
fn add_row(ui: &mut egui::Ui, group: &str, add: &mut AddForm, edits: &mut Vec<Edit>) {
    let (name, choice, options, button): (&mut String, &mut usize, Vec<&str>, &str) =
        if group == "behaviours" {
            (
                &mut add.behaviour,
                &mut add.kind,
                behaviour_kinds(),
                "Add behaviour",
            )
        } else {
            (
                &mut add.motivation,
                &mut add.model,
                motivation_models(),
                "Add motivation",
            )
        };
    ui.horizontal(|ui| {
        let l = ui.label(if group == "behaviours" {
            "Behaviour name"
        } else {
            "Motivation name"
        });
        ui.add(egui::TextEdit::singleline(name).desired_width(90.0))
            .labelled_by(l.id);
        egui::ComboBox::from_label(if group == "behaviours" {
            "kind"
        } else {
            "model"
        })
        .selected_text(options[*choice])
        .show_ui(ui, |ui| {
            for (i, o) in options.iter().enumerate() {
                ui.selectable_value(choice, i, *o);
            }
        });
    });
    if ui.button(button).clicked() && !name.trim().is_empty() {
        let n = name.trim().to_owned();
        edits.push(if group == "behaviours" {
            Edit::AddBehaviour {
                name: n,
                kind: options[*choice].to_owned(),
            }
        } else {
            Edit::AddMotivation {
                name: n,
                model: options[*choice].to_owned(),
            }
        });
        name.clear();
    }
}

/// The species form: name, tags and every number of its tables.
pub fn species_form(
    ui: &mut egui::Ui,
    doc: &DocumentMut,
    file: &SpeciesDoc,
    add: &mut AddForm,
    edits: &mut Vec<Edit>,
) {
    if let Some(parent) = file.parent() {
        ui.label(
            RichText::new(format!(
                "A variant of `{parent}`: greyed values are inherited"
            ))
            .weak(),
        );
    }
    let mut display = doc
        .get("display_name")
        .and_then(Item::as_str)
        .unwrap_or_default()
        .to_owned();
    ui.horizontal(|ui| {
        let l = ui.label("Display name");
        if ui
            .text_edit_singleline(&mut display)
            .labelled_by(l.id)
            .changed()
        {
            edits.push(Edit::SetString {
                key: "display_name".into(),
                text: display.clone(),
            });
        }
    });
    let mut tags = doc
        .get("tags")
        .and_then(Item::as_array)
        .map(|a| {
            a.iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default();
    ui.horizontal(|ui| {
        let l = ui.label("Tags");
        if ui
            .text_edit_singleline(&mut tags)
            .labelled_by(l.id)
            .on_hover_text("comma separated, e.g. prey, tetra")
            .changed()
        {
            let items = comma_separated(&tags);
            edits.push(Edit::SetList {
                key: "tags".into(),
                items,
            });
        }
    });
    for section in ["body", "perception"] {
        egui::CollapsingHeader::new(section)
            .default_open(section == "body")
            .open(revealing(ui, section))
            .show(ui, |ui| {
                number_rows(ui, doc, file, &[section], edits);
                for (key, items) in lists(doc, &[section]) {
                    list_row(ui, file, &key, items, edits);
                }
                if section == "body" {
                    gait_rows(ui, doc, file, edits);
                }
            });
    }
    guards_section(ui, doc, file, edits);
    for group in ["motivations", "behaviours"] {
        egui::CollapsingHeader::new(group)
            .open(revealing(ui, group))
            .show(ui, |ui| {
                let names: Vec<String> = doc
                    .get(group)
                    .and_then(Item::as_table_like)
                    .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
                    .unwrap_or_default();
                for name in names {
                    let kind = doc
                        .get(group)
                        .and_then(|g| g.get(&name))
                        .and_then(|t| t.get("model").or_else(|| t.get("kind")))
                        .and_then(Item::as_str)
                        .unwrap_or("?")
                        .to_owned();
                    ui.label(RichText::new(format!("{name} ({kind})")).strong());
                    number_rows(ui, doc, file, &[group, &name], edits);
                    for (key, items) in lists(doc, &[group, &name]) {
                        list_row(ui, file, &key, items, edits);
                    }
                }
                add_row(ui, group, add, edits);
            });
    }
}

/// The body's gait, when the file declares one (`[body.gait]`): its kind and numbers.
fn gait_rows(ui: &mut egui::Ui, doc: &DocumentMut, file: &SpeciesDoc, edits: &mut Vec<Edit>) {
    let Some(gait) = table_at(doc, &["body", "gait"]) else {
        return;
    };
    let kind = gait
        .get("kind")
        .and_then(Item::as_str)
        .unwrap_or("?")
        .to_owned();
    ui.label(RichText::new(format!("gait ({kind})")).strong());
    number_rows(ui, doc, file, &["body", "gait"], edits);
}

/// The "rename to" row of the state form.
fn rename_row(ui: &mut egui::Ui, state: &str, rename: &mut String, edits: &mut Vec<Edit>) {
    ui.horizontal(|ui| {
        let l = ui.label("Rename to");
        ui.text_edit_singleline(rename).labelled_by(l.id);
        if ui
            .button("Rename")
            .on_hover_text("every transition from or to it follows")
            .clicked()
            && !rename.trim().is_empty()
        {
            edits.push(Edit::RenameState {
                from: state.to_owned(),
                to: rename.trim().to_owned(),
            });
            rename.clear();
        }
    });
}

/// The state form: behaviour weights as sliders, and the transitions out of it.
pub fn state_form(
    ui: &mut egui::Ui,
    doc: &DocumentMut,
    file: &SpeciesDoc,
    state: &str,
    errors: &std::collections::HashMap<usize, String>,
    rename: &mut String,
    edits: &mut Vec<Edit>,
) {
    ui.heading(format!("State `{state}`"));
    rename_row(ui, state, rename, edits);
    for (label, key) in [("Description", "description"), ("Colour", "color")] {
        let text = string_at(doc, &["states", state, key]);
        text_row(
            ui,
            file,
            label,
            &format!("states.{state}.{key}"),
            text,
            edits,
        );
    }
    note_row(ui, doc, state, edits);
    let weights: Vec<(String, f64)> = numbers(doc, &["states", state, "behaviours"]);
    for (key, w) in &weights {
        let behaviour = key.rsplit('.').next().unwrap_or_default().to_owned();
        #[expect(clippy::cast_possible_truncation, reason = "weights are f32")]
        let mut v = *w as f32;
        ui.horizontal(|ui| {
            let l = row_label(ui, &format!("weight of {behaviour}"), file, key);
            if ui
                .add(egui::Slider::new(&mut v, 0.0..=5.0))
                .labelled_by(l.id)
                .changed()
            {
                edits.push(Edit::SetWeight {
                    state: state.to_owned(),
                    behaviour: behaviour.clone(),
                    weight: v,
                });
            }
            if ui
                .small_button("x")
                .on_hover_text("remove from this state")
                .clicked()
            {
                edits.push(Edit::RemoveWeight {
                    state: state.to_owned(),
                    behaviour: behaviour.clone(),
                });
            }
        });
    }
    let all: Vec<String> = doc
        .get("behaviours")
        .and_then(Item::as_table_like)
        .map(|t| t.iter().map(|(k, _)| k.to_owned()).collect())
        .unwrap_or_default();
    let missing: Vec<&String> = all
        .iter()
        .filter(|b| !weights.iter().any(|(k, _)| k.ends_with(&format!(".{b}"))))
        .collect();
    if !missing.is_empty() {
        ui.horizontal_wrapped(|ui| {
            ui.label("Blend in");
            for b in missing {
                if ui.small_button(format!("+ {b}")).clicked() {
                    edits.push(Edit::SetWeight {
                        state: state.to_owned(),
                        behaviour: b.clone(),
                        weight: 1.0,
                    });
                }
            }
        });
    }
    ui.separator();
    transitions_out(ui, doc, file, state, errors, edits);
}

/// The transitions out of `state` (its own and `any`), each deletable, and a row of
/// buttons to add one.
fn transitions_out(
    ui: &mut egui::Ui,
    doc: &DocumentMut,
    file: &SpeciesDoc,
    state: &str,
    errors: &std::collections::HashMap<usize, String>,
    edits: &mut Vec<Edit>,
) {
    let (states, transitions) = read_machine(doc);
    ui.label(RichText::new("Transitions out").strong());
    for (from, edge) in transitions.iter().filter(|(f, _)| f == state || f == "any") {
        ui.horizontal_wrapped(|ui| {
            let text = if edge.on.is_empty() {
                format!(
                    "{from} -> {} when `{}` (p {})",
                    edge.to, edge.when, edge.priority
                )
            } else {
                format!(
                    "{from} -> {} {} (p {})",
                    edge.to,
                    edge.label(),
                    edge.priority
                )
            };
            if file.transition_inherited(edge.index) {
                ui.label(RichText::new(format!("{text} (inherited)")).weak())
                    .on_hover_text(inherited_note(file));
                return;
            }
            if edge.when.trim() == NEW_GUARD {
                ui.label(
                    RichText::new(format!("{text}: unfinished, write its guard"))
                        .color(Color32::YELLOW),
                );
            } else {
                ui.label(text);
            }
            if from == state
                && ui
                    .small_button("x")
                    .on_hover_text("delete this transition")
                    .clicked()
            {
                edits.push(Edit::RemoveTransition(edge.index));
            }
        });
        if let Some(e) = errors.get(&edge.index) {
            ui.label(RichText::new(e).color(Color32::LIGHT_RED).small());
        }
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("Add transition to");
        for target in &states {
            if ui.small_button(format!("to {target}")).clicked() {
                edits.push(Edit::AddTransition {
                    from: state.to_owned(),
                    to: target.clone(),
                    when: NEW_GUARD.into(),
                });
            }
        }
    });
}
