//! The two files of every figure (`stem.png` and `stem.svg`, each written atomically) and the
//! title every figure carries, fitted to the picture's width.
//!
//! A figure is anything that draws itself on a plotters drawing area ([`Picture`]); the PNG and
//! the SVG may be drawn from two pictures (the line figures thin their dot clouds for the SVG,
//! whose size grows with the number of elements).

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// What a figure file holds: a drawing on any plotters backend.
pub trait Picture {
    /// Draws the whole picture on `root` (its background included).
    ///
    /// # Errors
    /// The backend's drawing error, as text.
    fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Writes `stem.png` from `png` and `stem.svg` from `svg`, both of `size_px`, each atomically
/// (a temporary sibling renamed into place, so a reader never sees half a picture), and
/// returns their paths. The extensions are appended: a stem such as `k_float0.1mm` has a dot
/// that is not one.
///
/// # Errors
/// A drawing or file error, naming the file.
pub fn save_png_svg(
    stem: &Path,
    size_px: (u32, u32),
    png_picture: &impl Picture,
    svg_picture: &impl Picture,
) -> Result<[PathBuf; 2]> {
    crate::plot::register_font();
    let png = PathBuf::from(format!("{}.png", stem.display()));
    let svg = PathBuf::from(format!("{}.svg", stem.display()));
    if let Some(dir) = png.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::io::ensure_dir(dir)?;
    }
    let tmp_png = crate::io::temp_sibling(&png);
    let drawn = (|| {
        let root = BitMapBackend::new(&tmp_png, size_px).into_drawing_area();
        png_picture
            .draw_on(&root)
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
        let root = SVGBackend::with_string(&mut text, size_px).into_drawing_area();
        svg_picture
            .draw_on(&root)
            .map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
        root.present()
            .map_err(|e| anyhow!("rendering {}: {e:?}", svg.display()))?;
    }
    crate::io::write_atomic(&svg, text.as_bytes())?;
    Ok([png, svg])
}

/// Side margin of a title line (px): the title never reaches the picture's edges.
pub const TITLE_SIDE_PX: u32 = 12;
/// Top of the first title line (px).
const TITLE_TOP_PX: u32 = 8;

/// Draws `title` centred at the top of `root` in `font_px` sans-serif and returns the chart's
/// top margin (px) below it. A title wider than the picture is broken at the last `": "`,
/// `", "` or space that fits (a second line; a third only if the second is still too wide),
/// so no title is clipped; a single word wider than the picture is drawn smaller until it fits.
///
/// # Errors
/// The backend's drawing error, as text.
pub fn draw_title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    font_px: u32,
) -> Result<u32, String> {
    let width = root.dim_in_pixel().0.saturating_sub(2 * TITLE_SIDE_PX);
    let mut size = font_px;
    let lines = loop {
        let style = TextStyle::from(("sans-serif", size).into_font());
        let fits = |s: &str| {
            root.estimate_text_size(s, &style)
                .map(|(w, _)| w <= width)
                .unwrap_or(true)
        };
        let lines = title_lines(title, &fits);
        if lines.len() <= 3 && lines.iter().all(|l| fits(l)) || size <= 10 {
            break lines;
        }
        size -= 2;
    };
    let line_px = size + size / 3;
    let centre = i32::try_from(root.dim_in_pixel().0 / 2).unwrap_or(i32::MAX);
    for (k, line) in lines.iter().enumerate() {
        let y = i32::try_from(TITLE_TOP_PX + line_px * u32::try_from(k).unwrap_or(0))
            .unwrap_or(i32::MAX);
        let style = ("sans-serif", size)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(line, &style, (centre, y))
            .map_err(|e| format!("{e:?}"))?;
    }
    let n = u32::try_from(lines.len()).unwrap_or(1);
    Ok(TITLE_TOP_PX + line_px * n + 8)
}

/// `title` broken into lines that `fits` accepts, greedily: each line ends at the last `": "`,
/// then `", "`, then space whose prefix fits (the break's punctuation stays on the line); a
/// remainder with no such break is one line, fitting or not.
pub fn title_lines(title: &str, fits: &dyn Fn(&str) -> bool) -> Vec<String> {
    let mut lines = Vec::new();
    let mut rest = title.trim();
    while !rest.is_empty() {
        if fits(rest) {
            lines.push(rest.to_string());
            break;
        }
        let cut = [": ", ", ", " "].iter().find_map(|sep| {
            rest.match_indices(sep)
                .map(|(i, s)| i + s.trim_end().len())
                .filter(|&end| fits(&rest[..end]))
                .last()
        });
        match cut {
            Some(end) => {
                lines.push(rest[..end].trim_end().to_string());
                rest = rest[end..].trim_start();
            }
            None => {
                lines.push(rest.to_string());
                break;
            }
        }
    }
    lines
}
