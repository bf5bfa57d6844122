//! The strip under the timeline's slider: the recorded run from its first step to its
//! last, with a tick where the selected fish changed state and where it received an
//! event (with no fish selected, where fish of the species shown received events), and
//! the step shown as a line. Hovering a tick says what happened; a click goes there.

use std::collections::BTreeMap;

use egui::{Color32, Sense, Stroke, vec2};
use shoal_runtime::World;

use super::timeline::Timeline;

/// One thing on the strip.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mark {
    /// The step it happened in.
    pub step: u64,
    /// A transition (else events received).
    pub transition: bool,
    /// What happened, in words.
    pub text: String,
}

const TRANSITION: Color32 = Color32::from_rgb(90, 200, 120);
const EVENT: Color32 = Color32::from_rgb(240, 150, 60);

/// The names of the events in `bits`.
fn event_names(world: &World, bits: u32) -> String {
    world
        .event_names()
        .iter()
        .enumerate()
        .filter(|(i, _)| bits & (1 << i) != 0)
        .map(|(_, n)| n.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The marks of the recording: the selected fish's transitions and the events it
/// received, or, with none selected, the events fish of `species` received (one mark a
/// step).
#[must_use]
pub fn marks(
    timeline: &Timeline,
    world: &World,
    fish: Option<usize>,
    species: Option<usize>,
) -> Vec<Mark> {
    let state = |s: usize, i: u16| {
        world.plan(s).species.machine.states[usize::from(i)]
            .name
            .clone()
    };
    if let Some(f) = fish.filter(|&f| f < world.fish_count()) {
        let s = world.fish.species(f);
        let changes = timeline
            .changes()
            .iter()
            .filter(|c| c.fish as usize == f)
            .map(|c| Mark {
                step: c.step,
                transition: true,
                text: format!("#{f}: {} -> {}", state(s, c.from), state(s, c.to)),
            });
        let events = timeline
            .signals()
            .iter()
            .filter(|e| e.fish as usize == f)
            .map(|e| Mark {
                step: e.step,
                transition: false,
                text: format!("#{f} received {}", event_names(world, e.events)),
            });
        return changes.chain(events).collect();
    }
    let Some(species) = species else {
        return Vec::new();
    };
    let mut per_step: BTreeMap<u64, (usize, u32)> = BTreeMap::new();
    for e in timeline.signals() {
        let f = e.fish as usize;
        if f < world.fish_count() && world.fish.species(f) == species {
            let entry = per_step.entry(e.step).or_default();
            entry.0 += 1;
            entry.1 |= e.events;
        }
    }
    per_step
        .into_iter()
        .map(|(step, (count, bits))| Mark {
            step,
            transition: false,
            text: format!("{count} fish received {}", event_names(world, bits)),
        })
        .collect()
}

/// Draws the strip for the recording `start..=end` with step `now` shown; returns the
/// step clicked, if any.
pub fn show(ui: &mut egui::Ui, marks: &[Mark], start: u64, end: u64, now: u64) -> Option<u64> {
    let (rect, response) = ui.allocate_exact_size(vec2(ui.available_width(), 16.0), Sense::click());
    let span = end.saturating_sub(start).max(1);
    #[expect(clippy::cast_precision_loss, reason = "a step's place on a strip")]
    let x_of =
        |step: u64| rect.left() + rect.width() * (step.saturating_sub(start)) as f32 / span as f32;
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, Color32::from_gray(30));
    for m in marks {
        let x = x_of(m.step);
        let (colour, band) = if m.transition {
            (TRANSITION, rect.y_range())
        } else {
            (EVENT, egui::Rangef::new(rect.center().y, rect.bottom()))
        };
        painter.vline(x, band, Stroke::new(1.5, colour));
    }
    painter.vline(x_of(now), rect.y_range(), Stroke::new(2.0, Color32::WHITE));
    if let Some(p) = response.hover_pos() {
        let near: Vec<&Mark> = marks
            .iter()
            .filter(|m| (x_of(m.step) - p.x).abs() <= 3.0)
            .take(6)
            .collect();
        if !near.is_empty() {
            let text = near
                .iter()
                .map(|m| format!("step {}: {}", m.step, m.text))
                .collect::<Vec<_>>()
                .join("\n");
            response.clone().on_hover_text_at_pointer(text);
        }
    }
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
    {
        let at = ((p.x - rect.left()) / rect.width().max(1.0)).clamp(0.0, 1.0);
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss,
            reason = "a place on a strip as a step"
        )]
        let step = start + (at * span as f32).round() as u64;
        return Some(step.min(end));
    }
    None
}
