//! Keys of a scene or of one of its species, set by their dotted names as `shoal sweep`
//! writes them (`couzin_mill.behaviours.school.orientation`, `scene.world.size.0`), the
//! result validated as the files are.

use serde_json::Value as Json;
use shoal_schema::Scene;

/// Why a key could not be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeyError {
    /// The key is not `OWNER.dotted.path`.
    #[error("`{key}`: write SPECIES.key or scene.key")]
    NoOwner {
        /// The key as given.
        key: String,
    },
    /// No species of the scene has that name.
    #[error("`{key}`: no species `{owner}` in the scene (its species: {names}; or `scene`)")]
    NoSpecies {
        /// The key as given.
        key: String,
        /// The species it names.
        owner: String,
        /// The scene's species, comma separated.
        names: String,
    },
    /// A part of the path is not there.
    #[error("`{key}`: there is no key `{part}` in `{within}` ({hint})")]
    NoKey {
        /// The key as given.
        key: String,
        /// The missing part.
        part: String,
        /// Where it was looked for.
        within: String,
        /// The nearest key, or the keys there.
        hint: String,
    },
    /// A part indexes a list wrongly.
    #[error("`{key}`: `{within}` is a list of {len}; `{part}` is not an index in it")]
    NoIndex {
        /// The key as given.
        key: String,
        /// The bad index.
        part: String,
        /// The list.
        within: String,
        /// Its length.
        len: usize,
    },
    /// A part goes into something that is neither a table nor a list.
    #[error("`{key}`: `{within}` is not a table")]
    NotATable {
        /// The key as given.
        key: String,
        /// The value that is not.
        within: String,
    },
    /// The key holds no number.
    #[error("`{key}`: `{path}` is not a number")]
    NotANumber {
        /// The key as given.
        key: String,
        /// Its path inside its owner.
        path: String,
    },
    /// The value makes the owner's file invalid.
    #[error("`{key}` = {value} makes `{owner}` invalid: {why}")]
    Invalid {
        /// The key as given.
        key: String,
        /// The value.
        value: f64,
        /// The scene or species.
        owner: String,
        /// The validator's findings.
        why: String,
    },
    /// A value list is not numbers.
    #[error("`{key}`: {why}")]
    Values {
        /// The key as given.
        key: String,
        /// What is wrong.
        why: String,
    },
}

/// One key and the value it is set to.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// `OWNER.dotted.path`.
    pub key: String,
    /// The value.
    pub value: f64,
}

/// Values written `START:END:STEP` (END included, at most 10,000) or `V1,V2,...`.
///
/// # Errors
/// Not numbers, or a range that is empty, backwards or too long.
pub fn parse_values(key: &str, text: &str) -> Result<Vec<f64>, KeyError> {
    let bad = |why: String| KeyError::Values {
        key: key.to_owned(),
        why,
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("`{s}` is not a number")))
    };
    if !text.contains(':') {
        return text.split(',').map(number).collect();
    }
    let parts: Vec<f64> = text.split(':').map(number).collect::<Result<_, _>>()?;
    let [start, end, step] = parts[..] else {
        return Err(bad("a range is START:END:STEP".into()));
    };
    if step <= 0.0 || end < start {
        return Err(bad("a range needs START ≤ END and a STEP above 0".into()));
    }
    let count = ((end - start) / step + 1e-9).floor() + 1.0;
    if count > 10_000.0 {
        return Err(bad(format!("{count} values; at most 10,000")));
    }
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "checked to be at most 10,000"
    )]
    let count = count as u32;
    Ok((0..count).map(|i| start + f64::from(i) * step).collect())
}

