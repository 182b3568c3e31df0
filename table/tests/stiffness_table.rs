//! The stiffness table's reader and writer: metadata and columns read and round-trip, the
//! periodic interpolant and its mean against values by hand, every bad file named with its row,
//! the in-memory constructor's checks and the atomic write.

use approx::assert_relative_eq;
use table::{PeriodicLinear, StiffnessTable, TableMeta, SCHEMA_VERSION};

const GOOD: &str = "# source: test\n# units: N/m\nmesh_phase,k_mesh_n_per_m,static_te_m,pressure_pa\n0,1e8,0,5\n0.25,3e8,1e-6,6\n0.5,2e8,0,7\n";

#[test]
fn reads_metadata_columns_and_round_trips() {
    let t = StiffnessTable::from_csv_str(GOOD, "good.csv").expect("valid table");
    assert_eq!(t.meta.source.as_deref(), Some("test"));
    assert_eq!(t.meta.schema_version, 1, "no schema_version line: schema 1");
    assert_eq!(t.mesh_phase, vec![0.0, 0.25, 0.5]);
    assert_eq!(t.static_te_m.as_deref(), Some(&[0.0, 1e-6, 0.0][..]));
    assert_eq!(t.extra_columns[0].0, "pressure_pa");
    let again = StiffnessTable::from_csv_str(&t.to_csv_string(), "again").expect("valid");
    // The writer writes the current schema; everything else comes back as it was read.
    assert_eq!(again.meta.schema_version, SCHEMA_VERSION);
    let mut t = t;
    t.meta.schema_version = SCHEMA_VERSION;
    assert_eq!(t, again);
}

#[test]
fn interpolant_wraps_and_mean_is_exact() {
    let t = StiffnessTable::from_csv_str(GOOD, "good.csv").expect("valid table");
    // Nodes (0,1e8) (0.25,3e8) (0.5,2e8) and the wrap (1,1e8): exact values by hand.
    assert_relative_eq!(t.k_mesh_at(0.125), 2e8, max_relative = 1e-15);
    assert_relative_eq!(t.k_mesh_at(0.75), 1.5e8, max_relative = 1e-15);
    assert_relative_eq!(t.k_mesh_at(1.75), 1.5e8, max_relative = 1e-15);
    assert_relative_eq!(t.k_mesh_at(-0.25), 1.5e8, max_relative = 1e-15);
    // Mean: 0.25·(1+3)/2 + 0.25·(3+2)/2 + 0.5·(2+1)/2 = 0.5 + 0.625 + 0.75 = 1.875 (×1e8).
    assert_relative_eq!(t.mean_k_mesh_n_per_m(), 1.875e8, max_relative = 1e-15);
}

#[test]
fn nonuniform_interpolant_matches_binary_search() {
    let phases: Vec<f64> = (0..37).map(|i| ((i as f64) / 37.0).powf(1.7)).collect();
    let values: Vec<f64> = (0..37).map(|i| 1.0 + (i as f64 * 0.7).sin()).collect();
    let p = PeriodicLinear::new(&phases, &values);
    for j in 0..5000 {
        let x = -2.0 + j as f64 * 0.00097;
        let u = x - x.floor();
        let (seg, du, slope) = match phases.iter().rposition(|&p0| p0 <= u) {
            Some(i) if i + 1 < phases.len() => (
                i,
                u - phases[i],
                (values[i + 1] - values[i]) / (phases[i + 1] - phases[i]),
            ),
            Some(i) => (
                i,
                u - phases[i],
                (values[0] - values[i]) / (1.0 + phases[0] - phases[i]),
            ),
            None => unreachable!("phase 0 is a node"),
        };
        // Same formula evaluated two ways: equal to rounding (1e-12 relative).
        assert_relative_eq!(p.value(x), values[seg] + slope * du, max_relative = 1e-12);
    }
}

