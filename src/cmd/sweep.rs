//! `shoal sweep`: a parameter study. Any number of species or scene keys vary over
//! ranges (`--vary couzin_mill.behaviours.school.orientation=0:15:1`); every combination
//! runs `--replicates` times with its own seed, all in parallel, and each run's group
//! measures, averaged over the last part of the run, become one row of `sweep.csv`.
//! `--plot METRIC` draws that metric over the first two varied keys as a heatmap.
//! `--shard K/N` runs a deterministic share of the runs, for spreading a large sweep over
//! machines; `shoal sweep merge` joins the shards' files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use serde_json::Value as Json;
use shoal_runtime::World;
use shoal_schema::Scene;

/// Arguments of `shoal sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    /// Join the CSV files of a sharded sweep, or plot one.
    #[command(subcommand)]
    merge: Option<Merge>,
    /// Scene whose species and keys are varied (default: the default scene).
    scene: Option<PathBuf>,
    /// A key to vary and its values: `SPECIES.dotted.key=START:END:STEP` (END included)
    /// or `=V1,V2,…`; `scene.dotted.key` for a scene key. Repeat for more keys.
    #[arg(long = "vary", value_parser = parse_vary, required = true)]
    vary: Vec<Vary>,
    /// Runs of each combination, seeds the scene's seed, +1, +2, …
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    replicates: u64,
    /// Steps of each run.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..))]
    steps: u64,
    /// The share of each run, at its end, that the measures are averaged over.
    #[arg(long, default_value_t = 0.5, value_parser = share)]
    last: f64,
    /// Measure every this many steps of that share.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
    /// Run only share K of N (`--shard 2/8`): the runs whose index is K−1 modulo N.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(u64, u64)>,
    /// Folder for `sweep.csv` (and the heatmap).
    #[arg(long, default_value = "sweep")]
    out: PathBuf,
    /// Draw this column of `sweep.csv` (e.g. `couzin_mill_rotation`), averaged over
    /// replicates, as a heatmap over the first two varied keys: `heatmap.png`.
    #[arg(long)]
    plot: Option<String>,
}

/// `shoal sweep merge`.
#[derive(Debug, clap::Subcommand)]
enum Merge {
    /// Join shards' `sweep.csv` files into one, in run order.
    Merge {
        /// The shards' CSV files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The merged file.
        #[arg(long, default_value = "sweep.csv")]
        out: PathBuf,
    },
    /// Draw one column of a `sweep.csv` as a heatmap over its first two varied keys.
    Plot {
        /// The sweep's CSV file.
        csv: PathBuf,
        /// The column to draw, e.g. `couzin_mill_rotation`.
        metric: String,
        /// The picture.
        #[arg(long, default_value = "heatmap.png")]
        out: PathBuf,
    },
}

/// One varied key and its values.
#[derive(Debug, Clone)]
struct Vary {
    key: String,
    values: Vec<f64>,
}

fn parse_vary(text: &str) -> Result<Vary, String> {
    let (key, range) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}`: write KEY=START:END:STEP or KEY=V1,V2,…"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{key}`: `{s}` is not a number"))
    };
    let values = if range.contains(':') {
        let parts: Vec<f64> = range.split(':').map(number).collect::<Result<_, _>>()?;
        let [start, end, step] = parts[..] else {
            return Err(format!("`{key}`: a range is START:END:STEP"));
        };
        if step <= 0.0 || end < start {
            return Err(format!(
                "`{key}`: a range needs START ≤ END and a STEP above 0"
            ));
        }
        let count = ((end - start) / step + 1e-9).floor() + 1.0;
        if count > 10_000.0 {
            return Err(format!("`{key}`: {count} values; at most 10,000"));
        }
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "checked to be at most 10,000"
        )]
        let count = count as u32;
        (0..count).map(|i| start + f64::from(i) * step).collect()
    } else {
        range.split(',').map(number).collect::<Result<_, _>>()?
    };
    Ok(Vary {
        key: key.trim().to_owned(),
        values,
    })
}

fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let parsed = text
        .split_once('/')
        .and_then(|(k, n)| Some((k.parse::<u64>().ok()?, n.parse::<u64>().ok()?)));
    match parsed {
        Some((k, n)) if (1..=n).contains(&k) => Ok((k, n)),
        _ => Err(format!("`{text}`: write K/N with 1 ≤ K ≤ N")),
    }
}

fn share(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 1.0 => Ok(v),
        _ => Err(format!("`{text}`: a share is a number in (0, 1]")),
    }
}

