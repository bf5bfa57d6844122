//! Tracks made by Shoal from five burst-and-coast tetras in Calovi et al.'s round tank,
//! with a known gait (its kick interval and kick speed drawn at every kick) and a known
//! kick decision, are fitted back: the gait read off the tracks' kicks (and corrected for
//! the kicks reading misses), the kick decision's wall repulsion and attraction to the
//! nearest mate searched. Every fitted
//! value comes back within 10 %, and the fitted model's Kolmogorov–Smirnov distance to
//! the data is at most 0.1 on speed, turning rate, nearest neighbour and the distance to
//! the wall, at two true settings.
//!
//! The "real fish" are filmed with other seeds than the fit's candidates, so no
//! candidate can match them exactly.
//!
//! What these statistics do not pin down (measured while writing this test, and said in
//! the README): the kick noise `γ_R` of five fish that spend most kicks near the wall,
//! where the noise is damped, trades against the wall's repulsion (a true (0.3, 0.25)
//! was fitted as (0.21, 0.29), (0.25, 0.27) and (0.27, 0.29)); and interactions nearly as
//! weak as the shipped pair's (wall 0.15, attraction 0.1, beside a noise of 0.45) came back
//! as (0.07, 0.17) and (0.11, 0.14), for two gaits.
//! So the two settings here are stronger than the shipped fish's, and the noise is not
//! searched.

mod common;

use rayon::prelude::*;
use shoal_schema::Distribution;
use shoal_study::{
    Bounds, Estimate, Filming, Fit, GaitFit, Setting, configured, film, fit_with_gait, with_gait,
};
use shoal_tracks::{Options, Statistic, Stats};

const SPECIES: &str = "rummy_nose_tetra";
const TRUTH: &str = "docs/fit-example/rummy_tank_truth.toml";
const SCENE: &str = "species/schooling/scenes/rummy_nose_five.toml";
/// Trials of the "real fish": the data's own sampling noise moves the fit's optimum along
/// the valley where a stronger wall and a weaker attraction look alike (with 8 trials, a
/// true (0.25, 0.2) came back as (0.21, 0.27) whatever the candidates' seeds).
const TRIALS: u64 = 24;

/// As `shoal fit` films the worked example: 10 s to settle (the data's `--from`), then
/// 110 s at the scene's 50 fps. A school of five mills up over tens of seconds, so shorter
/// runs would show another school than the data's.
const FILMING: Filming = Filming {
    settle: 500,
    every: 1,
    frames: 5500,
};

/// A true setting: the gait (interval and kick speed as log-normal median and spread,
/// kick duration, glide τ) and the kick decision's wall repulsion and attraction.
struct Truth {
    interval: (f64, f64),
    kick_speed: (f64, f64),
    kick_duration: f64,
    glide_tau: f64,
    wall: f64,
    attraction: f64,
}

impl Truth {
    /// Every true value by the key the fit reports it at (`…log_sd` for a spread).
    fn values(&self, species: &str) -> Vec<(String, f64)> {
        let gait = |key: &str| format!("{species}.body.gait.{key}");
        vec![
            (gait("interval"), self.interval.0),
            (gait("interval.log_sd"), self.interval.1),
            (gait("kick_speed"), self.kick_speed.0),
            (gait("kick_speed.log_sd"), self.kick_speed.1),
            (gait("kick_duration"), self.kick_duration),
            (gait("glide_tau"), self.glide_tau),
            (format!("{species}.behaviours.kicks.wall"), self.wall),
            (
                format!("{species}.behaviours.kicks.attraction"),
                self.attraction,
            ),
        ]
    }

