//! The regime map as a heat map (PNG + SVG): one rectangle per cell, one colour per class, the
//! legend in its own column right of the map so it never covers a cell; and the same picture of
//! a binned quantity (the dynamic factor) with a sequential colour ramp.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

use crate::plot::palette;

/// One cell of the picture: its centre and its class.
pub struct HeatCell {
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// The class label (`P1`, `chaotic`, …).
    pub class: String,
}

/// A bifurcation curve drawn over the map: a polyline (a continued curve's points, or row
/// points linked) and markers of its type (the points located on the map's rows).
pub struct CurveOverlay {
    /// The legend's name of its type (`period-doubling`, …).
    pub kind: String,
    /// (x, y) of the polyline, in curve order (none or one point: no line).
    pub line: Vec<(f64, f64)>,
    /// (x, y) of the markers.
    pub markers: Vec<(f64, f64)>,
}

/// The marker of a curve type: its index in the legend order (fold, period-doubling,
/// neimark-sacker, grazing).
fn curve_style(kind: &str) -> usize {
    match kind {
        "fold" => 0,
        "period-doubling" => 1,
        "neimark-sacker" => 2,
        _ => 3,
    }
}

fn draw_marker<DB: DrawingBackend, C: Copy, CT: plotters::coord::CoordTranslate<From = C>>(
    area: &DrawingArea<DB, CT>,
    at: C,
    style: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let s = ShapeStyle::from(&BLACK).stroke_width(2);
    match style {
        0 => area.draw(&TriangleMarker::new(at, 7, s)),
        1 => area.draw(&Circle::new(at, 6, s)),
        2 => area.draw(&plotters::element::Cross::new(at, 6, s)),
        _ => area.draw(&(EmptyElement::at(at) + Rectangle::new([(-5, -5), (5, 5)], s))),
    }
}

/// The colour of a class: the bifurcation diagram's colours (P1 green, P2 blue, other periods
/// purple, quasi-periodic orange, chaos red, unresolved grey, failed or unconverged brown).
pub fn class_colour(class: &str) -> RGBColor {
    match class {
        "P1" => palette(2),
        "P2" => palette(0),
        "quasi-periodic" => palette(1),
        "chaotic" => palette(3),
        "unresolved" => palette(7),
        "unconverged" | "failed" => palette(5),
        c if c.starts_with('P') => palette(4),
        _ => palette(9),
    }
}

