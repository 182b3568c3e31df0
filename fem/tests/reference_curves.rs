//! Published reference curves and their comparison ([`fem::reference::validate`]): parsing
//! (fuzzed, BOM and CRLF, malformed files), phase abscissae and the fitted error.

use table::PeriodicLinear;

use approx::assert_relative_eq;
use fem::reference::validate::*;

/// A two-level curve with rounded steps (0.01 wide): double contact (4e8) for φ in [0, 0.6),
/// single (2.6e8) after, plus a small ripple so that the levels are not flat.
fn two_level(phi: f64) -> f64 {
    let p = phi.rem_euclid(1.0);
    let smooth = |x: f64| 0.5 * (1.0 + (x / 0.01).tanh());
    let double = smooth(p) - smooth(p - 0.6) + smooth(p - 1.0);
    2.6e8 + 1.4e8 * double + 0.1e8 * (2.0 * std::f64::consts::PI * p).sin()
}

fn curve(n: usize, f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
    let p: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let k = p.iter().map(|&x| f(x)).collect();
    (p, k)
}

fn csv(p: &[f64], k: &[f64]) -> String {
    let mut s = String::from("# source: synthetic test curve\nmesh_phase,k_mesh_n_per_m\n");
    for (a, b) in p.iter().zip(k) {
        s.push_str(&format!("{a},{b}\n"));
    }
    s
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    /// A valid reference file: the base of the mutations below.
    fn valid() -> String {
        let (p, k) = curve(24, two_level);
        csv(&p, &k)
    }

    proptest! {
        // 2000 + 2000 cases, about a second in release mode.
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Arbitrary bytes: an error or a curve, never a panic; a curve that is read is
        /// one that `compare` accepts (phases in [0, 1), increasing; k finite and > 0).
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let text = String::from_utf8_lossy(&bytes);
            if let Ok(r) = ReferenceCurve::from_csv_str(&text, "fuzz.csv", 25) {
                prop_assert!(r.mesh_phase.windows(2).all(|w| w[0] < w[1]));
                prop_assert!(r.mesh_phase.iter().all(|p| (0.0..1.0).contains(p)));
                prop_assert!(r.k_mesh_n_per_m.iter().all(|k| k.is_finite() && *k > 0.0));
            }
        }

        /// A valid file with one byte replaced, inserted or deleted: an error naming the
        /// file, or a curve with the invariants above.
        #[test]
        fn mutated_valid_files_never_panic(at in 0usize..2000, byte in any::<u8>(), op in 0u8..3) {
            let mut bytes = valid().into_bytes();
            let i = at % bytes.len();
            match op {
                0 => bytes[i] = byte,
                1 => bytes.insert(i, byte),
                _ => {
                    bytes.remove(i);
                }
            }
            let text = String::from_utf8_lossy(&bytes);
            match ReferenceCurve::from_csv_str(&text, "mutated.csv", 25) {
                Ok(r) => {
                    prop_assert!(r.mesh_phase.windows(2).all(|w| w[0] < w[1]));
                    prop_assert!(r.mesh_phase.iter().all(|p| (0.0..1.0).contains(p)));
                    prop_assert!(r.k_mesh_n_per_m.iter().all(|k| k.is_finite() && *k > 0.0));
                }
                Err(e) => prop_assert!(e.to_string().contains("mutated.csv"), "{}", e),
            }
        }
    }
}

#[test]
fn a_bom_and_crlf_line_ends_read_as_the_plain_file() {
    let (p, k) = curve(50, two_level);
    let plain = csv(&p, &k);
    let windows = format!("\u{feff}{}", plain.replace('\n', "\r\n"));
    let a = ReferenceCurve::from_csv_str(&plain, "a.csv", 25).expect("plain");
    let b = ReferenceCurve::from_csv_str(&windows, "b.csv", 25).expect("BOM + CRLF");
    assert_eq!(a.source, b.source);
    assert_eq!(a.mesh_phase, b.mesh_phase);
    assert_eq!(a.k_mesh_n_per_m, b.k_mesh_n_per_m);
}

