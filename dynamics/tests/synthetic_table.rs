//! The synthetic mesh-stiffness table (dynamics::samples): the bundled file is the generator's
//! output, with its mean, zones and ratio.

use approx::assert_relative_eq;
use dynamics::samples::SyntheticMeshStiffness;
use dynamics::TableMethod;

#[test]
fn bundled_table_is_the_generators_output() {
    // The shipped file must be exactly what the generator writes (regenerate with the
    // `write_synthetic_table` example after changing the parameters).
    let shipped = include_str!("../../examples/seed-helicopter-stiffness-synthetic.csv");
    let generated = SyntheticMeshStiffness::bundled_example()
        .table()
        .expect("valid")
        .to_csv_string();
    assert_eq!(shipped, generated);
}

#[test]
fn synthetic_shape_has_its_mean_zones_and_ratio() {
    let s = SyntheticMeshStiffness::bundled_example();
    let t = s.table().expect("valid");
    assert!(t
        .meta
        .source
        .as_ref()
        .is_some_and(|v| v.contains("SYNTHETIC")));
    assert_eq!(t.meta.method, TableMethod::Synthetic);
    // The mean of the interpolant is the requested one (to rounding).
    assert_relative_eq!(t.mean_k_mesh_n_per_m(), 8.1e8, max_relative = 1e-12);
    // Mid double zone (φ = 0.3) over mid single zone (φ = 0.8): the ratio 2.
    assert_relative_eq!(
        t.k_mesh_at(0.3) / t.k_mesh_at(0.8),
        2.0,
        max_relative = 1e-12
    );
    // By hand: mean = k_s [(ε−1)·2 + (2−ε)·1] with symmetric ramps = 1.6 k_s.
    assert_relative_eq!(t.k_mesh_at(0.8), 8.1e8 / 1.6, max_relative = 1e-12);
}