/// The segment search multiplies by 1/P and takes ⌊·⌋ by integer conversion: against
/// `rem_euclid` and a linear search at phases far from 0 (many periods of a long run, negative
/// ones, past 2⁵² where the conversion gives way to floor) and at nodes ± one ulp, on a
/// three-cycle interpolant.
#[test]
fn segment_search_wraps_far_phases_like_rem_euclid() {
    let period = 3.0;
    let phases: Vec<f64> = (0..23)
        .map(|i| period * ((i as f64) / 23.0).powf(1.3))
        .collect();
    let values: Vec<f64> = (0..23).map(|i| 2.0 + (i as f64 * 1.1).cos()).collect();
    let p = PeriodicLinear::with_period(&phases, &values, period);
    let mut xs = vec![
        -1e6 - 0.3,
        -7.77,
        -1e-300,
        0.0,
        1e5 + 0.4,
        12345.678,
        1e16 + 2.0,
    ];
    for &node in &phases {
        for k in [-4.0, 0.0, 1.0, 1000.0] {
            let x: f64 = node + k * period;
            xs.extend([x, x.next_up(), x.next_down()]);
        }
    }
    for &x in &xs {
        // rem_euclid of a hair below 0 rounds to P itself: the same phase as 0.
        let u = match x.rem_euclid(period) {
            u if u >= period => 0.0,
            u => u,
        };
        let i = phases
            .iter()
            .rposition(|&q| q <= u)
            .unwrap_or(phases.len() - 1);
        let s = p.segment(x);
        let wrapped = s.wrapped_phase;
        assert!(
            (0.0..period).contains(&wrapped),
            "phase {x}: wrapped to {wrapped}"
        );
        // rem_euclid is exact; the search's wrap rounds r − P·⌊r/P⌋ (a few ulps of x).
        let tol = 4.0 * f64::EPSILON * x.abs().max(1.0);
        let dist = (wrapped - u).abs().min(period - (wrapped - u).abs());
        assert!(dist <= tol, "phase {x}: wrapped {wrapped}, rem_euclid {u}");
        if dist == 0.0 {
            assert_eq!(s.index, i, "phase {x}");
        }
        assert_eq!(p.value_in(&s), p.value(x), "phase {x}");
    }
}

/// A NaN phase gives a NaN value, not a finite one read at the first node.
#[test]
fn a_nan_phase_reads_nan() {
    let p = PeriodicLinear::new(&[0.0, 0.5], &[1.0, 2.0]);
    assert!(p.value(f64::NAN).is_nan());
    assert!(p.value_and_slope(f64::NAN).0.is_nan());
    assert!(p.value_in(&p.segment(f64::NAN)).is_nan());
}

/// A segment found on one interpolant serves another with the same nodes bit for bit, and
/// is not trusted by one with other nodes or another period.
#[test]
fn a_shared_segment_serves_only_interpolants_with_its_nodes() {
    let phases = [0.0, 0.2, 0.45, 0.8];
    let k = PeriodicLinear::new(&phases, &[1.0, 3.0, 2.0, 5.0]);
    let te = PeriodicLinear::new(&phases, &[0.0, -1e-6, 2e-6, 1e-6]);
    let other = PeriodicLinear::new(&[0.0, 0.5], &[1e-6, -1e-6]);
    let longer = PeriodicLinear::with_period(&[0.0, 0.2, 0.45, 0.8], &[0.0, 1.0, 2.0, 3.0], 2.0);
    for j in 0..2000 {
        let x = -3.0 + j as f64 * 0.003_7;
        let s = k.segment(x);
        assert_eq!(te.value_and_slope_near(&s, x), te.value_and_slope(x));
        assert_eq!(other.value_and_slope_near(&s, x), other.value_and_slope(x));
        assert_eq!(
            longer.value_and_slope_near(&s, x),
            longer.value_and_slope(x)
        );
    }
}

