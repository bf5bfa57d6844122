//! Pictures of tracks' statistics: a panel of each statistic's distribution (and the
//! force map), and data against model overlaid. Drawn as the sweep heatmap is: SVG
//! by `plotters`, PNG by `resvg`.

use std::path::Path;

use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use shoal_tracks::{Statistic, Stats};

/// Pixels of the picture's width.
const WIDTH: u32 = 1600;
/// Pixels of a row of panels.
const ROW_HEIGHT: u32 = 230;
/// Panels in a row.
const COLUMNS: usize = 4;
/// Bars of a histogram.
const BINS: usize = 30;

fn plot_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("could not draw the statistics: {e}")
}

/// The range the samples span but for their rarest half percent each side (a few
/// bounces off a wall would squeeze the rest into one bar), never empty.
#[expect(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "an index into the sorted samples"
)]
fn span(samples: &[&[f64]]) -> (f64, f64) {
    let mut all: Vec<f64> = samples
        .iter()
        .flat_map(|s| s.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    if all.is_empty() {
        return (0.0, 1.0);
    }
    all.sort_by(f64::total_cmp);
    let at = |q: f64| all[((all.len() - 1) as f64 * q).round() as usize];
    let (lo, hi) = (at(0.005), at(0.995));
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

/// Draws the distributions of `sets` (name, statistics, colour) into `png`: one panel per
/// statistic with the sets overlaid and each one's median marked, the speed
/// autocorrelation, and each set's force maps side by side, with colour bars.
pub fn draw(sets: &[(&str, &Stats, RGBColor)], title: &str, png: &Path) -> Result<()> {
    let panels_wanted = Statistic::ALL.len() + 1 + 2 * sets.len();
    let rows = panels_wanted.div_ceil(COLUMNS);
    let size = (WIDTH, ROW_HEIGHT * u32::try_from(rows).unwrap_or(8) + 40);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(plot_error)?;
        let panels = root.split_evenly((rows, COLUMNS));
        let mut panel = panels.iter();
        for (statistic, area) in Statistic::ALL.iter().zip(panel.by_ref()) {
            draw_distribution(area, *statistic, sets)?;
        }
        if let Some(area) = panel.next() {
            draw_autocorrelation(area, sets)?;
        }
        for (name, stats, _) in sets {
            for (layer, what) in [
                (MapLayer::Density, "where neighbours sit"),
                (MapLayer::Turning, "turning by neighbour"),
            ] {
                if let Some(area) = panel.next() {
                    draw_map(area, &stats.map, &format!("{what} ({name})"), layer)?;
                }
            }
        }
        root.present().map_err(plot_error)?;
    }
    let bytes = super::heatmap::rasterise(&svg, size)?;
    super::output::write(png, &bytes)
}

/// A chart of the distributions: values across, shares or correlations up.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `points` as a line of `colour`, named `label` in the legend.
fn labelled_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: impl IntoIterator<Item = (f64, f64)>,
    colour: RGBColor,
    label: String,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(LineSeries::new(points, colour.stroke_width(2)))
        .map_err(plot_error)?
        .label(label)
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
    Ok(())
}

/// The legend of every labelled line, in the upper right corner.
fn draw_legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}

/// The median of `values`, if any.
fn median(values: &[f64]) -> Option<f64> {
    let m = shoal_tracks::Summary::of(values);
    (m.n > 0).then_some(m.median)
}

/// One statistic's histograms, a line per set, each set's median a dashed line named in
/// the legend with its value.
fn draw_distribution<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    statistic: Statistic,
    sets: &[(&str, &Stats, RGBColor)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let samples: Vec<Vec<f64>> = sets.iter().map(|(_, s, _)| statistic.samples(s)).collect();
    let refs: Vec<&[f64]> = samples.iter().map(Vec::as_slice).collect();
    let range = span(&refs);
    let bars: Vec<Vec<f64>> = samples.iter().map(|s| histogram(s, range)).collect();
    let top = bars
        .iter()
        .flatten()
        .fold(0.0_f64, |a, b| a.max(*b))
        .max(1e-6)
        * 1.25;
    let unit = statistic.unit();
    let none = samples.iter().all(Vec::is_empty);
    let caption = if none {
        format!("{} (no samples)", statistic.name())
    } else {
        statistic.name().to_owned()
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(range.0..range.1, 0.0..top)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(if unit.is_empty() { "(no unit)" } else { unit })
        .y_desc("share")
        .light_line_style(WHITE)
        .draw()
        .map_err(plot_error)?;
    #[expect(clippy::cast_precision_loss, reason = "bin indices")]
    let width = (range.1 - range.0) / BINS as f64;
    for (((name, _, colour), shares), values) in sets.iter().zip(&bars).zip(&samples) {
        let line = shares.iter().enumerate().flat_map(|(k, share)| {
            #[expect(clippy::cast_precision_loss, reason = "bin indices")]
            let x = range.0 + k as f64 * width;
            [(x, *share), (x + width, *share)]
        });
        let label = match median(values) {
            Some(m) => format!("{name}: median {m:.3}"),
            None => format!("{name}: no samples"),
        };
        labelled_line(&mut chart, line, *colour, label)?;
        if let Some(m) = median(values) {
            chart
                .draw_series(DashedLineSeries::new(
                    [(m, 0.0), (m, top)],
                    6,
                    4,
                    colour.stroke_width(2),
                ))
                .map_err(plot_error)?;
        }
    }
    draw_legend(&mut chart)
}

/// The speed autocorrelation of each set by lag, with the 1/e line its memory is read at.
fn draw_autocorrelation<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    sets: &[(&str, &Stats, RGBColor)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let curves: Vec<Vec<(f64, f64)>> = sets
        .iter()
        .map(|(_, s, _)| s.autocorrelation.curve())
        .collect();
    let reach = curves
        .iter()
        .flatten()
        .fold(0.0_f64, |a, (lag, _)| a.max(*lag))
        .max(1e-3);
    let low = curves
        .iter()
        .flatten()
        .fold(0.0_f64, |a, (_, r)| a.min(*r))
        .max(-1.0);
    let mut chart = ChartBuilder::on(area)
        .caption("speed autocorrelation", ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..reach, low.min(0.0)..1.05)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("lag (s)")
        .y_desc("r")
        .light_line_style(WHITE)
        .draw()
        .map_err(plot_error)?;
    let e = (-1.0_f64).exp();
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, e), (reach, e)],
            4,
            4,
            BLACK.mix(0.5).stroke_width(1),
        ))
        .map_err(plot_error)?;
    for ((name, stats, colour), curve) in sets.iter().zip(curves) {
        let label = match stats.autocorrelation.memory() {
            Some(lag) => format!("{name}: below 1/e at {lag:.2} s"),
            None if curve.is_empty() => format!("{name}: no samples"),
            None => format!("{name}: above 1/e throughout"),
        };
        labelled_line(&mut chart, curve, *colour, label)?;
    }
    draw_legend(&mut chart)
}

