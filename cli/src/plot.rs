//! Figures as PNG and SVG side by side: lines, dot clouds and shaded, labelled x-bands
//! (regimes on a bifurcation diagram, single/double contact zones on a stiffness curve).
//!
//! Text is drawn with the DejaVu Sans font embedded in the binary (the `dejavu` crate), so the
//! plots need no system fonts or fontconfig.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: Once = Once::new();

pub fn register_font() {
    FONT.call_once(|| {
        // The embedded font is valid TrueType; a failure here would only lose text, not data.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The ten colours of the "tab10" palette, cycled by index.
pub fn palette(index: usize) -> RGBColor {
    const C: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = C[index % C.len()];
    RGBColor(r, g, b)
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    /// A polyline through the points in order.
    Line,
    /// A dot of the given radius (pixels) at each point.
    Dots(u32),
}

/// One data series of a figure.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text; `None` keeps the series out of the legend.
    pub label: Option<String>,
    /// (x, y) pairs in the figure's axis units; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Line or dots.
    pub mark: Mark,
    /// Palette index of the colour.
    pub color: usize,
}

/// A shaded vertical band over `x_from..x_to` with a label at its top.
#[derive(Debug, Clone)]
pub struct Band {
    /// Left edge, x-axis units.
    pub x_from: f64,
    /// Right edge, x-axis units.
    pub x_to: f64,
    /// Text drawn at the top of the band (may be empty).
    pub label: String,
    /// Palette index of the shade.
    pub color: usize,
}

/// A 2-D figure saved as `stem.png` and `stem.svg`.
#[derive(Debug, Clone)]
pub struct Figure {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    bands: Vec<Band>,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    size_px: (u32, u32),
}

impl Figure {
    /// An empty figure with its title and axis labels (put the unit in the label: "λ (µm)").
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            series: Vec::new(),
            bands: Vec::new(),
            x_range: None,
            y_range: None,
            size_px: (1000, 620),
        }
    }

    /// Adds a polyline; its colour is the next palette entry.
    pub fn line(mut self, label: &str, points: Vec<(f64, f64)>) -> Self {
        let color = self.series.len();
        self.series.push(Series {
            label: (!label.is_empty()).then(|| label.to_string()),
            points,
            mark: Mark::Line,
            color,
        });
        self
    }

    /// Adds a dot cloud with dots of `radius_px`; its colour is the next palette entry.
    pub fn dots(mut self, label: &str, points: Vec<(f64, f64)>, radius_px: u32) -> Self {
        let color = self.series.len();
        self.series.push(Series {
            label: (!label.is_empty()).then(|| label.to_string()),
            points,
            mark: Mark::Dots(radius_px),
            color,
        });
        self
    }

    /// Adds a fully specified series.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The series added so far, in drawing order.
    pub fn curves(&self) -> &[Series] {
        &self.series
    }

    /// Adds a shaded, labelled band.
    pub fn band(mut self, band: Band) -> Self {
        self.bands.push(band);
        self
    }

    /// Fixes the x-axis range instead of fitting it to the data.
    pub fn x_range(mut self, from: f64, to: f64) -> Self {
        self.x_range = Some((from, to));
        self
    }

    /// Fixes the y-axis range instead of fitting it to the data.
    pub fn y_range(mut self, from: f64, to: f64) -> Self {
        self.y_range = Some((from, to));
        self
    }

    /// Sets the picture size in pixels (default 1000 × 620).
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.size_px = (width_px, height_px);
        self
    }

    /// Writes `stem.png` and `stem.svg` (each atomically) and returns their paths.
    ///
    /// # Errors
    /// A drawing or file error, naming the file.
    pub fn save(&self, stem: &Path) -> Result<[PathBuf; 2]> {
        // The SVG holds one element per dot: thin the dot clouds to one dot per cell of the
        // dot's size (a 20 000-value sweep's 2 million Poincaré points draw the same picture
        // from the dots of the cells they cover), so the file stays bounded.
        crate::plot_file::save_png_svg(stem, self.size_px, self, &self.with_dots_thinned())
    }

    /// A copy whose dot series keep one point per cell of the dot's diameter (≥ 1 px) of the
    /// picture, the first in order; lines are kept whole.
    fn with_dots_thinned(&self) -> Figure {
        let ((x0, x1), (y0, y1)) = self.data_range();
        let (w, h) = (f64::from(self.size_px.0), f64::from(self.size_px.1));
        let mut fig = self.clone();
        for s in &mut fig.series {
            let Mark::Dots(r) = s.mark else { continue };
            let cell = f64::from((2 * r).max(1));
            let (sx, sy) = (w / cell / (x1 - x0), h / cell / (y1 - y0));
            if !(sx.is_finite() && sy.is_finite()) {
                continue;
            }
            let mut seen = std::collections::HashSet::new();
            s.points.retain(|&(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && seen.insert((((x - x0) * sx) as i64, ((y - y0) * sy) as i64))
            });
        }
        fig
    }

    fn data_range(&self) -> ((f64, f64), (f64, f64)) {
        let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
        let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &(x, y) in &s.points {
                if x.is_finite() && y.is_finite() {
                    xs = (xs.0.min(x), xs.1.max(x));
                    ys = (ys.0.min(y), ys.1.max(y));
                }
            }
        }
        for b in &self.bands {
            xs = (xs.0.min(b.x_from), xs.1.max(b.x_to));
        }
        let x = self.x_range.unwrap_or_else(|| padded(xs, 0.0));
        let y = self.y_range.unwrap_or_else(|| padded(ys, 0.06));
        (x, y)
    }
}

