//! Reading tracks and taking their statistics as `shoal tracks` and `shoal fit` both do,
//! and the tables and names they print data and a model with.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::style::RGBColor;
use shoal_tracks::{Comparison, Meta, Options, Smoothing, Space, Stats, Summary, Tracks, Unit};

/// Blue for data, orange for a model (Okabe–Ito, readable by colour-blind eyes).
pub const DATA_COLOUR: RGBColor = RGBColor(0, 114, 178);
/// The model's colour.
pub const MODEL_COLOUR: RGBColor = RGBColor(230, 159, 0);

/// A median speed, in body lengths a second, above which the tracks are warned of: a
/// sprint of the fastest small fish, held as a median, points at a wrong frame rate.
const IMPLAUSIBLE_SPEED: f64 = 50.0;

/// How to read tracks and take their statistics (`shoal tracks` and `shoal fit`).
#[derive(Debug, Clone, clap::Args)]
pub struct ReadArgs {
    /// Frames per second (or `frame_rate` in the sidecar `NAME.toml`).
    #[arg(long)]
    frame_rate: Option<f64>,
    /// Unit of the coordinates: m, cm, mm, px (video pixels) or bl (or `unit` in the sidecar).
    #[arg(long, value_parser = parse_unit)]
    unit: Option<Unit>,
    /// Body length in that unit (or `body_length` in the sidecar).
    #[arg(long)]
    body_length: Option<f64>,
    /// The species to take from a Shoal run with several.
    #[arg(long)]
    species: Option<String>,
    /// Start of the window, seconds from the first frame.
    #[arg(long)]
    from: Option<f64>,
    /// End of the window, seconds from the first frame.
    #[arg(long)]
    to: Option<f64>,
    /// Take the statistics in 3D (default: the horizontal plane, as tanks are filmed).
    #[arg(long = "3d")]
    volume: bool,
    /// Read no sidecar `NAME.toml` beside the tracks (one that is not Shoal's, holding
    /// none of `frame_rate`, `unit` and `body_length`, is passed over with a note anyway).
    #[arg(long)]
    no_sidecar: bool,
    /// The tank is round: measure each fish's distance to its wall (the circle about the
    /// middle of the tracks' extent through the farthest detection).
    #[arg(long)]
    round_tank: bool,
    /// Smooth positions before differencing them, with a cubic Savitzky–Golay filter:
    /// `auto` (over 0.05 s of frames, for tracks faster than 100 fps), `off`, or a
    /// window of that many frames (odd, at least 5).
    #[arg(long, default_value = "auto", value_parser = parse_smoothing)]
    smooth: Smoothing,
}

fn parse_smoothing(text: &str) -> Result<Smoothing, String> {
    match text {
        "auto" => Ok(Smoothing::Auto),
        "off" => Ok(Smoothing::Off),
        _ => match text.parse::<usize>() {
            Ok(n) if Smoothing::takes(n) => Ok(Smoothing::Frames(n)),
            _ => Err(format!(
                "`{text}` is not a smoothing: write `auto`, `off` or an odd number of frames above {}",
                Smoothing::ORDER
            )),
        },
    }
}

pub fn parse_unit(text: &str) -> Result<Unit, String> {
    Unit::parse(text)
        .ok_or_else(|| format!("`{text}` is not a unit; write one of {}", Unit::names()))
}

impl ReadArgs {
    /// These arguments with another file's description (`shoal tracks compare`'s model):
    /// its frame rate, unit and body length, where it does not say them itself.
    #[must_use]
    pub fn describing(
        &self,
        frame_rate: Option<f64>,
        unit: Option<Unit>,
        body_length: Option<f64>,
    ) -> Self {
        Self {
            frame_rate,
            unit,
            body_length,
            ..self.clone()
        }
    }

    /// The statistics' options.
    pub fn options(&self) -> Options {
        Options {
            from: self.from,
            to: self.to,
            space: if self.volume {
                Space::Volume
            } else {
                Space::Plane
            },
            round_tank: self.round_tank,
            smoothing: self.smooth,
            ..Options::default()
        }
    }

    /// The statistics of the trials in `paths`, pooled, and the first one's frame rate
    /// and frames in the window.
    pub fn trials(&self, paths: &[PathBuf]) -> Result<(Stats, f64, usize)> {
        let (mut frame_rate, mut frames) = (0.0, 0);
        let mut each = Vec::with_capacity(paths.len());
        for (k, path) in paths.iter().enumerate() {
            let tracks = self.read(path)?;
            if k == 0 {
                frame_rate = tracks.frame_rate();
                frames = tracks.window(self.from, self.to).frames();
            }
            each.push(self.stats(path, &tracks)?);
        }
        let stats = Stats::pooled(each).context("no tracks given")?;
        Ok((stats, frame_rate, frames))
    }