/// Which of a force map's layers a chart shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum MapLayer {
    /// How often a neighbour sat in each cell.
    Density,
    /// The focal fish's mean turning acceleration (left positive) there.
    Turning,
}

/// A force map as a heatmap around the focal fish (at the centre, heading up): side
/// across, front up; its colour bar beside it.
fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    map: &shoal_tracks::ForceMap,
    caption: &str,
    layer: MapLayer,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (width, _) = area.dim_in_pixel();
    let (left, bar) = area.split_horizontally(width.saturating_sub(100));
    let reach = map.reach;
    let mut chart = ChartBuilder::on(&left)
        .caption(caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(44)
        .build_cartesian_2d(-reach..reach, -reach..reach)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("side (BL, left +)")
        .y_desc("front (BL)")
        .disable_mesh()
        .draw()
        .map_err(plot_error)?;
    #[expect(clippy::cast_precision_loss, reason = "counts")]
    let total = map.count.iter().sum::<u64>().max(1) as f64;
    #[expect(clippy::cast_precision_loss, reason = "counts")]
    let values: Vec<Option<f64>> = (0..map.count.len())
        .map(|k| match layer {
            MapLayer::Density => (map.count[k] > 0).then(|| map.count[k] as f64 / total),
            MapLayer::Turning => map.mean(k).map(|(turning, _)| turning),
        })
        .collect();
    let top = values
        .iter()
        .flatten()
        .fold(0.0_f64, |a, v| a.max(v.abs()))
        .max(1e-9);
    let half = map.cell / 2.0;
    let cells = values.iter().enumerate().filter_map(|(k, v)| {
        let (front, side) = map.centre(k);
        Some(Rectangle::new(
            [(side - half, front - half), (side + half, front + half)],
            colour(layer, (*v)?, top).filled(),
        ))
    });
    chart.draw_series(cells).map_err(plot_error)?;
    draw_colour_bar(&bar, layer, top)
}

/// The colour of `value` in a `layer` whose largest magnitude is `top`: viridis for
/// density; for turning, red to the left, blue to the right, white for none.
fn colour(layer: MapLayer, value: f64, top: f64) -> RGBColor {
    match layer {
        MapLayer::Density => ViridisRGB::get_color(value / top),
        MapLayer::Turning => {
            let t = (value / top).clamp(-1.0, 1.0);
            #[expect(
                clippy::cast_possible_truncation,
                clippy::cast_sign_loss,
                reason = "0..=255"
            )]
            let fade = |x: f64| (255.0 * (1.0 - x.abs())) as u8;
            if t >= 0.0 {
                RGBColor(255, fade(t), fade(t))
            } else {
                RGBColor(fade(t), fade(t), 255)
            }
        }
    }
}

/// A colour bar of `layer` up to `top`, with its values and unit.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    layer: MapLayer,
    top: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    // Two significant digits at the bar's top: shares of neighbours are thousandths.
    #[expect(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "a digit count from 1 to 6"
    )]
    let digits = (1.0 - top.log10().floor()).clamp(1.0, 6.0) as usize;
    let (low, unit) = match layer {
        MapLayer::Density => (0.0, "share of neighbours"),
        MapLayer::Turning => (-top, "turning (BL/s², left +)"),
    };
    let mut chart = ChartBuilder::on(area)
        .margin_top(34)
        .margin_bottom(46)
        .margin_right(4)
        .y_label_area_size(66)
        .build_cartesian_2d(0.0..1.0, low..top)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_x_axis()
        .disable_mesh()
        .y_desc(unit)
        .y_labels(5)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 13))
        .y_label_formatter(&|v| format!("{v:.digits$}"))
        .draw()
        .map_err(plot_error)?;
    let steps = 60;
    let height = (top - low) / f64::from(steps);
    let bands = (0..steps).map(|k| {
        let y = low + f64::from(k) * height;
        Rectangle::new(
            [(0.0, y), (1.0, y + height)],
            colour(layer, y + height / 2.0, top).filled(),
        )
    });
    chart.draw_series(bands).map_err(plot_error)?;
    Ok(())
}
