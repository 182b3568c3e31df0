//! Unloaded TCA: conjugate action, insensitivity to misalignment (with the contact moving by
//! the amount geometry predicts), line versus point contact, and the gap field.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use approx::assert_relative_eq;
use geometry::{Design, FaceGearDrive, ToothSide};
use nalgebra::Vector3;

fn drive(replacements: &[(&str, &str)]) -> FaceGearDrive {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/seed-helicopter.toml"
    ))
    .unwrap();
    for (a, b) in replacements {
        assert!(text.contains(a), "{a}");
        text = text.replacen(a, b, 1);
    }
    match Design::from_toml_str(&text, "seed.toml").unwrap() {
        Design::FaceGear(d) => d,
        Design::Spur(_) => panic!("a face-gear file"),
    }
}

const ALIGNED: (&str, &str) = ("float_offset_m = 1.0e-4", "float_offset_m = 0.0");

#[test]
fn aligned_point_contact_has_zero_transmission_error_on_both_flanks() {
    let d = drive(&[ALIGNED]);
    for side in [ToothSide::Left, ToothSide::Right] {
        let r = d.tca(side, 24, 2, 21).unwrap();
        // Zero below 1e-10 rad (the bound); measured at rounding, ≈1e-16.
        assert!(
            r.unloaded_te_amplitude_rad < 1e-10,
            "{side:?}: {}",
            r.unloaded_te_amplitude_rad
        );
        assert!(r.unloaded_te_mean_offset_rad.abs() < 1e-12);
        // Aligned, Ns > N1: the contact runs across the profile at u_s = L = m·N2/2 (module doc).
        for c in &r.path {
            assert_relative_eq!(c.face_u_s_m, d.face_pitch_radius_m(), max_relative = 1e-12);
            // Point contact: the Jacobian of the five contact conditions has full rank.
            assert!(
                c.jacobian_conditioning > 1e-6,
                "{}",
                c.jacobian_conditioning
            );
        }
        assert!(
            r.contact_ratio > 1.2 && r.contact_ratio < 2.0,
            "{}",
            r.contact_ratio
        );
    }
}

#[test]
fn ns_equal_n1_gives_line_contact_and_zero_transmission_error() {
    let d = drive(&[ALIGNED, ("[shaper]\nteeth = 28", "[shaper]\nteeth = 25")]);
    let side = ToothSide::Left;
    for phi1 in [-0.1, -0.03, 0.0, 0.05] {
        let mut phi2s = Vec::new();
        // The contact conditions hold at every u_s across the face width: a line.
        for u in [0.192, 0.198, 0.205, 0.212, 0.219] {
            let c = d.solve_contact(side, phi1, None, Some(u)).unwrap();
            assert!(c.residual < 1e-12, "u_s {u}: residual {}", c.residual);
            phi2s.push(c.phi2_rad);
            // Conjugate: Δφ2 = 0 below 1e-10 rad.
            assert!(
                c.transmission_error_rad.abs() < 1e-10,
                "{}",
                c.transmission_error_rad
            );
        }
        let spread = phi2s.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - phi2s.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread < 1e-12, "{spread}");
        // Free solve: the Jacobian is rank deficient (a one-parameter family of solutions).
        let c = d.solve_contact(side, phi1, None, None).unwrap();
        assert!(
            c.jacobian_conditioning < 1e-8,
            "{}",
            c.jacobian_conditioning
        );
    }
}

#[test]
fn ns_above_n1_contacts_at_one_point_only() {
    let d = drive(&[ALIGNED]);
    // Off u_s = L no contact exists: the least-squares residual with u_s held stays finite and
    // grows with the distance from L.
    let mut last = 0.0;
    for du in [0.5e-3, 2e-3, 8e-3] {
        let c = d
            .solve_contact(
                ToothSide::Right,
                0.0,
                None,
                Some(d.face_pitch_radius_m() + du),
            )
            .unwrap();
        assert!(
            c.residual > 1e-6 && c.residual > last,
            "du {du}: {}",
            c.residual
        );
        last = c.residual;
    }
}

