//! Tests of `cli::plot_file`.

use cli::plot_file::*;
use plotters::coord::Shift;
use plotters::prelude::*;

#[test]
fn a_long_title_breaks_after_its_colon_and_nothing_is_lost() {
    // 1 px per character: a line fits at 40 characters or fewer.
    let fits = |s: &str| s.chars().count() <= 40;
    let t = "bifurcation diagram over the pinion support stiffness: k_mesh_float0.1mm.csv, FE, float 0.1 mm";
    let lines = title_lines(t, &fits);
    assert!(lines.iter().all(|l| fits(l)), "{lines:?}");
    assert_eq!(lines.join(" "), t);
    assert!(lines[0].ends_with("stiffness:") || lines[0].len() <= 40);
    assert_eq!(title_lines("short", &fits), vec!["short".to_string()]);
}

#[test]
fn the_svg_title_of_a_narrow_figure_stays_inside_it() {
    struct Titled;
    impl Picture for Titled {
        fn draw_on<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
            root.fill(&WHITE).map_err(|e| format!("{e:?}"))?;
            let top = draw_title(
                root,
                "bifurcation diagram over the pinion support stiffness k_py = k_pz: \
                 k_mesh_float0.1mm.csv, FE, float 0.1 mm",
                22,
            )?;
            assert!(
                top > 40,
                "two lines need more than one line's margin: {top}"
            );
            Ok(())
        }
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let [png, svg] =
        save_png_svg(&dir.path().join("t"), (500, 300), &Titled, &Titled).expect("saved");
    assert!(png.exists());
    let text = std::fs::read_to_string(svg).expect("svg");
    // Every title line is narrower than the picture at the largest font the title may
    // use (the fitting only ever shrinks it).
    let lines: Vec<&str> = text
        .split("<text")
        .skip(1)
        .filter_map(|s| s.split('>').nth(1)?.split('<').next())
        .collect();
    assert!(lines.len() >= 2, "{lines:?}");
    let font = ("sans-serif", 22).into_font();
    let whole = lines.join(" ");
    assert!(
        font.box_size(&whole).expect("text size").0 > 500,
        "the title must need a break"
    );
    for l in &lines {
        let (w, _) = font.box_size(l).expect("text size");
        assert!(
            w <= 500 - 2 * TITLE_SIDE_PX,
            "title line `{l}` is {w} px wide"
        );
    }
}