/// Sets the number at dotted `path` (list items by index) inside `value`; the key must
/// be there already (every key with a default is, once a file is typed).
fn set_path(value: &mut Json, path: &[&str], x: f64, key: &str) -> Result<(), KeyError> {
    let mut at = value;
    for (i, part) in path.iter().enumerate() {
        let within = path[..i].join(".");
        at = match at {
            Json::Object(map) => {
                let keys: Vec<String> = map.keys().cloned().collect();
                let hint = shoal_schema::expr::suggest(part, keys.iter().map(String::as_str))
                    .unwrap_or_else(|| format!("keys there: {}", keys.join(", ")));
                map.get_mut(*part).ok_or_else(|| KeyError::NoKey {
                    key: key.to_owned(),
                    part: (*part).to_owned(),
                    within,
                    hint,
                })?
            }
            Json::Array(items) => {
                let len = items.len();
                part.parse::<usize>()
                    .ok()
                    .and_then(|k| items.get_mut(k))
                    .ok_or_else(|| KeyError::NoIndex {
                        key: key.to_owned(),
                        part: (*part).to_owned(),
                        within,
                        len,
                    })?
            }
            _ => {
                return Err(KeyError::NotATable {
                    key: key.to_owned(),
                    within,
                });
            }
        };
    }
    if !at.is_number() {
        return Err(KeyError::NotANumber {
            key: key.to_owned(),
            path: path.join("."),
        });
    }
    // A whole number keeps an integer key an integer (a population's `count`).
    let integer = at.is_u64() || at.is_i64();
    *at = if integer && x.fract() == 0.0 && x.abs() < 9.0e15 {
        #[expect(clippy::cast_possible_truncation, reason = "whole and within i64")]
        Json::from(x as i64)
    } else {
        serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
    };
    Ok(())
}

/// A typed species file (its parents already merged in) as TOML that stands alone at the
/// species' own path: without `extends`, whose parents would merge in a second time, and
/// without its model, which is written relative to the file that named it (perhaps a
/// parent elsewhere) and was checked when that file was loaded.
pub(crate) fn self_contained_text(mut json: Json) -> Result<String, String> {
    if let Json::Object(map) = &mut json {
        map.remove("extends");
        if let Some(Json::Object(look)) = map.get_mut("look") {
            look.remove("model");
        }
    }
    toml::to_string(&json).map_err(|e| e.to_string())
}

/// A refused file's errors, one message after another.
pub(crate) fn errors_of(report: &shoal_schema::FileReport) -> String {
    let errors: Vec<&str> = report
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.as_str())
        .collect();
    errors.join("; ")
}

