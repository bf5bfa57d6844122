//! Pictures of tracks' statistics: a panel of each statistic's distribution (and the
//! force map), and data against model overlaid. Drawn as the sweep heatmap is: SVG
//! by `plotters`, PNG by `resvg`.

use std::path::Path;

use anyhow::Result;
use plotters::prelude::*;
use shoal_tracks::{Statistic, Stats};

/// Pixels of a panel.
const SIZE: (u32, u32) = (1200, 760);
/// Bars of a histogram.
const BINS: usize = 30;

fn plot_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("could not draw the statistics: {e}")
}

/// The range both samples span, a little wider, never empty.
fn span(samples: &[&[f64]]) -> (f64, f64) {
    let all = samples
        .iter()
        .flat_map(|s| s.iter().copied())
        .filter(|v| v.is_finite());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.02).max(1e-6);
    (lo - pad, hi + pad)
}

/// The share of `values` in each of [`BINS`] bins over `range`.
#[expect(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "bin indices and counts"
)]
fn histogram(values: &[f64], (lo, hi): (f64, f64)) -> Vec<f64> {
    let mut bins = vec![0.0; BINS];
    for v in values.iter().filter(|v| v.is_finite()) {
        let k = (((v - lo) / (hi - lo)) * BINS as f64)
            .floor()
            .clamp(0.0, BINS as f64 - 1.0) as usize;
        bins[k] += 1.0;
    }
    let n = values.len().max(1) as f64;
    bins.iter().map(|b| b / n).collect()
}

/// Draws the distributions of `sets` (name, statistics, colour) into `png`: one chart per
/// statistic, the sets overlaid.
pub fn draw(sets: &[(&str, &Stats, RGBColor)], title: &str, png: &Path) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(plot_error)?;
        let panels = root.split_evenly((2, 3));
        for (statistic, area) in Statistic::ALL.iter().zip(panels.iter()) {
            let samples: Vec<Vec<f64>> =
                sets.iter().map(|(_, s, _)| statistic.samples(s)).collect();
            let refs: Vec<&[f64]> = samples.iter().map(Vec::as_slice).collect();
            let range = span(&refs);
            let bars: Vec<Vec<f64>> = samples.iter().map(|s| histogram(s, range)).collect();
            let top = bars
                .iter()
                .flatten()
                .fold(0.0_f64, |a, b| a.max(*b))
                .max(1e-6)
                * 1.1;
            let unit = statistic.unit();
            let caption = if unit.is_empty() {
                statistic.name().to_owned()
            } else {
                format!("{} ({unit})", statistic.name())
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(48)
                .build_cartesian_2d(range.0..range.1, 0.0..top)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .y_desc("share")
                .light_line_style(WHITE)
                .draw()
                .map_err(plot_error)?;
            #[expect(clippy::cast_precision_loss, reason = "bin indices")]
            let width = (range.1 - range.0) / BINS as f64;
            for ((name, _, colour), shares) in sets.iter().zip(&bars) {
                let line = shares.iter().enumerate().flat_map(|(k, share)| {
                    #[expect(clippy::cast_precision_loss, reason = "bin indices")]
                    let x = range.0 + k as f64 * width;
                    [(x, *share), (x + width, *share)]
                });
                chart
                    .draw_series(LineSeries::new(line, colour.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(*name)
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                    });
            }
            if sets.len() > 1 {
                chart
                    .configure_series_labels()
                    .border_style(BLACK)
                    .background_style(WHITE.mix(0.8))
                    .draw()
                    .map_err(plot_error)?;
            }
        }
        root.present().map_err(plot_error)?;
    }
    let bytes = super::heatmap::rasterise(&svg, SIZE)?;
    super::output::write(png, &bytes)
}
