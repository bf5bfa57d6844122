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
use shoal_study::{Run, Sweep};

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
    let path = super::scene_or_default(args.scene.clone());
    let scene = super::simulate::load(&path)?;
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
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(sweep.header(&scene))?;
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