#[test]
fn float_and_offset_keep_zero_error_and_move_the_contact_as_geometry_says() {
    let l = 0.0025 * 160.0 / 2.0;
    let d0 = 0.0025 * (28.0 - 25.0) / 2.0;
    let alpha = 25f64.to_radians();
    for float in [5e-5, 1e-4, 2e-4] {
        let d = drive(&[(
            "float_offset_m = 1.0e-4",
            &format!("float_offset_m = {float:e}"),
        )]);
        // Hand geometry: the pinion's and the shaper's base circles keep a common tangent at
        // cos ψ = d0·cos α/(d0 + δ), and the face gear is met where cos ψ = r_bs/(m_s2·u_s):
        // u_s = L·(1 + δ/d0).
        let expect = l * (1.0 + float / d0);
        for side in [ToothSide::Left, ToothSide::Right] {
            // Newton started 2 mm, 0.05 rad and 1 mrad away from the closed form.
            let g = d.parallel_axis_contact(side, 0.0).unwrap();
            let start = [
                g[0] + 2e-3,
                g[1] - 0.05,
                g[2] - 2e-3,
                g[3] + 0.05,
                g[4] + 1e-3,
            ];
            let c = d.solve_contact(side, 0.0, Some(start), None).unwrap();
            assert_relative_eq!(c.face_u_s_m, expect, max_relative = 1e-12);
            let r = d.tca(side, 16, 1, 5).unwrap();
            assert!(
                r.unloaded_te_amplitude_rad < 1e-10,
                "{}",
                r.unloaded_te_amplitude_rad
            );
        }
    }
    for de in [-1e-4, 1e-4] {
        let d = drive(&[
            ALIGNED,
            ("offset_error_m = 0.0", &format!("offset_error_m = {de:e}")),
        ]);
        for (side, s) in [(ToothSide::Right, 1.0), (ToothSide::Left, -1.0)] {
            // Hand geometry: C = (±ΔE, −d0); ΔE·sin ψ + d0·cos ψ = d0·cos α.
            let e = s * de;
            let rho = (e * e + d0 * d0).sqrt();
            let psi = (e / d0).atan() + (d0 * alpha.cos() / rho).acos();
            let expect = l * alpha.cos() / psi.cos();
            let g = d.parallel_axis_contact(side, 0.01).unwrap();
            let start = [
                g[0] - 1e-3,
                g[1] + 0.03,
                g[2] + 1e-3,
                g[3] - 0.03,
                g[4] - 5e-4,
            ];
            let c = d.solve_contact(side, 0.01, Some(start), None).unwrap();
            assert_relative_eq!(c.face_u_s_m, expect, max_relative = 1e-12);
            let r = d.tca(side, 16, 1, 5).unwrap();
            assert!(r.unloaded_te_amplitude_rad < 1e-10);
            // ΔE moves the two flanks' contacts in opposite directions across the face.
            assert!((c.face_u_s_m - l) * e > 0.0);
        }
    }
}

/// Why misalignment leaves the error constant: every face-gear flank point satisfies
/// n_2·(z × r_2) = r_bs/m_s2 (the shaper's involute moves its flank along the normal at the
/// uniform speed ω_s·r_bs, and the equation of meshing carries that to the face gear), so a
/// turn of the face gear offsets its flank uniformly, as a turn of the pinion offsets the
/// pinion's: contact of two parallel-surface families gives φ2 linear in φ1 with ratio
/// r_b1·m_s2/r_bs = N1/N2, whatever rigid misalignment the pinion has.
#[test]
fn face_gear_flank_has_uniform_normal_speed() {
    let d = drive(&[]);
    let c = d.shaper.base_radius_m() / d.ratio_shaper_to_face();
    let surf = d.face_tooth_surface(9, 9).unwrap();
    let mut n_flank = 0;
    for i in 0..surf.points_m.len() {
        if surf.regions[i] != geometry::SurfaceRegion::Flank {
            continue;
        }
        let r = Vector3::from(surf.points_m[i]);
        let n = Vector3::from(surf.normals[i]);
        let s = if surf.sides[i] == ToothSide::Right {
            1.0
        } else {
            -1.0
        };
        assert_relative_eq!(s * n.dot(&Vector3::z().cross(&r)), c, max_relative = 1e-12);
        n_flank += 1;
    }
    assert!(n_flank > 50);
}