/// The cell edges of an axis: midpoints between values, the ends half a step outside.
fn edges(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    if n == 1 {
        let h = 0.5 * values[0].abs().max(1e-12) * 0.02;
        return vec![values[0] - h, values[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(values[0] - 0.5 * (values[1] - values[0]));
    for w in values.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
    e
}

/// The legend of a regime map: its classes, sorted, each with [`class_colour`].
pub fn class_legend(cells: &[HeatCell]) -> Vec<(String, RGBColor)> {
    let mut classes: Vec<&str> = cells.iter().map(|c| c.class.as_str()).collect();
    classes.sort_unstable();
    classes.dedup();
    classes
        .into_iter()
        .map(|c| (c.to_string(), class_colour(c)))
        .collect()
}

/// Bins of a positive quantity and their colours: `edges` (increasing) make the bins
/// [e_k, e_k+1) and a last one ≥ the last edge; colours from pale yellow to dark red.
pub fn binned_legend(edges: &[f64], unit: &str) -> Vec<(String, RGBColor)> {
    let n = edges.len();
    (0..n)
        .map(|k| {
            let label = if k + 1 < n {
                format!("{}–{}{unit}", edges[k], edges[k + 1])
            } else {
                format!("≥ {}{unit}", edges[k])
            };
            let t = if n > 1 {
                k as f64 / (n - 1) as f64
            } else {
                0.0
            };
            let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
            (
                label,
                RGBColor(lerp(255.0, 140.0), lerp(237.0, 20.0), lerp(160.0, 30.0)),
            )
        })
        .collect()
}

/// The bin label of `value` in [`binned_legend`]`(edges, unit)`; values below the first edge
/// join the first bin.
pub fn bin_label(value: f64, edges: &[f64], unit: &str) -> String {
    let legend = binned_legend(edges, unit);
    let k = edges.iter().rposition(|&e| value >= e).unwrap_or(0);
    legend[k].0.clone()
}

/// Draws `stem.png` and `stem.svg` of the cells on the grid (`xs`, `ys`), each cell in the
/// colour its class has in `legend` (in the legend's order).
///
/// # Errors
/// A drawing or file error, naming the file.
pub fn save_heat_map(
    stem: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    (xs, ys): (&[f64], &[f64]),
    cells: &[HeatCell],
    legend: &[(String, RGBColor)],
    curves: &[CurveOverlay],
) -> Result<[PathBuf; 2]> {
    let picture = HeatMap {
        title,
        labels: (x_label, y_label),
        grid: (xs, ys),
        cells,
        legend,
        curves,
    };
    crate::plot_file::save_png_svg(stem, (1000, 700), &picture, &picture)
}

/// The arguments of [`save_heat_map`] as one picture.
struct HeatMap<'a> {
    title: &'a str,
    labels: (&'a str, &'a str),
    grid: (&'a [f64], &'a [f64]),
    cells: &'a [HeatCell],
    legend: &'a [(String, RGBColor)],
    curves: &'a [CurveOverlay],
}

impl crate::plot_file::Picture for HeatMap<'_> {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        draw(
            root,
            self.title,
            self.labels,
            self.grid,
            self.cells,
            self.legend,
            self.curves,
        )
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    (x_label, y_label): (&str, &str),
    (xs, ys): (&[f64], &[f64]),
    cells: &[HeatCell],
    legend: &[(String, RGBColor)],
    curves: &[CurveOverlay],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
    root.fill(&WHITE).map_err(err)?;
    let (ex, ey) = (edges(xs), edges(ys));
    let (x0, x1) = (ex[0].min(ex[ex.len() - 1]), ex[0].max(ex[ex.len() - 1]));
    let (y0, y1) = (ey[0].min(ey[ey.len() - 1]), ey[0].max(ey[ey.len() - 1]));
    let colour_of = |class: &str| {
        legend
            .iter()
            .find(|l| l.0 == class)
            .map_or(palette(9), |l| l.1)
    };
    let legend_px = 170;
    let (plot_area, legend_area) = root.split_horizontally(root.dim_in_pixel().0 - legend_px);
    let top_px = crate::plot_file::draw_title(root, title, 20)?;
    let x_fmt = |v: &f64| crate::axis_ticks::tick_label(*v, x0, x1);
    let y_fmt = |v: &f64| crate::axis_ticks::tick_label(*v, y0, y1);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin_top(top_px)
        .margin_left(14)
        .margin_bottom(14)
        .margin_right(24)
        .x_label_area_size(48)
        .y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let index_of = |values: &[f64], v: f64| {
        values
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - v).abs().total_cmp(&(b.1 - v).abs()))
            .map(|(i, _)| i)
    };
    chart
        .draw_series(cells.iter().filter_map(|c| {
            let (i, j) = (index_of(xs, c.x)?, index_of(ys, c.y)?);
            Some(Rectangle::new(
                [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                colour_of(&c.class).filled(),
            ))
        }))
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(crate::axis_ticks::TICKS)
        .y_labels(crate::axis_ticks::TICKS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(err)?;
    for c in curves {
        if c.line.len() >= 2 {
            chart
                .draw_series(LineSeries::new(
                    c.line.iter().copied(),
                    ShapeStyle::from(&BLACK).stroke_width(2),
                ))
                .map_err(err)?;
        }
        for &p in &c.markers {
            draw_marker(chart.plotting_area(), p, curve_style(&c.kind)).map_err(err)?;
        }
    }
    let mut kinds: Vec<&str> = curves.iter().map(|c| c.kind.as_str()).collect();
    kinds.sort_by_key(|k| curve_style(k));
    kinds.dedup();
    for (k, kind) in kinds.iter().enumerate() {
        let y = 60 + 26 * (legend.len() + 1 + k) as i32;
        draw_marker(&legend_area, (19, y + 8), curve_style(kind)).map_err(err)?;
        legend_area
            .draw(&Text::new(
                kind.to_string(),
                (36, y + 1),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(err)?;
    }
    for (k, (class, colour)) in legend.iter().enumerate() {
        let y = 60 + 26 * k as i32;
        legend_area
            .draw(&Rectangle::new([(10, y), (28, y + 16)], colour.filled()))
            .map_err(err)?;
        legend_area
            .draw(&Text::new(
                class.to_string(),
                (36, y + 1),
                ("sans-serif", 14).into_font(),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The bin edges of a stress map, MPa: `bins` equal steps of a round size (1, 2 or 5 × 10ᵏ MPa)
/// from a multiple of the step at or below the smallest value up past the largest one, so every
/// value falls in a bin and the legend reads in round numbers.
pub fn stress_edges_mpa(values_mpa: &[f64], bins: usize) -> Vec<f64> {
    let lo = values_mpa.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values_mpa.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return vec![0.0];
    }
    let raw = ((hi - lo) / bins.max(1) as f64).max(1e-3);
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * decade);
    let start = (lo / step).floor() * step;
    let n = (((hi - start) / step).floor() as usize + 1).max(1);
    (0..n)
        .map(|k| {
            // Rounded to the step's decimals so the legend shows 150, not 150.00000000000003.
            let v = start + k as f64 * step;
            let digits = (-decade.log10()).max(0.0) as i32;
            let scale = 10f64.powi(digits);
            (v * scale).round() / scale
        })
        .collect()
}