/// `scene` with every setting made, each owner revalidated.
///
/// # Errors
/// A key that is not there or holds no number, or a value its file refuses.
pub fn configured(scene: &Scene, settings: &[Setting]) -> Result<Scene, KeyError> {
    let mut scene = scene.clone();
    for Setting { key, value } in settings {
        let (owner, path) = key
            .split_once('.')
            .ok_or_else(|| KeyError::NoOwner { key: key.clone() })?;
        let path: Vec<&str> = path.split('.').collect();
        let invalid = |why: String| KeyError::Invalid {
            key: key.clone(),
            value: *value,
            owner: owner.to_owned(),
            why,
        };
        if !value.is_finite() {
            // What the file's own check says of a number that is not one.
            return Err(invalid(format!(
                "`{}` must be a finite number, not {value}",
                path.join(".")
            )));
        }
        if owner == "scene" {
            let mut json = serde_json::to_value(&scene.file).map_err(|e| invalid(e.to_string()))?;
            set_path(&mut json, &path, *value, key)?;
            // Checked as the file would be, with the file's own messages.
            let text = toml::to_string(&json).map_err(|e| invalid(e.to_string()))?;
            let (report, file) = shoal_schema::parse_scene_file(&scene.path, &text);
            scene.file = file.ok_or_else(|| invalid(errors_of(&report)))?;
            continue;
        }
        let index = scene
            .species
            .iter()
            .position(|s| s.name() == owner)
            .ok_or_else(|| KeyError::NoSpecies {
                key: key.clone(),
                owner: owner.to_owned(),
                names: scene
                    .species
                    .iter()
                    .map(shoal_schema::Species::name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let species = &scene.species[index];
        let mut json = serde_json::to_value(&species.file).map_err(|e| invalid(e.to_string()))?;
        set_path(&mut json, &path, *value, key)?;
        let text = self_contained_text(json).map_err(invalid)?;
        let (report, parsed) = shoal_schema::parse_species(&species.path, &text);
        let mut parsed = parsed.ok_or_else(|| invalid(errors_of(&report)))?;
        // The text holds the central values of its distributions: every other key keeps
        // its own, and the key set is one number now.
        let set = path.join(".");
        let kept = |list: &[shoal_schema::Varying]| -> Vec<shoal_schema::Varying> {
            list.iter()
                .filter(|v| v.key.to_string() != set)
                .cloned()
                .collect()
        };
        parsed.variation = kept(&species.variation);
        parsed.per_kick = kept(&species.per_kick);
        // What the text left out to stand alone: its parent and its model, both resolved.
        parsed.file.extends.clone_from(&species.file.extends);
        parsed.file.look.model.clone_from(&species.file.look.model);
        parsed.parent.clone_from(&species.parent);
        parsed.model.clone_from(&species.model);
        scene.species[index] = parsed;
    }
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `scene` with one key set, or why not.
    fn set_one(scene: &Scene, key: &str, value: f64) -> Result<Scene, KeyError> {
        configured(
            scene,
            &[Setting {
                key: key.into(),
                value,
            }],
        )
    }

    fn default_scene() -> Scene {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../species/scenes/default.toml");
        shoal_schema::load_scene(&path).expect("the default scene")
    }

    /// A sweep or fit that sets one key of a species whose fish differ keeps every
    /// other distribution (and a burst-and-coast gait's per-kick ones); the key set is
    /// one number for every fish.
    #[test]
    fn setting_one_key_keeps_the_other_keys_distributions() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let varied =
            shoal_schema::load_scene(&root.join("species/schooling/scenes/spatial_sorting.toml"))
                .expect("the spatial-sorting scene");
        let set = configured(
            &varied,
            &[Setting {
                key: "couzin_varied.body.cruise_speed".into(),
                value: 2.5,
            }],
        )
        .expect("a valid setting");
        let keys: Vec<String> = set.species[0]
            .variation
            .iter()
            .map(|v| v.key.to_string())
            .collect();
        assert_eq!(keys, ["body.radius"], "only the key set stops varying");
        let rummy =
            shoal_schema::load_scene(&root.join("species/schooling/scenes/rummy_nose_pair.toml"))
                .expect("the rummy-nose pair");
        let set = configured(
            &rummy,
            &[Setting {
                key: "rummy_nose_tetra.body.gait.glide_tau".into(),
                value: 0.6,
            }],
        )
        .expect("a valid setting");
        assert_eq!(
            set.species[0].per_kick.len(),
            2,
            "kick speed and interval still drawn per kick"
        );
    }

    #[test]
    fn numbers_are_set_at_dotted_keys_integers_as_integers() {
        let scene = default_scene();
        let set = |key: &str, value: f64| set_one(&scene, key, value);
        let faster = set("neon_tetra.body.max_speed", 5.0).expect("a species key");
        assert!((faster.species[0].file.body.max_speed - 5.0).abs() < 1e-6);
        let crowd = set("scene.population.0.count", 300.0).expect("an integer key");
        assert_eq!(crowd.file.population[0].count, 300);
        assert!(
            set("scene.population.0.count", 2.5).is_err(),
            "a count is whole"
        );
        assert!(matches!(
            set("neon_tetra.body.max_sped", 1.0),
            Err(KeyError::NoKey { hint, .. }) if hint.contains("max_speed")
        ));
        assert!(matches!(
            set("salmon.body.mass", 1.0),
            Err(KeyError::NoSpecies { .. })
        ));
    }

    /// A scene key is checked as the file checks it, with the file's own messages: a step
    /// of 0 or below, a negative count and a number that is not one are refused.
    #[test]
    fn every_value_the_file_refuses_is_refused() {
        let scene = default_scene();
        let set = |key: &str, value: f64| {
            set_one(&scene, key, value)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        for dt in [0.0, -0.1, 2.0] {
            let e = set("scene.dt", dt).expect_err("a step the file refuses");
            assert!(e.contains("`dt`") || e.contains("dt"), "{e}");
        }
        let e = set("scene.population.0.count", -3.0).expect_err("a negative count");
        assert!(!e.contains("unsupported"), "{e}");
        let e = set("neon_tetra.body.mass", f64::NAN).expect_err("NaN");
        assert!(e.contains("must be a finite number, not NaN"), "{e}");
        let e = set("scene.seed", f64::INFINITY).expect_err("infinity");
        assert!(e.contains("must be a finite number"), "{e}");
        set("scene.dt", 0.05).expect("a good step");
        set("scene.world.size.0", 50.0).expect("a good size");
    }

    #[test]
    fn ranges_and_lists_parse_and_bad_ones_say_why() {
        assert_eq!(parse_values("k", "0:1:0.5"), Ok(vec![0.0, 0.5, 1.0]));
        assert_eq!(parse_values("k", "1,3"), Ok(vec![1.0, 3.0]));
        assert!(parse_values("k", "1:0:1").is_err());
        assert!(parse_values("k", "a").is_err_and(|e| e.to_string().contains("`a`")));
    }
}
