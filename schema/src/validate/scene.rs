//! Checks of a scene file: its own (the box, terrain, obstacles, population), and those
//! across the species it names (names, tags someone has, events someone emits).

use std::collections::HashSet;

use crate::compiled::Species;
use crate::diagnostic::{Diagnostic, FileReport};
use crate::scene::SceneFile;
use crate::source::{KeyPath, SourceDoc};
use crate::species::Behaviour;

/// The longest side a world box may have, in metres: every position stays exact to a
/// millimetre in `f32`, and the neighbour grid stays a size a machine can hold.
pub const MAX_WORLD_SIDE: f32 = 10_000.0;

/// The most fish one scene may start with, all populations together.
pub const MAX_FISH: u64 = 10_000_000;

/// Checks across the scene's species: unique names, tags someone actually has.
pub(crate) fn species_fit(
    file: &SceneFile,
    doc: &SourceDoc,
    species: &[Species],
    report: &mut FileReport,
) {
    if species.len() != file.population.len() {
        return;
    }
    let smallest = file
        .world
        .size
        .iter()
        .copied()
        .fold(f32::INFINITY, f32::min);
    if let Some(big) = species
        .iter()
        .max_by(|a, b| a.file.body.radius.total_cmp(&b.file.body.radius))
        // A side already refused as out of range is not reported twice.
        .filter(|s| smallest > 0.0 && smallest < 4.0 * s.file.body.radius)
    {
        let key = KeyPath::parse("world.size");
        report.diagnostics.push(
            Diagnostic::error(
                "out-of-range",
                key.to_string(),
                format!(
                    "the box's shortest side is {smallest} m, too small for `{}` (body radius {} m): every side must be at least {} m",
                    big.name(),
                    big.file.body.radius,
                    4.0 * big.file.body.radius
                ),
            )
            .at(doc.value_span(&key)),
        );
    }
    for (i, s) in species.iter().enumerate() {
        let key = KeyPath::parse("population").index(i).key("species");
        if species[..i].iter().any(|o| o.name() == s.name()) {
            report.diagnostics.push(
                Diagnostic::error(
                    "duplicate",
                    key.to_string(),
                    format!("two species in this scene are named `{}`", s.name()),
                )
                .at(doc.value_span(&key)),
            );
        }
        for tag in &s.file.perception.sees {
            let someone = tag == crate::species::KIN_TAG
                || tag == crate::species::FOOD_TAG
                || species.iter().any(|o| o.file.tags.contains(tag));
            if !someone {
                report.diagnostics.push(
                    Diagnostic::warning(
                        "unseen-tag",
                        key.to_string(),
                        format!(
                            "`{}` sees `{tag}`, but no species in this scene has that tag",
                            s.name()
                        ),
                    )
                    .at(doc.value_span(&key)),
                );
            }
        }
    }
}

/// Reads each zone model's per-step `noise` at the scene's own `dt` as the per-second
/// `noise_rate` the runtime steps with, its decisions (unless written) one a step of that
/// `dt`, and warns with the value to write: the fish is the animal it was at this `dt`,
/// and stays it at any other `dt` a run steps with.
pub(crate) fn per_step_noise(
    file: &SceneFile,
    doc: &SourceDoc,
    species: &mut [Species],
    report: &mut FileReport,
) {
    for (i, s) in species.iter_mut().enumerate() {
        let key = KeyPath::parse("population").index(i).key("species");
        let name = s.name().to_owned();
        for (behaviour, b) in &mut s.file.behaviours {
            let Behaviour::School(school) = b else {
                continue;
            };
            let (Some(sigma), None) = (school.noise, school.noise_rate) else {
                continue;
            };
            let rate = school.noise_rate_at(file.dt);
            (school.noise_rate, school.noise) = (Some(rate), None);
            // A per-step file decided every step: at this scene's dt it still does.
            school.decision_interval.get_or_insert(file.dt);
            report.diagnostics.push(
                Diagnostic::warning(
                    "per-step-noise",
                    key.to_string(),
                    format!(
                        "`{name}` writes `behaviours.{behaviour}.noise = {sigma}` in radians per step: at this scene's dt = {} s that is `noise_rate = {rate:.4}` rad/√s, and it is read so",
                        file.dt
                    ),
                )
                .at(doc.value_span(&key))
                .help(Some(format!(
                    "write `noise_rate = {rate:.4}` in place of `noise` in that species' `[behaviours.{behaviour}]`"
                ))),
            );
        }
    }
}

