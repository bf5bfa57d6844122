//! A burst-and-coast gait read off tracks directly, as Calovi et al. (2018) measure theirs
//! before fitting anything: the medians of the kicks `shoal_tracks` detects give the
//! gait's interval, kick duration, kick speed and glide time constant, so that a fit
//! searches only what the tracks cannot show at once.

use std::borrow::Cow;

use shoal_schema::species::Gait;
use shoal_schema::{Distribution, Scene, Species, Varying};
use shoal_tracks::{Statistic, Stats, Summary};
use statrs::statistics::Statistics as _;

use crate::{Fit, FitError, Fitted, KeyError, Setting, Stage, Trial, configured};

/// The fewest kicks an estimate is taken from.
pub const MIN_KICKS: usize = 20;

/// How often [`read_gait`] corrects its reading by the model's own.
pub const GAIT_CORRECTIONS: usize = 2;

/// One gait key read off the tracks: its central value and, where the species draws it
/// anew at each kick, the distribution the kicks show.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// `SPECIES.body.gait.KEY`.
    pub key: String,
    /// The median (the central value of `drawn`, when there is one).
    pub value: f64,
    /// The distribution each kick draws from, of the family the species declares, with
    /// the spread the tracks show; `None` for a key the species writes as one number.
    pub drawn: Option<Distribution>,
}

impl Estimate {
    /// The value as a setting of its key (the central value).
    #[must_use]
    pub fn setting(&self) -> Setting {
        Setting {
            key: self.key.clone(),
            value: self.value,
        }
    }

    /// The value as a species file writes it: a number, or the distribution.
    #[must_use]
    pub fn to_toml(&self) -> String {
        let e = self.rounded();
        e.drawn.map_or_else(|| e.value.to_string(), |d| d.to_toml())
    }

    /// This estimate rounded to the four decimals a fitted species file writes, so that
    /// the model fitted is the file written: a glide τ read as 0.6999990 and used as such
    /// would shift every glide of the model off the data's by more than their spread.
    #[must_use]
    pub fn rounded(&self) -> Self {
        Self {
            key: self.key.clone(),
            value: as_written(self.value),
            drawn: self.drawn.map(rounded),
        }
    }

    /// Scales this estimate by how far the `model`'s kicks fall short of the `data`'s:
    /// the central value by the ratio of their means (a mean moves smoothly with the
    /// value, where a median of durations counted in frames jumps), the spread by the
    /// ratio of theirs. A ratio that is not a finite positive number is left out.
    fn scale_by(&mut self, data: &[f64], model: &[f64]) {
        let ratio = |d: f64, m: f64| {
            let r = d / m;
            if r.is_finite() && r > 0.0 { r } else { 1.0 }
        };
        self.value *= ratio(data.mean(), model.mean());
        self.drawn = self.drawn.map(|d| {
            let widened = ratio(spread_of(d, data), spread_of(d, model));
            shaped(d, self.value, spread(d) * widened)
        });
    }
}

/// The gait keys of `species` (a `burst_coast` one) as the kicks in `data` show them;
/// none when the species swims steadily or the data show fewer than [`MIN_KICKS`]
/// kicks. Speeds are converted from the data's body lengths to the species' (twice its
/// radius). A key the species draws at each kick keeps its distribution's family with
/// the tracks' median and spread: a model whose kicks were all alike could not match
/// the data's spread of speeds, however its other keys were fitted.
#[must_use]
pub fn gait_from_kicks(species: &Species, data: &Stats) -> Vec<Estimate> {
    if !matches!(species.file.body.gait, Gait::BurstCoast(_))
        || data.kick_interval.len() < MIN_KICKS
    {
        return Vec::new();
    }
    kick_samples(species, data)
        .into_iter()
        .filter_map(|(key, samples)| {
            let value = Summary::of(&samples).median;
            (value.is_finite() && value > 0.0).then(|| {
                let declared = species
                    .per_kick
                    .iter()
                    .find(|v| v.key.last_key() == Some(key))
                    .map(|v| v.distribution);
                Estimate {
                    key: format!("{}.body.gait.{key}", species.name()),
                    value,
                    drawn: declared.map(|d| shaped(d, value, spread_of(d, &samples))),
                }
            })
        })
        .collect()
}

