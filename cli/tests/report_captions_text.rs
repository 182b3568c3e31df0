//! Tests of `cli::report_captions`.

use cli::report_captions::*;

#[test]
fn captions_say_what_which_float_and_which_method() {
    let c = plot_caption("stiffness", "k_mesh_float0.1mm_k_mesh", "FE contact");
    assert!(
        c.contains("float 0.1 mm") && c.contains("FE contact"),
        "{c}"
    );
    let c = plot_caption("stiffness", "k_mesh_float0mm_load_share", "analytic slices");
    assert!(
        c.contains("float 0 mm") && c.contains("analytic slices"),
        "{c}"
    );
    assert!(!plot_caption("dynamics", "spectrum", "FE").contains('_'));
    assert_eq!(file_description("bifurcation.png"), None);
    assert!(file_description("k_mesh_float0.1mm.csv").is_some_and(|d| d.contains("k_m")));
}
