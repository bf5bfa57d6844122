//! Checks of a scene file that need no species: the box, terrain, obstacles, population.

use std::collections::HashSet;

use crate::diagnostic::Diagnostic;
use crate::scene::SceneFile;
use crate::source::{KeyPath, SourceDoc};

/// Runs the scene's own checks.
#[must_use]
pub fn check(scene: &SceneFile, doc: &SourceDoc) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut error = |code, at: KeyPath, message: String| {
        let span = doc.value_span(&at);
        out.push(Diagnostic::error(code, at.to_string(), message).at(span));
    };
    let size = scene.world.size;
    for (i, s) in size.iter().enumerate() {
        if !(s.is_finite() && *s > 0.0) {
            error(
                "out-of-range",
                KeyPath::parse("world.size").index(i),
                format!(
                    "`world.size[{i}]` is {s}, but every side of the box must be greater than 0"
                ),
            );
        }
    }
    if let Some(t) = &scene.terrain
        && t.base + t.amplitude >= size[1]
    {
        error(
            "out-of-range",
            KeyPath::parse("terrain.amplitude"),
            format!(
                "the dunes reach {} m but the box is only {} m tall: no water is left",
                t.base + t.amplitude,
                size[1]
            ),
        );
    }
    let half = [size[0] / 2.0, size[2] / 2.0];
    for (i, o) in scene.obstacles.iter().enumerate() {
        let c = o.center;
        let inside =
            c[0].abs() <= half[0] && c[2].abs() <= half[1] && (0.0..=size[1]).contains(&c[1]);
        if !inside {
            error(
                "outside-world",
                KeyPath::parse("obstacles").index(i).key("center"),
                format!("obstacle {i} is centred at {c:?}, outside the world box"),
            );
        }
    }
    if scene.population.is_empty() {
        error(
            "empty-population",
            KeyPath::parse("population"),
            "the scene has no population: add a [[population]] entry".into(),
        );
    }
    let mut seen = HashSet::new();
    for (i, p) in scene.population.iter().enumerate() {
        if !seen.insert(p.species.as_str()) {
            error(
                "duplicate",
                KeyPath::parse("population").index(i).key("species"),
                format!(
                    "`{}` is listed twice: give one entry a larger `count`",
                    p.species
                ),
            );
        }
    }
    out
}
