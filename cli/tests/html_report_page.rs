//! Tests of `cli::html_report`.

use cli::html_report::*;

#[test]
fn the_page_links_every_image_and_escapes_text() {
    let page = render(
        "run <1>",
        &[Section {
            heading: "Dynamics".into(),
            paragraphs: vec!["a & b".into()],
            images: vec![("dynamics/phase.png".into(), "phase plane".into())],
            tables: vec![(
                "regimes".into(),
                vec!["from".into()],
                vec![vec!["1".into()]],
            )],
            files: vec![("dynamics/summary.json".into(), "numbers".into())],
            ..Section::default()
        }],
    );
    assert!(page.contains("<img src=\"dynamics/phase.png\""));
    assert!(page.contains("run &lt;1&gt;") && page.contains("a &amp; b"));
    assert!(page.contains("<td>1</td>"));
    assert!(page.contains("<a href=\"dynamics/summary.json\">"));
}

#[test]
fn numbers_get_sensible_precision_and_keys_their_units() {
    assert_eq!(significant(605574688.8582368, 4), "6.056e8");
    assert_eq!(significant(1.1551253120380098, 4), "1.155");
    assert_eq!(significant(0.00007377574881753464, 4), "7.378e-5");
    assert_eq!(significant(2500.0, 4), "2500");
    assert_eq!(significant(0.0004, 4), "4.000e-4");
    assert_eq!(
        quantity_and_unit("lambda_rms_m"),
        ("lambda rms".into(), "m")
    );
    assert_eq!(
        quantity_and_unit("mesh_damping_n_s_per_m"),
        ("mesh damping".into(), "N·s/m")
    );
    assert_eq!(
        quantity_and_unit("lyapunov_per_mesh_period"),
        ("lyapunov".into(), "1/period")
    );
    assert_eq!(
        quantity_and_unit("dynamic_factor"),
        ("dynamic factor".into(), "–")
    );
    let rows = quantity_rows(&serde_json::json!({"k_mean_n_per_m": 6.0557e8, "motion": "P1"}));
    assert_eq!(rows[0], vec!["k mean", "6.056e8", "N/m"]);
    assert_eq!(rows[1], vec!["motion", "P1", "–"]);
}
