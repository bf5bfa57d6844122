//! `shoal fit SCENE --tracks DATA --vary KEY=LOW:HIGH ...`: the values of a species'
//! keys whose runs best match tracked fish, by the statistics of `shoal tracks`. A grid
//! over the ranges first (in parallel), then Nelder–Mead from the best grid point; every
//! run deterministic by seed, several seeds per candidate. Writes a species file that
//! `extends` the original with only the fitted keys, and a report.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use shoal_study::{Bounds, Estimate, Filming, Fit, Fitted, Stage};
use shoal_tracks::{Statistic, Stats};

use crate::common::tracks::{
    DATA_COLOUR, MODEL_COLOUR, ReadArgs, comparison_csv, comparison_table, tracks_named,
};

/// Arguments of `shoal fit`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scene the species swims in (best the tank the fish were filmed in).
    scene: PathBuf,
    /// The tracked fish; several files are trials of one experiment (pooled).
    #[arg(long, required = true, num_args = 1..)]
    tracks: Vec<PathBuf>,
    /// A key and the range to search: `SPECIES.dotted.key=LOW:HIGH`. Repeat for more.
    #[arg(long = "vary", value_parser = parse_bounds, required = true)]
    vary: Vec<Bounds>,
    /// The species fitted (default: the scene's first).
    #[arg(long = "fit-species")]
    fit_species: Option<String>,
    /// Grid values per key.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(2..=50))]
    grid: u64,
    /// Seeds per candidate.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    seeds: u64,
    /// Steps each run swims before it is filmed.
    #[arg(long, default_value_t = 300)]
    settle: u64,
    /// Frames filmed per run (default: as many as the data has).
    #[arg(long)]
    frames: Option<usize>,
    /// Iterations of each local search, at most.
    #[arg(long, default_value_t = 25)]
    iterations: u64,
    /// Local searches, each from one of the best grid points.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=20))]
    starts: u64,
    /// Leave polarisation and rotation out of the distance (for bistable models, whose
    /// order depends on the seed more than on the keys).
    #[arg(long)]
    no_order: bool,
    #[command(flatten)]
    read: ReadArgs,
    /// Folder for the fitted species, `fit.csv`, `compare.csv`, `compare.png` and
    /// `report.md`.
    #[arg(long, default_value = "fit")]
    out: PathBuf,
}