#[test]
fn shaft_angle_error_moves_the_contact_but_keeps_the_error_zero() {
    // The issue expected a non-zero error from Δγ; the TCA finds none while the contact is on
    // the flanks (the theorem of the test above), and this test records that, with the shift.
    let base = drive(&[ALIGNED]).tca(ToothSide::Left, 16, 1, 9).unwrap();
    let mut last_shift = 0.0;
    for dg in [2.5e-4, 5e-4, 1e-3] {
        let d = drive(&[
            ALIGNED,
            (
                "shaft_angle_error_rad = 0.0",
                &format!("shaft_angle_error_rad = {dg:e}"),
            ),
        ]);
        let r = d.tca(ToothSide::Left, 16, 1, 9).unwrap();
        assert!(
            r.unloaded_te_amplitude_rad < 1e-10,
            "Δγ {dg}: {}",
            r.unloaded_te_amplitude_rad
        );
        let shift = r.path_summary.radius_mean_m - base.path_summary.radius_mean_m;
        assert!(shift > last_shift + 1e-3, "Δγ {dg}: shift {shift}");
        last_shift = shift;
        // Contact normals stay fixed in S_f: the path of contact is a straight line of action.
        let n0 = Vector3::from(r.path[0].normal_f);
        for c in &r.path {
            assert!((Vector3::from(c.normal_f) - n0).norm() < 1e-9);
            let p = Vector3::from(c.point_f_m) - Vector3::from(r.path[0].point_f_m);
            assert!(p.cross(&n0).norm() < 1e-12);
        }
    }
}

#[test]
fn gap_is_zero_at_contact_positive_around_it_and_on_idle_pairs() {
    let d = drive(&[(
        "shaft_angle_error_rad = 0.0",
        "shaft_angle_error_rad = 5.0e-4",
    )]);
    for side in [ToothSide::Left, ToothSide::Right] {
        let r = d.tca(side, 8, 1, 5).unwrap();
        for c in &r.points {
            let g = d
                .gap_m(
                    side,
                    -c.pair,
                    c.pair,
                    c.phi1_rad,
                    c.phi2_rad,
                    c.pinion_axial_m,
                    c.pinion_roll_rad,
                )
                .unwrap()
                .unwrap();
            // Zero at the contact, to the solver's 1e-15 m.
            assert!(g.abs() < 1e-12, "gap at contact {g}");
            let field = d
                .gap_field(
                    c,
                    c.phi1_rad,
                    c.phi2_rad,
                    &[-3e-3, -1e-3, 1e-3, 3e-3],
                    &[-0.04, 0.0, 0.04],
                )
                .unwrap();
            for s in field.iter().filter_map(|s| s.gap_m) {
                // Point contact: the flanks separate around it (no interpenetration).
                assert!(s > 0.0, "gap {s} near the contact");
            }
            // The other pairs that are on their flanks at this position stand apart.
            for k in -3..=3 {
                if k == c.pair {
                    continue;
                }
                let phi1k = c.phi1_rad + 2.0 * std::f64::consts::PI * f64::from(k) / 25.0;
                let Ok(ck) = d.solve_contact(side, phi1k, None, None) else {
                    continue;
                };
                if !ck.active {
                    continue;
                }
                let g = d
                    .gap_m(
                        side,
                        -k,
                        k,
                        c.phi1_rad,
                        c.phi2_rad,
                        ck.pinion_axial_m,
                        ck.pinion_roll_rad,
                    )
                    .unwrap()
                    .unwrap();
                assert!(g > -1e-12, "idle pair {k} penetrates: {g}");
            }
        }
    }
}

