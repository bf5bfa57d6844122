//! A lone burst-and-coast fish (`[body.gait] kind = "burst_coast"`) swims its declared
//! gait: in its speed trace the kicks come every `interval`, each accelerates for
//! `kick_duration` to `kick_speed`, and each glide decays with the time constant
//! `glide_tau`, all within 5 %. The same fish stepped four times as finely swims as fast
//! on average, and a state's `speed` and `kick_interval` make it kick harder and sooner.

mod common;

use glam::Vec3;
use shoal_runtime::World;
use shoal_schema::Species;

const INTERVAL: f32 = 0.5;
const KICK_DURATION: f32 = 0.1;
const KICK_SPEED: f32 = 0.2;
const GLIDE_TAU: f32 = 0.8;

/// A small tetra-like fish that wanders in bursts, its one state scaling the kick speed
/// by `speed` and the interval by `kick_interval`.
fn burst_coast(speed: f32, kick_interval: f32) -> Species {
    let text = format!(
        r#"
name = "burst_coaster"
tags = ["prey"]
initial_state = "swim"

[body]
radius = 0.015
mass = 0.001
max_force = 0.0003
max_speed = 0.5
cruise_speed = 0.15
min_speed = 0.01

[body.gait]
kind = "burst_coast"
kick_speed = {KICK_SPEED}
kick_duration = {KICK_DURATION}
interval = {INTERVAL}
glide_tau = {GLIDE_TAU}

[perception]
range = 0.3
fov = 300.0
sees = ["kin"]

[behaviours.roam]
kind = "wander"

[states.swim]
behaviours = {{ roam = 1.0 }}
speed = {speed}
kick_interval = {kick_interval}
"#
    );
    let path = common::repo("species/burst_coaster.toml");
    let (report, species) = shoal_schema::parse_species(&path, &text);
    species.unwrap_or_else(|| panic!("{}", report.render(false)))
}

/// The lone fish's speed after each step of `dt` for `seconds`, far from any wall.
fn speed_trace(species: &Species, dt: f32, seconds: f32) -> Vec<f32> {
    let mut world = common::open_world(Vec3::splat(30.0), std::slice::from_ref(species), 7);
    world.spawn(0, Vec3::splat(15.0), Vec3::new(0.1, 0.0, 0.0));
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a test's step count"
    )]
    let steps = (seconds / dt).round() as usize;
    (0..steps)
        .map(|_| {
            world.step(dt);
            speed_of(&world)
        })
        .collect()
}

fn speed_of(world: &World) -> f32 {
    world.fish.vel(0).length()
}

/// What the trace shows of the gait: each kick's start (the sample before the speed
/// rises) and peak (the sample before it falls), as sample indices.
fn kicks(trace: &[f32]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 1..trace.len() - 1 {
        if trace[i] <= trace[i - 1] && trace[i + 1] > trace[i] {
            start = Some(i);
        }
        if let Some(s) = start
            && trace[i] >= trace[i - 1]
            && trace[i + 1] < trace[i]
        {
            out.push((s, i));
            start = None;
        }
    }
    out
}

fn mean(xs: impl IntoIterator<Item = f32>) -> f32 {
    let (sum, n) = xs
        .into_iter()
        .fold((0.0, 0.0), |(s, n), x| (s + x, n + 1.0));
    sum / n
}

fn within(name: &str, got: f32, want: f32, share: f32) {
    assert!(
        (got / want - 1.0).abs() <= share,
        "{name}: {got:.4} against the declared {want:.4} (more than {:.0} % off)",
        share * 100.0
    );
}

#[test]
fn a_lone_fish_kicks_every_interval_for_its_duration_and_glides_with_its_time_constant() {
    let dt = 0.001;
    let trace = speed_trace(&burst_coast(1.0, 1.0), dt, 20.0);
    let kicks = kicks(&trace);
    assert!(kicks.len() >= 30, "only {} kicks in 20 s", kicks.len());
    #[expect(clippy::cast_precision_loss, reason = "sample indices")]
    let t = |i: usize| i as f32 * dt;
    let interval = mean(kicks.windows(2).map(|w| t(w[1].0) - t(w[0].0)));
    within("interval between kicks", interval, INTERVAL, 0.05);
    let duration = mean(kicks.iter().map(|&(s, p)| t(p) - t(s)));
    within("kick duration", duration, KICK_DURATION, 0.05);
    let peak = mean(kicks.iter().map(|&(_, p)| trace[p]));
    within("speed a kick reaches", peak, KICK_SPEED, 0.05);
    // Each glide's decay rate, from its first and last samples: ln(s₁/s₀) = −Δt/τ.
    let tau = mean(kicks.windows(2).map(|w| {
        let (from, to) = (w[0].1 + 1, w[1].0);
        (t(to) - t(from)) / (trace[from] / trace[to]).ln()
    }));
    within("glide time constant", tau, GLIDE_TAU, 0.05);
}

#[test]
fn the_same_fish_stepped_four_times_as_finely_swims_as_fast() {
    let species = burst_coast(1.0, 1.0);
    let coarse = mean(speed_trace(&species, 0.02, 60.0));
    let fine = mean(speed_trace(&species, 0.005, 60.0));
    within(
        "mean speed at dt = 0.02 s against 0.005 s",
        coarse,
        fine,
        0.02,
    );
}

#[test]
fn an_alarmed_state_kicks_harder_and_sooner() {
    let dt = 0.001;
    let trace = speed_trace(&burst_coast(1.5, 0.5), dt, 20.0);
    let kicks = kicks(&trace);
    #[expect(clippy::cast_precision_loss, reason = "sample indices")]
    let t = |i: usize| i as f32 * dt;
    let interval = mean(kicks.windows(2).map(|w| t(w[1].0) - t(w[0].0)));
    within("alarmed interval", interval, INTERVAL * 0.5, 0.05);
    let peak = mean(kicks.iter().map(|&(_, p)| trace[p]));
    within("alarmed kick speed", peak, KICK_SPEED * 1.5, 0.05);
}

/// A species that `extends` a burst-and-coast parent may draw its gait's keys at each
/// kick without writing the parent's `kind` again (the worked example's truth does).
#[test]
fn a_species_extending_a_burst_coast_parent_draws_its_kicks_as_it_writes() {
    let species = shoal_schema::load_species(&common::repo("docs/fit-example/rummy_truth.toml"))
        .unwrap_or_else(|e| panic!("{e:?}"));
    let drawn = |key: &str| {
        species
            .per_kick
            .iter()
            .find(|v| v.key.to_string() == key)
            .map(|v| v.distribution)
    };
    assert_eq!(
        drawn("body.gait.interval"),
        Some(shoal_schema::Distribution::LogNormal {
            median: 0.6,
            log_sd: 0.4
        })
    );
    assert_eq!(
        drawn("body.gait.kick_speed"),
        Some(shoal_schema::Distribution::LogNormal {
            median: 0.15,
            log_sd: 0.4
        })
    );
    assert_eq!(
        drawn("body.gait.kick_duration"),
        None,
        "written as one number"
    );
}