/// What serde writes of an interpolant reads back into one that evaluates the same (the two
/// reciprocals are derived again, not read).
#[test]
fn an_interpolant_survives_serde() {
    let p = PeriodicLinear::with_period(&[0.0, 0.7, 1.9], &[4.0, 1.0, 2.5], 2.5);
    let text = serde_json::to_string(&p).expect("serializes");
    assert!(!text.contains("inv_period"), "{text}");
    let back: PeriodicLinear = serde_json::from_str(&text).expect("reads back");
    assert_eq!(back, p);
    for j in 0..100 {
        let x = -4.0 + j as f64 * 0.11;
        assert_eq!(back.value_and_slope(x), p.value_and_slope(x));
    }
}

fn err(text: &str) -> String {
    match StiffnessTable::from_csv_str(text, "bad.csv") {
        Ok(_) => panic!("expected an error for {text:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_bad_table_names_file_and_row() {
    let e = err("# only: metadata\n");
    assert!(e.contains("bad.csv") && e.contains("empty"), "{e}");
    let e = err("");
    assert!(e.contains("bad.csv") && e.contains("empty"), "{e}");
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n");
    assert!(e.contains("bad.csv") && e.contains("1 data row"), "{e}");
    let e = err("mesh_phase,stiffness\n0,1e8\n0.5,1e8\n");
    assert!(
        e.contains("bad.csv") && e.contains("`k_mesh_n_per_m`"),
        "{e}"
    );
    let e = err("k_mesh_n_per_m\n1e8\n1e8\n");
    assert!(e.contains("`mesh_phase`"), "{e}");
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n1.0,1e8\n");
    assert!(
        e.contains("line 3 (data row 2)") && e.contains("outside [0, 1)"),
        "{e}"
    );
    let e = err("mesh_phase,k_mesh_n_per_m\n-0.1,1e8\n0.5,1e8\n");
    assert!(
        e.contains("line 2 (data row 1)") && e.contains("outside"),
        "{e}"
    );
    let e = err("# c\nmesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,1e8\n0.5,1e8\n");
    assert!(
        e.contains("line 5 (data row 3)") && e.contains("increase"),
        "{e}"
    );
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,0\n");
    assert!(
        e.contains("line 3 (data row 2)") && e.contains("> 0"),
        "{e}"
    );
    let e = err("mesh_phase,k_mesh_n_per_m\n0,-1e8\n0.5,1e8\n");
    assert!(
        e.contains("line 2 (data row 1)") && e.contains("> 0"),
        "{e}"
    );
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,inf\n");
    assert!(e.contains("line 3") && e.contains("not finite"), "{e}");
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,NaN\n");
    assert!(e.contains("line 3") && e.contains("not finite"), "{e}");
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,abc\n");
    assert!(
        e.contains("line 3") && e.contains("`abc` is not a number"),
        "{e}"
    );
    let e = err("mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5\n");
    assert!(e.contains("line 3") && e.contains("1 field"), "{e}");
}

#[test]
fn in_memory_constructor_validates() {
    let e = StiffnessTable::new(
        TableMeta::default(),
        vec![0.0, 0.5],
        vec![1e8],
        None,
        vec![],
    )
    .expect_err("length mismatch");
    assert!(e.to_string().contains("k_mesh_n_per_m"), "{e}");
    let e = StiffnessTable::new(
        TableMeta::default(),
        vec![0.0, 0.5],
        vec![1e8, -1.0],
        None,
        vec![],
    )
    .expect_err("negative");
    assert!(e.to_string().contains("data row 2"), "{e}");
}

#[test]
fn atomic_write_round_trips() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path().to_path_buf();
    let path = dir.join("k.csv");
    let mut t = StiffnessTable::from_csv_str(GOOD, "good.csv").expect("valid");
    t.meta.schema_version = SCHEMA_VERSION;
    t.write_csv_atomic(&path).expect("write");
    let back = StiffnessTable::from_csv_path(&path).expect("read");
    assert_eq!(t, back);
    let e = StiffnessTable::from_csv_path(dir.join("missing.csv")).expect_err("missing");
    assert!(e.to_string().contains("missing.csv"), "{e}");
}
