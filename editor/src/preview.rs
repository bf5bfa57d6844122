//! The live preview: the scene's world stepping in real time, drawn by the renderer into
//! an image in the editor, with timeline controls, fish picking and a follow camera.

use std::collections::BTreeMap;

use glam::Vec3;
use shoal_runtime::{Event, World};
use shoal_schema::{Scene, Species};

use std::sync::Arc;

use shoal_render::{Camera, Caps, Frame, Gpu, Overlays, RenderError, Renderer, UncaughtErrors};

use super::breakpoints::{self, Breakpoint, Hit, Trigger};
use super::timeline::{self, Timeline};

/// The colour the selected fish is marked in.
const SELECTED: egui::Color32 = egui::Color32::from_rgb(255, 220, 60);

/// Steps of motivation history the plot shows, up to the step shown.
const PLOT_STEPS: u64 = 600;
/// Most steps of the selected fish's motivations kept.
const MAX_TRACE: usize = 200_000;

/// Fish the preview swims of a species the scene does not list, so that its edits can
/// be watched (they are not added to the scene).
pub const UNLISTED_FISH: u32 = 20;

/// How long the framed species' fish are drawn in the default view, in pixels: near
/// enough to see them swim (a whole tank shows them as specks of a few pixels).
const FRAMED_FISH_PX: f32 = 30.0;
/// How far from a school's middle, in body lengths, a fish counts as one of it.
const SCHOOL_LENGTHS: f32 = 8.0;

/// The simulation and its picture.
pub struct Preview {
    /// The scene the world was built from.
    pub scene: Scene,
    /// The running world.
    pub world: World,
    /// The species in the world, by index (the scene's, plus any new one).
    pub species: Vec<Species>,
    /// Whether time runs.
    pub playing: bool,
    /// Time multiplier.
    pub speed: f32,
    /// Seed of the next reset.
    pub seed: u64,
    /// The fish being inspected.
    pub selected: Option<usize>,
    /// Follow the selected fish with the camera.
    pub follow: bool,
    /// Show the whole tank instead of framing the fish of [`Self::framed`].
    pub whole_tank: bool,
    /// The species the default camera frames (the one whose graph is open).
    pub framed: Option<usize>,
    /// Where the framed species' fish are, eased from frame to frame so the view glides
    /// with the school; with the species it was found for.
    framing: Option<(usize, Vec3)>,
    /// The camera and picture size of the last frame drawn.
    last_view: Option<(Camera, u32, u32)>,
    /// Overlays drawn on the picture.
    pub overlays: Overlays,
    /// The selected fish's motivations at each step it was watched: step, then time and
    /// values. A rewind keeps it (the run is the run), an edit drops what came after.
    pub trace: BTreeMap<u64, (f64, Vec<f32>)>,
    /// The last transition the selected fish took, and when.
    pub last_transition: Option<(usize, f64)>,
    painter: Option<Painter>,
    /// Why there is no picture, when there is none.
    pub no_picture: Option<String>,
    /// Where the selected fish was ringed on screen last frame, if it was.
    pub marked: Option<egui::Pos2>,
    /// The run so far, for rewinding.
    pub timeline: Timeline,
    /// Where the run pauses.
    pub breakpoints: Vec<Breakpoint>,
    /// The compiled condition of each `When` breakpoint, and whether it held of each
    /// fish before the last step.
    conditions: Vec<(Option<shoal_schema::expr::Program>, Vec<bool>)>,
    /// The breakpoint that paused the run last, until it runs again.
    pub hit: Option<Hit>,
    accumulator: f32,
    yaw: f32,
    pitch: f32,
    zoom: f32,
    /// The host-moved body being dragged, if a drag started on one.
    dragging: Option<usize>,
}

impl std::fmt::Debug for Preview {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Preview")
            .field("fish", &self.world.fish_count())
            .finish_non_exhaustive()
    }
}