fn parse_bounds(text: &str) -> Result<Bounds, String> {
    let (key, range) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}`: write KEY=LOW:HIGH"))?;
    let (low, high) = range
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
        .ok_or_else(|| format!("`{text}`: the range is LOW:HIGH, two numbers"))?;
    if !(low.is_finite() && high.is_finite() && low < high) {
        return Err(format!("`{text}`: LOW must be below HIGH"));
    }
    Ok(Bounds {
        key: key.trim().to_owned(),
        low,
        high,
    })
}

/// Runs the command.
///
/// # Errors
/// An invalid scene or tracks, a key the species refuses, or an output that cannot be
/// written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let scene = crate::common::scene::load(&args.scene)?;
    let options = args.read.options();
    let (data, frame_rate, trial_frames) = args.read.trials(&args.tracks)?;
    let species = args
        .fit_species
        .clone()
        .or_else(|| scene.species.first().map(|s| s.name().to_owned()))
        .context("the scene has no species")?;
    for b in &args.vary {
        if !b.key.starts_with(&format!("{species}.")) {
            bail!(
                "`{}`: `shoal fit` fits keys of `{species}`; write `{species}.dotted.key`",
                b.key
            );
        }
    }
    // What the tracks show directly is read off them first; only the rest is searched.
    let fitted_species = scene
        .species
        .iter()
        .find(|s| s.name() == species)
        .context("the fitted species is not in the scene")?;
    out_can_extend(&args.out, &fitted_species.path)?;
    let fit = Fit {
        vary: args.vary.clone(),
        grid: usize::try_from(args.grid).unwrap_or(5),
        seeds: args.seeds,
        filming: Filming {
            settle: args.settle,
            every: Filming::every_for(frame_rate, scene.file.dt),
            frames: args.frames.unwrap_or(trial_frames).max(3),
        },
        species,
        // The window is the data's: the model's runs are filmed for as long as it asks.
        options: shoal_tracks::Options {
            from: None,
            to: None,
            ..options
        },
        iterations: args.iterations,
        starts: usize::try_from(args.starts).unwrap_or(3),
        statistics: shoal_study::statistics_for(fitted_species)
            .into_iter()
            .filter(|s| {
                !args.no_order || !matches!(s, Statistic::Polarisation | Statistic::Rotation)
            })
            .collect(),
    };
    fit.check(&scene)?;
    if let Some(warning) = frame_rate_warning(frame_rate, scene.file.dt, fit.filming.every) {
        eprintln!("warning: {warning}");
    }
    let bar = super::progress_bar(
        shoal_study::candidates_at_most(&fit, fitted_species),
        "{spinner} fitting [{bar:40}] {pos}/{len} candidates ({elapsed}, eta {eta}) {msg}",
    );
    let best = std::sync::Mutex::new(f64::INFINITY);
    let shoal_study::GaitFit {
        fitted,
        gait: estimated,
        scene,
    } = shoal_study::fit_with_gait(&fit, &scene, &data, &|trial| {
        bar.inc(1);
        if let Ok(mut best) = best.lock()
            && trial.distance < *best
        {
            *best = trial.distance;
            bar.set_message(format!("best {:.4}", trial.distance));
        }
    })?;
    bar.finish_and_clear();
    for e in &estimated {
        eprintln!(
            "estimated from the tracks' kicks (not searched): {} = {}",
            e.key,
            e.to_toml()
        );
    }
    for warning in bound_warnings(&fit, &fitted) {
        eprintln!("warning: {warning}");
    }
    print!("{}", report_text(&fit, &fitted, &estimated));
    write_outputs(args, &scene, &fit, (&fitted, &estimated), &data)?;
    Ok(ExitCode::SUCCESS)
}

/// What is wrong with filming the model every `every` steps of `dt` against data at
/// `frame_rate`, if its frame rate is another (by more than 1 %): the speeds and turns
/// compared would be taken over other intervals.
fn frame_rate_warning(frame_rate: f64, dt: f32, every: u64) -> Option<String> {
    #[expect(clippy::cast_precision_loss, reason = "a step count")]
    let model = 1.0 / (f64::from(dt) * every as f64);
    ((model / frame_rate - 1.0).abs() > 0.01).then(|| {
        format!(
            "the model is filmed at {model:.3} fps (every {every} steps of {dt} s), the data at {frame_rate} fps: speeds and turning rates are taken over other intervals; a scene `dt` of {:.6} s (1 / {frame_rate} fps, or a whole fraction of it) films both alike",
            1.0 / frame_rate
        )
    })
}

/// A fitted value within 1 % of its range's end: the best may lie beyond it.
fn bound_warnings(fit: &Fit, fitted: &Fitted) -> Vec<String> {
    fit.vary
        .iter()
        .zip(&fitted.values)
        .filter(|(b, v)| {
            let at = (**v - b.low) / (b.high - b.low);
            !(0.01..=0.99).contains(&at)
        })
        .map(|(b, v)| {
            format!(
                "`{}` = {v:.4} sits on its search bound ({}:{}): the best value may lie beyond it; widen the range",
                b.key, b.low, b.high
            )
        })
        .collect()
}

/// The fitted values (and those read off the tracks) and data against model, for people.
fn report_text(fit: &Fit, fitted: &Fitted, estimated: &[Estimate]) -> String {
    let mut text = format!(
        "fitted after {} candidates ({} on the grid), distance {:.4}:\n",
        fitted.trials.len(),
        fitted
            .trials
            .iter()
            .filter(|t| t.stage == Stage::Grid)
            .count(),
        fitted.distance
    );
    for (b, v) in fit.vary.iter().zip(&fitted.values) {
        let _ = writeln!(
            text,
            "  {} = {v:.4}   (searched {}:{})",
            b.key, b.low, b.high
        );
    }
    for e in estimated {
        let _ = writeln!(
            text,
            "  {} = {}   (read off the tracks' kicks)",
            e.key,
            e.to_toml()
        );
    }
    for warning in bound_warnings(fit, fitted) {
        let _ = writeln!(text, "warning: {warning}");
    }
    text.push('\n');
    text.push_str(&comparison_table(&fitted.comparison));
    text
}

/// The fitted species, `fit.csv`, `compare.csv`, `compare.png` and `report.md`.
fn write_outputs(
    args: &Args,
    scene: &shoal_schema::Scene,
    fit: &Fit,
    (fitted, estimated): (&Fitted, &[Estimate]),
    data: &Stats,
) -> Result<()> {
    let out = &args.out;
    let species = scene
        .species
        .iter()
        .find(|s| s.name() == fit.species)
        .context("the fitted species is not in the scene")?;
    std::fs::create_dir_all(out).with_context(|| format!("could not make `{}`", out.display()))?;
    // Rounded to what a person would write; the fit's resolution is coarser.
    let mut values: Vec<(String, toml_edit::Item)> = fit
        .vary
        .iter()
        .map(|b| b.key.clone())
        .zip(
            fitted
                .values
                .iter()
                .map(|v| toml_edit::value(shoal_study::as_written(*v))),
        )
        .collect();
    values.extend(estimated.iter().map(|e| (e.key.clone(), estimate_item(e))));
    let variant = fitted_species(
        species,
        (fit, fitted),
        &values,
        out,
        &tracks_named(&args.tracks),
    );
    let variant_path = out.join(format!("{}_fitted.toml", fit.species));
    super::output::write(&variant_path, variant.as_bytes())?;
    let mut trials = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["candidate".to_owned(), "stage".to_owned()];
    header.extend(fit.vary.iter().map(|b| b.key.clone()));
    header.push("distance".into());
    trials.write_record(&header)?;
    for (k, t) in fitted.trials.iter().enumerate() {
        let mut row = vec![
            k.to_string(),
            if t.stage == Stage::Grid {
                "grid"
            } else {
                "local"
            }
            .to_owned(),
        ];
        row.extend(t.values.iter().map(ToString::to_string));
        row.push(t.distance.to_string());
        trials.write_record(&row)?;
    }
    super::output::write(
        &out.join("fit.csv"),
        &trials.into_inner().context("could not write the table")?,
    )?;
    super::output::write(
        &out.join("compare.csv"),
        comparison_csv(&fitted.comparison)?.as_bytes(),
    )?;
    let title = format!(
        "{} against the fitted {}",
        tracks_named(&args.tracks),
        fit.species
    );
    super::tracks_plot::draw(
        &[
            ("data", data, DATA_COLOUR),
            ("fitted model", &fitted.model, MODEL_COLOUR),
        ],
        &title,
        &out.join("compare.png"),
    )?;
    let report = format!(
        "# Fit of `{}` to `{}`\n\n```text\n{}```\n\n![data against the fitted model](compare.png)\n\nEvery candidate is in `fit.csv`; the fitted species is `{}`.\n",
        fit.species,
        tracks_named(&args.tracks),
        report_text(fit, fitted, estimated),
        variant_path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    );
    super::output::write(&out.join("report.md"), report.as_bytes())?;
    eprintln!(
        "wrote {}/{{{}_fitted.toml,fit.csv,compare.csv,compare.png,report.md}}",
        out.display(),
        fit.species
    );
    Ok(())
}

/// Refuses, before any run, an output folder whose fitted species could not `extends`
/// the original: an `extends` path stays inside its file's project.
fn out_can_extend(out: &Path, species: &Path) -> Result<()> {
    use shoal_schema::validate::assets::{inside, project_root};
    let root = project_root(&std::path::absolute(out)?.join("fitted.toml"));
    if inside(species, &root) {
        return Ok(());
    }
    bail!(
        "`--out {}`: the fitted species extends `{}`, which is outside the output's project \
         (`{}`, the nearest folder above it with `shoal.toml`, `.git` or `Cargo.toml`), and an \
         `extends` path stays inside its project; write the fit inside `{}`, or put a \
         `shoal.toml` in a folder above both",
        out.display(),
        species.display(),
        root.display(),
        project_root(species).display()
    )
}

/// An estimated gait key as its species file writes it: a number, or an inline table.
fn estimate_item(e: &Estimate) -> toml_edit::Item {
    e.to_toml()
        .parse::<toml_edit::Value>()
        .map_or_else(|_| toml_edit::value(e.value), toml_edit::Item::Value)
}

/// A species file that extends `species` with only the fitted keys.
fn fitted_species(
    species: &shoal_schema::Species,
    (fit, fitted): (&Fit, &Fitted),
    values: &[(String, toml_edit::Item)],
    out: &Path,
    tracks: &str,
) -> String {
    let mut doc = toml_edit::DocumentMut::new();
    doc["extends"] = toml_edit::value(shoal_schema::relative_path(out, &species.path));
    doc["name"] = toml_edit::value(format!("{}_fitted", fit.species));
    doc["description"] = toml_edit::value(format!(
        "{} with the values `shoal fit` found for {}.",
        species.name(),
        tracks
    ));
    for (key, v) in values {
        let parts: Vec<&str> = key.split('.').skip(1).collect();
        let Some((last, tables)) = parts.split_last() else {
            continue;
        };
        let mut item = doc.as_item_mut();
        for (depth, t) in tables.iter().enumerate() {
            if item.get(t).is_none() {
                // `[behaviours.school]`, not an inline table: only the innermost shows.
                let mut table = toml_edit::Table::new();
                table.set_implicit(depth + 1 < tables.len());
                item[*t] = toml_edit::Item::Table(table);
            }
            item = &mut item[*t];
        }
        item[*last] = v.clone();
    }
    // The same JSON Schema as the original's, for editors, from the new folder.
    let schema = std::fs::read_to_string(&species.path)
        .ok()
        .and_then(|text| {
            text.lines()
                .next()
                .and_then(|l| l.strip_prefix("#:schema "))
                .map(str::to_owned)
        })
        .and_then(|rel| Some(species.path.parent()?.join(rel.trim())))
        .map(|schema| format!("#:schema {}\n", shoal_schema::relative_path(out, &schema)))
        .unwrap_or_default();
    format!(
        "{schema}# Fitted by `shoal fit` to {} ({} candidates, distance {:.4}).\n{doc}",
        tracks,
        fitted.trials.len(),
        fitted.distance
    )
}