/// Sets the number at dotted `path` (array items by index) inside `value`; the key must
/// be there already (every key with a default is, once a file is typed).
fn set_path(value: &mut Json, path: &[&str], x: f64, shown: &str) -> Result<()> {
    let mut at = value;
    for (i, part) in path.iter().enumerate() {
        let here = path[..i].join(".");
        at = match at {
            Json::Object(map) => {
                let keys: Vec<String> = map.keys().cloned().collect();
                map.get_mut(*part).with_context(|| {
                    let hint = shoal_schema::expr::suggest(part, keys.iter().map(String::as_str))
                        .unwrap_or_else(|| format!("keys there: {}", keys.join(", ")));
                    format!("`--vary {shown}`: there is no key `{part}` in `{here}` ({hint})")
                })?
            }
            Json::Array(items) => {
                let len = items.len();
                part.parse::<usize>()
                    .ok()
                    .and_then(|k| items.get_mut(k))
                    .with_context(|| {
                        format!("`--vary {shown}`: `{here}` is a list of {len}; `{part}` is not an index in it")
                    })?
            }
            _ => bail!("`--vary {shown}`: `{here}` is not a table"),
        };
    }
    anyhow::ensure!(
        at.is_number(),
        "`--vary {shown}`: `{}` is not a number",
        path.join(".")
    );
    *at = serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number);
    Ok(())
}

/// The scene with each key of `values` set, revalidated.
fn configured(scene: &Scene, keys: &[Vary], values: &[f64]) -> Result<Scene> {
    let mut scene = scene.clone();
    for (vary, &x) in keys.iter().zip(values) {
        let (owner, path) = vary
            .key
            .split_once('.')
            .with_context(|| format!("`--vary {}`: write SPECIES.key or scene.key", vary.key))?;
        let path: Vec<&str> = path.split('.').collect();
        if owner == "scene" {
            let mut json = serde_json::to_value(&scene.file)?;
            set_path(&mut json, &path, x, &vary.key)?;
            scene.file = serde_json::from_value(json)
                .with_context(|| format!("`--vary {}` = {x} makes the scene invalid", vary.key))?;
            continue;
        }
        let index = scene
            .species
            .iter()
            .position(|s| s.name() == owner)
            .with_context(|| {
                let names: Vec<&str> = scene
                    .species
                    .iter()
                    .map(shoal_schema::Species::name)
                    .collect();
                format!(
                    "`--vary {}`: no species `{owner}` in the scene (its species: {}; or `scene`)",
                    vary.key,
                    names.join(", ")
                )
            })?;
        let species = &scene.species[index];
        let mut json = serde_json::to_value(&species.file)?;
        set_path(&mut json, &path, x, &vary.key)?;
        let text = toml::to_string(&json)?;
        let (report, parsed) = shoal_schema::parse_species(&species.path, &text);
        scene.species[index] = parsed.with_context(|| {
            let why: Vec<String> = report
                .diagnostics
                .iter()
                .map(|d| d.message.clone())
                .collect();
            format!(
                "`--vary {}` = {x} makes `{owner}` invalid: {}",
                vary.key,
                why.join("; ")
            )
        })?;
    }
    Ok(scene)
}

/// Every combination of the keys' values, the first key varying slowest.
fn combinations(keys: &[Vary]) -> Vec<Vec<f64>> {
    keys.iter().fold(vec![Vec::new()], |acc, k| {
        acc.iter()
            .flat_map(|prefix| {
                k.values.iter().map(move |&v| {
                    let mut c = prefix.clone();
                    c.push(v);
                    c
                })
            })
            .collect()
    })
}

/// One run of a configured scene: its measures for `sweep.csv`.
fn run_one(scene: &Scene, args: &Args, seed: u64) -> Result<Vec<f64>> {
    let mut world =
        World::from_scene_with_seed(scene, seed).context("could not build the world")?;
    world.record_events = false;
    #[expect(
        clippy::cast_precision_loss,
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "step counts"
    )]
    let from = (args.steps as f64 * (1.0 - args.last)) as u64;
    let species = world.species().len();
    let mut sums = vec![0.0_f64; species * super::simulate::METRICS.len()];
    let mut samples = 0.0;
    for step in 1..=args.steps {
        world.step(scene.file.dt);
        if step > from && (step - from).is_multiple_of(args.every) {
            samples += 1.0;
            for s in 0..species {
                let row = super::simulate::metric_values(&super::simulate::group_stats(&world, s));
                for (k, v) in row.iter().enumerate() {
                    sums[s * row.len() + k] += v;
                }
            }
        }
    }
    Ok(sums
        .into_iter()
        .map(|v| v / f64::max(samples, 1.0))
        .collect())
}

