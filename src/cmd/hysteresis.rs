//! The hysteresis loop of a continuation sweep: one metric of its `sweep.csv` against the
//! key, the upward branch and the downward one in two colours (each replicate's chain
//! thin, their mean thick). Drawn as the other pictures are: SVG by `plotters`, PNG by
//! `resvg`.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Result;
use plotters::prelude::*;
use shoal_study::Branch;

/// Pixels of the picture.
const SIZE: (u32, u32) = (900, 600);

fn plot_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("could not draw the hysteresis loop: {e}")
}

/// Per branch and replicate, `(value, metric)` in the order the chain ran them.
type Branches = BTreeMap<(&'static str, u64), Vec<(f64, f64)>>;

/// Draws `metric` of the continuation sweep in `csv` (chains of `runs_per_chain` runs,
/// half up and half down) against its key into `png`.
///
/// # Errors
/// The CSV has no such column, or the picture could not be drawn or written.
pub fn draw(csv: &Path, metric: &str, runs_per_chain: usize, png: &Path) -> Result<()> {
    let (key, branches) = read(csv, metric, runs_per_chain)?;
    let svg = svg(&key, metric, &branches)?;
    let bytes = super::heatmap::rasterise(&svg, SIZE)?;
    super::output::write(png, &bytes)
}

fn read(csv: &Path, metric: &str, runs_per_chain: usize) -> Result<(String, Branches)> {
    let (mut reader, header, column) = super::heatmap::open_sweep(csv, metric)?;
    let key = header.get(3).unwrap_or("value").to_owned();
    let mut branches = Branches::new();
    for row in reader.records() {
        let row = row?;
        let get = |i: usize| super::heatmap::number(&row, i, csv);
        #[expect(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            reason = "run numbers"
        )]
        let (run, replicate) = (get(0)? as usize, get(1)? as u64);
        let branch = if run % runs_per_chain.max(1) < runs_per_chain / 2 {
            Branch::Up
        } else {
            Branch::Down
        };
        branches
            .entry((branch.name(), replicate))
            .or_default()
            .push((get(3)?, get(column)?));
    }
    Ok((key, branches))
}

/// The mean over replicates of one branch, by value.
fn mean(branches: &Branches, branch: &str) -> Vec<(f64, f64)> {
    let mut sums: BTreeMap<u64, (f64, f64, f64)> = BTreeMap::new();
    for ((b, _), points) in branches {
        if *b != branch {
            continue;
        }
        for &(x, y) in points {
            let cell = sums.entry(x.to_bits()).or_insert((x, 0.0, 0.0));
            cell.1 += y;
            cell.2 += 1.0;
        }
    }
    let mut out: Vec<(f64, f64)> = sums.into_values().map(|(x, s, n)| (x, s / n)).collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

fn svg(key: &str, metric: &str, branches: &Branches) -> Result<String> {
    let points = branches.values().flatten();
    let (lo, hi) = points.clone().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
        (lo.min(p.0), hi.max(p.0))
    });
    let top = points.fold(0.0_f64, |a, p| a.max(p.1)).max(1e-6) * 1.1;
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{metric}: up, then back down"), ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(key)
            .y_desc(metric)
            .light_line_style(WHITE)
            .draw()
            .map_err(plot_error)?;
        for (branch, colour, label) in [
            (
                "up",
                RGBColor(200, 80, 40),
                "up (each run from the last, from below)",
            ),
            (
                "down",
                RGBColor(40, 90, 200),
                "down (each run from the last, from above)",
            ),
        ] {
            for ((b, _), chain) in branches {
                if *b == branch {
                    chart
                        .draw_series(LineSeries::new(chain.iter().copied(), colour.mix(0.25)))
                        .map_err(plot_error)?;
                }
            }
            let line = mean(branches, branch);
            chart
                .draw_series(LineSeries::new(
                    line.iter().copied(),
                    colour.stroke_width(3),
                ))
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(3))
                });
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(plot_error)?;
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.85))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
