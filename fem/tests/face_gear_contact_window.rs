//! The contact the loaded teeth make on the seed face-gear drive (`examples/seed-helicopter.toml`,
//! default mesh, FE compliance of both bodies computed once for every test of this file): the
//! candidate window grows with the loaded deflection, the pair entering early bears before its
//! theoretical start at the rated torque and not at a tenth of a per cent of it, the load shares
//! account for every pair, and no tooth left out of the contact problem could have touched
//! (checked by turning the pinion rigidly to its loaded angle and measuring the gaps with the
//! geometry, independently of the solver's own check). Eight positions keep it to seconds in
//! release mode.

use fem::contact::FaceFlankCompliance;
use fem::contact::FlankCompliance;
use fem::cycle::face_gear::{face_gear_mesh_cycle, FacePositionResult};
use fem::cycle::table::face_cycle_table;
use fem::cycle::CycleSettings;
use fem::fe_bodies::{face_gear_fe_compliance, FACE_GEAR_LOADED_SIDE};
use fem::mesh::settings::MeshSettings;
use geometry::{Design, FaceGearDrive};
use std::sync::OnceLock;

fn drive(float_m: f64) -> FaceGearDrive {
    let text = include_str!("../../examples/seed-helicopter.toml");
    match Design::from_toml_str(text, "seed-helicopter.toml") {
        Ok(Design::FaceGear(mut d)) => {
            d.misalignment.float_offset_m = float_m;
            d
        }
        other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
    }
}

/// The FE flank compliances of the pinion and the face-gear sector (default mesh), once.
fn bodies() -> &'static (FlankCompliance, FaceFlankCompliance) {
    static BODIES: OnceLock<(FlankCompliance, FaceFlankCompliance)> = OnceLock::new();
    BODIES.get_or_init(|| {
        // The contact window is the subject, on the held-base sector its figures were measured
        // on (the whole face gear's factorization would add minutes to the suite).
        let mesh = MeshSettings {
            face_gear_model: fem::mesh::settings::BodyModel::Sector,
            ..MeshSettings::default()
        };
        match face_gear_fe_compliance(&drive(0.0), &mesh, 1) {
            Ok((p, f, _)) => (p, f),
            Err(e) => panic!("{e}"),
        }
    })
}

