//! `shoal tracks stats FILE` and `shoal tracks compare DATA SIM`: the statistics of
//! tracked fish (or of a Shoal run's `trajectories.csv`), and data against a model.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use shoal_tracks::{Comparison, Statistic, Stats, Summary, Unit};

use crate::common::tracks::{
    DATA_COLOUR, MODEL_COLOUR, ReadArgs, comparison_csv, comparison_table, parse_unit, tracks_named,
};

/// Arguments of `shoal tracks`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Print (and with --out write as CSV and PNG) the statistics of tracks: several
    /// files are trials of one experiment, pooled.
    Stats {
        /// Long CSVs (`frame,id,x,y[,z]`), Shoal's `trajectories.csv`, TRex `.npz` files
        /// or folders of them.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[command(flatten)]
        read: ReadArgs,
        /// Folder for `stats.csv`, `order.csv`, `force_map.csv` and `stats.png`.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Data and model side by side, per statistic: medians, quartiles, and the
    /// Kolmogorov–Smirnov and Wasserstein-1 distances.
    Compare {
        /// The tracked fish.
        data: PathBuf,
        /// The model's tracks (a `shoal simulate --out` folder's `trajectories.csv`).
        sim: PathBuf,
        /// How to read and window both; its `--frame-rate`, `--unit` and
        /// `--body-length` describe the data only.
        #[command(flatten)]
        read: ReadArgs,
        /// The model's frame rate, where its own sidecar does not say it.
        #[arg(long)]
        model_frame_rate: Option<f64>,
        /// The model's coordinate unit, where its header and sidecar do not say it.
        #[arg(long, value_parser = parse_unit)]
        model_unit: Option<Unit>,
        /// The model's body length in its unit, where its sidecar does not say it.
        #[arg(long)]
        model_body_length: Option<f64>,
        /// Folder for `compare.csv` and `compare.png`.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Runs the command.
///
/// # Errors
/// Tracks that cannot be read, or an output that cannot be written.
pub fn run(args: &Args) -> Result<ExitCode> {
    match &args.command {
        Command::Stats { files, read, out } => {
            let (stats, _, _) = read.trials(files)?;
            print!("{}", table(&stats));
            if let Some(out) = out {
                write_stats(&stats, out)?;
                let title = tracks_named(files);
                super::tracks_plot::draw(
                    &[("data", &stats, DATA_COLOUR)],
                    &title,
                    &out.join("stats.png"),
                )?;
                eprintln!(
                    "wrote {}/{{stats.csv,order.csv,force_map.csv,autocorrelation.csv,stats.png}}",
                    out.display()
                );
            }
        }
        Command::Compare {
            data,
            sim,
            read,
            model_frame_rate,
            model_unit,
            model_body_length,
            out,
        } => {
            let seen = read.stats(data, &read.read(data)?)?;
            // The model is described by its own flags (or its sidecar), not the data's.
            let model = read.describing(*model_frame_rate, *model_unit, *model_body_length);
            let made = model.stats(sim, &model.read(sim)?)?;
            let comparison = Comparison::of(&seen, &made, &Statistic::ALL);
            print!("{}", comparison_table(&comparison));
            println!("data:  {}", memory_line(&seen.autocorrelation));
            println!("model: {}", memory_line(&made.autocorrelation));
            if let Some(out) = out {
                super::output::write(
                    &out.join("compare.csv"),
                    comparison_csv(&comparison)?.as_bytes(),
                )?;
                let title = format!(
                    "{} (data) against {} (model)",
                    data.display(),
                    sim.display()
                );
                super::tracks_plot::draw(
                    &[("data", &seen, DATA_COLOUR), ("model", &made, MODEL_COLOUR)],
                    &title,
                    &out.join("compare.png"),
                )?;
                eprintln!("wrote {}/{{compare.csv,compare.png}}", out.display());
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The statistics as a table for people.
fn table(stats: &Stats) -> String {
    let mut text = format!(
        "{:<18} {:>8} {:>10} {:>10} {:>10} {:>10}\n",
        "statistic", "n", "mean", "q1", "median", "q3"
    );
    for s in Statistic::ALL {
        let m = Summary::of(&s.samples(stats));
        if m.n == 0 {
            // No samples is not a value: say so, and what it needs.
            let _ = writeln!(
                text,
                "{:<18} {:>8}  no samples: needs {}",
                s.name(),
                0,
                s.needs()
            );
            continue;
        }
        let _ = writeln!(
            text,
            "{:<18} {:>8} {:>10.4} {:>10.4} {:>10.4} {:>10.4}  {}",
            s.name(),
            m.n,
            m.mean,
            m.q1,
            m.median,
            m.q3,
            s.unit()
        );
    }
    let _ = writeln!(text, "{}", memory_line(&stats.autocorrelation));
    text
}

/// The speed's memory, for people: how long until its autocorrelation falls below 1/e.
pub(crate) fn memory_line(autocorrelation: &shoal_tracks::stats::Autocorrelation) -> String {
    match (autocorrelation.memory(), autocorrelation.curve().last()) {
        (Some(lag), _) => format!("speed autocorrelation falls below 1/e after {lag:.3} s"),
        (None, Some((reach, r))) => {
            format!("speed autocorrelation stays above 1/e for {reach:.2} s (r = {r:.3} there)")
        }
        (None, None) => {
            "speed autocorrelation: no samples: needs a fish detected in consecutive frames"
                .to_owned()
        }
    }
}

/// `stats.csv` (summaries), `order.csv` (P and M over time), `force_map.csv`,
/// `autocorrelation.csv` (the speed autocorrelation by lag).
fn write_stats(stats: &Stats, out: &Path) -> Result<()> {
    let mut summary = csv::Writer::from_writer(Vec::new());
    summary.write_record(["statistic", "unit", "n", "mean", "q1", "median", "q3"])?;
    for s in Statistic::ALL {
        let m = Summary::of(&s.samples(stats));
        let value = |x: f64| {
            if m.n == 0 {
                String::new()
            } else {
                x.to_string()
            }
        };
        summary.write_record([
            s.name().to_owned(),
            s.unit().to_owned(),
            m.n.to_string(),
            value(m.mean),
            value(m.q1),
            value(m.median),
            value(m.q3),
        ])?;
    }
    let mut order = csv::Writer::from_writer(Vec::new());
    order.write_record(["time", "polarisation", "rotation"])?;
    for m in &stats.order {
        order.write_record([
            m.time.to_string(),
            m.polarisation.to_string(),
            m.rotation.to_string(),
        ])?;
    }
    let mut map = csv::Writer::from_writer(Vec::new());
    map.write_record(["front", "side", "count", "turning", "speeding"])?;
    for k in 0..stats.map.count.len() {
        // Cells no neighbour entered have no mean: they are left out, never NaN.
        if let Some((turning, speeding)) = stats.map.mean(k) {
            let (front, side) = stats.map.centre(k);
            map.write_record([
                front.to_string(),
                side.to_string(),
                stats.map.count[k].to_string(),
                turning.to_string(),
                speeding.to_string(),
            ])?;
        }
    }
    let mut memory = csv::Writer::from_writer(Vec::new());
    memory.write_record(["lag_s", "speed_autocorrelation"])?;
    for (lag, r) in stats.autocorrelation.curve() {
        memory.write_record([lag.to_string(), r.to_string()])?;
    }
    for (name, writer) in [
        ("stats.csv", summary),
        ("order.csv", order),
        ("force_map.csv", map),
        ("autocorrelation.csv", memory),
    ] {
        let bytes = writer.into_inner().context("could not write the table")?;
        super::output::write(&out.join(name), &bytes)?;
    }
    Ok(())
}