impl Preview {
    /// A preview of `scene`.
    #[must_use]
    pub fn new(scene: Scene) -> Self {
        let world = Self::empty_world(&scene);
        let species = scene.species.clone();
        let seed = scene.file.seed;
        let mut preview = Self {
            scene,
            world,
            species,
            playing: true,
            speed: 1.0,
            seed,
            selected: None,
            follow: false,
            whole_tank: false,
            framed: None,
            framing: None,
            last_view: None,
            overlays: Overlays {
                state_colors: true,
                ..Overlays::default()
            },
            trace: BTreeMap::new(),
            last_transition: None,
            painter: None,
            no_picture: None,
            marked: None,
            timeline: Timeline::new(&world_placeholder(), 1.0, 0),
            breakpoints: Vec::new(),
            conditions: Vec::new(),
            hit: None,
            accumulator: 0.0,
            yaw: 0.9,
            pitch: 0.32,
            zoom: 1.0,
            dragging: None,
        };
        preview.reset();
        preview
    }

    fn empty_world(scene: &Scene) -> World {
        World::empty(shoal_runtime::Tank::from_scene(&scene.file), &[], 0)
            .expect("a world with no species always builds")
    }

    /// Rebuilds the world from the scene (and any extra species) with the current seed:
    /// the scene's populations, plus [`UNLISTED_FISH`] of each species the scene does not
    /// list.
    pub fn reset(&mut self) {
        let n = self.scene.species.len();
        let mut scene = self.scene.clone();
        scene.species = self.species[..n].to_vec();
        let world = if self.species.len() == n {
            World::from_scene_with_seed(&scene, self.seed)
        } else {
            let tank = shoal_runtime::Tank::from_scene(&scene.file);
            World::empty(tank, &self.species, self.seed).map(|mut w| {
                for (s, p) in scene.file.population.iter().enumerate() {
                    for _ in 0..p.count {
                        w.spawn_random(s);
                    }
                }
                for s in n..self.species.len() {
                    for _ in 0..UNLISTED_FISH {
                        w.spawn_random(s);
                    }
                }
                w
            })
        };
        self.world = world.unwrap_or_else(|_| Self::empty_world(&self.scene));
        self.world.set_probe(self.selected);
        self.timeline = Timeline::new(&self.world, self.scene.file.dt, timeline::BUDGET);
        self.conditions.clear();
        self.hit = None;
        self.trace.clear();
        self.last_transition = None;
        self.renderer_stale();
        if self.selected.is_some_and(|s| s >= self.world.fish_count()) {
            self.selected = None;
        }
    }

    fn renderer_stale(&mut self) {
        if let Some(p) = &mut self.painter {
            match Renderer::new(&p.device, &p.caps, Frame::COLOR, &self.world) {
                Ok(r) => p.renderer = r,
                Err(e) => {
                    self.no_picture = Some(e.to_string());
                    self.painter = None;
                }
            }
        }
    }

    /// Takes a new version of a species: live, without a restart. A species the world
    /// does not have yet joins it, with [`UNLISTED_FISH`] fish: then it returns true.
    pub fn update_species(&mut self, species: &Species) -> bool {
        if let Some(i) = self.species.iter().position(|s| s.name() == species.name()) {
            self.species[i] = species.clone();
            if self.world.replace_species(i, species).is_ok() {
                // Made at the step shown: a rewound run goes on from here with the edit.
                self.timeline
                    .edit_at(self.world.steps(), i, species.clone());
                self.trace.split_off(&(self.world.steps() + 1));
                self.conditions.clear();
                self.renderer_stale();
            }
            false
        } else {
            self.species.push(species.clone());
            self.reset();
            true
        }
    }

    /// Shows the run as it was after `step` steps (within the recording), paused.
    pub fn seek(&mut self, step: u64) {
        self.playing = false;
        // The steps replayed on the way are the selected fish's too: the plot gets them.
        let mut seen = Vec::new();
        let selected = self.selected;
        let world = self.timeline.world_at_each(step, selected, |w| {
            if let Some(values) = selected.and_then(|f| motivations(w, f)) {
                seen.push((w.steps(), (w.time(), values)));
            }
        });
        self.trace.extend(seen);
        // Scrubbing shows the same fish most of the time: the renderer is built again
        // only when what it draws them from (a look edited in the recorded run) differs.
        let drawn = |w: &World| {
            w.species()
                .map(|s| (s.file.look.clone(), s.file.body.radius, s.model.clone()))
                .collect::<Vec<_>>()
        };
        let redraw = drawn(&world) != drawn(&self.world);
        self.world = world;
        self.conditions.clear();
        self.sample();
        self.last_transition = None;
        if redraw {
            self.renderer_stale();
        }
    }