/// Each gait key's samples in `data`: the kicks' intervals, durations, peak speeds (in
/// the species' unit, twice its radius a body length) and glide time constants (these
/// only from [`MIN_KICKS`] glides on).
fn kick_samples<'a>(species: &Species, data: &'a Stats) -> Vec<(&'static str, Cow<'a, [f64]>)> {
    let body_length = 2.0 * f64::from(species.file.body.radius);
    let mut keys = vec![
        ("interval", Cow::Borrowed(data.kick_interval.as_slice())),
        (
            "kick_duration",
            Cow::Borrowed(data.kick_duration.as_slice()),
        ),
        (
            "kick_speed",
            Cow::Owned(data.kick_speed.iter().map(|s| s * body_length).collect()),
        ),
    ];
    if data.glide_tau.len() >= MIN_KICKS {
        keys.push(("glide_tau", Cow::Borrowed(data.glide_tau.as_slice())));
    }
    keys
}

/// The samples of gait key `key` among `all` (from [`kick_samples`]).
fn samples_of<'s>(all: &'s [(&str, Cow<'_, [f64]>)], key: &str) -> Option<&'s [f64]> {
    all.iter()
        .find(|(k, _)| *k == key)
        .map(|(_, xs)| xs.as_ref())
}

/// The gait of `fit`'s species read off `data` (keys `fit` searches left out), then
/// corrected for what reading kicks off tracks misses: a drawn kick slower than the
/// glide it ends is no rise in speed, so the tracks show fewer, stronger kicks further
/// apart than the fish made, and a duration is counted in whole frames. The model with
/// the reading is filmed as `fit` films its candidates, with its searched keys `at`
/// these values, its kicks are read the same way, and each value is scaled by data /
/// model, [`GAIT_CORRECTIONS`] times.
///
/// # Errors
/// As [`Fit::model`].
pub fn read_gait(
    fit: &Fit,
    scene: &Scene,
    data: &Stats,
    at: &[f64],
) -> Result<Vec<Estimate>, FitError> {
    let index = fit.check(scene)?;
    let species = &scene.species[index];
    let searched = |e: &Estimate| fit.vary.iter().any(|b| b.key == e.key);
    let mut estimates: Vec<Estimate> = gait_from_kicks(species, data)
        .into_iter()
        .filter(|e| !searched(e))
        .collect();
    let data_samples = kick_samples(species, data);
    for _ in 0..GAIT_CORRECTIONS {
        if estimates.is_empty() {
            break;
        }
        let model = fit.model(&with_gait(scene, &estimates)?, at)?;
        let model_samples = kick_samples(species, &model);
        // A glide's τ is read exactly off any glide the next kick does not cut short,
        // whatever kick came before it: there is nothing missed to correct.
        for e in estimates
            .iter_mut()
            .filter(|e| !e.key.ends_with(".glide_tau"))
        {
            let key = e.key.rsplit('.').next().unwrap_or_default();
            if let (Some(d), Some(m)) = (
                samples_of(&data_samples, key),
                samples_of(&model_samples, key),
            ) {
                e.scale_by(d, m);
            }
        }
    }
    Ok(estimates.iter().map(Estimate::rounded).collect())
}

/// What [`fit_with_gait`] found: the fit, the gait read off the tracks, and the scene
/// with that gait, which the fit's values are for.
#[derive(Debug, Clone)]
pub struct GaitFit {
    /// The search's result (every candidate of both rounds in its trials).
    pub fitted: Fitted,
    /// The gait read off the tracks (empty for a steady species).
    pub gait: Vec<Estimate>,
    /// The scene with the gait set.
    pub scene: Scene,
}

/// The most candidates [`fit_with_gait`] measures for `fit` of `species`: the grid, a
/// local search from each start (argmin's Nelder–Mead measures about two a step), and
/// for a burst-and-coast species the second round's restart and search.
#[must_use]
pub fn candidates_at_most(fit: &Fit, species: &Species) -> u64 {
    let steps = fit.iterations * 2;
    let second_round = if matches!(species.file.body.gait, Gait::BurstCoast(_)) {
        steps + 1
    } else {
        0
    };
    fit.grid_points().len() as u64 + steps * fit.starts as u64 + second_round
}

/// `fit` run as Calovi et al. fit theirs: the gait read off the tracks first (at the
/// searched keys' midpoints), the rest searched; then, because what reading kicks misses
/// depends on the searched keys too, the gait read again at the values found and the
/// search continued from them. A steady species is fitted in one round.
///
/// # Errors
/// As [`Fit::run`].
pub fn fit_with_gait(
    fit: &Fit,
    scene: &Scene,
    data: &Stats,
    progress: &(dyn Fn(&Trial) + Sync),
) -> Result<GaitFit, FitError> {
    let middle: Vec<f64> = fit.vary.iter().map(|b| b.low.midpoint(b.high)).collect();
    let gait = read_gait(fit, scene, data, &middle)?;
    let first_scene = with_gait(scene, &gait)?;
    let first = fit.run(&first_scene, data, progress)?;
    if gait.is_empty() {
        return Ok(GaitFit {
            fitted: first,
            gait,
            scene: first_scene,
        });
    }
    let gait = read_gait(fit, scene, data, &first.values)?;
    let scene = with_gait(scene, &gait)?;
    let restart = Trial {
        stage: Stage::Local,
        distance: fit.distance(&scene, data, &first.values)?,
        values: first.values,
    };
    progress(&restart);
    let mut fitted = fit.refine(&scene, data, vec![restart], progress)?;
    let mut trials = first.trials;
    trials.append(&mut fitted.trials);
    fitted.trials = trials;
    Ok(GaitFit {
        fitted,
        gait,
        scene,
    })
}

/// How widely `samples` spread, as a distribution of `family`'s measures it: the
/// standard deviation of ln x for a log-normal, of x for a normal, the half-width of the
/// uniform of the same standard deviation.
fn spread_of(family: Distribution, samples: &[f64]) -> f64 {
    match family {
        Distribution::LogNormal { .. } => samples
            .iter()
            .filter(|x| **x > 0.0)
            .map(|x| x.ln())
            .std_dev(),
        Distribution::Normal { .. } => samples.std_dev(),
        Distribution::Uniform { .. } => 3.0_f64.sqrt() * samples.std_dev(),
    }
}

/// The spread of `d`, as [`spread_of`] measures it.
fn spread(d: Distribution) -> f64 {
    match d {
        Distribution::LogNormal { log_sd, .. } => log_sd,
        Distribution::Normal { sd, .. } => sd,
        Distribution::Uniform { min, max } => (max - min) / 2.0,
    }
}

/// A distribution of `family`'s about `centre` (its median, mean or midpoint) with
/// `spread` (as [`spread_of`] measures it).
fn shaped(family: Distribution, centre: f64, spread: f64) -> Distribution {
    match family {
        Distribution::LogNormal { .. } => Distribution::LogNormal {
            median: centre,
            log_sd: spread,
        },
        Distribution::Normal { .. } => Distribution::Normal {
            mean: centre,
            sd: spread,
        },
        Distribution::Uniform { .. } => Distribution::Uniform {
            min: centre - spread,
            max: centre + spread,
        },
    }
}

/// `x` rounded to the four decimals a fitted species file writes.
#[must_use]
pub fn as_written(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// `d` with its parameters rounded to four decimals.
fn rounded(d: Distribution) -> Distribution {
    let r = as_written;
    match d {
        Distribution::Normal { mean, sd } => Distribution::Normal {
            mean: r(mean),
            sd: r(sd),
        },
        Distribution::Uniform { min, max } => Distribution::Uniform {
            min: r(min),
            max: r(max),
        },
        Distribution::LogNormal { median, log_sd } => Distribution::LogNormal {
            median: r(median),
            log_sd: r(log_sd),
        },
    }
}

/// `scene` with the gait of its species set as `estimates` say: each central value set
/// (and checked) as [`configured`] sets a key, and each drawn key drawn at every kick
/// from its estimated distribution, within the key's own bounds.
///
/// # Errors
/// A key the scene's species lack, or a value their files refuse.
pub fn with_gait(scene: &Scene, estimates: &[Estimate]) -> Result<Scene, KeyError> {
    let settings: Vec<Setting> = estimates.iter().map(Estimate::setting).collect();
    let mut out = configured(scene, &settings)?;
    for e in estimates {
        let Some(distribution) = e.drawn else {
            continue;
        };
        let (owner, path) = e.key.split_once('.').unwrap_or_default();
        let declared = scene
            .species
            .iter()
            .find(|s| s.name() == owner)
            .and_then(|s| s.per_kick.iter().find(|v| v.key.to_string() == path));
        if let (Some(species), Some(declared)) =
            (out.species.iter_mut().find(|s| s.name() == owner), declared)
        {
            species.per_kick.push(Varying {
                distribution,
                ..declared.clone()
            });
        }
    }
    Ok(out)
}

/// The statistics a fit of `species` compares: every one for a burst-and-coast species
/// (its kicks, the neighbour's angles and the acceleration describe how it swims), and
/// for a steady one the statistics its fits were validated on (speed, turning, the two
/// spacings, P and M) with the wall's distance where the tracks have a round tank. A
/// steady fish's only "kicks" are a wall stopping it short.
#[must_use]
pub fn statistics_for(species: &Species) -> Vec<Statistic> {
    if matches!(species.file.body.gait, Gait::BurstCoast(_)) {
        return Statistic::ALL.to_vec();
    }
    Statistic::ALL
        .into_iter()
        .filter(|s| {
            !s.is_kick()
                && !matches!(
                    s,
                    Statistic::Acceleration | Statistic::RelativeHeading | Statistic::ViewingAngle
                )
        })
        .collect()
}