    /// The truth scene with these values.
    fn scene(&self) -> shoal_schema::Scene {
        let scene = common::scene(TRUTH);
        let name = scene.species[0].name().to_owned();
        let drawn = |key: &str, (median, log_sd): (f64, f64)| Estimate {
            key: format!("{name}.body.gait.{key}"),
            value: median,
            drawn: Some(Distribution::LogNormal { median, log_sd }),
        };
        let fixed = |key: &str, value: f64| Estimate {
            key: format!("{name}.body.gait.{key}"),
            value,
            drawn: None,
        };
        let scene = with_gait(
            &scene,
            &[
                drawn("interval", self.interval),
                drawn("kick_speed", self.kick_speed),
                fixed("kick_duration", self.kick_duration),
                fixed("glide_tau", self.glide_tau),
            ],
        )
        .expect("the true gait");
        let set = |key: &str, value: f64| Setting {
            key: format!("{name}.behaviours.kicks.{key}"),
            value,
        };
        configured(
            &scene,
            &[set("wall", self.wall), set("attraction", self.attraction)],
        )
        .expect("the true kick decision")
    }
}

fn plan() -> Fit {
    let bounds = |key: &str, low: f64, high: f64| Bounds {
        key: format!("{SPECIES}.behaviours.kicks.{key}"),
        low,
        high,
    };
    Fit {
        vary: vec![bounds("wall", 0.05, 0.5), bounds("attraction", 0.02, 0.4)],
        grid: 4,
        seeds: 8,
        filming: FILMING,
        species: SPECIES.into(),
        options: Options {
            round_tank: true,
            ..Options::default()
        },
        iterations: 12,
        starts: 2,
        statistics: Statistic::ALL.to_vec(),
    }
}

/// Every value the fit gives, by the keys of [`Truth::values`].
fn fitted_values(fit: &Fit, values: &[f64], gait: &[Estimate]) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = fit
        .vary
        .iter()
        .map(|b| b.key.clone())
        .zip(values.iter().copied())
        .collect();
    for e in gait {
        out.push((e.key.clone(), e.value));
        if let Some(Distribution::LogNormal { log_sd, .. }) = e.drawn {
            out.push((format!("{}.log_sd", e.key), log_sd));
        }
    }
    out
}

fn recover(truth: &Truth) {
    let plan = plan();
    let true_scene = truth.scene();
    let runs: Vec<Stats> = (0..TRIALS)
        .into_par_iter()
        .map(|k| {
            Stats::of(
                &film(&true_scene, 10_000 + k, 0, FILMING).expect("film"),
                &plan.options,
            )
        })
        .collect();
    let data = Stats::pooled(runs).expect("a run");
    let scene = common::scene(SCENE);
    let GaitFit { fitted, gait, .. } = fit_with_gait(&plan, &scene, &data, &|_| {}).expect("fit");
    let got = fitted_values(&plan, &fitted.values, &gait);
    eprintln!("fitted {got:?}, distance {:.4}", fitted.distance);
    for (key, want) in truth.values(SPECIES) {
        let value = got
            .iter()
            .find(|(k, _)| *k == key)
            .unwrap_or_else(|| panic!("no fitted {key} in {got:?}"))
            .1;
        assert!(
            (value / want - 1.0).abs() <= 0.1,
            "{key}: fitted {value:.4}, true {want}"
        );
    }
    for row in &fitted.comparison.rows {
        if matches!(
            row.statistic,
            Statistic::Speed
                | Statistic::Turning
                | Statistic::NearestNeighbour
                | Statistic::WallDistance
        ) {
            assert!(
                row.ks <= 0.1,
                "{:?}: KS {:.3} between data and fitted model",
                row.statistic,
                row.ks
            );
        }
    }
}

#[test]
fn quick_kicks_near_a_strong_wall_are_fitted_back() {
    recover(&Truth {
        interval: (0.6, 0.4),
        kick_speed: (0.15, 0.4),
        kick_duration: 0.1,
        glide_tau: 0.7,
        wall: 0.25,
        attraction: 0.2,
    });
}

#[test]
fn slow_kicks_near_a_stronger_wall_in_a_tighter_school_are_fitted_back() {
    recover(&Truth {
        interval: (0.9, 0.3),
        kick_speed: (0.12, 0.3),
        kick_duration: 0.15,
        glide_tau: 0.5,
        wall: 0.35,
        attraction: 0.3,
    });
}
