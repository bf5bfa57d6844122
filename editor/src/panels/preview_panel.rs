//! The preview panel: the rendered fish, and the controls of the run (play, step, step
//! back, the step field and slider over the recording, the seed, the overlays), with the
//! pause a breakpoint made and the selected fish.

use egui::{Color32, RichText};

use crate::preview::Preview;
use crate::{strip, timeline};

/// Draws the preview as tall as a 5:3 picture (leaving the controls in sight), its
/// controls, and a line on the selected fish. `shown` is the species whose graph is
/// open (its transitions are marked on the strip).
pub fn show(
    ui: &mut egui::Ui,
    p: &mut Preview,
    wgpu: Option<&egui_wgpu::RenderState>,
    shown: Option<usize>,
) {
    let height = (ui.available_width() * 0.6)
        .min(ui.ctx().content_rect().height() * 0.55)
        .max(120.0);
    p.framed = shown;
    ui.allocate_ui(egui::vec2(ui.available_width(), height), |ui| {
        p.ui(ui, wgpu);
    });
    controls(p, ui, shown);
    if let Some(f) = p.selected.filter(|&f| f < p.world.fish_count()) {
        let s = p.world.fish.species(f);
        if p.world.fish.alive(f) {
            ui.label(format!(
                "selected fish #{f}: {} in `{}`",
                p.world.plan(s).species.name(),
                p.world.state_name(f)
            ));
        } else {
            ui.label(format!(
                "selected fish #{f} was eaten; click another fish, or wait for it to respawn"
            ));
        }
    } else {
        ui.label("click a fish to follow its state and motivations");
    }
}

/// Play, step, step back, the scrubbed timeline, the seed, the overlays, the clock and
/// the pause a breakpoint made.
fn controls(p: &mut Preview, ui: &mut egui::Ui, shown: Option<usize>) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button(if p.playing { "Pause" } else { "Play" })
            .clicked()
        {
            p.playing = !p.playing;
            p.hit = None;
        }
        if ui
            .add_enabled(
                p.world.steps() > p.timeline.start(),
                egui::Button::new("Step back"),
            )
            .on_hover_text("the run one step earlier, exactly as it was")
            .clicked()
        {
            p.step_back();
        }
        if ui.button("Step").clicked() {
            p.playing = false;
            p.step_once();
        }
        if ui
            .add_enabled(
                p.world.steps() < p.timeline.end(),
                egui::Button::new("To end"),
            )
            .clicked()
        {
            p.to_end();
        }
        ui.add(
            egui::Slider::new(&mut p.speed, 0.1..=8.0)
                .logarithmic(true)
                .text("speed"),
        );
    });
    scrub_ui(p, ui, shown);
    ui.horizontal_wrapped(|ui| {
        let l = ui.label("Seed");
        ui.add(egui::DragValue::new(&mut p.seed)).labelled_by(l.id);
        if ui.button("Reset").clicked() {
            p.reset();
        }
        ui.checkbox(&mut p.follow, "Follow selected");
        ui.checkbox(&mut p.whole_tank, "Whole tank")
            .on_hover_text("show the whole tank instead of the fish of the species being edited");
        ui.checkbox(&mut p.overlays.state_colors, "State colours");
        ui.checkbox(&mut p.overlays.velocities, "Velocities");
    });
    let recorded = if p.world.steps() < p.timeline.end() {
        format!(" (rewound; recorded to step {})", p.timeline.end())
    } else {
        String::new()
    };
    ui.label(format!(
        "step {} · t = {:.3} s · {} fish{recorded}",
        p.world.steps(),
        p.world.time(),
        p.world.fish_count()
    ));
    if let Some(hit) = &p.hit {
        ui.label(
            RichText::new(format!(
                "paused by a breakpoint at step {}: fish #{} {}",
                hit.step, hit.fish, hit.what
            ))
            .color(Color32::YELLOW),
        );
    }
}

/// The step field, the slider over the recording, the strip of marks under it and the
/// keys that step through it.
fn scrub_ui(p: &mut Preview, ui: &mut egui::Ui, shown: Option<usize>) {
    let (start, end) = (p.timeline.start(), p.timeline.end());
    let mut at = p.world.steps();
    // A step field to type into, and a slider as wide as the panel: thousands of
    // steps on a short slider jump hundreds a pixel.
    let scrub = ui
        .horizontal(|ui| {
            let field = ui.add(
                egui::DragValue::new(&mut at)
                    .range(start..=end)
                    .speed(1.0)
                    .prefix("step "),
            );
            ui.spacing_mut().slider_width = (ui.available_width() - 8.0).max(120.0);
            let slider = ui.add(
                egui::Slider::new(&mut at, start..=end.max(start + 1))
                    .show_value(false)
                    .clamping(egui::SliderClamping::Always),
            );
            field.union(slider)
        })
        .inner;
    at = step_keys(ui, at, start, end);
    if at != p.world.steps() {
        p.seek(at.min(end));
    }
    let marks = strip::marks(&p.timeline, &p.world, p.selected, shown);
    if let Some(step) = strip::show(ui, &marks, start, end, p.world.steps()) {
        p.seek(step);
    }
    scrub.on_hover_text(format!(
            "the recorded run: drag to go back and forth; keyframes every {} steps ({} of {} MiB); editing while back replays from there with the edit",
            p.timeline.every(),
            p.timeline.bytes() >> 20,
            timeline::BUDGET >> 20
        ));
}

/// The step after the timeline keys, when no field has the keyboard: `←`/`→` one step,
/// with Shift sixty (a keyframe's worth), within the recording.
fn step_keys(ui: &egui::Ui, at: u64, start: u64, end: u64) -> u64 {
    if ui.ctx().memory(|m| m.focused().is_some()) {
        return at;
    }
    ui.input(|i| {
        let by = if i.modifiers.shift { 60 } else { 1 };
        if i.key_pressed(egui::Key::ArrowRight) {
            at.saturating_add(by).min(end)
        } else if i.key_pressed(egui::Key::ArrowLeft) {
            at.saturating_sub(by).max(start)
        } else {
            at
        }
    })
}
