//! Checks of a scene file that need no species: the box, terrain, obstacles, population.

use std::collections::HashSet;

use crate::diagnostic::Diagnostic;
use crate::scene::SceneFile;
use crate::source::{KeyPath, SourceDoc};

/// The longest side a world box may have, in metres: every position stays exact to a
/// millimetre in `f32`, and the neighbour grid stays a size a machine can hold.
pub const MAX_WORLD_SIDE: f32 = 10_000.0;

/// The most fish one scene may start with, all populations together.
pub const MAX_FISH: u64 = 10_000_000;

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
        if !(s.is_finite() && *s > 0.0 && *s <= MAX_WORLD_SIDE) {
            error(
                "out-of-range",
                KeyPath::parse("world.size").index(i),
                format!(
                    "`world.size[{i}]` is {s}, but every side of the box must be greater than 0 and at most {MAX_WORLD_SIDE} m"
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
    let total: u64 = scene.population.iter().map(|p| u64::from(p.count)).sum();
    if total > MAX_FISH {
        error(
            "out-of-range",
            KeyPath::parse("population"),
            format!(
                "the populations add up to {total} fish; a scene may start with at most {MAX_FISH}"
            ),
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
