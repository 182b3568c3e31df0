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

/// The Hessian of the gap g(z_1, t_1) of pair k around (z, t) with the mesh at (φ1, φ2), by
/// central differences (steps 0.2 mm and 2 mrad: the gap's quartic terms contribute < 1e-4 of
/// it); with `modified`, the gap between the modified flanks.
#[allow(clippy::too_many_arguments)]
fn gap_hessian(
    d: &FaceGearDrive,
    k: i32,
    phi1: f64,
    phi2: f64,
    z: f64,
    t: f64,
    modified: bool,
) -> [[f64; 2]; 2] {
    let (hz, ht) = (2e-4, 2e-3);
    let g = |dz: f64, dt: f64| {
        let r = if modified {
            d.modified_gap_root(ToothSide::Left, -k, k, phi1, phi2, z + dz, t + dt, None)
        } else {
            d.gap_root(ToothSide::Left, -k, k, phi1, phi2, z + dz, t + dt, None)
        };
        r.unwrap().unwrap().gap_m
    };
    let g0 = g(0.0, 0.0);
    let zz = (g(hz, 0.0) - 2.0 * g0 + g(-hz, 0.0)) / (hz * hz);
    let tt = (g(0.0, ht) - 2.0 * g0 + g(0.0, -ht)) / (ht * ht);
    let zt = (g(hz, ht) - g(hz, -ht) - g(-hz, ht) + g(-hz, -ht)) / (4.0 * hz * ht);
    [[zz, zt], [zt, tt]]
}

/// The face-gear drive at zero float with linear tip relief C_a = 10 µm from t_s (a quarter
/// into the single-pair zone): where one pair engages, the TE is the minimum of the quadratic
/// model of the nominal gap plus the relief over the flank,
///
/// ```text
/// e = 0                              t* ≤ t_s
/// e = ½·H_eff·(t* − t_s)²            0 < t* − t_s < k/H_eff   (the minimum sits at the kink t_s)
/// e = δ(t*) − k²/(2·H_eff)           t* − t_s ≥ k/H_eff
/// k = C_a/(t_a − t_s),   H_eff = H_tt − H_tz²/H_zz
/// ```
/// with H the Hessian of the nominal gap in (z_1, t_1) at the contact (central differences).
/// The face gear's flank is nearly the shaper's (Ns = 28 against N1 = 25), so the relative
/// curvature across the profile is ten times smaller than a spur pair's and the minimum moves
/// far: k/H_eff ≈ 0.033 rad of roll, over which the pinion's radius of curvature r_b1·t changes
/// by ≈ 7 %. The cubic term of the gap over that shift is a third of it: the bound stated is
/// |e − model| ≤ 3 % of the model (+1e-12 m). Exactly, e ≤ δ(t*) (g_0 = 0 at the nominal
/// contact) and e = 0 before the relief starts.
#[test]
fn face_gear_tip_relief_te_at_zero_float_is_the_relief_less_the_curvature_term() {
    let nominal = seed(0.0, "");
    let side = ToothSide::Left;
    let positions = 24;
    let tca = nominal.tca(side, positions, 1, 2).unwrap();
    let (a, b) = nominal.engagement_interval(side).unwrap();
    let pitch = 2.0 * PI / f64::from(nominal.pinion.teeth);
    let single = |phi1: f64| {
        (-4..=4)
            .filter(|&k| {
                let p = phi1 + pitch * f64::from(k);
                p >= a && p <= b
            })
            .count()
            == 1
    };
    let rolls: Vec<f64> = tca
        .points
        .iter()
        .filter(|c| single(c.phi1_rad))
        .map(|c| c.pinion_roll_rad)
        .collect();
    let lo = rolls.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = rolls.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ts = lo + 0.25 * (hi - lo);
    let ca = 1e-5;
    let d = seed(
        0.0,
        &format!(
            "\n[modification.pinion]\ntip_relief_m = {ca:e}\ntip_relief_start_roll_rad = {ts}\n"
        ),
    );
    let ta = d.pinion.tip_roll_rad();
    let k_slope = ca / (ta - ts);
    let te = d.unloaded_te(side, positions, 1).unwrap();
    let mut checked = 0;
    let mut max_dev: f64 = 0.0;
    for (c, n) in te.points.iter().zip(&tca.points) {
        if !single(c.phi1_rad) || c.pair != n.pair {
            continue;
        }
        let t = n.pinion_roll_rad;
        let delta = if t > ts { k_slope * (t - ts) } else { 0.0 };
        assert!(c.unloaded_te_m <= delta + 1e-12, "{c:?}");
        let h = gap_hessian(
            &nominal,
            n.pair,
            n.phi1_rad,
            n.phi2_rad,
            n.pinion_axial_m,
            t,
            false,
        );
        let h_eff = h[1][1] - h[0][1] * h[0][1] / h[0][0];
        // The minimum of ½·H_eff·Δt² + k·(t* + Δt − t_s)⁺: at Δt = −k/H_eff if that stays above
        // the start, else at the start's kink.
        let shift = k_slope / h_eff;
        let expected = if t <= ts {
            0.0
        } else if t - ts >= shift {
            delta - k_slope * k_slope / (2.0 * h_eff)
        } else {
            0.5 * h_eff * (t - ts).powi(2)
        };
        let term = delta - expected;
        let dev = (c.unloaded_te_m - expected).abs();
        if expected > 0.0 {
            max_dev = max_dev.max(dev / expected);
        }
        assert!(
            dev <= 0.03 * expected + 1e-12,
            "phi1 {}: TE {} vs {expected} (δ {delta}, curvature term {term})",
            c.phi1_rad,
            c.unloaded_te_m
        );
        if t > ts {
            checked += 1;
        }
    }
    assert!(checked >= 3, "{checked}");
    eprintln!(
        "face gear tip relief: {checked} relieved single-pair positions, max |TE − model|/model {max_dev:e}, TE p-p {:e} m",
        te.peak_to_peak_m
    );
}

