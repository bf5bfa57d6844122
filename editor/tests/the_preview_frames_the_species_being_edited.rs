//! The preview's default camera frames the fish of the species whose graph is open, near
//! enough that their swimming shows: at 1280×720 its median fish is drawn at least 15
//! pixels long, where the whole tank showed them as specks of a few pixels.

mod common;

use common::scratch;
use egui_kittest::kittest::Queryable;
use glam::Vec3;
use shoal_render::Camera;
use shoal_runtime::World;

/// The length on screen, in pixels, of each fish of `species` whose middle is in the
/// `w` × `h` picture: its nose and tail (half a length along its heading, as the
/// renderer draws it) projected by `camera`.
fn lengths_in_picture(world: &World, camera: &Camera, species: usize, w: u32, h: u32) -> Vec<f32> {
    #[expect(clippy::cast_precision_loss, reason = "a picture's size")]
    let (wf, hf) = (w as f32, h as f32);
    world
        .members(species)
        .into_iter()
        .filter_map(|f| {
            let pos = world.fish.pos(f);
            let (x, y) = camera.project(pos, w, h)?;
            if !(0.0..wf).contains(&x) || !(0.0..hf).contains(&y) {
                return None;
            }
            let half = world.fish.vel(f).normalize_or(Vec3::X)
                * world.individual_species(f).file.body.radius;
            let (nx, ny) = camera.project(pos + half, w, h)?;
            let (tx, ty) = camera.project(pos - half, w, h)?;
            Some((nx - tx).hypot(ny - ty))
        })
        .collect()
}

/// The editor on a scratch copy's default scene, in a 1280×720 window.
fn editor_at_1280x720(
    tmp: &tempfile::TempDir,
) -> egui_kittest::Harness<'static, shoal_editor::EditorApp> {
    let mut h = common::editor(&tmp.path().join("species/scenes/default.toml"), 720.0);
    h.set_size(egui::vec2(1280.0, 720.0));
    h
}

fn median(mut xs: Vec<f32>) -> f32 {
    assert!(!xs.is_empty(), "no fish in the picture");
    let mid = xs.len() / 2;
    *xs.select_nth_unstable_by(mid, f32::total_cmp).1
}

#[test]
fn the_default_view_draws_the_edited_species_fish_at_least_15_px_long_at_1280x720() {
    let tmp = scratch();
    let mut h = editor_at_1280x720(&tmp);
    // A second of swimming: the schools form and the view settles on them.
    h.run_steps(60);
    let app = h.state();
    let species = app
        .preview
        .species_index(&app.doc().species_name())
        .expect("the open species swims in the scene");
    let (camera, w, ph) = app.preview.last_view().expect("the preview was drawn");
    let world = &app.preview.world;
    let framed = lengths_in_picture(world, &camera, species, w, ph);
    let total = world.members(species).len();
    assert!(
        framed.len() >= 10,
        "{} of {total} fish of the species in the picture",
        framed.len()
    );
    let framed = median(framed);
    assert!(
        framed >= 15.0,
        "the median fish is {framed:.1} px long in a {w}×{ph} picture"
    );
    // The whole tank from the same angle: what the default view was, and why it changed.
    let tank = Camera::overview(world);
    let whole = median(lengths_in_picture(world, &tank, species, w, ph));
    assert!(
        whole < 8.0,
        "the whole tank shows the fish at {whole:.1} px: the framing must be what makes them big"
    );
}

#[test]
fn nothing_under_the_pointer_moves_in_the_right_panel_while_the_preview_plays() {
    let tmp = scratch();
    let mut h = editor_at_1280x720(&tmp);
    h.run_steps(3);
    // A fish picked and a state open: the panel at its fullest.
    let fish = h.state().preview.world.members(0)[0];
    h.state_mut().preview.select(Some(fish));
    h.state_mut().graph.selected_state = Some("school".into());
    h.run_steps(3);
    let widgets = ["Rename", "Seed", "Whole tank", "Step back"];
    let at = |h: &egui_kittest::Harness<'_, shoal_editor::EditorApp>| -> Vec<egui::Rect> {
        widgets.iter().map(|w| h.get_by_label(w).rect()).collect()
    };
    let first = at(&h);
    for frame in 0..120 {
        h.run_steps(1);
        assert_eq!(at(&h), first, "moved at frame {frame}: {widgets:?}");
    }
}
