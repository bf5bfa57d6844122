//! A zone model's `noise` written the old way, in radians per step, keeps its meaning at
//! the step of the scene that runs it: the scene reads it as `noise_rate = σ / √dt` (so
//! the fish is the animal it was at that step, and stays it at any other), warns with the
//! value to write, and the species file alone warns that the key depends on the step.

mod common;

use shoal_schema::species::Behaviour;
use shoal_schema::{Loader, Severity};

/// The mill fish with the per-step `noise = 0.05` of files written before `noise_rate`,
/// in a scene at `dt`, in a scratch project; returns the loader after loading the scene.
fn load_at(dt: f32) -> (tempfile::TempDir, Loader, shoal_schema::Scene) {
    let dir = common::scratch_project();
    let species = std::fs::read_to_string(common::repo("tests/broken/per_step_noise.toml"))
        .expect("the corpus file")
        .replace("#:schema ../../schema/species.schema.json\n", "");
    std::fs::write(dir.path().join("fish.toml"), species).expect("write");
    let scene = format!(
        "name = \"noisy\"\ndt = {dt}\n\n[world]\nsize = [30.0, 10.0, 30.0]\n\n[[population]]\nspecies = \"fish.toml\"\ncount = 10\n"
    );
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, scene).expect("write");
    let mut loader = Loader::new();
    let scene = loader.scene(&path).expect("a warning is not an error");
    (dir, loader, scene)
}

#[test]
fn a_scene_reads_a_per_step_noise_at_its_own_step_and_says_what_to_write() {
    for dt in [0.1_f32, 0.025] {
        let (_dir, loader, scene) = load_at(dt);
        let Some(Behaviour::School(school)) = scene.species[0].file.behaviours.get("school") else {
            panic!("the mill fish schools");
        };
        let expected = 0.05 / dt.sqrt();
        assert_eq!(school.noise, None, "the per-step key is read, not kept");
        let rate = school.noise_rate.expect("a rate");
        assert!(
            (rate - expected).abs() < 1e-5,
            "at dt = {dt}: noise_rate {rate}, not {expected}"
        );
        let warnings: Vec<_> = loader
            .reports()
            .iter()
            .flat_map(|r| &r.diagnostics)
            .filter(|d| d.code == "per-step-noise" && d.severity == Severity::Warning)
            .collect();
        assert_eq!(
            warnings.len(),
            2,
            "the species and the scene each warn once: {warnings:?}"
        );
        let in_scene = warnings
            .iter()
            .find(|d| d.key.starts_with("population"))
            .expect("the scene's warning");
        assert!(
            in_scene.message.contains(&format!("{expected:.4}")),
            "the scene names the value to write: {}",
            in_scene.message
        );
    }
}
