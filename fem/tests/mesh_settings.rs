//! The `[fem]` mesh settings ([`fem::mesh::settings`]): defaults, unknown keys, refinement and
//! the coarse-teeth count.

use fem::mesh::settings::*;

#[test]
fn reads_fem_section_with_defaults_and_refuses_unknown_keys() {
    let s = MeshSettings::from_toml_str(
        "[pair]\nkind = \"spur\"\n[fem]\nmodel = \"sector\"\npositions = 20\nflank_elements = 12\n",
    )
    .expect("valid");
    assert_eq!(s.model, BodyModel::Sector);
    assert_eq!(s.flank_elements, 12);
    assert_eq!(s.rim_elements, MeshSettings::default().rim_elements);
    assert!(MeshSettings::from_toml_str("[fem]\nbore_radius_ratio = 1.5\n").is_err());
    assert!(MeshSettings::from_toml_str("").is_ok());
    assert!(MeshSettings::from_toml_str("[fem]\nface_width_element = 3\n").is_err());
}

#[test]
fn refinement_keeps_the_contact_patch_grid() {
    // One patch per facet by default; refined ×2 and ×3 the grid stays the unrefined one's
    // (2 and 3 facets per patch), and a patch count that does not divide is refused by name.
    let s = MeshSettings::default();
    assert_eq!(s.contact_patch_group().expect("divides"), [1, 1]);
    let r2 = s.refined(2.0);
    assert_eq!(r2.contact_profile_patches, s.flank_elements);
    assert_eq!(r2.contact_patch_group().expect("divides"), [2, 2]);
    assert_eq!(
        s.refined(3.0).contact_patch_group().expect("divides"),
        [3, 3]
    );
    assert_eq!(r2.refined(1.0).contact_patch_group().expect("kept"), [2, 2]);
    // Coarsened, one patch per facet of the coarser mesh.
    let half = s.refined(0.5);
    assert_eq!(half.contact_profile_patches, 0);
    assert_eq!(half.contact_patch_group().expect("facets"), [1, 1]);
    let e = s
        .refined(1.5)
        .contact_patch_group()
        .expect_err("12 facets in 8 patches");
    assert!(e.to_string().contains("fem.contact_profile_patches"), "{e}");
    assert!(MeshSettings::from_toml_str(
        "[fem]\nflank_elements = 10\ncontact_profile_patches = 4\n"
    )
    .is_err());
    let ok =
        MeshSettings::from_toml_str("[fem]\nflank_elements = 10\ncontact_profile_patches = 5\n")
            .expect("5 divides 10");
    assert_eq!(ok.contact_patch_group().expect("divides"), [2, 1]);
}

#[test]
fn coarse_teeth_is_a_count_per_side_or_all() {
    let all = MeshSettings::from_toml_str("[fem]\nface_coarse_teeth = \"all\"\n").expect("all");
    assert_eq!(all.face_coarse_teeth, CoarseTeeth::All);
    // 160 teeth, 5 fine: 155 coarse, 77 before and 78 after the fine ones.
    assert_eq!(CoarseTeeth::All.sides(160, 5).expect("fits"), (77, 78));
    assert_eq!(
        CoarseTeeth::PerSide(77).sides(160, 5).expect("fits"),
        (77, 77)
    );
    let e = CoarseTeeth::PerSide(78)
        .sides(160, 5)
        .expect_err("161 teeth");
    assert!(e.to_string().contains("fem.face_coarse_teeth"), "{e}");
    let eight = MeshSettings::from_toml_str("[fem]\nface_coarse_teeth = 8\n").expect("8");
    assert_eq!(eight.face_coarse_teeth, CoarseTeeth::PerSide(8));
    for bad in ["\"most\"", "-1", "2.5"] {
        let e = MeshSettings::from_toml_str(&format!("[fem]\nface_coarse_teeth = {bad}\n"))
            .expect_err(bad)
            .to_string();
        assert!(
            e.contains("face_coarse_teeth") && e.contains("all"),
            "{bad}: {e}"
        );
    }
    // Written back as the user types it.
    let v = toml::Value::try_from(MeshSettings {
        face_coarse_teeth: CoarseTeeth::All,
        ..MeshSettings::default()
    })
    .expect("serializes");
    assert_eq!(v["face_coarse_teeth"].as_str(), Some("all"));
    assert_eq!(
        toml::Value::try_from(MeshSettings::default()).expect("serializes")["face_coarse_teeth"]
            .as_integer(),
        Some(8)
    );
}
