//! The heatmap of a sweep: one metric of `sweep.csv`, averaged over replicates, over the
//! first two varied keys, with labelled axes and a colour scale. Drawn with `plotters`
//! as SVG and rasterised to PNG with `resvg`, in egui's bundled Ubuntu font, so it needs
//! no system fonts.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, bail};
use plotters::prelude::*;

/// Pixels of the picture.
const SIZE: (u32, u32) = (900, 700);

/// Draws `metric` of the sweep in `csv` over its first two varied keys into `png`.
///
/// # Errors
/// The CSV has no such column, fewer than two varied keys, or the picture could not be
/// drawn or written.
pub fn draw(csv: &Path, metric: &str, png: &Path) -> Result<()> {
    let (keys, cells) = read(csv, metric)?;
    let svg = svg(&keys, metric, &cells)?;
    let bytes = rasterise(&svg, SIZE)?;
    super::output::write(png, &bytes)
}

/// A sweep's CSV opened, with its header and the place of column `metric` (a located
/// error naming the columns there are when it has none).
pub(super) fn open_sweep(
    csv: &Path,
    metric: &str,
) -> Result<(csv::Reader<std::fs::File>, csv::StringRecord, usize)> {
    let mut reader = csv::Reader::from_path(csv)
        .with_context(|| format!("could not read `{}`", csv.display()))?;
    let header = reader.headers()?.clone();
    let column = header.iter().position(|h| h == metric).with_context(|| {
        let metrics: Vec<&str> = header.iter().skip(3).collect();
        format!(
            "`--plot {metric}`: no such column in the sweep (columns: {})",
            metrics.join(", ")
        )
    })?;
    Ok((reader, header, column))
}

/// The number in column `i` of a row of the sweep in `csv`.
pub(super) fn number(row: &csv::StringRecord, i: usize, csv: &Path) -> Result<f64> {
    row.get(i)
        .and_then(|v| v.parse::<f64>().ok())
        .with_context(|| format!("`{}`: a row without a number in column {i}", csv.display()))
}

/// The two keys' names and, per (x, y), the metric's mean over replicates.
type Cells = BTreeMap<(u64, u64), (f64, f64, f64)>;

fn read(csv: &Path, metric: &str) -> Result<([String; 2], Cells)> {
    let (mut reader, header, column) = open_sweep(csv, metric)?;
    // Columns: run, replicate, seed, then the varied keys, then the metrics.
    let keys = [header.get(3), header.get(4)];
    let ([Some(x), Some(y)], true) = (keys, column > 4) else {
        bail!("a heatmap needs two varied keys before the metric columns");
    };
    let mut sums: BTreeMap<(u64, u64), (f64, f64, f64, f64)> = BTreeMap::new();
    for row in reader.records() {
        let row = row?;
        let get = |i: usize| number(&row, i, csv);
        let (vx, vy, m) = (get(3)?, get(4)?, get(column)?);
        let cell = sums
            .entry((vx.to_bits(), vy.to_bits()))
            .or_insert((vx, vy, 0.0, 0.0));
        cell.2 += m;
        cell.3 += 1.0;
    }
    let cells = sums
        .into_iter()
        .map(|(k, (vx, vy, sum, n))| (k, (vx, vy, sum / n)))
        .collect();
    Ok(([x.to_owned(), y.to_owned()], cells))
}

/// Sorted distinct values and the spacing between neighbours (1 for a single value).
fn axis(values: impl Iterator<Item = f64>) -> (Vec<f64>, f64) {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    let step = v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    (v, if step.is_finite() { step } else { 1.0 })
}

fn svg(keys: &[String; 2], metric: &str, cells: &Cells) -> Result<String> {
    let (xs, dx) = axis(cells.values().map(|c| c.0));
    let (ys, dy) = axis(cells.values().map(|c| c.1));
    let (lo, hi) = cells
        .values()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.2), hi.max(c.2))
        });
    let span = (hi - lo).max(1e-12);
    let colour = |v: f64| ViridisRGB::get_color((v - lo) / span);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (main, bar) = root.split_horizontally(SIZE.0 - 130);
        let (x0, x1) = (xs[0] - dx / 2.0, xs[xs.len() - 1] + dx / 2.0);
        let (y0, y1) = (ys[0] - dy / 2.0, ys[ys.len() - 1] + dy / 2.0);
        let mut chart = ChartBuilder::on(&main)
            .caption(
                format!("{metric} over {} and {}", short(&keys[0]), short(&keys[1])),
                ("sans-serif", 20),
            )
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(keys[0].as_str())
            .y_desc(keys[1].as_str())
            .axis_desc_style(("sans-serif", 15))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(cells.values().map(|&(x, y, v)| {
                Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    colour(v).filled(),
                )
            }))
            .map_err(plot_error)?;
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(66)
            .margin_right(20)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, lo..lo + span)
            .map_err(plot_error)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        scale
            .draw_series((0..100).map(|k| {
                let a = lo + span * f64::from(k) / 100.0;
                let b = lo + span * f64::from(k + 1) / 100.0;
                Rectangle::new([(0.0, a), (1.0, b)], colour(f64::midpoint(a, b)).filled())
            }))
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(out)
}

/// A key without its leading owner when long (`couzin_mill.behaviours.school.orientation`
/// → `school.orientation`), for the title.
fn short(key: &str) -> &str {
    let parts: Vec<&str> = key.rsplitn(3, '.').collect();
    if parts.len() == 3 {
        &key[parts[2].len() + 1..]
    } else {
        key
    }
}

fn plot_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("could not draw the heatmap: {e}")
}

/// The SVG as PNG bytes of `size` pixels, text in the bundled Ubuntu font.
pub(super) fn rasterise(svg: &str, size: (u32, u32)) -> Result<Vec<u8>> {
    let mut options = resvg::usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    fonts.set_sans_serif_family("Ubuntu");
    "Ubuntu".clone_into(&mut options.font_family);
    let tree = resvg::usvg::Tree::from_str(svg, &options).map_err(plot_error)?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.0, size.1)
        .context("could not make the picture's pixels")?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(plot_error)
}