#[test]
fn a_row_at_phase_one_must_repeat_the_first() {
    let (mut p, mut k) = curve(50, two_level);
    p.push(1.0);
    k.push(k[0]);
    let r = ReferenceCurve::from_csv_str(&csv(&p, &k), "r.csv", 25).expect("a true repeat");
    assert_eq!(r.mesh_phase.len(), 50, "the repeat is dropped");
    *k.last_mut().expect("row") = 1.5 * k[0];
    let e = ReferenceCurve::from_csv_str(&csv(&p, &k), "r.csv", 25).expect_err("no repeat");
    // 1 metadata line + header + 50 rows: the repeat is line 53.
    assert!(
        matches!(e, table::TableError::RepeatMismatch { line: 53, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("r.csv: line 53"), "{e}");
}

#[test]
fn a_curve_against_itself_has_zero_error() {
    let (p, k) = curve(200, two_level);
    let r = ReferenceCurve::from_csv_str(&csv(&p, &k), "self.csv", 25).expect("reads");
    let c = compare(&p, &k, &r, 0.0).expect("compares");
    // Identical interpolants: exact zero up to round-off in the Brent refinement.
    assert!(
        c.rms_difference_n_per_m <= 1e-6 * 3e8,
        "rms {}",
        c.rms_difference_n_per_m
    );
    assert!(
        c.phase_shift.min(1.0 - c.phase_shift) < 1e-6,
        "shift {}",
        c.phase_shift
    );
    for m in &c.metrics {
        assert!(
            m.relative_error.abs() < 1e-9,
            "{} {}",
            m.name,
            m.relative_error
        );
    }
    assert_relative_eq!(c.scale, 1.0, max_relative = 1e-12);
    // Double-contact share of the two-level curve is 0.6 (resolution 1/2048 plus the
    // rounding of the steps, 0.01 wide, symmetric about the threshold).
    assert!((c.reference.double_contact_share - 0.6).abs() < 2e-3);
}

#[test]
fn a_shifted_and_scaled_copy_is_found() {
    let shift = 0.2371;
    let scale = 1.15;
    let (p, k) = curve(300, two_level);
    let (pc, kc) = curve(300, |x| scale * two_level(x - shift));
    let r = ReferenceCurve::from_csv_str(&csv(&p, &k), "ref.csv", 25).expect("reads");
    let c = compare(&pc, &kc, &r, 1.0).expect("compares");
    // The shift is recovered to far below one sample of the 300-point curve (3.3e-3).
    assert!(
        (c.phase_shift - shift).abs() < 2e-4,
        "shift {}",
        c.phase_shift
    );
    assert_relative_eq!(c.scale, scale, max_relative = 1e-3);
    let mean = c
        .metrics
        .iter()
        .find(|m| m.name == "mean_n_per_m")
        .expect("mean");
    assert_relative_eq!(mean.relative_error, scale - 1.0, max_relative = 1e-3);
    assert!(!c.pass, "15 % off fails a 1 % tolerance");
    let share = c
        .metrics
        .iter()
        .find(|m| m.name == "double_contact_share")
        .expect("share");
    assert!(
        share.relative_error.abs() < 5e-3,
        "the scale does not change the share"
    );
}

#[test]
fn angle_and_time_abscissae_convert_to_phase() {
    let teeth = 25;
    let (p, k) = curve(100, two_level);
    let mut by_angle = String::from("# source: synthetic\npinion_angle_rad,k_mesh_n_per_m\n");
    let mut by_time =
        String::from("# source: synthetic\n# pinion_speed_rpm: 3000\ntime_s,k_mesh_n_per_m\n");
    let fm = 25.0 * 3000.0 / 60.0;
    for (a, b) in p.iter().zip(&k) {
        by_angle.push_str(&format!(
            "{},{b}\n",
            (a + 3.0) * 2.0 * std::f64::consts::PI / 25.0
        ));
        by_time.push_str(&format!("{},{b}\n", a / fm));
    }
    let ra = ReferenceCurve::from_csv_str(&by_angle, "a.csv", teeth).expect("angle");
    let rt = ReferenceCurve::from_csv_str(&by_time, "t.csv", teeth).expect("time");
    for r in [ra, rt] {
        // Compare the interpolants (the first phase may wrap to 0.999… by round-off).
        for (x, y) in p.iter().zip(&k) {
            let v = PeriodicLinear::new(&r.mesh_phase, &r.k_mesh_n_per_m).value(*x);
            assert_relative_eq!(v, *y, max_relative = 1e-6);
        }
    }
}

#[test]
fn malformed_references_name_file_and_row() {
    let e = ReferenceCurve::from_csv_str(
        "mesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,2e8\n",
        "nosrc.csv",
        25,
    )
    .expect_err("no source");
    assert!(matches!(e, table::TableError::MissingSource { .. }));
    assert!(e.to_string().contains("nosrc.csv"));

    let e = ReferenceCurve::from_csv_str("# source: x\nphase,stiffness\n0,1e8\n", "cols.csv", 25)
        .expect_err("bad columns");
    assert!(
        matches!(e, table::TableError::ReferenceMissingColumn { line: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("cols.csv") && e.to_string().contains("k_mesh_n_per_m"));

    let e = ReferenceCurve::from_csv_str(
        "# source: x\nmesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,2e8\n0.4,2e8\n",
        "mono.csv",
        25,
    )
    .expect_err("non-monotonic");
    match &e {
        table::TableError::NonMonotonic { line, row, .. } => assert_eq!((*line, *row), (5, 3)),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("mono.csv") && e.to_string().contains("line 5"));

    let e = ReferenceCurve::from_csv_str(
        "# source: x\nmesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,abc\n",
        "val.csv",
        25,
    )
    .expect_err("bad value");
    assert!(
        matches!(
            e,
            table::TableError::BadValue {
                line: 4,
                row: 2,
                ..
            }
        ),
        "{e}"
    );

    let e = ReferenceCurve::from_csv_str(
        "# source: x\ntime_s,k_mesh_n_per_m\n0,1e8\n0.001,2e8\n",
        "t.csv",
        25,
    )
    .expect_err("no speed");
    assert!(matches!(e, table::TableError::MissingSpeed { .. }));

    let e = ReferenceCurve::from_csv_str(
        "# source: x\nmesh_phase,k_mesh_n_per_m\n0,1e8\n1.5,2e8\n",
        "span.csv",
        25,
    )
    .expect_err("span");
    assert!(matches!(e, table::TableError::SpansMoreThanOneCycle { .. }));

    let e = ReferenceCurve::from_csv_str(
        "# source: x\nmesh_phase,k_mesh_n_per_m\n0,1e8\n0.5,-2e8\n",
        "neg.csv",
        25,
    )
    .expect_err("negative");
    assert!(matches!(
        e,
        table::TableError::ReferenceNonPositive { row: 2, .. }
    ));
}
