//! Tests of `cli::bifurcation_diagram`.

use cli::bifurcation_diagram::*;
use std::path::Path;

#[test]
fn sparse_sweeps_get_larger_dots() {
    let few = (0..10).flat_map(|i| [f64::from(i); 4]);
    assert_eq!(sparse_dot_px(few), 3);
    assert_eq!(sparse_dot_px((0..300).map(f64::from)), 1);
    assert_eq!(sparse_dot_px((0..100).map(f64::from)), 2);
}

fn table(meta: &str) -> table::StiffnessTable {
    let text = format!("{meta}mesh_phase,k_mesh_n_per_m\n0,8e8\n0.5,9e8\n");
    table::StiffnessTable::from_csv_str(&text, "t.csv").expect("a table")
}

#[test]
fn the_title_names_the_table_its_method_and_its_float() {
    let fe = table("# method: fe: hex8 incompatible modes\n# float_offset_m: 1e-4\n");
    assert_eq!(
        table_subject(Path::new("out/k_mesh_float0.1mm.csv"), &fe),
        "k_mesh_float0.1mm.csv, FE, float 0.1 mm"
    );
    let analytic =
        table("# source: facegear 0.1.0 stiffness --method analytic\n# float_offset_m: 0e0\n");
    assert_eq!(
        table_subject(Path::new("k_mesh_float0mm.csv"), &analytic),
        "k_mesh_float0mm.csv, analytic, float 0 mm"
    );
    let synthetic = table("# method: synthetic\n");
    assert_eq!(
        table_subject(Path::new("examples/synthetic.csv"), &synthetic),
        "synthetic.csv, synthetic"
    );
}
