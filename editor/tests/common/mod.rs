//! What the editor's integration tests share: scratch copies of the project, so that no
//! test touches the repository or another test's files.

use std::path::Path;

/// A scratch copy of the project's species, scenes and assets, in a temporary folder
/// removed when the returned handle is dropped.
#[must_use]
pub fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let root = dir.path();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for sub in [
        "species",
        "species/scenes",
        "species/schooling",
        "species/schooling/scenes",
        "assets",
    ] {
        std::fs::create_dir_all(root.join(sub)).expect("scratch dir");
        for entry in std::fs::read_dir(repo.join(sub)).expect("repo dir") {
            let path = entry.expect("entry").path();
            if path.is_file() {
                let to = root.join(sub).join(path.file_name().expect("name"));
                std::fs::copy(&path, to).expect("copy");
            }
        }
    }
    std::fs::write(root.join("shoal.toml"), "# project root marker\n").expect("marker");
    dir
}

/// The editor on `scene` in a headless window 1500 points wide and `height` tall.
#[must_use]
pub fn editor(
    scene: &Path,
    height: f32,
) -> egui_kittest::Harness<'static, shoal_editor::EditorApp> {
    let scene = scene.to_owned();
    egui_kittest::Harness::builder()
        .with_size(egui::vec2(1500.0, height))
        .wgpu()
        .build_eframe(move |_| shoal_editor::EditorApp::open(&scene).expect("the editor opens"))
}