#[test]
fn warm_started_gap_equals_the_cold_one() {
    // gap_root started from a neighbouring query's root must land on the same root as the cold
    // start: both are Newton solutions to 1e-15 m of one equation, so they agree to 1e-13 m.
    // The neighbours are those the FE position loop uses: the next point of a profile scan
    // (Δt = 0.03 rad), a neighbouring strip (Δz = 0.5 mm) and the same point at φ₁ ± 1e-6.
    let d = drive(&[]);
    let side = ToothSide::Right;
    let r = d.tca(side, 6, 1, 4).unwrap();
    let mut warm_used = 0;
    for c in &r.points {
        let at = |phi1: f64, z: f64, t: f64, near| {
            d.gap_root(side, -c.pair, c.pair, phi1, c.phi2_rad, z, t, near)
                .unwrap()
        };
        let (z0, t0) = (c.pinion_axial_m, c.pinion_roll_rad);
        let start = at(c.phi1_rad, z0, t0, None).unwrap();
        for (dphi, dz, dt) in [
            (0.0, 0.0, 0.03),
            (0.0, 0.0, -0.03),
            (0.0, 5e-4, 0.0),
            (0.0, -5e-4, 0.01),
            (1e-6, 0.0, 0.0),
            (-1e-6, 0.0, 0.0),
        ] {
            let (phi1, z, t) = (c.phi1_rad + dphi, z0 + dz, t0 + dt);
            let cold = at(phi1, z, t, None);
            let warm = at(phi1, z, t, Some(start));
            match (cold, warm) {
                (Some(a), Some(b)) => {
                    assert!((a.gap_m - b.gap_m).abs() < 1e-13, "{a:?} vs {b:?}");
                    assert!((a.theta_s_rad - b.theta_s_rad).abs() < 1e-9);
                    warm_used += 1;
                }
                (None, None) => {}
                other => panic!("cold and warm starts disagree on existence: {other:?}"),
            }
            assert_eq!(
                d.gap_m(side, -c.pair, c.pair, phi1, c.phi2_rad, z, t)
                    .unwrap(),
                cold.map(|r| r.gap_m)
            );
        }
    }
    assert!(warm_used >= 12, "only {warm_used} comparisons had a root");
}