fn cycle(
    float_m: f64,
    torque_n_m: f64,
    positions: usize,
    window_m: f64,
) -> Vec<FacePositionResult> {
    let (pc, fc) = bodies();
    let settings = CycleSettings {
        positions,
        pinion_torque_n_m: torque_n_m,
        initial_window_m: window_m,
        ..CycleSettings::face_gear_defaults()
    };
    match face_gear_mesh_cycle(&drive(float_m), pc, fc, &settings, &|| {}) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

fn share(r: &FacePositionResult, pair: i32) -> f64 {
    let total: f64 = r.base.tooth_force_n.iter().map(|t| t.1).sum();
    r.base
        .tooth_force_n
        .iter()
        .find(|t| t.0 == pair)
        .map_or(0.0, |t| t.1 / total)
}

/// At 400 N·m the next pair (k = −1, whose theoretical start is at phase 1) bears at the pinion
/// tip over the second half of the cycle; at 10 N·m, where the loaded approach is about 13 times
/// smaller, only in the last eighth. The shares of the table's
/// columns sum to one at every position, and the normal forces balance the torque through the
/// base radius (a = r_b1 for every flank and edge point of an involute pinion, so Σ F·r_b1 = T_p
/// up to the tilt of the face-gear normal off the pinion's, measured below 1e-3).
#[test]
fn the_entering_pair_bears_early_under_load_and_not_at_light_load() {
    let d = drive(0.0);
    let rb1 = d.pinion.base_radius_m();
    let heavy = cycle(0.0, 400.0, 8, 60e-6);
    let light = cycle(0.0, 10.0, 8, 60e-6);
    for (torque, res) in [(400.0, &heavy), (10.0, &light)] {
        let table = match face_cycle_table(res, table::TableMeta::default()) {
            Ok(t) => t,
            Err(e) => panic!("{e}"),
        };
        let cols: Vec<&Vec<f64>> = table
            .extra_columns
            .iter()
            .filter(|c| c.0.starts_with("load_share_pinion_tooth_"))
            .map(|c| &c.1)
            .collect();
        for (i, r) in res.iter().enumerate() {
            let b = &r.base;
            let sum: f64 = cols.iter().map(|c| c[i]).sum();
            let force: f64 = b.tooth_force_n.iter().map(|t| t.1).sum();
            let w = &b.window;
            eprintln!(
                "T {torque} phase {:.3}: k {:.4e} pairs {:?} considered {:?} shares {:?} approach {:.2} µm min excluded {:.2} µm window {:.1} µm solves {} ΣF·rb/T {:.6}",
                b.mesh_phase,
                b.k_mesh_n_per_m,
                b.pairs_in_contact,
                b.pairs_considered,
                b.tooth_force_n
                    .iter()
                    .map(|t| (t.0, (t.1 / force * 1e4).round() / 1e4))
                    .collect::<Vec<_>>(),
                w.loaded_approach_m * 1e6,
                w.min_excluded_clearance_m * 1e6,
                w.window_m * 1e6,
                w.solves,
                force * rb1 / torque
            );
            // The shares are fractions of one total: their sum is one to rounding.
            approx::assert_relative_eq!(sum, 1.0, max_relative = 1e-12);
            approx::assert_relative_eq!(force * rb1, torque, max_relative = 1e-3);
            assert!(b.residuals.max() < 1e-8, "{:?}", b.residuals);
            // The solver's own check: nothing left out could touch.
            assert!(
                w.min_excluded_clearance_m > w.loaded_approach_m,
                "phase {}: {w:?}",
                b.mesh_phase
            );
        }
    }
    // Phase 0.75: pair −1 is a quarter of a pitch before its start. At 400 N·m (approach
    // 23.5 µm) it bears at the pinion tip; at 10 N·m (approach 2.2 µm) it does not, and the
    // pair in contact carries the whole load.
    let (h, l) = (&heavy[6], &light[6]);
    assert!(
        share(h, -1) > 0.1,
        "400 N·m, phase {}: the entering pair carries {}",
        h.base.mesh_phase,
        share(h, -1)
    );
    assert!(h.base.pairs_in_contact >= 2);
    assert_eq!(
        share(l, -1),
        0.0,
        "10 N·m, phase {}: the entering pair carries load",
        l.base.mesh_phase
    );
    assert_eq!(l.base.pairs_in_contact, 1);
    // The extension scales with the deflection: the entering pair first bears at phase 0.5 at
    // 400 N·m and only at 0.875 (an eighth of a pitch before its start) at 10 N·m, and there it
    // carries less than at 400 N·m.
    let first = |r: &[FacePositionResult]| r.iter().position(|p| share(p, -1) > 0.0);
    assert_eq!(first(&heavy), Some(4));
    assert_eq!(first(&light), Some(7));
    assert!(share(&light[7], -1) < share(&heavy[7], -1));
    // The extension scales with the deflection: the loaded approach at 10 N·m is a small
    // fraction of that at 400 N·m (Hertz makes it more than 10/400 = 2.5 %, the bending less).
    let approach = |r: &[FacePositionResult]| {
        r.iter()
            .map(|p| p.base.window.loaded_approach_m)
            .sum::<f64>()
            / r.len() as f64
    };
    let ratio = approach(&light) / approach(&heavy);
    eprintln!("approach ratio 10/400 N·m: {ratio:.4}");
    assert!(ratio > 0.025 && ratio < 0.1, "approach ratio {ratio}");
}

/// The solver's candidate set is complete, checked from outside: with the pinion turned rigidly
/// to its loaded angle θ (σ the sense that closes the loaded flank), every flank point and every
/// face-gear top-edge point of the two pairs beyond each end of the pairs considered is still
/// apart (gap > 0), on a grid of 2 mm across the face and 25 rolls over the active profile; and
/// a first window five times wider gives the same solution (extra candidates carry nothing), at
/// both floats.
#[test]
fn nothing_left_out_could_touch() {
    for float in [0.0, 1e-4] {
        let d = drive(float);
        let side = FACE_GEAR_LOADED_SIDE;
        let res = cycle(float, 400.0, 8, 60e-6);
        let wide = cycle(float, 400.0, 8, 300e-6);
        let (tf, ta) = (d.pinion.form_roll_rad(), d.pinion.tip_roll_rad());
        let b = d.pinion.face_width_m;
        let rb1 = d.pinion.base_radius_m();
        for (r, rw) in res.iter().zip(&wide) {
            let p = &r.base;
            // The same solution from a wider first window: the same k_m and shares.
            approx::assert_relative_eq!(
                p.k_mesh_n_per_m,
                rw.base.k_mesh_n_per_m,
                max_relative = 1e-9
            );
            for &(k, f) in &p.tooth_force_n {
                let fw = rw
                    .base
                    .tooth_force_n
                    .iter()
                    .find(|t| t.0 == k)
                    .map_or(0.0, |t| t.1);
                assert!(
                    (f - fw).abs() < 1e-6 * (f + fw + 1.0),
                    "pair {k}: {f} vs {fw}"
                );
            }
            let theta = p.loaded_te_m / rb1;
            let phi1 = p.pinion_angle_rad;
            let phi2 = r.face_gear_angle_rad;
            let min_gap = |k: i32, ph1: f64| -> f64 {
                let mut g = f64::INFINITY;
                for iz in 0..=(b / 2e-3) as usize {
                    let z = -0.5 * b + 2e-3 * iz as f64;
                    for it in 0..=24 {
                        let t = tf + (ta - tf) * it as f64 / 24.0;
                        if let Ok(Some(root)) = d.gap_root(side, -k, k, ph1, phi2, z, t, None) {
                            g = g.min(root.gap_m);
                        }
                    }
                }
                let (r_in, r_out) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
                for ir in 0..=16 {
                    let radius = r_in + (r_out - r_in) * ir as f64 / 16.0;
                    if let Ok(Some(e)) = d.face_top_edge_gap(side, -k, k, ph1, phi2, radius) {
                        let on_flank = e.pinion_roll_rad >= tf
                            && e.pinion_roll_rad <= ta
                            && e.pinion_axial_m.abs() <= 0.5 * b;
                        if on_flank {
                            g = g.min(e.gap_m);
                        }
                    }
                }
                g
            };
            // σ: the sense in which the loaded pair 0 closes.
            let sigma = if min_gap(0, phi1 + theta) < min_gap(0, phi1 - theta) {
                1.0
            } else {
                -1.0
            };
            let [lo, hi] = p.pairs_considered;
            for k in [lo - 2, lo - 1, hi + 1, hi + 2] {
                let g = min_gap(k, phi1 + sigma * theta);
                eprintln!(
                    "float {float:e} phase {:.3}: pair {k} outside {lo}..={hi}, rigid gap at the loaded angle {:.2} µm",
                    p.mesh_phase,
                    g * 1e6
                );
                assert!(g > 0.0, "pair {k} could touch: gap {g} m");
            }
            // And the pairs inside do close: pair 0 penetrates rigidly at the loaded angle.
            assert!(min_gap(0, phi1 + sigma * theta) < 0.0);
        }
    }
}
