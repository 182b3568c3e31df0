//! Tables written before the typed metadata (schema 1: no `schema_version` line, the method in
//! words, `mesh_face_gear`) still read, into the same typed fields; the fixtures are files
//! facegear 0.1.0 wrote (an FE face-gear table of the seed drive, the analytic face-gear and
//! spur tables). A table read and written again is in the current schema and reads back to
//! the same metadata. Every typed field survives the writer; a bad value, a conflicting
//! repeat, a half-given design, a unit against the contract and a newer schema are errors.

use table::{
    ColumnUnit, DesignSummary, MeshSize, StiffnessTable, TableError, TableMeta, TableMethod,
    SCHEMA_VERSION,
};

const FE: &str = include_str!("fixtures/legacy_fe_face_gear.csv");
const ANALYTIC_FACE: &str = include_str!("fixtures/legacy_analytic_face_gear.csv");
const ANALYTIC_SPUR: &str = include_str!("fixtures/legacy_analytic_spur.csv");
const SYNTHETIC: &str = include_str!("../../examples/seed-helicopter-stiffness-synthetic.csv");

fn read(text: &str) -> StiffnessTable {
    StiffnessTable::from_csv_str(text, "fixture.csv").expect("reads")
}

/// Written again in the current schema, the metadata reads back unchanged.
fn upgrades(t: &StiffnessTable) {
    let back = read(&t.to_csv_string());
    assert_eq!(back.meta.schema_version, SCHEMA_VERSION);
    let mut meta = t.meta.clone();
    meta.schema_version = SCHEMA_VERSION;
    assert_eq!(back.meta, meta);
    assert_eq!(back.k_mesh_n_per_m, t.k_mesh_n_per_m);
    assert_eq!(back.extra_columns, t.extra_columns);
}

#[test]
fn an_fe_face_gear_table_of_version_0_1_reads_into_the_typed_fields() {
    let t = read(FE);
    let m = &t.meta;
    assert_eq!(m.schema_version, 1);
    assert_eq!(m.method, TableMethod::Fe);
    assert!(m
        .method_detail
        .as_deref()
        .is_some_and(|d| d.starts_with("fe: hex8 incompatible-modes")));
    assert_eq!(
        m.design_file.as_deref(),
        Some("examples/seed-helicopter.toml")
    );
    assert_eq!(m.design, None, "schema 1 has no design summary");
    assert_eq!(
        (m.float_offset_m, m.pinion_torque_n_m, m.positions),
        (Some(1e-4), Some(400.0), Some(32))
    );
    assert_eq!(
        m.mesh_pinion,
        Some(MeshSize {
            nodes: 24975,
            elements: 18880,
            free_dofs: 68445
        })
    );
    assert_eq!(
        m.mesh_gear,
        Some(MeshSize {
            nodes: 11682,
            elements: 9200,
            free_dofs: 32373
        })
    );
    assert_eq!(m.flank_patches, Some([320, 400]));
    assert_eq!(m.wall_time_s, Some(72.81));
    assert_eq!(m.cycles, 1);
    assert_eq!(m.unit_of("static_te_m"), Some("m"));
    assert_eq!(m.unit_of("load_share_pinion_tooth_m1"), Some("1"));
    assert_eq!(m.unit_of("tca_contact_radius_m"), Some("m"));
    assert!(m.extras.is_empty(), "every key is typed: {:?}", m.extras);
    assert_eq!(t.mesh_phase.len(), 32);
    upgrades(&t);
}

#[test]
fn analytic_tables_of_version_0_1_read_their_method_and_numbers() {
    let f = read(ANALYTIC_FACE);
    assert_eq!(f.meta.method, TableMethod::Analytic);
    assert_eq!(f.meta.float_offset_m, Some(1e-4));
    assert_eq!(f.meta.slice_width_m, Some(1e-3));
    assert_eq!(f.meta.contact_ratio, Some(1.487781));
    assert!(
        f.meta.units.is_empty(),
        "that version wrote no units line here"
    );
    upgrades(&f);
    let s = read(ANALYTIC_SPUR);
    assert_eq!(s.meta.method, TableMethod::Analytic);
    assert_eq!(s.meta.pitch_point_pair_stiffness_n_per_m, Some(2.509595e8));
    assert!(s
        .meta
        .phase_origin
        .as_deref()
        .is_some_and(|p| p.contains("gear tip")));
    assert_eq!(s.meta.unit_of("max_contact_pressure_pa"), Some("Pa"));
    upgrades(&s);
}

#[test]
fn the_bundled_synthetic_table_is_current_and_stable_under_the_writer() {
    let t = read(SYNTHETIC);
    assert_eq!(t.meta.schema_version, SCHEMA_VERSION);
    assert_eq!(t.meta.method, TableMethod::Synthetic);
    assert_eq!(t.to_csv_string(), SYNTHETIC);
}