impl crate::plot_file::Picture for Figure {
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
        root.fill(&WHITE).map_err(err)?;
        let ((x0, x1), (y0, y1)) = self.data_range();
        // The legend gets its own column right of the data, so it never covers a curve.
        let labelled: Vec<&Series> = self.series.iter().filter(|s| s.label.is_some()).collect();
        let legend_px = legend_width_px(&labelled);
        let (plot_area, legend_area) = root.split_horizontally(self.size_px.0 - legend_px);
        let top_px = crate::plot_file::draw_title(root, &self.title, 22)?;
        let x_fmt = |v: &f64| crate::axis_ticks::tick_label(*v, x0, x1);
        let y_fmt = |v: &f64| crate::axis_ticks::tick_label(*v, y0, y1);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin_top(top_px)
            .margin_left(14)
            .margin_bottom(14)
            // Room for half of the last x tick's text, which is centred on the axis end.
            .margin_right(if legend_px == 0 { 36 } else { 24 })
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(crate::axis_ticks::TICKS)
            .y_labels(crate::axis_ticks::TICKS)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .max_light_lines(2)
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .map_err(err)?;
        for b in &self.bands {
            let c = palette(b.color);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(b.x_from, y0), (b.x_to, y1)],
                    c.mix(0.16).filled(),
                )))
                .map_err(err)?;
            if !b.label.is_empty() {
                let x = 0.5 * (b.x_from + b.x_to);
                let y = y1 - 0.03 * (y1 - y0);
                chart
                    .draw_series(std::iter::once(Text::new(
                        b.label.clone(),
                        (x, y),
                        ("sans-serif", 13)
                            .into_font()
                            .color(&c.mix(0.95))
                            .pos(text_anchor_center()),
                    )))
                    .map_err(err)?;
            }
        }
        let lines = self.series.iter().filter(|s| s.mark == Mark::Line).count();
        let mut line_rank = 0;
        for s in &self.series {
            let c = palette(s.color);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            match s.mark {
                Mark::Line => {
                    // Curves that coincide stay distinguishable: the first drawn is the widest
                    // and every other one dashed, so a later curve on top leaves its edges
                    // visible.
                    let style = line_style(c, line_rank, lines);
                    if line_rank % 2 == 1 {
                        chart
                            .draw_series(DashedLineSeries::new(pts.clone(), 9, 5, style))
                            .map_err(err)?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(pts.clone(), style))
                            .map_err(err)?;
                    }
                    if (3..=SPARSE_POINTS).contains(&pts.len()) {
                        let pts = pts.iter().copied();
                        match MarkerShape::of(line_rank) {
                            MarkerShape::Circle => chart
                                .draw_series(pts.map(|p| Circle::new(p, 4, c.filled())))
                                .map(|_| ()),
                            MarkerShape::Triangle => chart
                                .draw_series(pts.map(|p| TriangleMarker::new(p, 6, c.filled())))
                                .map(|_| ()),
                            MarkerShape::Square => chart
                                .draw_series(pts.map(|p| {
                                    EmptyElement::at(p)
                                        + Rectangle::new([(-4, -4), (4, 4)], c.filled())
                                }))
                                .map(|_| ()),
                            MarkerShape::Cross => chart
                                .draw_series(pts.map(|p| Cross::new(p, 5, c.stroke_width(2))))
                                .map(|_| ()),
                        }
                        .map_err(err)?;
                    }
                    line_rank += 1;
                }
                Mark::Dots(r) => {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, r, c.filled())))
                        .map_err(err)?;
                }
            }
        }
        if legend_px > 0 {
            self.draw_legend(&legend_area, &labelled, lines)
                .map_err(err)?;
        }
        Ok(())
    }
}

