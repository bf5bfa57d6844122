//! A loaded scene as text that stands alone: what a task sent to another process or
//! machine carries, so that it runs the scene that was loaded (with every setting made
//! since), not whatever the files on that machine say now, wherever it is started.
//!
//! Each species goes as its merged file (its parents already in, so no `extends`), its
//! drawn keys listed beside it in their order (the draws follow that order), and the
//! scene as its typed file. Models are left out: only a renderer reads them.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use serde_json::Value as Json;
use shoal_schema::source::KeyPath;
use shoal_schema::{Bounds, Distribution, Scene, Species, Varying};

/// Why a carried scene could not be rebuilt.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PortableError {
    /// The text is not a carried scene.
    #[error("not a carried scene: {0}")]
    Format(String),
    /// A species' text no longer validates (a different Shoal version on the other end).
    #[error("species `{species}` does not rebuild: {why}")]
    Species {
        /// Its name.
        species: String,
        /// The validator's findings.
        why: String,
    },
}

/// A drawn key, as carried.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct CarriedVarying {
    key: String,
    /// `normal`, `uniform` or `log_normal`, with its two parameters.
    kind: String,
    a: f64,
    b: f64,
    /// The key's range; `None` for an open end.
    min: Option<f64>,
    min_exclusive: bool,
    max: Option<f64>,
}

impl CarriedVarying {
    fn of(v: &Varying) -> Self {
        let (kind, a, b) = match v.distribution {
            Distribution::Normal { mean, sd } => ("normal", mean, sd),
            Distribution::Uniform { min, max } => ("uniform", min, max),
            Distribution::LogNormal { median, log_sd } => ("log_normal", median, log_sd),
        };
        let finite = |x: f64| x.is_finite().then_some(x);
        Self {
            key: v.key.to_string(),
            kind: kind.to_owned(),
            a,
            b,
            min: finite(v.bounds.min),
            min_exclusive: v.bounds.min_exclusive,
            max: finite(v.bounds.max),
        }
    }

    fn varying(&self) -> Result<Varying, PortableError> {
        let distribution = match self.kind.as_str() {
            "normal" => Distribution::Normal {
                mean: self.a,
                sd: self.b,
            },
            "uniform" => Distribution::Uniform {
                min: self.a,
                max: self.b,
            },
            "log_normal" => Distribution::LogNormal {
                median: self.a,
                log_sd: self.b,
            },
            other => return Err(PortableError::Format(format!("no distribution `{other}`"))),
        };
        Ok(Varying {
            key: KeyPath::parse(&self.key),
            distribution,
            bounds: Bounds {
                min: self.min.unwrap_or(f64::NEG_INFINITY),
                min_exclusive: self.min_exclusive,
                max: self.max.unwrap_or(f64::INFINITY),
            },
        })
    }
}

/// One species, as carried.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct CarriedSpecies {
    path: PathBuf,
    parent: Option<PathBuf>,
    /// The merged file as TOML: no `extends`, no model, drawn keys at their central values.
    text: String,
    variation: Vec<CarriedVarying>,
    per_kick: Vec<CarriedVarying>,
}

/// A scene that stands alone, to send elsewhere and rebuild there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PortableScene {
    path: PathBuf,
    file: Json,
    species: Vec<CarriedSpecies>,
}

impl PortableScene {
    /// The scene as it is now, settings included.
    ///
    /// # Errors
    /// A species file that cannot be written as TOML (not one the loader accepted).
    pub fn of(scene: &Scene) -> Result<Self, PortableError> {
        let species = scene
            .species
            .iter()
            .map(|s| {
                let json = serde_json::to_value(&s.file)
                    .map_err(|e| PortableError::Format(e.to_string()))?;
                Ok(CarriedSpecies {
                    path: s.path.clone(),
                    parent: s.parent.clone(),
                    text: crate::keys::self_contained_text(json).map_err(PortableError::Format)?,
                    variation: s.variation.iter().map(CarriedVarying::of).collect(),
                    per_kick: s.per_kick.iter().map(CarriedVarying::of).collect(),
                })
            })
            .collect::<Result<_, PortableError>>()?;
        Ok(Self {
            path: scene.path.clone(),
            file: serde_json::to_value(&scene.file)
                .map_err(|e| PortableError::Format(e.to_string()))?,
            species,
        })
    }

    /// As JSON text.
    ///
    /// # Errors
    /// Never for a scene [`PortableScene::of`] made; the serialiser's error otherwise.
    pub fn to_json(&self) -> Result<String, PortableError> {
        serde_json::to_string(self).map_err(|e| PortableError::Format(e.to_string()))
    }

    /// From JSON text [`PortableScene::to_json`] wrote.
    ///
    /// # Errors
    /// Text that is not a carried scene.
    pub fn from_json(text: &str) -> Result<Self, PortableError> {
        serde_json::from_str(text).map_err(|e| PortableError::Format(e.to_string()))
    }

    /// The scene rebuilt, reading no file: each species validated again from its text.
    ///
    /// # Errors
    /// A species that no longer validates, or a scene file that no longer types.
    pub fn scene(&self) -> Result<Scene, PortableError> {
        let species = self
            .species
            .iter()
            .map(CarriedSpecies::species)
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Scene {
            file: serde_json::from_value(self.file.clone())
                .map_err(|e| PortableError::Format(e.to_string()))?,
            path: self.path.clone(),
            species,
        })
    }
}

impl CarriedSpecies {
    fn species(&self) -> Result<Species, PortableError> {
        let (report, parsed) = shoal_schema::parse_species(&self.path, &self.text);
        let mut species = parsed.ok_or_else(|| PortableError::Species {
            species: self.path.display().to_string(),
            why: crate::keys::errors_of(&report),
        })?;
        species.variation = self
            .variation
            .iter()
            .map(CarriedVarying::varying)
            .collect::<Result<_, _>>()?;
        species.per_kick = self
            .per_kick
            .iter()
            .map(CarriedVarying::varying)
            .collect::<Result<_, _>>()?;
        species.parent.clone_from(&self.parent);
        Ok(species)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A carried scene rebuilds to the same run, bit for bit: drawn individuals, a
    /// species that extends another and a scene key set since loading included.
    #[test]
    fn a_carried_scene_runs_as_the_loaded_one() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for rel in [
            "species/schooling/scenes/spatial_sorting.toml",
            "species/evasion/scenes/predator_attack.toml",
        ] {
            let loaded = shoal_schema::load_scene(&root.join(rel)).expect("a shipped scene");
            let scene = crate::configured(
                &loaded,
                &[crate::Setting {
                    key: "scene.seed".into(),
                    value: 9.0,
                }],
            )
            .expect("a setting");
            let carried = PortableScene::of(&scene).expect("carried");
            let json = carried.to_json().expect("JSON");
            let rebuilt = PortableScene::from_json(&json)
                .and_then(|p| p.scene())
                .expect("rebuilt");
            let run = |s: &Scene| {
                let mut w = shoal_runtime::World::from_scene(s).expect("a world");
                for _ in 0..40 {
                    w.step(s.file.dt);
                }
                (0..w.fish_count())
                    .map(|i| w.fish.pos(i).to_array())
                    .collect::<Vec<_>>()
            };
            assert_eq!(run(&rebuilt), run(&scene), "{rel}");
            assert_eq!(rebuilt.file.seed, 9);
        }
    }
}