    /// One step back in the recording.
    pub fn step_back(&mut self) {
        let now = self.world.steps();
        if now > self.timeline.start() {
            self.seek(now - 1);
        }
    }

    /// Back to the end of the recording.
    pub fn to_end(&mut self) {
        let end = self.timeline.end();
        self.seek(end);
    }

    /// The breakpoints changed: conditions are compiled again.
    pub fn breakpoints_changed(&mut self) {
        self.conditions.clear();
    }

    /// Pauses at the first enabled breakpoint the last step met; the fish that met it.
    fn check_breakpoints(&mut self) -> Option<usize> {
        self.conditions
            .resize_with(self.breakpoints.len(), || (None, Vec::new()));
        for (b, (program, was)) in self.breakpoints.iter().zip(&mut self.conditions) {
            if let (Trigger::When(text), None) = (&b.trigger, &program)
                && let Some(s) = self.world.species().position(|s| s.name() == b.species)
            {
                *program = breakpoints::condition(&self.world, s, text).ok();
            }
            if let Some(hit) = b.check(&self.world, self.selected, program.as_ref(), was) {
                self.playing = false;
                let fish = hit.fish;
                self.hit = Some(hit);
                return Some(fish);
            }
        }
        None
    }

    /// Index of a species in the world.
    #[must_use]
    pub fn species_index(&self, name: &str) -> Option<usize> {
        self.species.iter().position(|s| s.name() == name)
    }

    /// Advances by `dt` seconds of wall time (scaled by `speed`), in fixed steps.
    pub fn advance(&mut self, dt: f32) {
        if !self.playing {
            return;
        }
        self.accumulator += dt * self.speed;
        let step = self.scene.file.dt;
        let mut steps = 0;
        // A breakpoint stops the loop at its own step, not at the end of the frame's.
        while self.playing && self.accumulator >= step && steps < 16 {
            self.step_once();
            self.accumulator -= step;
            steps += 1;
        }
        self.accumulator = self.accumulator.min(step * 4.0);
    }

    /// One fixed step: over recorded time it replays the run (and the edits made in
    /// it); past the end it records. Then the breakpoints are checked.
    pub fn step_once(&mut self) {
        let at = self.world.steps();
        if at < self.timeline.end() {
            self.timeline.apply_edits(&mut self.world, at);
        }
        self.world.step(self.scene.file.dt);
        self.timeline.record(&self.world);
        let hit = self.check_breakpoints();
        if let Some(fish) = self.selected {
            for e in self.world.events() {
                if let Event::StateChanged {
                    fish: f,
                    transition,
                    ..
                } = *e
                    && f as usize == fish
                {
                    self.last_transition = Some((usize::from(transition), self.world.time()));
                }
            }
        }
        self.sample();
        // The fish that met the breakpoint is the one to look at.
        if let Some(fish) = hit {
            self.select(Some(fish));
        }
    }

    /// Keeps the selected fish's motivations at the step shown, for the plot.
    fn sample(&mut self) {
        let Some(values) = self.selected.and_then(|f| motivations(&self.world, f)) else {
            return;
        };
        self.trace
            .insert(self.world.steps(), (self.world.time(), values));
        while self.trace.len() > MAX_TRACE {
            self.trace.pop_first();
        }
    }

    /// The plot's points: `(time, values)` of the selected fish over the last
    /// 600 steps up to the one shown.
    pub fn plotted(&self) -> impl Iterator<Item = &(f64, Vec<f32>)> {
        let now = self.world.steps();
        self.trace
            .range(now.saturating_sub(PLOT_STEPS)..=now)
            .map(|(_, v)| v)
    }

    /// Selects a fish (clearing its history). The step shown is found again with the
    /// fish watched, so its guards (Why (not)) and its recent motivations (the plot) are
    /// there at once, without stepping.
    pub fn select(&mut self, fish: Option<usize>) {
        if self.selected != fish {
            self.selected = fish;
            self.world.set_probe(fish);
            self.trace.clear();
            self.last_transition = None;
            let now = self.world.steps();
            if fish.is_some() && now > self.timeline.start() {
                let playing = self.playing;
                self.seek(now);
                self.playing = playing;
            }
        }
    }

