//! Tooth modifications: the unloaded TE they cause against closed forms (spur pair), the zero TE
//! of nominal flanks, and the modified surfaces and gaps.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use geometry::{Design, FaceGearDrive, SpurPair, ToothSide};
use nalgebra::{Point3, Vector2};
use std::f64::consts::PI;

fn example(name: &str) -> String {
    std::fs::read_to_string(format!("{}/../examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn spur(extra: &str) -> SpurPair {
    let text = example("spur-validation.toml") + extra;
    match Design::from_toml_str(&text, "spur.toml").unwrap() {
        Design::Spur(p) => p,
        Design::FaceGear(_) => panic!("a spur file"),
    }
}

fn seed(float_m: f64, extra: &str) -> FaceGearDrive {
    let text = example("seed-helicopter.toml").replacen(
        "float_offset_m = 1.0e-4",
        &format!("float_offset_m = {float_m:e}"),
        1,
    ) + extra;
    match Design::from_toml_str(&text, "seed.toml").unwrap() {
        Design::FaceGear(d) => d,
        Design::Spur(_) => panic!("a face-gear file"),
    }
}

/// The pinion roll t* where the drive flank of pinion tooth j crosses the line of action at φ1,
/// found independently of the TE search: the line of action is the common internal tangent of
/// the base circles through the pitch point at ±α_w; the one on which the nominal flanks touch
/// is the drive side. Bisection of the flank point's signed distance to that line.
fn roll_on_line_of_action(p: &SpurPair, j: i32, phi1: f64, sign: f64) -> Option<f64> {
    let a = p.centre_distance_m().unwrap();
    let aw = p.working_pressure_angle_rad().unwrap();
    let r1 = a * p.pinion.pitch_radius_m() / (p.pinion.pitch_radius_m() + p.gear.pitch_radius_m());
    let pitch_point = Vector2::new(0.0, r1);
    let dir = Vector2::new(aw.cos(), sign * aw.sin());
    let normal = Vector2::new(-dir.y, dir.x);
    let pose = p.pinion_pose(phi1 + 2.0 * PI * f64::from(j) / f64::from(p.pinion.teeth));
    let dist = |t: f64| {
        let (q, _) = p.pinion.involute_point(ToothSide::Left, t);
        let v = pose * Point3::new(q.x, q.y, 0.0);
        (Vector2::new(v.x, v.y) - pitch_point).dot(&normal)
    };
    let (mut lo, mut hi) = (p.pinion.form_roll_rad(), p.pinion.tip_roll_rad());
    let (flo, fhi) = (dist(lo), dist(hi));
    if flo * fhi > 0.0 {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if dist(mid) * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[test]
fn nominal_spur_flanks_have_zero_unloaded_te() {
    let p = spur("");
    let te = p.unloaded_te(20, 1).unwrap();
    for c in &te.points {
        assert!(c.unloaded_te_m.abs() <= 1e-12, "{c:?}");
    }
}

/// Linear tip relief C_a from roll t_s: in the single-pair zone the TE is the relief of the
/// contact at t*, less the curvature term of a sloped relief (the minimum of
/// δ* + δ′·Δs + ½κΔs² over the arc length Δs):
///
/// ```text
/// e = δ(t*) − δ′²/(2κ),   δ′ = C_a/((t_a − t_s)·r_b1·t*),   κ = 1/(r_b1·t*) + 1/(a·sin α_w − r_b1·t*)
/// ```
/// The next term is cubic in the shift δ′/κ of the contact (the involutes' curvature changes
/// along the profile, dρ/ds = 1/t): ∝ C_a³, measured 1.05e-9 m at C_a = 20 µm, so 1.3e-10 m at
/// the 10 µm used here. At 1 µm the curvature term itself (3e-10 m) is below 1e-9 m, and the TE is
/// the relief at the contact, δ(t*), to 1e-9 m.
#[test]
fn spur_tip_relief_te_is_the_relief_on_the_line_of_action() {
    let ts = 0.33;
    for (ca, expect_curvature_term) in [(1e-6, false), (1e-5, true)] {
        let p = spur(&format!(
            "\n[modification.pinion]\ntip_relief_m = {ca:e}\ntip_relief_start_roll_rad = {ts}\n"
        ));
        let nominal = spur("");
        let te = p.unloaded_te(40, 1).unwrap();
        let a = p.centre_distance_m().unwrap();
        let aw = p.working_pressure_angle_rad().unwrap();
        let rb1 = p.pinion.base_radius_m();
        let loa = a * aw.sin();
        let t_start =
            (loa - (p.gear.tip_radius_m().powi(2) - p.gear.base_radius_m().powi(2)).sqrt()) / rb1;
        let ta = p.pinion.tip_roll_rad();
        // The drive side's line of action: the nominal flanks touch on it.
        let sign = [1.0, -1.0]
            .into_iter()
            .find(|&s| {
                roll_on_line_of_action(&nominal, 0, 0.0, s).is_some_and(|t| {
                    nominal
                        .modified_gap_m(0, 0.0, 0.0, 0.0, t)
                        .unwrap()
                        .is_some_and(|(g, _)| g.abs() < 1e-12)
                })
            })
            .unwrap();
        let mut single = 0;
        let mut max_term: f64 = 0.0;
        let mut max_dev: f64 = 0.0;
        for c in &te.points {
            let on: Vec<(i32, f64)> = (-3..=3)
                .filter_map(|j| roll_on_line_of_action(&p, j, c.phi1_rad, sign).map(|t| (j, t)))
                .filter(|&(_, t)| t >= t_start && t <= ta)
                .collect();
            // One pair on the line of action, and it carries the mesh: near the end of the
            // single-pair zone the relieved pair lags so far that the next pair's flank meets the
            // gear's tip edge first (outside the line of action: that is not this closed form).
            if on.len() != 1 || on[0].0 != c.pair {
                continue;
            }
            let t = on[0].1;
            let k = ca / (ta - ts);
            let rho1 = rb1 * t;
            let kappa = 1.0 / rho1 + 1.0 / (loa - rho1);
            let slope = k / rho1;
            // Skip the transition near the start, where the minimum straddles the kink
            // (within 3 shifts δ′/κ of it).
            let shift_rad = slope / kappa / rho1;
            if t > ts && t - ts < 3.0 * shift_rad {
                continue;
            }
            single += 1;
            let (delta, term) = if t > ts {
                (k * (t - ts), slope * slope / (2.0 * kappa))
            } else {
                (0.0, 0.0)
            };
            max_term = max_term.max(term);
            let expected = delta - term;
            max_dev = max_dev.max((c.unloaded_te_m - expected).abs());
            assert!(
                (c.unloaded_te_m - expected).abs() <= 1e-9,
                "C_a {ca}: phi1 {} t* {t}: TE {} vs closed form {expected} (δ {delta}, term {term})",
                c.phi1_rad,
                c.unloaded_te_m
            );
            if !expect_curvature_term {
                assert!((c.unloaded_te_m - delta).abs() <= 1e-9, "{c:?}");
            }
        }
        assert!(single >= 6, "single-pair positions: {single}");
        if expect_curvature_term {
            // The curvature term is real: without it the closed form would miss by > 20 nm.
            assert!(max_term > 2e-8, "{max_term}");
        }
        eprintln!(
            "C_a {ca}: {single} single-pair positions, max |TE - closed form| {max_dev:e} m, max curvature term {max_term:e} m, TE p-p {:e} m",
            te.peak_to_peak_m
        );
    }
}

#[test]
fn nominal_face_gear_flanks_have_zero_unloaded_te_at_every_float() {
    for float in [0.0, 5e-5, 1e-4] {
        let d = seed(float, "");
        let te = d.unloaded_te(ToothSide::Left, 8, 1).unwrap();
        for c in &te.points {
            assert!(c.unloaded_te_m.abs() <= 1e-12, "float {float}: {c:?}");
        }
        eprintln!(
            "float {float}: max |TE| {:e}",
            te.points
                .iter()
                .map(|c| c.unloaded_te_m.abs())
                .fold(0.0, f64::max)
        );
    }
}