/// Every field set (a negative float, comments, extras, several cycles): the writer's text
/// reads back to the same `TableMeta`, field for field.
#[test]
fn every_field_survives_the_writer() {
    let meta = TableMeta {
        source: Some("a test: every field".into()),
        tool_version: Some("0.1.0".into()),
        method_detail: Some("hex8, exact contact".into()),
        design_file: Some("examples/seed-helicopter.toml".into()),
        design: Some(DesignSummary {
            pinion_teeth: 25,
            module_m: 0.0047,
            pinion_pitch_radius_m: 0.05875,
            pinion_base_radius_m: 0.05875 * 25f64.to_radians().cos(),
            pressure_angle_rad: 25f64.to_radians(),
        }),
        float_offset_m: Some(-3e-6),
        pinion_torque_n_m: Some(412.5),
        body_model: Some("pinion whole body, face gear 5-tooth sector".into()),
        sector_teeth: Some(5),
        element: Some("C3D8I".into()),
        mesh_pinion: Some(MeshSize {
            nodes: 10,
            elements: 2,
            free_dofs: 24,
        }),
        mesh_gear: Some(MeshSize {
            nodes: 12,
            elements: 3,
            free_dofs: 30,
        }),
        flank_patches: Some([320, 400]),
        contact_grid: Some("11 profile points".into()),
        positions: Some(4),
        cycles: 2,
        units: vec![
            ColumnUnit::of(table::columns::MESH_PHASE),
            ColumnUnit::noted(table::columns::STATIC_TE, "unloaded TE, along the normal"),
            ColumnUnit {
                column: "root_stress_pinion_pa".into(),
                unit: "Pa".into(),
                note: Some("(max principal, tension positive)".into()),
            },
        ],
        k_mesh_definition: Some("T_p / (r_b1^2 * (theta - theta_0))".into()),
        contact_ratio: Some(1.487781),
        mean_k_mesh_n_per_m: Some(6.813882e8),
        pitch_point_pair_stiffness_n_per_m: Some(2.509595e8),
        load_centre_radius_m: Some(0.2103),
        slice_width_m: Some(1e-3),
        bore_radius_ratio: Some(0.5),
        phase_origin: Some("a pair enters at the tip".into()),
        wall_time_s: Some(72.81),
        extras: vec![
            ("modification_pinion".into(), "Tip { amount: 1e-5 }".into()),
            (String::new(), "a comment line without a colon".into()),
            ("note".into(), "a: value with a colon".into()),
        ],
        ..TableMeta::new(TableMethod::Fe)
    };
    let t = StiffnessTable::new(
        meta.clone(),
        vec![0.0, 0.5, 1.0, 1.5],
        vec![6e8, 7e8, 6.5e8, 7.1e8],
        Some(vec![0.0, 1e-7, 0.0, -1e-7]),
        vec![],
    )
    .expect("valid");
    let back = read(&t.to_csv_string());
    assert_eq!(back.meta, meta);
    assert_eq!(back, t);
    for method in TableMethod::ALL {
        let t = StiffnessTable::new(
            TableMeta::new(method),
            vec![0.0, 0.5],
            vec![1e8, 2e8],
            None,
            vec![],
        )
        .expect("valid");
        assert_eq!(read(&t.to_csv_string()).meta.method, method);
    }
}

fn error(meta_lines: &str) -> TableError {
    let text = format!("{meta_lines}mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,2e8\n");
    match StiffnessTable::from_csv_str(&text, "bad.csv") {
        Ok(t) => panic!("expected an error for {meta_lines:?}, read {:?}", t.meta),
        Err(e) => e,
    }
}

#[test]
fn bad_metadata_is_an_error_naming_the_file_the_key_and_the_value() {
    let e = error("# float_offset_m: 0.1mm\n");
    assert!(matches!(e, TableError::MetaValue { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("bad.csv") && msg.contains("float_offset_m: 0.1mm"),
        "{msg}"
    );
    let e = error("# float_offset_m: 1e-4\n# float_offset_m: 2e-4\n");
    assert!(matches!(e, TableError::MetaConflict { .. }), "{e}");
    // A repeat that agrees with itself is what earlier analytic tables wrote: it reads.
    let text = "# float_offset_m: 1e-4\n# float_offset_m: 1e-4\nmesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,2e8\n";
    assert_eq!(read(text).meta.float_offset_m, Some(1e-4));
    let e = error("# pinion_teeth: 25\n# module_m: 0.0047\n");
    assert!(matches!(e, TableError::DesignIncomplete { .. }), "{e}");
    let e = error("# units: mesh_phase 1, k_mesh_n_per_m N/mm\n");
    assert!(
        matches!(&e, TableError::UnitMismatch { column, .. } if column == "k_mesh_n_per_m"),
        "{e}"
    );
    let e = error(&format!("# schema_version: {}\n", SCHEMA_VERSION + 1));
    assert!(matches!(e, TableError::SchemaTooNew { .. }), "{e}");
    let e = error("# schema_version: 2\n# method: fe: hex8\n");
    assert!(e.to_string().contains("one of fe, analytic"), "{e}");
    let e = error("# mesh_pinion: 10 nodes\n");
    assert!(e.to_string().contains("free dofs"), "{e}");
    let e = error("# cycles: 0\n");
    assert!(matches!(e, TableError::BadCycles { .. }), "{e}");
}