    /// The camera for a picture `height` pixels tall: following the selected fish when
    /// asked; else orbiting the framed species' fish, near enough to draw them
    /// [`FRAMED_FISH_PX`] long; else (or asked) the whole tank. Scrolling scales the
    /// distance of either orbit.
    fn camera(&self, height: u32) -> Camera {
        if let Some(f) = self
            .selected
            .filter(|&f| self.follow && self.world.fish.alive(f))
        {
            let radius = self.world.individual_species(f).file.body.radius;
            return Camera::follow(&self.world, f, radius * 10.0);
        }
        let (lo, hi) = (self.world.tank.min, self.world.tank.max);
        let whole = Camera::orbit(
            (lo + hi) * 0.5,
            self.yaw,
            self.pitch,
            (hi - lo).length() * 0.5 * self.zoom,
        );
        let Some((species, centre)) = self.framing.filter(|_| !self.whole_tank) else {
            return whole;
        };
        let length = 2.0 * self.world.plan(species).species.file.body.radius;
        // The focal length in pixels: a length `l` at distance `d` is drawn l·f/d long.
        #[expect(clippy::cast_precision_loss, reason = "a picture's height")]
        let focal = height.max(1) as f32 / (2.0 * (whole.fov_y * 0.5).tan());
        let near = (length * focal / FRAMED_FISH_PX).clamp(3.0 * length, (hi - lo).length() * 0.5);
        Camera::orbit(centre, self.yaw, self.pitch, near * self.zoom)
    }

    /// The camera and picture size of the last frame drawn, if one was.
    #[must_use]
    pub fn last_view(&self) -> Option<(Camera, u32, u32)> {
        self.last_view
    }

    /// Eases the framing towards the framed species' school as it is now, so the view
    /// glides with it; a new species is framed at once.
    fn ease_framing(&mut self, dt: f32) {
        let centre = self.framed.and_then(|s| Some((s, self.school_centre(s)?)));
        self.framing = match (self.framing, centre) {
            (Some((was, at)), Some((s, c))) if was == s => {
                Some((s, at.lerp(c, 1.0 - (-3.0 * dt).exp())))
            }
            (_, now) => now,
        };
    }

    /// The middle of the densest group of `species`' fish: the mean place of the fish
    /// within [`SCHOOL_LENGTHS`] body lengths of the fish with the most mates that near
    /// (a species spread over several schools is framed on its biggest, not on the
    /// empty water between them). Up to 64 fish are tried as the middle.
    fn school_centre(&self, species: usize) -> Option<Vec3> {
        let fish = self.world.members(species);
        let reach = SCHOOL_LENGTHS * 2.0 * self.world.plan(species).species.file.body.radius;
        let at = |f: usize| self.world.fish.pos(f);
        let near = |c: Vec3| fish.iter().filter(move |&&f| at(f).distance(c) <= reach);
        let middle = fish
            .iter()
            .step_by(fish.len().div_ceil(64).max(1))
            .max_by_key(|&&f| near(at(f)).count())?;
        let (sum, n) = near(at(*middle)).fold((Vec3::ZERO, 0_u16), |(sum, n), &f| {
            (sum + at(f), n.saturating_add(1))
        });
        Some(sum / f32::from(n.max(1)))
    }