    /// The statistics of `tracks` (read from `path`) in the window, warning of speeds no
    /// fish swims.
    ///
    /// # Errors
    /// A window that holds too few frames to measure a speed.
    pub fn stats(&self, path: &Path, tracks: &Tracks) -> Result<Stats> {
        let window = tracks.window(self.from, self.to).frames();
        if window < 2 {
            let end = tracks.time(tracks.frames().saturating_sub(1));
            let asked = match (self.from, self.to) {
                (Some(from), Some(to)) => format!("`--from {from} --to {to}`"),
                (Some(from), None) => format!("`--from {from}`"),
                (None, Some(to)) => format!("`--to {to}`"),
                (None, None) => "the whole run".to_owned(),
            };
            anyhow::bail!(
                "{}: {asked} holds {window} frame(s), and a speed needs two; the tracks run from 0 to {end:.2} s",
                path.display()
            );
        }
        let stats = Stats::of(tracks, &self.options());
        if let Some(frames) = stats.smoothed_over {
            #[expect(clippy::cast_precision_loss, reason = "a frame count")]
            let seconds = frames as f64 / tracks.frame_rate();
            eprintln!(
                "{}: positions smoothed before differencing (Savitzky–Golay, cubic, {frames} frames = {seconds:.3} s; `--smooth off` to keep them raw)",
                path.display()
            );
        }
        let median = shoal_tracks::Summary::of(&stats.speed).median;
        if median > IMPLAUSIBLE_SPEED {
            eprintln!(
                "warning: {}: the fish's median speed is {median:.0} body lengths a second at {} fps; few fish sprint at {IMPLAUSIBLE_SPEED:.0}: is the frame rate (or the unit, or the body length) right?",
                path.display(),
                tracks.frame_rate()
            );
        }
        Ok(stats)
    }

    /// Reads `path` as these arguments say.
    pub fn read(&self, path: &Path) -> Result<Tracks> {
        let mut meta = Meta::given(self.frame_rate, self.unit, self.body_length)?;
        if self.no_sidecar {
            meta = meta.without_sidecar();
        } else if let Some(foreign) = Meta::foreign_sidecar(path) {
            eprintln!(
                "note: {} is not a Shoal sidecar (it has none of frame_rate, unit, body_length): not read",
                foreign.display()
            );
        }
        let tracks = shoal_tracks::read::read(path, meta, self.species.as_deref())?;
        if self.volume && tracks.space() == Space::Plane {
            anyhow::bail!(
                "{}: the tracks are flat (no z column): drop `--3d`",
                path.display()
            );
        }
        eprintln!(
            "{}: {} fish, {} frames at {:.3} fps ({:.1} s), {:.1}% of detections missing",
            path.display(),
            tracks.fish(),
            tracks.frames(),
            tracks.frame_rate(),
            tracks.time(tracks.frames().saturating_sub(1)),
            tracks.missing_share() * 100.0
        );
        Ok(tracks)
    }
}

/// Data against model, for people.
pub fn comparison_table(comparison: &Comparison) -> String {
    let mut text = format!(
        "{:<18} {:>28} {:>28} {:>7} {:>10}\n",
        "statistic", "data median [q1, q3]", "model median [q1, q3]", "KS", "W1"
    );
    for r in &comparison.rows {
        let cell = |m: &Summary| {
            if m.n == 0 {
                "no samples".to_owned()
            } else {
                format!("{:.3} [{:.3}, {:.3}]", m.median, m.q1, m.q3)
            }
        };
        let _ = writeln!(
            text,
            "{:<18} {:>28} {:>28} {:>7.3} {:>10.4}  {}",
            r.statistic.name(),
            cell(&r.data),
            cell(&r.model),
            r.ks,
            r.wasserstein,
            r.statistic.unit()
        );
    }
    let _ = writeln!(
        text,
        "force maps: {:.4} (where neighbours sit, and how the focal fish turns)",
        comparison.map
    );
    let _ = writeln!(
        text,
        "distance (sum of W1 / data spread): {:.4}",
        comparison.distance()
    );
    text
}

/// Data against model as CSV.
pub fn comparison_csv(comparison: &Comparison) -> Result<String> {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record([
        "statistic",
        "unit",
        "data_n",
        "data_median",
        "data_q1",
        "data_q3",
        "model_n",
        "model_median",
        "model_q1",
        "model_q3",
        "ks",
        "wasserstein",
    ])?;
    for r in &comparison.rows {
        let mut row = vec![r.statistic.name().to_owned(), r.statistic.unit().to_owned()];
        for m in [&r.data, &r.model] {
            row.push(m.n.to_string());
            // A statistic with no samples has no median: empty cells, not zeros.
            row.extend([m.median, m.q1, m.q3].map(|x| {
                if m.n == 0 {
                    String::new()
                } else {
                    x.to_string()
                }
            }));
        }
        row.extend([r.ks.to_string(), r.wasserstein.to_string()]);
        out.write_record(&row)?;
    }
    Ok(String::from_utf8(
        out.into_inner().context("could not write the table")?,
    )?)
}

/// Tracks files for titles and reports: the first, and how many more trials.
pub fn tracks_named(tracks: &[PathBuf]) -> String {
    match tracks {
        [one] => one.display().to_string(),
        [first, ..] => format!("{} and {} more trials", first.display(), tracks.len() - 1),
        [] => String::new(),
    }
}