/// The Hertz ellipse of two bodies whose gap is A·x² + B·y² (A ≤ B) under load P, effective
/// modulus E* (Johnson, Contact Mechanics, §3.5 and §4.2): with e² = 1 − (b/a)²,
///
/// ```text
/// B/A = ((a/b)²·E(e) − K(e)) / (K(e) − E(e)),    a³ = 3P·(K(e) − E(e)) / (2·E*·e²·A)
/// ```
/// (the semi-axis a lies along the direction of A). K, E by the arithmetic-geometric mean.
fn hertz_semi_axes(a_curv: f64, b_curv: f64, load_n: f64, e_star_pa: f64) -> (f64, f64) {
    let ke = |e: f64| {
        let (mut a, mut g) = (1.0, (1.0 - e * e).sqrt());
        let mut sum = 0.5 * e * e;
        let mut p = 0.5;
        for _ in 0..40 {
            let an = 0.5 * (a + g);
            let c = 0.5 * (a - g);
            g = (a * g).sqrt();
            a = an;
            p *= 2.0;
            sum += p * c * c;
        }
        let k = PI / (2.0 * a);
        (k, k * (1.0 - sum))
    };
    let ratio = |e: f64| {
        let (k, ee) = ke(e);
        let ab2 = 1.0 / (1.0 - e * e);
        (ab2 * ee - k) / (k - ee)
    };
    let target = b_curv / a_curv;
    let (mut lo, mut hi) = (1e-9, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let e = 0.5 * (lo + hi);
    let (k, ee) = ke(e);
    let a = (3.0 * load_n * (k - ee) / (2.0 * e_star_pa * e * e * a_curv)).cbrt();
    (a, a * (1.0 - e * e).sqrt())
}

/// Lead crowning C_β = 10 µm centred at z_c on the seed design: the crown adds K = 8·C_β/b² to
/// the gap's second derivative along the lead, which (i) moves the unloaded contact from the
/// nominal z_0 toward z_c by the quadratic model's fraction, Δz = K·(z_c − z_0)/(H_eff + K),
/// H_eff = H_zz − H_zt²/H_tt (the face gear's own lead mismatch holds it back; on the spur pair,
/// with no mismatch, it goes all the way: the next test). The model's error is the nominal gap's
/// cubic term over the move, so it must shrink in proportion to the move: the observed order
/// over z_c = 1.25, 2.5, 5 mm is asserted in [0.8, 1.2] and the error below 5 % at the largest
/// move (1.7 mm). (ii) The TE there is the model's ½·(H_eff·K/(H_eff + K))·(z_c − z_0)², to the
/// same order. (iii) The crown shortens the Hertz ellipse as the curvature sum predicts: the
/// semi-axes from the modified gap's Hessian equal those from the nominal Hessian plus K along the
/// lead to 0.3 % (central differences of the gap, 1e-3 of K).
#[test]
fn lead_crowning_moves_the_contact_to_the_crown_and_shortens_the_hertz_ellipse() {
    let c_beta = 1e-5;
    let side = ToothSide::Left;
    let nominal = seed(1e-4, "");
    let n = nominal.tca(side, 4, 1, 2).unwrap().points[0];
    let (z0, t0) = (n.pinion_axial_m, n.pinion_roll_rad);
    let h0 = gap_hessian(&nominal, n.pair, n.phi1_rad, n.phi2_rad, z0, t0, false);
    let h_eff = h0[0][0] - h0[0][1] * h0[0][1] / h0[1][1];
    let b = nominal.pinion.face_width_m;
    let kc = 8.0 * c_beta / (b * b);
    let mut errors = Vec::new();
    let mut crowned = None;
    for zc in [1.25e-3, 2.5e-3, 5e-3] {
        let d = seed(
            1e-4,
            &format!(
                "\n[modification.pinion]\ncrowning_m = {c_beta:e}\ncrowning_offset_m = {zc:e}\n"
            ),
        );
        let te = d.unloaded_te(side, 4, 1).unwrap().points[0];
        assert_eq!(te.pair, n.pair);
        let dd = zc - z0;
        let dz = kc * dd / (h_eff + kc);
        let moved = te.pinion_axial_m - z0;
        let te_model = 0.5 * h_eff * kc / (h_eff + kc) * dd * dd;
        let err = (moved - dz).abs() / dz.abs();
        let err_te = (te.unloaded_te_m - te_model).abs() / te_model;
        eprintln!(
            "crown at {zc:e}: contact z {:e} (nominal {z0:e}, model {:e}, error {err:.4}); TE {:e} (model {te_model:e}, error {err_te:.4})",
            te.pinion_axial_m,
            z0 + dz,
            te.unloaded_te_m
        );
        assert!(moved > 0.0 && moved < dd, "toward the crown, not past it");
        errors.push((dz.abs(), err, err_te));
        crowned = Some(d);
    }
    for w in errors.windows(2) {
        let order = (w[1].1 / w[0].1).ln() / (w[1].0 / w[0].0).ln();
        assert!(
            (0.8..=1.2).contains(&order),
            "order of the position error {order}"
        );
    }
    let last = errors[errors.len() - 1];
    assert!(last.1 < 0.05 && last.2 < 0.05, "{last:?}");
    let d = crowned.unwrap();
    // (iii) The Hessian of the modified gap at the nominal contact, against nominal + K along z.
    let hm = gap_hessian(&d, n.pair, n.phi1_rad, n.phi2_rad, z0, t0, true);
    assert!(
        ((hm[0][0] - h0[0][0]) - kc).abs() <= 1e-3 * kc,
        "{} vs {kc}",
        hm[0][0] - h0[0][0]
    );
    // Principal relative curvatures in metres: t_1 to arc length s = r_b1·t_1 ds.
    let ds_dt = d.pinion.base_radius_m() * t0;
    let principal = |h: [[f64; 2]; 2]| {
        let (zz, zs, ss) = (h[0][0], h[0][1] / ds_dt, h[1][1] / (ds_dt * ds_dt));
        let mean = 0.5 * (zz + ss);
        let dev = (0.25 * (zz - ss).powi(2) + zs * zs).sqrt();
        // gap = ½·Δᵀ·H·Δ = A·x² + B·y²: A, B are half the eigenvalues.
        (0.5 * (mean - dev), 0.5 * (mean + dev))
    };
    let e_star = d.material.youngs_modulus_pa / (2.0 * (1.0 - d.material.poisson_ratio.powi(2)));
    let load = 400.0 / d.pinion.base_radius_m();
    let (a0, b0) = principal(h0);
    let (am, bm) = principal(hm);
    let mut h_sum = h0;
    h_sum[0][0] += kc;
    let (asum, bsum) = principal(h_sum);
    let nominal_ellipse = hertz_semi_axes(a0, b0, load, e_star);
    let measured = hertz_semi_axes(am, bm, load, e_star);
    let predicted = hertz_semi_axes(asum, bsum, load, e_star);
    eprintln!("Hertz semi-axes (m): nominal {nominal_ellipse:?}, crowned (modified gap) {measured:?}, nominal + 8c/b² {predicted:?}");
    assert!((measured.0 - predicted.0).abs() <= 3e-3 * predicted.0);
    assert!((measured.1 - predicted.1).abs() <= 3e-3 * predicted.1);
    // The crown shortens the long axis.
    assert!(
        measured.0 < 0.95 * nominal_ellipse.0,
        "{measured:?} vs {nominal_ellipse:?}"
    );
}

/// On the spur pair (line contact along the face), the crown alone decides where the contact
/// sits: at its centre z_c, to the search's resolution.
#[test]
fn spur_crowning_puts_the_contact_at_the_crown_centre() {
    for zc in [0.0, 4e-3, -6e-3] {
        let p = spur(&format!(
            "\n[modification.pinion]\ncrowning_m = 1e-5\ncrowning_offset_m = {zc:e}\n"
        ));
        let te = p.unloaded_te(6, 1).unwrap();
        for c in &te.points {
            // Golden section to 0.618^40 of the face width: 1e-10 m; the gap's minimum is
            // flat (quadratic), so the position is resolved to ~√(1e-16 m / K) ≈ 1e-7 m.
            assert!((c.pinion_axial_m - zc).abs() < 1e-6, "{zc}: {c:?}");
            // Zero TE: at the crown's centre the crown removes nothing.
            assert!(c.unloaded_te_m.abs() < 1e-12, "{c:?}");
        }
    }
}

/// The exported surfaces carry the modification: every flank point of the pinion moves by
/// −δ(t, z) along its nominal normal and every face-gear flank point by +δ_s(θ_s, u_s − x_mid)
/// (the shaper cuts less), to rounding; the other regions do not move.
#[test]
fn modified_surfaces_move_the_flank_points_by_the_removal() {
    let d = seed(
        1e-4,
        "\n[modification.pinion]\ntip_relief_m = 1e-5\ntip_relief_start_diameter_m = 0.0628\ncrowning_m = 5e-6\n\
         [modification.shaper]\nroot_relief_m = 4e-6\nroot_relief_start_diameter_m = 0.070\n",
    );
    let nominal = d.pinion.tooth_surface(5, 8).unwrap();
    let modified = d.modified_pinion_tooth_surface(5, 8).unwrap();
    let mut moved = 0;
    for i in 0..nominal.points_m.len() {
        let p0 = nalgebra::Vector3::from(nominal.points_m[i]);
        let p1 = nalgebra::Vector3::from(modified.points_m[i]);
        let n = nalgebra::Vector3::from(nominal.normals[i]);
        let [z, t] = nominal.params[i];
        let expected = if nominal.regions[i] == geometry::SurfaceRegion::Flank {
            d.pinion_modification.removal_m(t, z)
        } else {
            0.0
        };
        assert!(((p0 - p1).dot(&n) - expected).abs() < 1e-15, "{i}");
        assert!(((p0 - p1) - expected * n).norm() < 1e-15);
        moved += usize::from(expected > 0.0);
    }
    assert!(moved > 10, "{moved}");
    let face0 = d.face_tooth_surface(3, 6).unwrap();
    let face1 = d.modified_face_tooth_surface(3, 6).unwrap();
    let mut moved = 0;
    for i in 0..face0.points_m.len() {
        let p0 = nalgebra::Vector3::from(face0.points_m[i]);
        let p1 = nalgebra::Vector3::from(face1.points_m[i]);
        let n = nalgebra::Vector3::from(face0.normals[i]);
        let expected = if face0.regions[i] == geometry::SurfaceRegion::Flank {
            let [r, theta] = face0.params[i];
            let fp = d.flank_point_at_radius(face0.sides[i], r, theta).unwrap();
            d.shaper_modification
                .removal_m(theta, fp.u_s_m - d.mid_face_m())
        } else {
            0.0
        };
        // 1e-14 m: the flank point is re-solved at its radius (Newton to 1e-14 relative).
        assert!(((p1 - p0).dot(&n) - expected).abs() < 1e-14, "{i}");
        moved += usize::from(expected > 0.0);
    }
    assert!(moved > 3, "{moved}");
}

/// A typo, an unknown member, a shaper on a spur pair, or an out-of-range start: refused with
/// the file, the key, the value and the valid range, never ignored.
#[test]
fn bad_modification_sections_are_refused_naming_the_key() {
    let face = |extra: &str| {
        let text = example("seed-helicopter.toml") + extra;
        Design::from_toml_str(&text, "seed.toml")
            .unwrap_err()
            .to_string()
    };
    let e = face("\n[modification.pinion]\ntip_releif_m = 1e-5\n");
    assert!(e.contains("seed.toml") && e.contains("tip_releif_m"), "{e}");
    let e = face("\n[modification.gear]\ncrowning_m = 1e-6\n");
    assert!(e.contains("gear"), "{e}");
    // Start diameter above the seed pinion's tip diameter 2·33.75 mm.
    let e =
        face("\n[modification.pinion]\ntip_relief_m = 1e-5\ntip_relief_start_diameter_m = 0.07\n");
    assert!(
        e.contains("modification.pinion.tip_relief_start_diameter_m")
            && e.contains("0.07")
            && e.contains("6.75e-2"),
        "{e}"
    );
    // 5 % of the 2.5 mm module is 125 µm.
    let e = face("\n[modification.shaper]\ncrowning_m = 2e-4\n");
    assert!(
        e.contains("modification.shaper.crowning_m") && e.contains("1.25e-4"),
        "{e}"
    );
    let text = example("spur-validation.toml") + "\n[modification.shaper]\ncrowning_m = 1e-6\n";
    let e = Design::from_toml_str(&text, "spur.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("modification.shaper") && e.contains("spur"),
        "{e}"
    );
}