    /// Draws the picture; clicking picks the nearest fish, dragging orbits, scrolling zooms.
    /// With eframe's wgpu state the picture is drawn on eframe's own device into a texture
    /// egui samples directly; without it (no wgpu backend) on a device of its own, read back.
    pub fn ui(&mut self, ui: &mut egui::Ui, shared: Option<&egui_wgpu::RenderState>) {
        let size = ui.available_size().max(egui::vec2(64.0, 48.0));
        if self.painter.is_none() && self.no_picture.is_none() {
            match Painter::new(shared, &self.world) {
                Ok(p) => self.painter = Some(p),
                Err(e) => self.no_picture = Some(e.to_string()),
            }
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a panel's size in pixels"
        )]
        let (w, h) = (size.x as u32, size.y as u32);
        if !self.whole_tank {
            self.ease_framing(ui.input(|i| i.stable_dt).clamp(0.0, 0.1));
        }
        let camera = self.camera(h);
        self.last_view = Some((camera, w, h));
        let mut overlays = self.overlays;
        overlays.perception_of = self.selected;
        let texture = match &mut self.painter {
            Some(p) => match p.paint(ui.ctx(), &self.world, &camera, &overlays, w, h) {
                Ok(id) => Some(id),
                Err(e) => {
                    self.no_picture = Some(e.to_string());
                    None
                }
            },
            None => None,
        };
        let response = if let Some(id) = texture {
            ui.add(egui::Image::new((id, size)).sense(egui::Sense::click_and_drag()))
        } else {
            let text = self
                .no_picture
                .clone()
                .unwrap_or_else(|| "no picture yet".into());
            ui.label(format!("3D preview unavailable: {text}"))
        };
        self.mark_selected(ui, &camera, response.rect);
        if response.drag_started()
            && let Some(p) = response.interact_pointer_pos()
        {
            let local = p - response.rect.min;
            let body = self.pick(&camera, local, w, h);
            self.dragging = body.filter(|&f| self.world.is_driven(f));
        }
        if response.dragged() {
            let d = response.drag_delta();
            if let Some(body) = self.dragging {
                let dt = ui.input(|i| i.stable_dt).max(1e-3);
                self.drag_body(body, &camera, d, h, dt);
            } else {
                self.yaw += d.x * 0.01;
                self.pitch = (self.pitch + d.y * 0.01).clamp(-1.4, 1.4);
            }
        }
        if response.drag_stopped()
            && let Some(body) = self.dragging.take()
        {
            // Let go: it stays where it was dropped, still.
            let _ = self
                .world
                .drive(body, self.world.fish.pos(body), Vec3::ZERO);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            self.zoom = (self.zoom * (1.0 - scroll * 0.002)).clamp(0.1, 4.0);
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let local = p - response.rect.min;
            self.select(self.pick(&camera, local, w, h));
        }
    }

    /// Moves the host-moved body `fish` by a drag of `d` pixels on a picture `h` high,
    /// in the plane facing the camera at the body's depth, over `dt` seconds.
    pub fn drag_body(&mut self, fish: usize, camera: &Camera, d: egui::Vec2, h: u32, dt: f32) {
        let pos = self.world.fish.pos(fish);
        let forward = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        // A pixel spans this much at the body's depth along the view.
        let depth = (pos - camera.eye).dot(forward).max(0.1);
        #[expect(clippy::cast_precision_loss, reason = "a panel's height in pixels")]
        let per_pixel = 2.0 * depth * (camera.fov_y * 0.5).tan() / h.max(1) as f32;
        let delta = (right * d.x - up * d.y) * per_pixel;
        let _ = self.world.drive(fish, pos + delta, delta / dt);
    }

    /// A ring around the selected fish on the picture in `rect`, and its number, so it
    /// can be told from its school.
    fn mark_selected(&mut self, ui: &egui::Ui, camera: &Camera, rect: egui::Rect) {
        self.marked = None;
        let Some(fish) = self.selected.filter(|&f| f < self.world.fish_count()) else {
            return;
        };
        if !self.world.fish.alive(fish) {
            return;
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "a panel's size in pixels"
        )]
        let (width, height) = (rect.width() as u32, rect.height() as u32);
        let Some((x, y)) = camera.project(self.world.fish.pos(fish), width, height) else {
            return;
        };
        let at = rect.min + egui::vec2(x, y);
        if !rect.contains(at) {
            return;
        }
        self.marked = Some(at);
        let painter = ui.painter().with_clip_rect(rect);
        painter.circle_stroke(at, 11.0, egui::Stroke::new(3.0, egui::Color32::BLACK));
        painter.circle_stroke(at, 11.0, egui::Stroke::new(1.5, SELECTED));
        painter.text(
            at + egui::vec2(13.0, -13.0),
            egui::Align2::LEFT_BOTTOM,
            format!("#{fish}"),
            egui::FontId::proportional(12.0),
            SELECTED,
        );
    }

    /// The living fish nearest to a click, within 16 pixels.
    #[must_use]
    pub fn pick(&self, camera: &Camera, at: egui::Vec2, w: u32, h: u32) -> Option<usize> {
        (0..self.world.fish_count())
            .filter(|&i| self.world.fish.alive(i))
            .filter_map(|i| {
                camera
                    .project(self.world.fish.pos(i), w, h)
                    .map(|(x, y)| (i, Vec3::new(x - at.x, y - at.y, 0.0).length()))
            })
            .filter(|(_, d)| *d < 16.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}

/// Draws the preview, on eframe's device when it has one.
struct Painter {
    device: wgpu::Device,
    queue: wgpu::Queue,
    caps: Caps,
    /// Device errors outside the renderer's own checks, shown instead of a panic.
    uncaught: UncaughtErrors,
    renderer: Renderer,
    target: Target,
}

#[expect(
    clippy::large_enum_variant,
    reason = "one painter per editor, built once"
)]
enum Target {
    /// eframe's device: render into a texture registered with egui-wgpu (no copy).
    Shared {
        egui: Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
        frame: Option<(Frame, egui::TextureId)>,
    },
    /// A device of our own: render, read back, upload as an egui image.
    Readback(Option<egui::TextureHandle>),
}

