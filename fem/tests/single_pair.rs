//! The single-pair measures ([`fem::single_pair`]): where one pair carries, and the CSV's
//! metadata and percentiles.

use table::StiffnessTable;

use fem::single_pair::*;

fn table(text: &str) -> StiffnessTable {
    StiffnessTable::from_csv_str(text, "t.csv").expect("table")
}

#[test]
fn the_pair_count_decides_where_one_pair_carries() {
    // Two pairs carry 4e8–5e8, one pair 2.5e8–2.8e8; the single-pair value is the largest
    // single-pair k, not the mean (2.65e8) nor a two-pair value.
    let t = table(
        "mesh_phase,k_mesh_n_per_m,pairs_in_contact\n0.0,4e8,2\n0.25,5e8,2\n0.5,2.5e8,1\n0.75,2.8e8,1\n",
    );
    assert_eq!(
        single_pair_stiffness(&t),
        Some((2.8e8, SinglePairSource::SinglePairPositions))
    );
    let all_two = table("mesh_phase,k_mesh_n_per_m,pairs_in_contact\n0.0,4e8,2\n0.5,5e8,2\n");
    assert_eq!(single_pair_stiffness(&all_two), None);
}

#[test]
fn metadata_first_percentiles_last() {
    let t = table("# pitch_point_pair_stiffness_n_per_m: 2.7e8\nmesh_phase,k_mesh_n_per_m\n0.0,4e8\n0.5,2e8\n");
    assert_eq!(
        single_pair_stiffness(&t),
        Some((2.7e8, SinglePairSource::PitchPointMetadata))
    );
    let t = table("mesh_phase,k_mesh_n_per_m\n0.0,4e8\n0.2,4.2e8\n0.4,2e8\n0.6,2.1e8\n0.8,2.2e8\n");
    assert_eq!(
        single_pair_stiffness(&t),
        Some((2.2e8, SinglePairSource::PercentileZone))
    );
}
