//! Tests of `cli::plot`.

use cli::plot::*;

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

/// The texts of an SVG's `<text>` elements with their x positions.
fn svg_texts(svg: &str) -> Vec<(f64, String)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let x = t.split("x=\"").nth(1)?.split('"').next()?.parse().ok()?;
            let body = t.split('>').nth(1)?.split('<').next()?.trim().to_string();
            Some((x, body))
        })
        .collect()
}

#[test]
fn tick_text_is_short_unclipped_and_the_legend_sits_beside_the_data() {
    let dir = tempfile::tempdir().expect("temp dir");
    let line: Vec<(f64, f64)> = (0..=20)
        .map(|i| (1000.0 + 550.0 * f64::from(i), 5e8 + 7.5e7 * f64::from(i)))
        .collect();
    let fig = Figure::new("support sweep", "speed (rpm)", "k (N/m)")
        .line("floated table", line.clone())
        .line("standard table", line);
    let [_, svg] = fig.save(&dir.path().join("ticks")).expect("saved");
    let text = std::fs::read_to_string(svg).expect("svg");
    let texts = svg_texts(&text);
    let numbers: Vec<&(f64, String)> = texts
        .iter()
        .filter(|(_, t)| t.parse::<f64>().is_ok())
        .collect();
    assert!(numbers.len() >= 8, "tick labels found: {texts:?}");
    for (_, t) in &numbers {
        // A journal's tick has at most 5 characters here ("12000", "1.4e9"); raw floats such
        // as "600000000.0" or "12000." are what this test exists to refuse.
        assert!(t.len() <= 5 && !t.ends_with('.'), "raw tick text `{t}`");
    }
    assert!(texts.iter().any(|(_, t)| t == "12000"), "{texts:?}");
    assert!(texts.iter().any(|(_, t)| t == "2e9"), "{texts:?}");
    // The last x tick is centred on the axis end: its centre must leave room for half of
    // its text (5 characters at 14 px, about 20 px) before the plot column ends, and the
    // legend's labels start right of every tick.
    let (w, legend_w) = (
        1000.0,
        f64::from(legend_width_px(&fig.curves().iter().collect::<Vec<_>>())),
    );
    let x_12000 = texts
        .iter()
        .find(|(_, t)| t == "12000")
        .map(|p| p.0)
        .expect("tick");
    assert!(x_12000 + 20.0 < w - legend_w, "last tick at {x_12000} px");
    for label in ["floated table", "standard table"] {
        let x = texts
            .iter()
            .find(|(_, t)| t == label)
            .map(|p| p.0)
            .expect("legend");
        assert!(
            x > w - legend_w,
            "legend `{label}` at {x} px overlaps the data"
        );
    }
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