impl Painter {
    fn new(shared: Option<&egui_wgpu::RenderState>, world: &World) -> Result<Self, RenderError> {
        let (device, queue, caps, uncaught, target) = if let Some(rs) = shared {
            let target = Target::Shared {
                egui: rs.renderer.clone(),
                frame: None,
            };
            let caps = Caps::of(&rs.adapter, &rs.device);
            let uncaught = UncaughtErrors::install(&rs.device);
            (rs.device.clone(), rs.queue.clone(), caps, uncaught, target)
        } else {
            let gpu = Gpu::headless()?;
            let target = Target::Readback(None);
            (gpu.device, gpu.queue, gpu.caps, gpu.uncaught, target)
        };
        let renderer = Renderer::new(&device, &caps, Frame::COLOR, world)?;
        Ok(Self {
            device,
            queue,
            caps,
            uncaught,
            renderer,
            target,
        })
    }

    /// A device error that happened outside the renderer's checks, as an error.
    fn uncaught_error(&self) -> Result<(), RenderError> {
        match self.uncaught.take() {
            None => Ok(()),
            Some(message) => Err(RenderError::Device {
                adapter: self.caps.adapter.clone(),
                backend: self.caps.backend.clone(),
                doing: "show the preview".to_owned(),
                message,
            }),
        }
    }

    fn paint(
        &mut self,
        ctx: &egui::Context,
        world: &World,
        camera: &Camera,
        overlays: &Overlays,
        w: u32,
        h: u32,
    ) -> Result<egui::TextureId, RenderError> {
        // What went wrong since the last frame (eframe's own use of the device included).
        self.uncaught_error()?;
        match &mut self.target {
            Target::Shared { egui, frame } => {
                let stale = frame
                    .as_ref()
                    .is_none_or(|(f, _)| f.width != w.max(1) || f.height != h.max(1));
                if stale {
                    let new = Frame::new(&self.device, &self.caps, w, h)?;
                    let mut egui = egui.write();
                    let id = match frame.take() {
                        Some((_, id)) => {
                            egui.update_egui_texture_from_wgpu_texture(
                                &self.device,
                                &new.gamma_view,
                                wgpu::FilterMode::Linear,
                                id,
                            );
                            id
                        }
                        None => egui.register_native_texture(
                            &self.device,
                            &new.gamma_view,
                            wgpu::FilterMode::Linear,
                        ),
                    };
                    *frame = Some((new, id));
                }
                let Some((target, id)) = frame.as_ref() else {
                    return Err(RenderError::Readback("no target".into()));
                };
                self.renderer
                    .render(&self.device, &self.queue, target, world, camera, overlays)?;
                Ok(*id)
            }
            Target::Readback(texture) => {
                let target = Frame::new(&self.device, &self.caps, w, h)?;
                self.renderer.render(
                    &self.device,
                    &self.queue,
                    &target,
                    world,
                    camera,
                    overlays,
                )?;
                let image = target.read(&self.device, &self.queue)?;
                let colour = egui::ColorImage::from_rgba_unmultiplied(
                    [image.width() as usize, image.height() as usize],
                    image.as_raw(),
                );
                let handle = texture.get_or_insert_with(|| {
                    ctx.load_texture("preview", colour.clone(), egui::TextureOptions::LINEAR)
                });
                handle.set(colour, egui::TextureOptions::LINEAR);
                Ok(handle.id())
            }
        }
    }
}

