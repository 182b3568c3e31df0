//! Figures as PNG and SVG side by side: lines, dot clouds and shaded, labelled x-bands
//! (regimes on a bifurcation diagram, single/double contact zones on a stiffness curve).
//!
//! Text is drawn with the DejaVu Sans font embedded in the binary (the `dejavu` crate), so the
//! plots need no system fonts or fontconfig.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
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
        register_font();
        // Append the extension (a stem such as `k_float0.10mm` has a dot that is not one).
        let png = PathBuf::from(format!("{}.png", stem.display()));
        let svg = PathBuf::from(format!("{}.svg", stem.display()));
        if let Some(dir) = png.parent().filter(|d| !d.as_os_str().is_empty()) {
            crate::io::ensure_dir(dir)?;
        }
        let tmp_png = crate::io::temp_sibling(&png);
        let drawn = (|| {
            let root = BitMapBackend::new(&tmp_png, self.size_px).into_drawing_area();
            self.draw(&root)
                .map_err(|e| anyhow!("drawing {}: {e}", png.display()))?;
            root.present()
                .map_err(|e| anyhow!("writing {}: {e:?}", png.display()))?;
            drop(root);
            std::fs::rename(&tmp_png, &png)
                .map_err(|e| anyhow!("renaming {} to {}: {e}", tmp_png.display(), png.display()))
        })();
        if drawn.is_err() {
            let _ = std::fs::remove_file(&tmp_png);
        }
        drawn?;
        let mut text = String::new();
        {
            // The SVG holds one element per dot: thin the dot clouds to one dot per cell of the
            // dot's size (a 20 000-value sweep's 2 million Poincaré points draw the same picture
            // from the dots of the cells they cover), so the file stays bounded.
            let thinned = self.with_dots_thinned();
            let root = SVGBackend::with_string(&mut text, self.size_px).into_drawing_area();
            thinned
                .draw(&root)
                .map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
            root.present()
                .map_err(|e| anyhow!("rendering {}: {e:?}", svg.display()))?;
        }
        crate::io::write_atomic(&svg, text.as_bytes())?;
        Ok([png, svg])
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

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("{e:?}");
        root.fill(&WHITE).map_err(err)?;
        let ((x0, x1), (y0, y1)) = self.data_range();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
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
        let mut any_label = false;
        for s in &self.series {
            let c = palette(s.color);
            let pts = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            let anno = match s.mark {
                Mark::Line => chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(err)?,
                Mark::Dots(r) => chart
                    .draw_series(pts.map(|p| Circle::new(p, r, c.filled())))
                    .map_err(err)?,
            };
            if let Some(label) = &s.label {
                any_label = true;
                anno.label(label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 18, y + 4)], c.filled())
                });
            }
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
        Ok(())
    }
}

fn text_anchor_center() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Top)
}

/// Fits a range to `(lo, hi)` with a relative margin; degenerate or empty ranges get a width.
fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_writes_a_png_and_an_svg_with_its_text() {
        let dir = std::env::temp_dir().join(format!("facegear-plot-{}", std::process::id()));
        let pts: Vec<(f64, f64)> = (0..100)
            .map(|i| (i as f64, (i as f64 * 0.1).sin()))
            .collect();
        let [png, svg] = Figure::new("sine", "x (1)", "y (1)")
            .line("sin", pts.clone())
            .dots("", pts, 2)
            .band(Band {
                x_from: 10.0,
                x_to: 30.0,
                label: "P1".into(),
                color: 2,
            })
            .save(&dir.join("sine"))
            .expect("saved");
        let png_bytes = std::fs::read(&png).expect("png");
        assert_eq!(&png_bytes[1..4], b"PNG");
        let svg_text = std::fs::read_to_string(&svg).expect("svg");
        assert!(svg_text.contains("sine") && svg_text.contains("P1"));
        std::fs::remove_dir_all(&dir).expect("clean up");
    }

    #[test]
    fn the_svg_of_two_million_dots_stays_small() {
        // A 20 000-value sweep with 100 Poincaré points each (issue 13 measured a 184 MB SVG).
        // The points fill the plot densely (a chaotic band), the worst case for thinning.
        let dir = std::env::temp_dir().join(format!("facegear-plot-big-{}", std::process::id()));
        let mut pts = Vec::with_capacity(2_000_000);
        let mut x = 0.1234_f64;
        for i in 0..20_000 {
            for _ in 0..100 {
                x = 3.99 * x * (1.0 - x); // logistic map: spread over (0, 1)
                pts.push((i as f64, x));
            }
        }
        let [_, svg] = Figure::new("big", "value", "λ")
            .series(Series {
                label: None,
                points: pts,
                mark: Mark::Dots(1),
                color: 7,
            })
            .save(&dir.join("big"))
            .expect("saved");
        let bytes = std::fs::metadata(&svg).expect("svg").len();
        // Bound: one dot per 2 × 2 px cell of the 1000 × 620 picture, 155 000 dots of ≈ 95
        // bytes each (`<circle cx=".." cy=".." r="1" opacity=.. fill=.. stroke=.. …/>`), 14.7 MB.
        assert!(bytes < 16_000_000, "SVG of {bytes} bytes");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }

    #[test]
    fn degenerate_ranges_get_a_width() {
        assert_eq!(padded((2.0, 2.0), 0.05), (1.8, 2.2));
        assert_eq!(padded((f64::INFINITY, f64::NEG_INFINITY), 0.05), (0.0, 1.0));
    }
}