impl Figure {
    /// One row per labelled series in the column right of the data: the line (with its marker
    /// when the series is sparse) or a dot, then the label.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labelled: &[&Series],
        lines: usize,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let font = ("sans-serif", 14).into_font();
        let mut line_rank = 0;
        for s in &self.series {
            let rank = (s.mark == Mark::Line).then_some(line_rank);
            if s.mark == Mark::Line {
                line_rank += 1;
            }
            let Some(row) = labelled.iter().position(|l| std::ptr::eq(*l, s)) else {
                continue;
            };
            let y = 60 + 24 * row as i32;
            let c = palette(s.color);
            match rank {
                Some(rank) => {
                    let seg = vec![(4, y), (34, y)];
                    let style = line_style(c, rank, lines);
                    if rank % 2 == 1 {
                        area.draw(&plotters::element::DashedPathElement::new(seg, 6, 4, style))?;
                    } else {
                        area.draw(&PathElement::new(seg, style))?;
                    }
                    if (3..=SPARSE_POINTS).contains(&s.points.len()) {
                        let p = (19, y);
                        match MarkerShape::of(rank) {
                            MarkerShape::Circle => area.draw(&Circle::new(p, 4, c.filled()))?,
                            MarkerShape::Triangle => {
                                area.draw(&TriangleMarker::new(p, 6, c.filled()))?
                            }
                            MarkerShape::Square => {
                                area.draw(&Rectangle::new([(15, y - 4), (23, y + 4)], c.filled()))?
                            }
                            MarkerShape::Cross => {
                                area.draw(&Cross::new(p, 5, c.stroke_width(2)))?
                            }
                        }
                    }
                }
                None => area.draw(&Circle::new((19, y), 4, c.filled()))?,
            }
            let label = s.label.clone().unwrap_or_default();
            area.draw(&Text::new(
                label,
                (42, y),
                font.clone()
                    .into_text_style(area)
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    )),
            ))?;
        }
        Ok(())
    }
}

/// A line with 3 to this many points gets a marker at every point (two points are a reference
/// line).
const SPARSE_POINTS: usize = 40;

/// Width of the legend column: the longest label at about 8 px per character, or 0 without
/// labels.
pub fn legend_width_px(labelled: &[&Series]) -> u32 {
    let chars = labelled
        .iter()
        .filter_map(|s| s.label.as_ref())
        .map(|l| l.chars().count())
        .max();
    chars.map_or(0, |n| (52 + 8 * n as u32).clamp(120, 380))
}

/// The stroke of the `rank`-th of `lines` line series: the first drawn is the widest.
fn line_style(c: RGBColor, rank: usize, lines: usize) -> ShapeStyle {
    let width = 2 + (lines.saturating_sub(rank + 1)).min(2) as u32;
    c.stroke_width(width)
}

/// The marker of a sparse line series, by its rank among the lines.
#[derive(Debug, Clone, Copy)]
enum MarkerShape {
    Circle,
    Triangle,
    Square,
    Cross,
}

impl MarkerShape {
    fn of(rank: usize) -> Self {
        [Self::Circle, Self::Triangle, Self::Square, Self::Cross][rank % 4]
    }
}

fn text_anchor_center() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Top)
}

/// Fits a range to `(lo, hi)` with a relative margin; degenerate or empty ranges get a width.
pub fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let w = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - w, hi + w);
    }
    let pad = margin * (hi - lo);
    (lo - pad, hi + pad)
}