/// Fish `fish`'s motivations, in declaration order, if it is in `world`.
fn motivations(world: &World, fish: usize) -> Option<Vec<f32>> {
    (fish < world.fish_count()).then(|| {
        let n = world.plan(world.fish.species(fish)).motivations.len();
        (0..n).map(|m| world.motivation(fish, m)).collect()
    })
}

/// A world with nothing in it, for the moment before the first reset.
fn world_placeholder() -> World {
    World::empty(shoal_runtime::Tank::open(Vec3::ONE), &[], 0)
        .expect("a world with no species always builds")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every living fish's place on a `w` x `h` picture.
    fn on_screen(p: &Preview, camera: &Camera, w: u32, h: u32) -> Vec<(usize, egui::Vec2)> {
        (0..p.world.fish_count())
            .filter(|&i| p.world.fish.alive(i))
            .filter_map(|i| {
                camera
                    .project(p.world.fish.pos(i), w, h)
                    .map(|(x, y)| (i, egui::vec2(x, y)))
            })
            .collect()
    }

    #[test]
    #[expect(clippy::cast_precision_loss, reason = "pixel coordinates")]
    fn a_click_near_a_fish_picks_the_nearest_and_a_click_on_water_none() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/scenes/default.toml");
        let preview = Preview::new(shoal_schema::load_scene(&path).expect("scene"));
        let (w, h) = (800, 480);
        let camera = preview.camera(h);
        let fish = on_screen(&preview, &camera, w, h);
        assert!(fish.len() > 50, "the fish are in the picture");
        // A few pixels beside a fish (a click that misses the body) still picks one:
        // the nearest to the click.
        let at = fish[0].1 + egui::vec2(9.0, 5.0);
        let picked = preview
            .pick(&camera, at, w, h)
            .expect("a fish near the click");
        let nearest = fish
            .iter()
            .min_by(|a, b| (a.1 - at).length().total_cmp(&(b.1 - at).length()))
            .map(|(i, _)| *i);
        assert_eq!(Some(picked), nearest);
        // Where no fish is within 16 pixels, nothing is picked.
        let far = (0..h)
            .step_by(8)
            .flat_map(|y| {
                (0..w)
                    .step_by(8)
                    .map(move |x| egui::vec2(x as f32, y as f32))
            })
            .find(|p| fish.iter().all(|(_, f)| (*f - *p).length() > 24.0))
            .expect("open water somewhere");
        assert_eq!(preview.pick(&camera, far, w, h), None);
    }

    #[test]
    fn dragging_the_diver_moves_it_where_the_pointer_goes_and_it_stays_there() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../species/scenes/aquarium.toml");
        let mut preview = Preview::new(shoal_schema::load_scene(&path).expect("scene"));
        let diver = (0..preview.world.fish_count())
            .find(|&f| preview.world.is_driven(f))
            .expect("the aquarium has a diver");
        let (w, h) = (800, 480);
        let camera = preview.camera(h);
        let before = camera
            .project(preview.world.fish.pos(diver), w, h)
            .expect("on screen");
        preview.drag_body(diver, &camera, egui::vec2(40.0, -25.0), h, 1.0 / 60.0);
        let after = camera
            .project(preview.world.fish.pos(diver), w, h)
            .expect("on screen");
        assert!(
            (after.0 - before.0 - 40.0).abs() < 2.0 && (after.1 - before.1 + 25.0).abs() < 2.0,
            "the diver followed the pointer: {before:?} to {after:?}"
        );
        let dropped = preview.world.fish.pos(diver);
        preview.world.step(1.0 / 60.0);
        assert_eq!(
            preview.world.fish.pos(diver),
            dropped,
            "a step leaves the diver where it was put"
        );
    }
}