#[test]
fn face_top_edge_lies_on_the_pinion_normal_and_closes_at_the_contact_ends() {
    // The edge point E and its foot on the pinion flank satisfy E = P₁ + g·n₁ exactly (the foot
    // comes from the involute's closed-form normal, so 1e-12 m), with the edge on the top land
    // (z₂ = top-land height to 1e-12 m). And at a contact of the TCA path the face gear's top
    // edge stands apart from the pinion flank everywhere (no interpenetration of the unloaded
    // drive): g > −1e-9 m over the whole face width, for every pair and position sampled.
    let d = drive(&[]);
    let side = ToothSide::Right;
    let r = d.tca(side, 8, 1, 3).unwrap();
    let (r_in, r_out) = (d.face_gear.inner_radius_m, d.face_gear.outer_radius_m);
    let mut checked = 0;
    let mut g_min = f64::INFINITY;
    for c in &r.points {
        for k in -2..=2 {
            for i in 0..=10 {
                let radius = r_in + (r_out - r_in) * f64::from(i) / 10.0;
                let Some(e) = d
                    .face_top_edge_gap(side, -k, k, c.phi1_rad, c.phi2_rad, radius)
                    .unwrap()
                else {
                    continue;
                };
                let phi1 = c.phi1_rad + 2.0 * std::f64::consts::PI * f64::from(k) / 25.0;
                let (p1, n1) = d.pinion_point_f(side, phi1, e.pinion_axial_m, e.pinion_roll_rad);
                assert!(
                    (p1 + n1 * e.gap_m - e.edge_point_m).norm() < 1e-12,
                    "E ≠ P₁ + g·n₁ at R {radius}, pair {k}"
                );
                assert!((e.edge_point_m.z - d.top_land_z_m()).abs() < 1e-12);
                assert_relative_eq!(e.edge_point_m.xy().norm(), radius, max_relative = 1e-12);
                let on_flank = e.pinion_roll_rad >= d.pinion.form_roll_rad()
                    && e.pinion_roll_rad <= d.pinion.tip_roll_rad()
                    && e.pinion_axial_m.abs() <= 0.5 * d.pinion.face_width_m;
                if on_flank {
                    g_min = g_min.min(e.gap_m);
                    assert!(
                        e.gap_m > -1e-9,
                        "edge penetrates the pinion by {} m",
                        -e.gap_m
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} edge points");
    assert!(g_min.is_finite(), "no edge point faces the pinion flank");
}

#[test]
fn gap_rate_equals_the_central_difference() {
    // dg/dφ₁ in closed form against (g(φ₁ + ε) − g(φ₁ − ε))/2ε with ε = 1e-6 rad at points
    // around the TCA contacts of both flanks, with and without a float: the difference is
    // O(ε²·g‴) plus Newton's 1e-15 m over 2ε, so 1e-6 relative (rates are ≈ r_b = 3e-2 m/rad).
    for float in ["float_offset_m = 0.0", "float_offset_m = 1.0e-4"] {
        let d = drive(&[("float_offset_m = 1.0e-4", float)]);
        for side in [ToothSide::Left, ToothSide::Right] {
            let r = d.tca(side, 6, 1, 3).unwrap();
            let mut compared = 0;
            for c in &r.points {
                for (dz, dt) in [(0.0, 0.0), (2e-3, 0.02), (-3e-3, -0.03)] {
                    let (z, t) = (c.pinion_axial_m + dz, c.pinion_roll_rad + dt);
                    let at = |phi1: f64| {
                        d.gap_root(side, -c.pair, c.pair, phi1, c.phi2_rad, z, t, None)
                            .unwrap()
                    };
                    let (Some(g0), Some(gp), Some(gm)) =
                        (at(c.phi1_rad), at(c.phi1_rad + 1e-6), at(c.phi1_rad - 1e-6))
                    else {
                        continue;
                    };
                    let fd = (gp.gap_m - gm.gap_m) / 2e-6;
                    assert_relative_eq!(g0.gap_rate_m_per_rad, fd, max_relative = 1e-6);
                    compared += 1;
                }
            }
            assert!(compared >= 6, "{side:?}, {float}: {compared} points");
        }
    }
}

#[test]
fn a_float_that_moves_the_contact_off_the_face_is_a_named_design_limit() {
    // At −0.2 mm the aligned contact moves from L = 0.200 m to L(1 + δ/(r_ps − r_p1)) = 0.1893 m,
    // inside the inner radius 0.190 m: the engagement error must say that, with the key, the
    // radius and the face width, not "no active contact".
    let d = drive(&[("float_offset_m = 1.0e-4", "float_offset_m = -2.0e-4")]);
    let e = d
        .engagement_interval(ToothSide::Right)
        .expect_err("off the face");
    let text = e.to_string();
    assert!(
        matches!(e, geometry::GeometryError::DesignLimit { .. }),
        "{text}"
    );
    assert!(
        text.contains("misalignment.float_offset_m") && text.contains("R = 0.1893"),
        "{text}"
    );
    // At −0.1 mm the contact (0.1947 m) is on the face and the engagement is found.
    let d = drive(&[("float_offset_m = 1.0e-4", "float_offset_m = -1.0e-4")]);
    assert!(d.engagement_interval(ToothSide::Right).is_ok());
}