/// Runs the command.
///
/// # Errors
/// An invalid scene, a bad `--vary`, or an output that could not be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    match &args.merge {
        Some(Merge::Merge { files, out }) => return merge(files, out),
        Some(Merge::Plot { csv, metric, out }) => {
            super::heatmap::draw(csv, metric, out)?;
            eprintln!("wrote {}", out.display());
            return Ok(ExitCode::SUCCESS);
        }
        None => {}
    }
    let path = super::scene_or_default(args.scene.clone());
    let scene = super::simulate::load(&path)?;
    let combos = combinations(&args.vary);
    // Every combination is configured (and validated) once, before anything runs: a
    // bad key fails at once, and replicates share their scene.
    let scenes: Vec<Scene> = combos
        .iter()
        .map(|values| configured(&scene, &args.vary, values))
        .collect::<Result<_>>()?;
    let runs: Vec<(u64, usize, u64)> = (0..combos.len())
        .flat_map(|c| (0..args.replicates).map(move |r| (c, r)))
        .enumerate()
        .map(|(i, (c, r))| (i as u64, c, r))
        .filter(|(i, _, _)| args.shard.is_none_or(|(k, n)| i % n == k - 1))
        .collect();
    eprintln!(
        "sweep over {} key(s): {} combination(s) × {} replicate(s), {} run(s) here, {} steps each",
        args.vary.len(),
        combos.len(),
        args.replicates,
        runs.len(),
        args.steps
    );
    let bar = super::progress_bar(
        runs.len() as u64,
        "{spinner} sweeping [{bar:40}] {pos}/{len} runs ({eta})",
    );
    let rows: Vec<Result<Vec<String>>> = runs
        .par_iter()
        .map(|&(index, combo, replicate)| {
            let seed = scene.file.seed.wrapping_add(replicate);
            let measured = run_one(&scenes[combo], args, seed);
            bar.inc(1);
            let mut row = vec![index.to_string(), replicate.to_string(), seed.to_string()];
            row.extend(combos[combo].iter().map(f64::to_string));
            row.extend(measured?.iter().map(|v| format!("{v:.6}")));
            Ok(row)
        })
        .collect();
    bar.finish_and_clear();
    let mut header = vec!["run".to_owned(), "replicate".to_owned(), "seed".to_owned()];
    header.extend(args.vary.iter().map(|v| v.key.clone()));
    for s in &scene.species {
        header.extend(
            super::simulate::METRICS
                .iter()
                .map(|m| format!("{}_{m}", s.name())),
        );
    }
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(&header)?;
    for row in rows {
        csv.write_record(row?)?;
    }
    let bytes = csv
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{}", e.error()))?;
    let target = args.out.join("sweep.csv");
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("could not create `{}`", args.out.display()))?;
    super::output::write(&target, &bytes)?;
    eprintln!("wrote {}", target.display());
    if let Some(metric) = &args.plot {
        let png = args.out.join("heatmap.png");
        super::heatmap::draw(&target, metric, &png)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Joins shards' CSV files (one header, rows in run order).
fn merge(files: &[PathBuf], out: &Path) -> Result<ExitCode> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows = Vec::new();
    for file in files {
        let mut reader = csv::Reader::from_path(file)
            .with_context(|| format!("could not read `{}`", file.display()))?;
        let h = reader.headers()?.clone();
        match &header {
            Some(first) if *first != h => bail!(
                "`{}` has other columns than `{}`: not shards of one sweep",
                file.display(),
                files[0].display()
            ),
            _ => header = Some(h),
        }
        for row in reader.records() {
            let row = row.with_context(|| format!("could not read `{}`", file.display()))?;
            let run: u64 = row
                .get(0)
                .and_then(|r| r.parse().ok())
                .with_context(|| format!("`{}`: a row without a run number", file.display()))?;
            rows.push((run, row));
        }
    }
    rows.sort_by_key(|(run, _)| *run);
    let mut csv = csv::Writer::from_writer(Vec::new());
    if let Some(h) = &header {
        csv.write_record(h)?;
    }
    for (_, row) in &rows {
        csv.write_record(row)?;
    }
    let bytes = csv
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{}", e.error()))?;
    super::output::write(out, &bytes)?;
    eprintln!("wrote {} ({} runs)", out.display(), rows.len());
    Ok(ExitCode::SUCCESS)
}
