//! `shoal sweep`: a parameter study. Any number of species or scene keys vary over
//! ranges (`--vary couzin_mill.behaviours.school.orientation=0:15:1`); every combination
//! runs `--replicates` times with its own seed, all in parallel, and each run's group
//! measures, averaged over the last part of the run, become one row of `sweep.csv`.
//! `--plot METRIC` draws that metric over the first two varied keys as a heatmap.
//! `--continue` runs one key's values up and back down, each run starting from the
//! world the last one left (collective memory), and `--plot` then draws the hysteresis
//! loop. `--shard K/N` runs a deterministic share of the runs, for spreading a large sweep over
//! machines; `shoal sweep merge` joins the shards' files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use rayon::prelude::*;
use shoal_schema::Scene;
use shoal_study::{Continuation, Run, Sweep};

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
    /// Run the one varied key's values in order up and then back down, each run
    /// starting from the world the previous run left rather than afresh (each replicate
    /// a chain of its own); `--plot` then draws the metric against the key, the two
    /// branches in two colours: `hysteresis.png`.
    #[arg(long = "continue", conflicts_with = "shard")]
    continuation: bool,
    /// Run only share K of N (`--shard 2/8`): the runs whose index is K−1 modulo N.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(u64, u64)>,
    /// Folder for `sweep.csv` (and the heatmap).
    #[arg(long, default_value = "sweep")]
    out: PathBuf,
    /// Draw this column of `sweep.csv` (e.g. `couzin_mill_rotation`), averaged over
    /// replicates, as a heatmap over the first two varied keys: `heatmap.png`; with
    /// `--continue`, against the key, up and down: `hysteresis.png`.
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
    let values = shoal_study::parse_values(key.trim(), range).map_err(|e| e.to_string())?;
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
    if args.continuation && args.vary.len() != 1 {
        bail!("`--continue` runs one key up and down: give exactly one --vary");
    }
    let path = super::scene_or_default(args.scene.clone());
    let scene = crate::common::scene::load(&path)?;
    let sweep = Sweep {
        vary: args
            .vary
            .iter()
            .map(|v| (v.key.clone(), v.values.clone()))
            .collect(),
        replicates: args.replicates,
        steps: args.steps,
        last: args.last,
        every: args.every,
    };
    // Every combination is configured (and validated) once, before anything runs.
    let scenes = sweep
        .scenes(&scene)
        .map_err(|e| anyhow::anyhow!("--vary {e}"))?;
    if args.continuation {
        return continued(args, &scene, sweep, &scenes);
    }
    let runs: Vec<Run> = sweep
        .runs()
        .into_iter()
        .filter(|run| args.shard.is_none_or(|(k, n)| run.index % n == k - 1))
        .collect();
    eprintln!(
        "sweep over {} key(s): {} combination(s) × {} replicate(s), {} run(s) here, {} steps each",
        args.vary.len(),
        scenes.len(),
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
        .map(|&run| {
            let row = sweep
                .row(run, &scenes[run.combination])
                .context("could not build the world");
            bar.inc(1);
            row
        })
        .collect();
    bar.finish_and_clear();
    let rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let target = write_csv(&args.out, &sweep.header(&scene), &rows)?;
    if let Some(metric) = &args.plot {
        let png = args.out.join("heatmap.png");
        super::heatmap::draw(&target, metric, &png)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes `sweep.csv` into `out`; returns its path.
fn write_csv(out: &Path, header: &[String], rows: &[Vec<String>]) -> Result<PathBuf> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(header)?;
    for row in rows {
        csv.write_record(row)?;
    }
    let bytes = csv
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{}", e.error()))?;
    let target = out.join("sweep.csv");
    std::fs::create_dir_all(out)
        .with_context(|| format!("could not create `{}`", out.display()))?;
    super::output::write(&target, &bytes)?;
    eprintln!("wrote {}", target.display());
    Ok(target)
}

/// `--continue`: each replicate's chain up and back down the key, chains in parallel.
fn continued(args: &Args, scene: &Scene, sweep: Sweep, scenes: &[Scene]) -> Result<ExitCode> {
    let header = sweep.header(scene);
    let continuation = Continuation::new(sweep)?;
    let per_chain = continuation.runs_per_chain();
    eprintln!(
        "continuation of `{}`: {} value(s) up and back down, {} chain(s), {} steps a run",
        args.vary[0].key,
        scenes.len(),
        args.replicates,
        args.steps
    );
    let bar = super::progress_bar(
        per_chain as u64 * args.replicates,
        "{spinner} continuing [{bar:40}] {pos}/{len} runs ({eta})",
    );
    let chains: Vec<Result<Vec<Vec<String>>, _>> = (0..args.replicates)
        .into_par_iter()
        .map(|r| continuation.chain(scenes, r, || bar.inc(1)))
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::new();
    for chain in chains {
        rows.extend(chain.context("could not run a chain")?);
    }
    let target = write_csv(&args.out, &header, &rows)?;
    if let Some(metric) = &args.plot {
        let png = args.out.join("hysteresis.png");
        super::hysteresis::draw(&target, metric, per_chain, &png)?;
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