/// Warns of events a species waits for (a transition's `on`) or heeds (a `source`
/// behaviour) that no species of the scene emits.
pub(crate) fn unheard_events(species: &[Species], doc: &SourceDoc, report: &mut FileReport) {
    let emitted: Vec<&str> = species
        .iter()
        .flat_map(|s| {
            let m = &s.machine;
            m.states
                .iter()
                .flat_map(|st| st.on_enter.iter().chain(&st.on_exit))
                .chain(m.transitions.iter().flat_map(|t| &t.actions))
                .filter_map(|a| match a {
                    crate::CompiledAction::Emit { event, .. } => Some(m.events[*event].as_str()),
                    _ => None,
                })
        })
        .collect();
    let unheard =
        |e: &str| crate::species::BuiltinEvent::named(e).is_none() && !emitted.contains(&e);
    for (i, s) in species.iter().enumerate() {
        let key = KeyPath::parse("population").index(i).key("species");
        let m = &s.machine;
        let mut waited: Vec<&str> = m
            .transitions
            .iter()
            .filter_map(|t| t.on.map(|e| m.events[e].as_str()))
            .filter(|e| unheard(e))
            .collect();
        waited.dedup();
        let name = s.name();
        let mut found: Vec<(String, &str)> = waited
            .into_iter()
            .map(|event| (format!("`{name}` waits for the event `{event}`"), event))
            .collect();
        found.extend(
            s.file
                .behaviours
                .iter()
                .filter_map(|(behaviour, b)| match b {
                    crate::species::Behaviour::Source(source) if unheard(&source.event) => Some((
                        format!(
                            "`{name}`'s behaviour `{behaviour}` heeds the event `{}`",
                            source.event
                        ),
                        source.event.as_str(),
                    )),
                    _ => None,
                }),
        );
        for (what, event) in found {
            report.diagnostics.push(
                Diagnostic::warning(
                    "unheard-event",
                    key.to_string(),
                    format!("{what}, but no species in this scene emits it"),
                )
                .at(doc.value_span(&key))
                .help(Some(format!(
                    "emit it with an action: {{ emit = \"{event}\", range = 5 }}"
                ))),
            );
        }
    }
}

/// Each population's start heading: an aligned start needs a direction.
fn headings(scene: &SceneFile, doc: &SourceDoc) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (i, p) in scene.population.iter().enumerate() {
        if let Some(crate::StartHeading::Aligned { direction, .. }) = p.heading
            && direction.iter().map(|d| d * d).sum::<f32>() <= 0.0
        {
            let at = KeyPath::parse("population")
                .index(i)
                .key("heading")
                .key("direction");
            out.push(
                Diagnostic::error(
                    "out-of-range",
                    at.to_string(),
                    "an aligned start needs a direction: `[0, 0, 0]` points nowhere",
                )
                .at(doc.value_span(&at)),
            );
        }
    }
    out
}

/// Everything placed in the tank (a population's start ball, an obstacle) is inside
/// its shape: the box, or the round tank within it.
fn placements(scene: &SceneFile, doc: &SourceDoc, cylinder: bool) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut error = |code, at: KeyPath, message: String| {
        let span = doc.value_span(&at);
        out.push(Diagnostic::error(code, at.to_string(), message).at(span));
    };
    let size = scene.world.size;
    let half = [size[0] / 2.0, size[2] / 2.0];
    let inside = |c: [f32; 3]| {
        c[0].abs() <= half[0]
            && c[2].abs() <= half[1]
            && (0.0..=size[1]).contains(&c[1])
            && (!cylinder || c[0].hypot(c[2]) <= half[0])
    };
    let shape = if cylinder { "round tank" } else { "world box" };
    for (i, p) in scene.population.iter().enumerate() {
        let Some(start) = &p.start else { continue };
        if !inside(start.center) {
            error(
                "outside-world",
                KeyPath::parse("population")
                    .index(i)
                    .key("start")
                    .key("center"),
                format!(
                    "population {i}'s start ball is centred at {:?}, outside the {shape}: its fish would be pushed to the wall",
                    start.center
                ),
            );
        }
    }
    for (i, o) in scene.obstacles.iter().enumerate() {
        let c = o.center;
        if !inside(c) {
            error(
                "outside-world",
                KeyPath::parse("obstacles").index(i).key("center"),
                format!("obstacle {i} is centred at {c:?}, outside the {shape}"),
            );
        }
    }
    out
}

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
    let cylinder = scene.world.shape == crate::TankShape::Cylinder;
    if cylinder && (size[0] - size[2]).abs() > f32::EPSILON * size[0].abs() {
        error(
            "out-of-range",
            KeyPath::parse("world.size"),
            format!(
                "a cylinder tank is round: `world.size[0]` ({}) and `world.size[2]` ({}) are its diameter and must be equal",
                size[0], size[2]
            ),
        );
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
    out.extend(placements(scene, doc, cylinder));
    out.extend(headings(scene, doc));
    out
}
